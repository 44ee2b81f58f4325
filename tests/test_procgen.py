"""Generated scenes: reproducible, walled correctly, valid, placeable and passable."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crowdsteer.world.builder import build_world
from crowdsteer.world.geometry import min_distance
from crowdsteer.world.lps import least_passage_space
from crowdsteer.world.procgen import PRESETS, GenConfig, generate, passage_m, wall_boxes
from crowdsteer.world.scenario import load_scenario

SEEDS = range(0, 12)


def test_same_seed_same_scene_and_seeds_differ():
    a, b, c = generate(3), generate(3), generate(4)
    assert a.scenario == b.scenario and a.boxes == b.boxes
    assert a.boxes != c.boxes


def test_walls_enclose_a_rectangle_with_a_0_2_m_band():
    boxes = wall_boxes([(0.0, 4.0, -1.0, 1.0)])
    inner = np.array([[0.05, 0.0], [3.95, 0.0], [2.0, 0.95], [2.0, -0.95]])
    b = np.array(boxes)
    inside_any = lambda p: ((b[:, 0] <= p[0]) & (p[0] <= b[:, 1]) & (b[:, 2] <= p[1])  # noqa: E731
                            & (p[1] <= b[:, 3])).any()  # fmt: skip
    assert not any(inside_any(p) for p in inner)  # the free rectangle stays free
    for p in ([-0.1, 0.0], [4.1, 0.0], [2.0, 1.1], [2.0, -1.1], [-0.1, 1.1]):
        assert inside_any(p), p  # the band is walled all round, corners included
    assert not inside_any([2.0, 1.3])  # and only 0.2 m thick


@pytest.mark.parametrize(
    ("preset", "seed"),
    [("train", s) for s in SEEDS]
    + [
        ("crowd", 3000),
        ("crowd", 3001),
        ("tight-near", 5000),
        ("tight-near", 5001),
        ("pinch", 7),
        ("ranks", 11),
        ("ranks", 12),
    ],
)
def test_generated_scene_is_valid_placeable_and_passable(tmp_path, preset, seed):
    scene = generate(seed, PRESETS[preset])
    scenario = load_scenario(scene.write(tmp_path))  # the scenario validator
    world = build_world(scenario, lidar=False, depth=False)
    rects, circles = world.static_map
    bounds = (rects[:, 0].min() - 1, rects[:, 0].max() + 1, rects[:, 1].min() - 1,
              rects[:, 1].max() + 1)  # fmt: skip
    for s in range(3):
        ep = world.sample(100 + s)  # seeds the generator did not check
        start, goal = ep.robot_poses[0, :2], ep.goals[0]
        assert min_distance(np.vstack([start, ep.targets[0]]), rects, circles).min() > 0.177
        if len(ep.pedestrians.start):
            assert min_distance(ep.pedestrians.start, rects, circles).min() > 0.3
            # Nobody spawns on the robot.
            assert np.linalg.norm(ep.pedestrians.start - start, axis=1).min() >= 0.6
        lps = least_passage_space(rects, circles, start, goal, bounds, 0.05)
        assert 0.6 - 1e-6 < lps < 20.0, (seed, lps)  # a Turtlebot fits; the walls are closed


def test_config_is_checked():
    with pytest.raises(ValueError, match="patterns"):
        GenConfig(patterns=("rank", "stampede"))
    with pytest.raises(ValueError, match="pinch_gap_m"):
        GenConfig(pinch_gap_m=(0.3, 0.5))
    with pytest.raises(ValueError, match="width_m"):
        GenConfig(width_m=(3.0, 2.0))
    with pytest.raises(ValueError, match="start_clear_m"):
        GenConfig(start_clear_m=0.5)
    with pytest.raises(ValueError, match="min_passage_m"):
        GenConfig(min_passage_m=0.75)  # above the narrowest gap drawn (0.7 m by default)
    with pytest.raises(ValueError, match="min_passage_m"):
        GenConfig(min_passage_m=0.5)
    with pytest.raises(ValueError, match="rank_gap_m"):
        GenConfig(rank_gap_m=-1.0)


@pytest.mark.parametrize("preset", ["pinch", "tight-near"])
def test_first_obstacles_come_as_near_as_start_clear_m_and_no_nearer(preset):
    """Obstacles on the first leg (along +x from the origin) begin from ``start_clear_m``
    ahead, less half a pinch's 0.3 m depth; presets "pinch" and "tight-near" draw them from
    1.5 m, so some come nearer than the 3 m that every other preset keeps."""
    from crowdsteer.world import procgen

    cfg = procgen.PRESETS[preset]
    assert cfg.start_clear_m == 1.5
    nearest = []
    for seed in range(12):
        rng = np.random.default_rng([seed, 0x5CE9E])
        legs = procgen._route(rng, cfg)
        b = procgen._Builder(rng, cfg, legs)
        b.rooms_and_branches()
        b.pinches_and_boxes()
        first = [o for o in b.obstacles if abs(o[2] + o[3]) / 2 < legs[0].width / 2 and o[1] <
                 legs[0].length]  # fmt: skip
        if first:
            nearest.append(min(o[0] for o in first))
    assert nearest and min(nearest) >= 1.5 - 0.15 - 1e-9
    assert min(nearest) < 2.85  # nearer than the default's 3 m less half a partition


def test_chicanes_alternate_sides_and_leave_a_turtlebot_room():
    from crowdsteer.world import procgen

    cfg = procgen.PRESETS["chicane"]
    seen = 0
    for seed in range(8):
        rng = np.random.default_rng(seed)
        legs = [procgen.Leg(np.zeros(2), np.array([1.0, 0.0]), 12.0, 2.4)]
        b = procgen._Builder(rng, cfg, legs)
        b.chicanes()
        blocks = sorted(b.obstacles)  # along +x: (x0, x1, y0, y1)
        assert 2 <= len(blocks) <= 3
        seen += len(blocks)
        gap_sides = []
        for x0, x1, y0, y1 in blocks:
            assert 0.3 - 1e-9 <= x1 - x0 <= 1.0 + 1e-9  # depth
            at_right = abs(y0 + 1.2) < 1e-9  # the block stands on the right wall
            gap = 1.2 - y1 if at_right else y0 + 1.2
            assert cfg.pinch_gap_m[0] - 1e-9 <= gap <= cfg.pinch_gap_m[1] + 1e-9
            gap_sides.append(at_right)
        assert all(a != c for a, c in zip(gap_sides, gap_sides[1:], strict=False))
        assert all(n[0] - p[1] >= 1.2 - 1e-9 for p, n in zip(blocks, blocks[1:], strict=False))
    assert seen >= 16
    # Whole scenes keep a way through (older presets keep their scenes: the suite test below).
    for seed in range(3):
        scene = generate(seed, cfg)
        goal = scene.scenario["robots"][0]["goal"]
        assert passage_m(scene.boxes, np.array([goal["x"], goal["y"]])) >= 0.65


def test_robot_aware_share_and_pattern_choice_are_honoured():
    blind = [generate(s, GenConfig(robot_aware_share=0.0)) for s in range(6)]
    aware = [generate(s, GenConfig(robot_aware_share=1.0)) for s in range(6)]
    groups = lambda scenes: [g for sc in scenes for g in sc.scenario.get("pedestrians", [])  # noqa: E731
                             if g.get("behaviour") != "stand"]  # fmt: skip
    assert groups(blind) and not any(g["robot_aware"] for g in groups(blind))
    assert groups(aware) and all(g["robot_aware"] for g in groups(aware))
    ranks = [generate(s, GenConfig(patterns=("rank",), turns=(0, 0), width_m=(3.0, 4.0)))
             for s in range(4)]  # fmt: skip
    assert all(g.get("layout") == "row" for g in groups(ranks))


def _rank_gaps(seed: int, cfg: GenConfig) -> tuple[int, list[float]]:
    """(number of ranks, gaps in m between neighbouring spawn rows) of a generated scene."""
    rows = [g for g in generate(seed, cfg).scenario["pedestrians"] if g.get("layout") == "row"]
    xs = sorted(g["spawn"]["x"][0] for g in rows)
    return len(rows), [b - a for a, b in zip(xs, xs[1:], strict=False)]


def test_ranks_preset_keeps_its_ranks_apart_and_draws_several():
    cfg = PRESETS["ranks"]
    drawn = [_rank_gaps(s, cfg) for s in range(20)]
    for s, (_, gaps) in enumerate(drawn):
        assert all(gap >= cfg.rank_gap_m - 1e-3 for gap in gaps), s
    per_scene = [n for n, _ in drawn]
    # Three patterns in six are ranks, 4-6 groups a scene: ~2.5 ranks where the gap allows.
    assert 1.5 <= np.mean(per_scene) <= 3.5 and max(per_scene) >= 3
    # Unchecked ranks (rank_gap_m 0, every other preset) may walk inside each other.
    loose = dataclasses.replace(cfg, rank_gap_m=0.0)
    close = sum(any(gap < cfg.rank_gap_m for gap in _rank_gaps(s, loose)[1]) for s in range(20))
    assert close > 0


def test_the_shipped_validation_suite_is_what_the_generator_writes(tmp_path):
    from crowdsteer.paths import scenarios_dir, sdf_dir
    from crowdsteer.world.procgen import PRESETS, VALIDATION_SEED
    from crowdsteer.world.scenario import expand_scenarios

    names = expand_scenarios(["val-*"])
    assert len(names) == 48 and {n.rsplit("-", 1)[0] for n in names} == {
        "val-narrow", "val-occluded", "val-dense", "val-static", "val-chicane",
        "val-pinch"}  # fmt: skip
    second = expand_scenarios(["val2-*"])  # a held-out family outside the val-* suite
    assert len(second) == 8 and {n.rsplit("-", 1)[0] for n in second} == {"val2-ranks"}
    names += second
    for name in names:
        preset, k = name.split("-")[1], int(name.rsplit("-", 1)[1])
        path = generate(VALIDATION_SEED + k, PRESETS[preset], name=name).write(tmp_path)
        assert path.read_text() == (scenarios_dir() / f"{name}.yaml").read_text(), name
        assert (tmp_path / "worlds" / f"{name}.sdf").read_text() == (
            sdf_dir() / "worlds" / f"{name}.sdf"
        ).read_text()


def test_a_seed_without_room_for_a_walker_is_resampled_and_good_seeds_are_kept(tmp_path):
    """Generator seed 21 has a walker spawn region that some episode seeds crowd out (72 among
    them): World.sample draws again from derived seeds, and a seed that samples keeps its
    episode exactly."""
    from crowdsteer.world.sampling import PlacementError, sample_episode

    sc = load_scenario(generate(21, GenConfig(), name="crowded").write(tmp_path))
    world = build_world(sc, lidar=False, depth=False)
    with pytest.raises(PlacementError, match="no free position"):
        sample_episode(sc, 72, world.static_map)
    ep = world.sample(72)
    assert ep.pedestrians.start.shape[0] == sc.num_pedestrians
    same = sample_episode(sc, 5, world.static_map)
    assert np.array_equal(world.sample(5).pedestrians.start, same.pedestrians.start)
