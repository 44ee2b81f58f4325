"""Recorded crowds: parsing, repairs, errors, and replayed positions that match the file."""

import numpy as np
import pytest
from crowdsteer.systems.recorded_crowd import RecordedCrowd
from pydrake.geometry import SceneGraph
from pydrake.systems.framework import DiagramBuilder

from crowdsteer.paths import data_dir
from crowdsteer.world.trajectories import RecordedCrowdData, TrajectoryError, parse_eth_ucy

ROWS = """\
# frame ped x y
0 1 0.0 0.0
10 1 1.0 0.0
20 1 2.0 0.5
30 1 3.0 1.0
10 2 5.0 5.0
20 2 5.0 4.0
20 2 5.0 4.0
60 2 5.0 1.0
70 2 5.0 0.0
"""


@pytest.fixture
def small_file(tmp_path):
    p = tmp_path / "crowd.txt"
    p.write_text(ROWS)
    return p


def test_parse_repairs_duplicates_and_splits_appearances(small_file):
    data = RecordedCrowdData.load(small_file, 0.4)
    assert len(parse_eth_ucy(small_file)) == 8  # identical duplicate row dropped
    # Pedestrian 2 skips frames 30-50: two appearances; ped 1 one.
    assert len(data.appearances) == 3
    assert data.num_slots == 2  # never more than two people at once


def test_positions_match_file_at_timestamps(small_file):
    data = RecordedCrowdData.load(small_file, 0.4)
    builder = DiagramBuilder()
    sg = builder.AddSystem(SceneGraph())
    dut = builder.AddSystem(RecordedCrowd(sg, data))
    builder.Connect(dut.GetOutputPort("geometry_pose"), sg.get_source_pose_port(dut.source_id))
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    sub = dut.GetMyMutableContextFromRoot(ctx)
    dut.set_placement(sub, 0.0, (0.0, 0.0), 0.0)
    for frame, ped, x, y in np.loadtxt(small_file, comments="#"):
        ctx.SetTime(frame / 10 * 0.4)
        agents = dut.GetOutputPort("agents").Eval(sub).reshape(-1, 5)
        present = agents[agents[:, 4] > 0.5]
        d = np.linalg.norm(present[:, :2] - [x, y], axis=1)
        assert d.min() < 1e-9, (frame, ped)
    # Between frames 30 and 60 pedestrian 2 is gone, ped 1 left after frame 30.
    ctx.SetTime(1.8)
    agents = dut.GetOutputPort("agents").Eval(sub).reshape(-1, 5)
    assert agents[:, 4].sum() == 0
    assert np.all(np.abs(agents[:, :2]) > 1e3)  # parked out of sensor range
    # Placement: rotate 90 degrees and shift; the first point (0, 0) goes to the offset.
    dut.set_placement(sub, 0.0, (10.0, -2.0), np.pi / 2)
    ctx.SetTime(0.4)
    agents = dut.GetOutputPort("agents").Eval(sub).reshape(-1, 5)
    assert np.min(np.linalg.norm(agents[:, :2] - [10.0, -1.0], axis=1)) < 1e-9


def test_interpolation_is_smooth(small_file):
    data = RecordedCrowdData.load(small_file, 0.4)
    ts = np.linspace(0.0, 1.2, 121)
    xs = np.array([data.sample(t)[0][0] for t in ts])
    v = np.diff(xs, axis=0) / np.diff(ts)[:, None]
    assert np.max(np.abs(np.diff(v, axis=0))) < 0.2  # C1: no velocity jumps at the knots


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "no trajectory rows"),
        ("0 1 0.0\n", "expected 4 fields"),
        ("0 1 a b\n", "non-numeric"),
        ("0 1 0 0\n0 1 1 1\n", "two different positions"),
        ("0 1 1e9 0\n", "coordinate beyond"),
        ("0 1 nan 0\n", "non-finite"),
    ],
)
def test_bad_files_fail_clearly(tmp_path, text, message):
    p = tmp_path / "bad.txt"
    p.write_text(text)
    with pytest.raises(TrajectoryError, match=message) as err:
        RecordedCrowdData.load(p)
    assert str(p) in str(err.value)


def test_shipped_eth_file_loads():
    data = RecordedCrowdData.load(data_dir() / "eth_ucy" / "biwi_eth.txt")
    assert data.num_slots >= 5 and data.duration_s > 300


def test_busiest_cell_and_replacing_the_recording_recentres_it():
    import numpy as np

    from crowdsteer.world.scenario import load_scenario, replace_recorded_file
    from crowdsteer.world.trajectories import busiest_cell

    pts = np.array([[0.5, 0.5], [9.1, 3.2], [9.5, 3.9], [8.2, 2.1]])
    np.testing.assert_allclose(busiest_cell(pts, 2.0), [9.0, 3.0])
    sc = load_scenario("replay")
    eth = sc.recorded_crowd.file.parent / "biwi_eth.txt"
    new = replace_recorded_file(sc, eth)
    assert new.recorded_crowd.offset == (-11.0, -5.0)  # same file: the shipped placement


