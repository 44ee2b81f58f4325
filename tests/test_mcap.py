"""Episodes as MCAP: read back with rosbags (an independent reader) against the simulator."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("mcap_ros2", reason="the robot extra is not installed")
rosbags = pytest.importorskip("rosbags", reason="the robot extra is not installed")


class _Capture:
    """Keeps what the simulator's ports give at every step (no MCAP involved)."""

    robot = 0

    def __init__(self, world):
        d = world.diagram
        self.ports = (d.GetOutputPort("robot0_ranges"), d.GetOutputPort("robot0_depth"),
                      d.GetOutputPort("robot_states"))  # fmt: skip
        self.scans, self.depths, self.states, self.times, self.cmds = [], [], [], [], []

    def start(self, ctx, episode):
        self.goal = episode.goals[0]

    def record(self, ctx, command):
        r, dp, st = (p.Eval(ctx) for p in self.ports)
        self.scans.append(np.array(r, np.float32))
        self.depths.append(np.array(dp, np.float32))
        self.states.append(np.array(st).reshape(-1, 5)[0])
        self.times.append(ctx.get_time())
        self.cmds.append(np.array(command))


def _read(path: Path) -> dict[str, list]:
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    out: dict[str, list] = {}
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        for conn, t, raw in reader.messages():
            out.setdefault(conn.topic, []).append((t, reader.deserialize(raw, conn.msgtype)))
    return out


def test_simulated_episode_as_mcap_reads_back_with_rosbags(tmp_path):
    from crowdsteer.episode import make_controllers, run_episode
    from crowdsteer.mcap_log import TOPICS, McapRecorder
    from crowdsteer.scenario import load_scenario
    from crowdsteer.world import build_world

    sc = load_scenario("narrow-ped")

    def world():
        return build_world(sc, lidar=True, depth=True, controllers=make_controllers("dwa", sc))

    w = world()
    rec = McapRecorder(tmp_path / "ep.mcap", w)
    res = run_episode(w, 3, recorder=rec)
    rec.close()
    w2 = world()  # the same episode again, its readings kept without MCAP
    cap = _Capture(w2)
    again = run_episode(w2, 3, recorder=cap)
    assert again.outcomes == res.outcomes and again.steps == res.steps

    got = _read(tmp_path / "ep.mcap")
    assert set(got) == set(TOPICS)
    n = res.steps
    for topic in ("/scan", "/camera/depth/image_raw", "/camera/depth/camera_info", "/odom",
                  "/cmd_vel", "/tf", "/walkers"):  # fmt: skip
        assert len(got[topic]) == n, topic
    for topic in ("/tf_static", "/walls", "/goal"):
        assert len(got[topic]) == 1, topic
    dt_ns = int(round(sc.dt_s * 1e9))
    stamps = [t for t, _ in got["/scan"]]
    assert stamps == [k * dt_ns for k in range(n)]
    for k, (t, scan) in enumerate(got["/scan"]):
        assert scan.header.frame_id == "laser"
        assert scan.header.stamp.sec * 10**9 + scan.header.stamp.nanosec == t
        np.testing.assert_array_equal(np.asarray(scan.ranges, np.float32), cap.scans[k])
        assert len(scan.ranges) == 512
        assert scan.angle_min == pytest.approx(-np.deg2rad(120), abs=1e-6)
        assert scan.angle_max == pytest.approx(np.deg2rad(120), abs=1e-6)
    for k, (_, img) in enumerate(got["/camera/depth/image_raw"]):
        assert (img.encoding, img.height, img.width, img.step) == ("32FC1", 120, 150, 600)
        depth = np.frombuffer(bytes(img.data), "<f4").reshape(120, 150)
        np.testing.assert_array_equal(depth, cap.depths[k])
    for k, (_, odom) in enumerate(got["/odom"]):
        x, y, yaw = cap.states[k][:3]
        p, q = odom.pose.pose.position, odom.pose.pose.orientation
        assert (p.x, p.y) == pytest.approx((x, y), abs=1e-12)
        assert 2 * np.arctan2(q.z, q.w) == pytest.approx(yaw, abs=1e-9)
    cmds = np.array([[c.linear.x, c.angular.z] for _, c in got["/cmd_vel"]])
    np.testing.assert_allclose(cmds, np.array(cap.cmds), atol=1e-12)
    walkers = got["/walkers"][0][1].markers
    assert walkers[0].action == 3 and len(walkers) == 1 + sc.num_pedestrians
    goal = got["/goal"][0][1].markers[0].pose.position
    assert (goal.x, goal.y) == pytest.approx(tuple(cap.goal), abs=1e-12)
    frames = {t.child_frame_id for t in got["/tf_static"][0][1].transforms}
    assert frames == {"laser", "camera_link", "camera_depth_optical_frame"}


def test_simulate_and_evaluate_write_mcap_through_the_cli(tmp_path, capsys):
    from crowdsteer.cli import main

    assert main(["simulate", "empty", "--seed", "2", "--mcap", str(tmp_path / "s.mcap")]) == 0
    assert len(_read(tmp_path / "s.mcap")["/scan"]) > 10
    args = ["evaluate", "--methods", "goal", "--scenarios", "empty", "--episodes", "2",
            "--workers", "1", "--no-replays", "--mcap", str(tmp_path / "m"),
            "--out", str(tmp_path / "e")]  # fmt: skip
    assert main(args) == 0
    assert sorted(p.name for p in (tmp_path / "m").iterdir()) == [
        "goal__empty__0.mcap", "goal__empty__1.mcap"]  # fmt: skip
