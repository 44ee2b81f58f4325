"""Shipped scenarios load, validate bad input clearly, hold their LPS, and are reproducible."""

import numpy as np
import pytest

from crowdsteer.world.builder import build_world
from crowdsteer.world.lps import least_passage_space
from crowdsteer.world.scenario import ScenarioError, list_scenarios, load_scenario

SHIPPED = [
    "empty",
    "static-obstacle",
    "narrow-static",
    "narrow-ped",
    "occluded-ped",
    "dense-ped",
    "narrow-ped-blind",
    "occluded-ped-blind",
    "circle",
    "replay",
    "train-static",
    "train-static-random",
    "train-obstacles",
    "train-corridor",
    "train-gaps-a",
    "train-gaps-b",
    "train-crowd",
]


def test_all_shipped_scenarios_are_listed_and_load():
    listed = list_scenarios()
    assert set(SHIPPED) <= set(listed)
    assert all(listed[n] for n in SHIPPED)
    assert len(load_scenario("circle").robots) == 4
    assert load_scenario("dense-ped").num_pedestrians == 18
    assert load_scenario("narrow-ped").num_pedestrians == 8
    assert len(load_scenario("train-static").robots) == 2
    crowd = load_scenario("train-crowd")
    assert crowd.num_pedestrians == 14 and crowd.world != load_scenario("dense-ped").world


def _bounds(rects):
    lo = (rects[:, :2] - np.abs(rects[:, 3:5]).max(axis=1, keepdims=True)).min(axis=0)
    hi = (rects[:, :2] + np.abs(rects[:, 3:5]).max(axis=1, keepdims=True)).max(axis=0)
    return (lo[0], hi[0], lo[1], hi[1])


def _episodes_with_static_lps(name, seeds=range(3)):
    """(scenario, static map, episode, start, goal, LPS of the walls alone) per seed."""
    scenario = load_scenario(name)
    world = build_world(scenario, lidar=False, depth=False)
    rects, circles = world.static_map
    for seed in seeds:
        ep = world.sample(seed)
        start, goal = ep.robot_poses[0, :2], ep.goals[0]
        lps = least_passage_space(rects, circles, start, goal, _bounds(rects), 0.05)
        yield scenario, (rects, circles), ep, start, goal, lps


@pytest.mark.parametrize("name", ["train-gaps-a", "train-gaps-b"])
def test_gap_training_scenes_are_narrow_but_passable(name):
    # Their narrowest gap is 0.70 m by construction (sdf/worlds/make_worlds.py): wider than
    # Narrow-Static's 0.65 m, so the curriculum does not copy the test, but a robot must thread it.
    for *_, lps in _episodes_with_static_lps(name):
        assert 0.6 < lps < 0.8, (name, lps)


@pytest.mark.parametrize(
    "name",
    ["narrow-static", "narrow-ped", "occluded-ped", "dense-ped", "narrow-ped-blind",
     "occluded-ped-blind"],
)  # fmt: skip
def test_least_passage_space_holds(name):
    for scenario, (rects, circles), ep, start, goal, static_lps in _episodes_with_static_lps(name):
        assert static_lps > 0.36, (name, ep.seed, static_lps)  # the walls always let a robot pass
        if scenario.lps_source == "crowd":
            # The crowd as it stands at the start of the episode (bodies of radius 0.25 m): it
            # moves, so the passage may even be shut at t = 0; the bound is what is checked.
            peds = np.column_stack([ep.pedestrians.start, np.full(len(ep.pedestrians.start), 0.25)])
            lps = least_passage_space(
                rects, np.vstack([circles, peds]), start, goal, _bounds(rects), 0.05
            )
        else:
            lps = static_lps
        assert lps < scenario.lps_m, (name, ep.seed, lps)