def test_a_slot_body_is_parked_between_two_people_and_plots_break_there():
    """A recorded-crowd slot that serves two people in turn: between their tracks the body is
    parked (not present, zero velocity, at its parking spot), and the trajectory plots draw the
    two tracks as separate lines, not one walk from the end of the first to the start of the
    second."""
    from crowdsteer.evaluation.episode import simulate
    from crowdsteer.evaluation.viz import present_runs
    from crowdsteer.world.scenario import load_scenario

    _, res = simulate(load_scenario("replay"), 0, "goal")
    a = res.agents  # (T+1, S, 5): x, y, vx, vy, present
    gaps = [(s, k) for s in range(a.shape[1]) for k in range(1, a.shape[0] - 1)
            if a[k - 1, s, 4] > 0.5 and a[k, s, 4] < 0.5 and (a[k:, s, 4] > 0.5).any()]  # fmt: skip
    assert gaps, "no slot hands over from one person to another in this episode"
    s, k = gaps[0]
    parked = a[k, s]
    assert parked[4] == 0.0 and parked[2] == 0.0 and parked[3] == 0.0
    back = k + int(np.argmax(a[k:, s, 4] > 0.5))
    assert np.allclose(a[k:back, s, :2], parked[:2])  # it stays parked until the next person
    runs = present_runs(a[:, s, :2], a[:, s, 4] > 0.5)
    assert len(runs) >= 2 and sum(len(r) for r in runs) == int((a[:, s, 4] > 0.5).sum())


def test_the_robot_never_starts_on_a_recorded_person():
    """13 of replay's seeds 0-99 drew a time offset with a person within 1 m of the robot's start
    (seed 8 among them); the world redraws the offset until the start is clear."""
    from crowdsteer.world.builder import START_CLEARANCE_M, build_world
    from crowdsteer.world.sampling import sample_episode
    from crowdsteer.world.scenario import load_scenario

    sc = load_scenario("replay")
    world = build_world(sc, lidar=False, depth=False)
    rc = sc.recorded_crowd

    def room(ep):
        pos, _, present = world.crowd.placed_sample(
            ep.recorded_time_offset_s, rc.offset, np.deg2rad(rc.yaw_deg)
        )
        d = np.linalg.norm(pos[present] - ep.robot_poses[0, :2], axis=1)
        return d.min() if len(d) else np.inf

    assert room(sample_episode(sc, 8, world.static_map)) < START_CLEARANCE_M
    for seed in (8, 12, 17, 0, 1):
        ep = world.sample(seed)
        assert room(ep) >= START_CLEARANCE_M, seed
        assert world.sample(seed).recorded_time_offset_s == ep.recorded_time_offset_s


def test_recorded_passing_distance_of_two_crossing_people_and_not_of_a_pair(tmp_path):
    """Two people walking towards each other 0.8 m apart sideways pass at 0.8 m; two walking
    side by side (a group) are not a passing."""
    from crowdsteer.evaluation.calibration import recorded_passing_distances

    rows = []
    for frame in range(0, 100, 4):  # 0.4 s frames (ETH/UCY), 1 m/s
        t = frame / 10
        rows += [
            (frame, 1, -5 + t, 0.0),
            (frame, 2, 5 - t, 0.8),  # towards each other
            (frame, 3, -5 + t, 10.0),
            (frame, 4, -5 + t, 10.6),
        ]  # side by side
    f = tmp_path / "pass.txt"
    f.write_text("\n".join(f"{fr} {pid} {x} {y}" for fr, pid, x, y in rows))
    d = recorded_passing_distances(RecordedCrowdData.load(f))
    assert len(d) == 1 and d[0] == pytest.approx(0.8, abs=0.02)


def test_a_users_recording_is_placed_with_its_busiest_cell_across_the_route(tmp_path):
    """--trajectories with another recording (the shipped one moved 30 m away and mirrored, as
    a user's file in its own coordinates): its busiest 2 m cell lands on the middle of the
    robot's route, not at one end of it."""
    from crowdsteer.paths import data_dir
    from crowdsteer.world.scenario import load_scenario, replace_recorded_file
    from crowdsteer.world.trajectories import busiest_cell

    rows = parse_eth_ucy(data_dir() / "eth_ucy" / "biwi_eth.txt")
    mine = tmp_path / "mine.txt"
    mine.write_text("\n".join(f"{f:.0f} {p:.0f} {30 - x:.3f} {y + 30:.3f}" for f, p, x, y in rows))
    sc = replace_recorded_file(load_scenario("replay"), mine)
    data = RecordedCrowdData.load(mine, sc.recorded_crowd.frame_period_s)
    cell = busiest_cell(data.all_points()) + np.array(sc.recorded_crowd.offset)
    r = sc.robots[0]
    start = np.array([r.start.x.mid, r.start.y.mid])
    goal = np.array([r.goal.x.mid, r.goal.y.mid])
    mid = (start + goal) / 2
    assert np.linalg.norm(cell - mid) < 1.0
    assert np.linalg.norm(goal - start) > 8.0  # the crowd is crossed, with room on both sides
