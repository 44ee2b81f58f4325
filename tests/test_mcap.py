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
    from crowdsteer.evaluation.episode import make_controllers, run_episode
    from crowdsteer.evaluation.mcap_log import TOPICS, McapRecorder
    from crowdsteer.world.builder import build_world
    from crowdsteer.world.scenario import load_scenario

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


def _episode_mcap(path: Path, method: str = "crowdsteer-cpu", scenario: str = "narrow-ped",
                  seed: int = 3):  # fmt: skip
    """A simulated episode written as MCAP; returns (goal, commands (T, 2) the policy sent)."""
    from crowdsteer.evaluation.episode import simulate
    from crowdsteer.world.scenario import load_scenario

    world, _ = simulate(load_scenario(scenario), seed, method, mcap=path)
    got = _read(path)
    goal = got["/goal"][0][1].markers[0].pose.position
    cmds = np.array([[c.linear.x, c.angular.z] for _, c in got["/cmd_vel"]])
    return (goal.x, goal.y), cmds


def test_drive_log_reproduces_the_simulated_actions_from_mcap_and_a_ros1_bag(tmp_path):
    from rosbags.convert import convert
    from rosbags.typesys import Stores, get_typestore

    from crowdsteer.deploy.drive_log import drive
    from crowdsteer.evaluation.methods import default_checkpoint
    from crowdsteer.learn.checkpoint import load_policy

    mcap = tmp_path / "ep.mcap"
    goal, sent = _episode_mcap(mcap)
    model = load_policy(default_checkpoint("crowdsteer-cpu"), "crowdsteer-cpu")
    topics = ("/scan", "/camera/depth/image_raw", "/odom")
    rows = drive(mcap, *topics, goal, model)
    got = np.array([[r["v_cmd"], r["w_cmd"]] for r in rows])
    assert got.shape == sent.shape and len(got) > 10
    np.testing.assert_allclose(got, sent, atol=1e-5)  # float32 network, same inputs
    bag = tmp_path / "ep.bag"  # ROS 1 (headers gain a seq; stamps and data are kept)
    convert([mcap], bag, "sqlite3", 8, None, "file", get_typestore(Stores.ROS2_HUMBLE), None,
            [], [], [], [])  # fmt: skip
    rows1 = drive(bag, *topics, goal, model)
    np.testing.assert_allclose(np.array([[r["v_cmd"], r["w_cmd"]] for r in rows1]), sent,
                               atol=1e-5)  # fmt: skip


def test_drive_log_cli_writes_commands_and_refuses_bad_logs(tmp_path, capsys):
    from crowdsteer.cli import main

    mcap = tmp_path / "ep.mcap"
    goal, sent = _episode_mcap(mcap, "lidar", "empty", 1)
    base = ["drive-log", str(mcap), "--scan", "/scan", "--odom", "/odom", "--method", "lidar",
            "--goal", f"{goal[0]},{goal[1]}"]  # fmt: skip
    assert main([*base, "--out", str(tmp_path / "d")]) == 0
    lines = (tmp_path / "d" / "commands.csv").read_text().splitlines()
    assert len(lines) == 1 + len(sent) and (tmp_path / "d" / "drive-log.png").is_file()
    # without --goal: the goal the log recorded on /goal, the same commands
    assert main([*base[:-2], "--out", str(tmp_path / "d2")]) == 0
    assert (tmp_path / "d2" / "commands.csv").read_text().splitlines() == lines
    capsys.readouterr()
    assert main([*base, "--scan", "/nope", "--out", str(tmp_path / "e")]) == 2
    err = capsys.readouterr().err.strip()
    assert "--scan: no topic /nope" in err and "/odom" in err and "\n" not in err
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 3])
    assert main(["drive-log", str(cut), *base[2:], "--out", str(tmp_path / "f")]) == 2
    assert "cannot read it" in capsys.readouterr().err
    assert main([*base[:-1], "15", "--out", str(tmp_path / "g")]) == 2
    assert "--goal takes X,Y" in capsys.readouterr().err


def test_scan_and_depth_conversion_rules():
    from types import SimpleNamespace as NS

    from crowdsteer.deploy.drive_log import LogError, depth_to_image, scan_to_beams

    hdr = NS(frame_id="laser")
    n = 1081  # a 270 deg Hokuyo-like scan at 0.25 deg
    r = np.linspace(1.0, 2.0, n).astype(np.float32)
    r[540] = np.inf
    scan = NS(header=hdr, ranges=r, angle_min=-np.deg2rad(135), angle_increment=np.deg2rad(0.25),
              range_min=0.1, range_max=30.0)  # fmt: skip
    out = scan_to_beams(scan, "log", 512, 240.0, 4.0)
    assert out.shape == (512,)
    assert out[0] == pytest.approx(r[60], abs=1e-6) and out[-1] == pytest.approx(r[1020], abs=1e-6)
    narrow = NS(**{**vars(scan), "ranges": r[:400], "angle_min": -np.deg2rad(50)})
    with pytest.raises(LogError, match="narrower than the policy's 240 deg"):
        scan_to_beams(narrow, "log", 512, 240.0, 4.0)
    with pytest.raises(LogError, match="frame_id is empty"):
        scan_to_beams(NS(**{**vars(scan), "header": NS(frame_id="")}), "log", 512, 240.0, 4.0)
    mm = np.array([[0, 1500], [2500, 65535]], "<u2")
    img = NS(height=2, width=2, encoding="16UC1", is_bigendian=0, data=mm.tobytes())
    d = depth_to_image(img, "log", (2, 2))
    assert np.isnan(d[0, 0]) and d[0, 1] == pytest.approx(1.5) and d[1, 0] == pytest.approx(2.5)
    with pytest.raises(LogError, match="unknown encoding 'rgb8'"):
        depth_to_image(NS(**{**vars(img), "encoding": "rgb8"}), "log", (2, 2))
    big = NS(height=240, width=300, encoding="32FC1", is_bigendian=0,
             data=np.arange(72000, dtype="<f4").tobytes())  # fmt: skip
    assert depth_to_image(big, "log", (120, 150)).shape == (120, 150)