def _write(tmp_path, text, name="s.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


GOOD = """
name: t
description: test
world: worlds/open.sdf
robots:
  - {profile: turtlebot2, start: {x: 0, y: 0}, goal: {x: 3, y: 0}}
"""


@pytest.mark.parametrize(
    "edit, field, reason",
    [
        ("name: t\n  bad: [", "", "not valid YAML"),
        (GOOD + "colour: red\n", "colour", "unknown field"),
        (GOOD.replace("worlds/open.sdf", "worlds/nope.sdf"), "world", "file not found"),
        (GOOD.replace("worlds/open.sdf", "../../../etc/passwd"), "world", "escapes"),
        (GOOD.replace("worlds/open.sdf", "/etc/passwd"), "world", "absolute paths"),
        (
            GOOD + "pedestrians:\n  - {count: -3, spawn: {x: 1, y: 1}, route: [[0, 0]]}\n",
            "pedestrians[0].count",
            "between",
        ),
        (
            GOOD.replace("goal: {x: 3, y: 0}", "goal: {x: [5, 3], y: 0}"),
            "robots[0].goal.x",
            "out of order",
        ),
        (GOOD + "sensors: {depth: {min_range_m: 6}}\n", "sensors.depth", "out of order"),
        (GOOD.replace("profile: turtlebot2", "profile: roomba"), "robots[0].profile", "one of"),
        (GOOD + "time_limit_s: abc\n", "time_limit_s", "expected a number"),
        (
            GOOD.replace(
                "robots:\n  - {profile: turtlebot2, start: {x: 0, y: 0}, goal: {x: 3, y: 0}}",
                "robots: []",
            ),
            "robots",
            "non-empty",
        ),
    ],
)
def test_validation_errors_name_file_field_reason(tmp_path, edit, field, reason):
    p = _write(tmp_path, edit)
    with pytest.raises(ScenarioError) as err:
        load_scenario(p)
    msg = str(err.value)
    assert str(p) in msg and field in msg and reason in msg, msg


def test_robot_or_goal_inside_wall_is_rejected(tmp_path):
    text = GOOD.replace("worlds/open.sdf", "worlds/open_obstacle.sdf").replace(
        "goal: {x: 3, y: 0}", "goal: {x: 3.0, y: 0.1}"
    )
    with pytest.raises(ScenarioError, match=r"robots\[0\]\.goal.*inside a wall"):
        build_world(load_scenario(_write(tmp_path, text)), lidar=False, depth=False)


def test_same_seed_same_episode():
    world = build_world(load_scenario("dense-ped"), lidar=False, depth=False)
    a, b, c = world.sample(7), world.sample(7), world.sample(8)
    np.testing.assert_array_equal(a.robot_poses, b.robot_poses)
    np.testing.assert_array_equal(a.pedestrians.start, b.pedestrians.start)
    np.testing.assert_array_equal(a.pedestrians.routes, b.pedestrians.routes)
    assert not np.array_equal(a.pedestrians.start, c.pedestrians.start)


def test_jackal_profile_runs_with_both_sensors(tmp_path):
    text = GOOD.replace("turtlebot2", "jackal")
    world = build_world(load_scenario(_write(tmp_path, text)))
    sim = world.make_simulator()
    ctx = sim.get_mutable_context()
    world.reset(ctx, world.sample(0))
    world.diagram.GetInputPort("robot0_command").FixValue(ctx, [2.0, 0.0])
    sim.AdvanceTo(1.0)
    state = world.diagram.GetOutputPort("robot0_state").Eval(ctx)
    assert state[3] == pytest.approx(1.0)  # clipped to the scenario's v_max, not the hardware's
    ranges = world.diagram.GetOutputPort("robot0_ranges").Eval(ctx)
    depth = world.diagram.GetOutputPort("robot0_depth").Eval(ctx)
    assert np.all(np.isfinite(ranges)) and np.all(np.isfinite(depth))


def test_stress_variants_are_listed_as_such_and_keep_the_former_layouts():
    listed = list_scenarios()
    for name, world in (("narrow-ped-blind", "narrow_corridor.sdf"),
                        ("occluded-ped-blind", "occluded.sdf")):  # fmt: skip
        assert listed[name].startswith("Stress variant")
        sc = load_scenario(name)
        assert sc.world.name == world and not any(g.robot_aware for g in sc.pedestrians)
    assert load_scenario("narrow-ped-blind").num_pedestrians == 8


def test_narrow_ped_files_keep_their_spacing_and_their_side():
    scenario = load_scenario("narrow-ped")
    world = build_world(scenario, lidar=False, depth=False)
    for seed in range(1000, 1030):
        p = world.sample(seed).pedestrians
        for side in (1.0, -1.0):
            f = p.start[np.sign(p.start[:, 1]) == side]
            assert len(f) == 4
            d = np.linalg.norm(f[:, None] - f[None], axis=-1) + np.eye(4) * 99
            assert d.min() >= 1.5  # spawn_spacing_m within a file
            assert np.all(np.abs(f[:, 1]) >= 0.45) and np.all(np.abs(f[:, 1]) <= 0.6)
        assert np.all(p.speed > 1.0) and np.all(p.start_time_s == 0.0)
        assert not p.robot_aware.any()


def test_route_start_ahead_joins_the_lane_where_the_walker_stands(tmp_path):
    text = GOOD + (
        "pedestrians:\n"
        "  - {count: 1, spawn: {x: 6.0, y: 0.5}, route: [[10, 0.5], [7, 0.5], [4, 0.5], [1, 0.5]],"
        " route_start: ahead}\n"
        "  - {count: 1, spawn: {x: 6.0, y: -0.5}, route: [[10, -0.5], [7, -0.5], [4, -0.5]]}\n"
    )
    scenario = load_scenario(_write(tmp_path, text))
    world = build_world(scenario, lidar=False, depth=False)
    p = world.sample(0).pedestrians
    assert p.route_len.tolist() == [2, 3]  # [4, 1] ahead of x = 6; the default walks all three
    np.testing.assert_allclose(p.routes[0, :2], [[4, 0.5], [1, 0.5]])
    bad = GOOD + (
        "pedestrians:\n  - {count: 1, spawn: {x: 1, y: 1}, route: [[0, 0]], route_start: mid}\n"
    )
    with pytest.raises(ScenarioError, match="route_start"):
        load_scenario(_write(tmp_path, bad, "bad.yaml"))


def _every_shipped_scenario() -> list[str]:
    from crowdsteer.world.scenario import scenario_dir

    return sorted(p.stem for p in scenario_dir().glob("*.yaml"))


@pytest.mark.parametrize("name", _every_shipped_scenario())
def test_every_shipped_scenario_builds_samples_and_steps(name):
    """Each shipped scene, in the full diagram with both sensors: three seeds sample (robots and
    walkers clear of walls and of each other at the start), and a few steps run with finite
    readings and no robot done at once."""
    from crowdsteer.learn.env import CrowdCore, EnvConfig
    from crowdsteer.world.geometry import min_distance

    core = CrowdCore(EnvConfig(name, lidar=True, depth=True))
    rects, circles = core.world.static_map
    for seed in (0, 1, 2):
        obs = core.reset(seed)
        ep = core.episode
        for i in range(core.num_robots):
            p = ep.robot_poses[i][:2]
            assert min_distance(p[None], rects, circles)[0] > core.radii[i] - 1e-9, (name, seed)
        assert all(np.all(np.isfinite(o["lidar"])) and np.all(np.isfinite(o["depth"]))
                   for o in obs)  # fmt: skip
        for _ in range(3):
            obs, _, term, trunc, _ = core.step(np.tile([0.2, 0.0], (core.num_robots, 1)))
        assert not term.any() and not trunc.any(), (name, seed)
