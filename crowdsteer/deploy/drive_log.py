"""``crowdsteer drive-log``: a recorded robot log (ROS 1 bag, ROS 2 bag or MCAP) driven through a
policy offline — what the policy would have commanded at every control step of the recording.

The three streams (a ``sensor_msgs/LaserScan``, a depth ``sensor_msgs/Image`` in 32FC1 metres or
16UC1 millimetres, a ``nav_msgs/Odometry``) are sampled at the policy's control rate: tick k is
``t0 + k dt`` from the first instant all three have a message, and each stream gives its latest
message at or before the tick (log time). Each scan becomes the policy's 512 beams over 240 deg
(nearest beam of the scan's own angle grid, which must cover 240 deg), each depth image the
150x120 image (nearest pixel), the goal is put in the robot frame from odometry, and the frame
stacks and normalization are the simulator's (``crowdsteer.world.observation``). Needs the robot
extra.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from crowdsteer.errors import InputError
from crowdsteer.world.geometry import beam_angles


class LogError(InputError):
    """A log that cannot be driven: ``<log>: <what>: <reason>``."""

    def __init__(self, log: str | Path, what: str, reason: str):
        self.log, self.what, self.reason = str(log), what, reason
        super().__init__(f"{log}: {what}: {reason}")

    def __reduce__(self):
        return type(self), (self.log, self.what, self.reason)


@dataclass(frozen=True)
class Readings:
    """One control tick's inputs: time (s from the first tick), state (x, y, yaw, v, w) from
    odometry, lidar ranges (num_beams,) and depth (H, W) in metres (None when not used)."""

    t_s: float
    state: np.ndarray
    ranges: np.ndarray | None
    depth: np.ndarray | None


def read_streams(log: Path, topics: dict[str, str]) -> dict[str, list[tuple[int, object]]]:
    """``role -> [(log time ns, message)]`` for ``topics`` (role -> topic) of ``log``."""
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
    except ImportError as exc:
        raise InputError(
            f'drive-log needs the robot extra (pip install ".[robot]"): {exc}'
        ) from None
    if not log.exists():
        raise LogError(log, "LOG", "no such file or folder")
    out: dict[str, list] = {role: [] for role in topics}
    try:
        with AnyReader([log], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
            have = {c.topic: c for c in reader.connections}
            for role, topic in topics.items():
                if topic not in have:
                    raise LogError(log, f"--{role}", f"no topic {topic} (the log has "
                                   f"{', '.join(sorted(have)) or 'none'})")  # fmt: skip
            conns = [have[t] for t in topics.values()]
            role_of = {t: r for r, t in topics.items()}
            for conn, t, raw in reader.messages(connections=conns):
                out[role_of[conn.topic]].append((t, reader.deserialize(raw, conn.msgtype)))
    except LogError:
        raise
    except Exception as exc:  # noqa: BLE001 - rosbags raises many types for a damaged file
        raise LogError(log, "LOG", f"cannot read it ({type(exc).__name__}: {exc})") from None
    for role, msgs in out.items():
        if not msgs:
            raise LogError(log, f"--{role}", f"topic {topics[role]} has no messages")
    return out


def log_goal(log: str | Path, topic: str = "/goal") -> tuple[float, float]:
    """The goal recorded in a log: the first marker of its first ``visualization_msgs/
    MarkerArray`` on ``topic`` (what ``crowdsteer simulate --mcap`` writes)."""
    msgs = read_streams(Path(log), {"goal": topic})["goal"]
    markers = msgs[0][1].markers
    if not markers:
        raise LogError(log, "--goal", f"the first message on {topic} has no marker")
    p = markers[0].pose.position
    return float(p.x), float(p.y)


def scan_to_beams(msg, log, num_beams: int, fov_deg: float, max_range_m: float) -> np.ndarray:
    """A LaserScan -> ranges (num_beams,) over ``fov_deg`` centred ahead, rightmost first (m).
    Readings outside the scan's [range_min, range_max] or non-finite read as ``max_range_m``."""
    if not msg.header.frame_id:
        raise LogError(log, "--scan", "the scan's frame_id is empty: its mounting is unknown")
    n = len(msg.ranges)
    inc = float(msg.angle_increment)
    if n < 2 or inc == 0.0:
        raise LogError(log, "--scan", f"a scan of {n} beams with increment {inc} is not a sweep")
    own = float(msg.angle_min) + inc * np.arange(n)
    want = beam_angles(np.deg2rad(fov_deg), num_beams)
    lo, hi = min(own[0], own[-1]), max(own[0], own[-1])
    slack = abs(inc) / 2 + 1e-6
    if lo > want[0] + slack or hi < want[-1] - slack:
        raise LogError(log, "--scan", f"its field of view ({np.rad2deg(hi - lo):.1f} deg) is "
                       f"narrower than the policy's {fov_deg:.0f} deg")  # fmt: skip
    idx = np.clip(np.rint((want - float(msg.angle_min)) / inc).astype(int), 0, n - 1)
    r = np.asarray(msg.ranges, np.float64)[idx]
    ok = np.isfinite(r) & (r >= float(msg.range_min)) & (r <= float(msg.range_max))
    return np.where(ok, np.minimum(r, max_range_m), max_range_m)


def depth_to_image(msg, log, shape: tuple[int, int]) -> np.ndarray:
    """A depth Image (32FC1 m or 16UC1 mm; 0 = no return) -> (rows, cols) float32 metres."""
    h, w, enc = int(msg.height), int(msg.width), msg.encoding
    dtype = {"32FC1": "f4", "16UC1": "u2"}.get(enc)
    if dtype is None:
        raise LogError(log, "--depth", f"unknown encoding {enc!r} (32FC1 or 16UC1)")
    order = ">" if msg.is_bigendian else "<"
    data = np.frombuffer(bytes(msg.data), order + dtype)
    if data.size != h * w:
        raise LogError(log, "--depth", f"{data.size} pixels for a {w}x{h} image")
    img = data.reshape(h, w).astype(np.float32)
    if enc == "16UC1":
        img = np.where(img > 0, img / 1000.0, np.nan).astype(np.float32)
    rows, cols = shape
    if (h, w) != (rows, cols):  # nearest pixel centre
        ri = np.minimum(((np.arange(rows) + 0.5) * h / rows).astype(int), h - 1)
        ci = np.minimum(((np.arange(cols) + 0.5) * w / cols).astype(int), w - 1)
        img = img[np.ix_(ri, ci)]
    return img


def odom_state(msg) -> np.ndarray:
    """(x, y, yaw, v, w) from a nav_msgs/Odometry (planar: yaw from the quaternion)."""
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    yaw = np.arctan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
    return np.array([p.x, p.y, yaw, msg.twist.twist.linear.x, msg.twist.twist.angular.z])


def ticks(streams: dict[str, list], dt_s: float) -> list[dict[str, int]]:
    """Per control tick, the index of each stream's latest message at or before it."""
    times = {r: np.array([t for t, _ in msgs], np.int64) for r, msgs in streams.items()}
    t0 = max(int(ts[0]) for ts in times.values())
    t_end = min(int(ts[-1]) for ts in times.values())
    dt_ns = int(round(dt_s * 1e9))
    out = []
    for k in range((t_end - t0) // dt_ns + 1):
        t = t0 + k * dt_ns
        out.append({r: int(np.searchsorted(ts, t, side="right")) - 1 for r, ts in times.items()})
    return out


class PolicyStepper:
    """A learned policy outside the simulator: the simulator's normalization and frame stacks
    (``ObservationBuilder``) over converted readings, and the mean action clamped to the
    policy's limits, as ``PolicyController`` does in the Diagram (drive-log and ros-bridge)."""

    def __init__(self, model, lidar_max_m: float = 4.0):
        from crowdsteer.world.observation import ObservationBuilder, ObservationSpec
        from crowdsteer.world.robots import RobotLimits

        self.model = model
        self.limits = RobotLimits(v_max=float(model.action_scale[0]),
                                  w_max=float(model.action_scale[1]))  # fmt: skip
        self.builder = ObservationBuilder(
            ObservationSpec(num_beams=model.num_beams, lidar_max_range_m=lidar_max_m,
                            depth_shape=tuple(model.depth_shape), limits=self.limits),
            lidar=model.spec.lidar, depth=model.spec.depth, frames=model.frames,
        )  # fmt: skip

    def command(self, state, goal, ranges, depth, reset: bool) -> np.ndarray:
        """(v, w) for one control step; ``reset`` starts new frame stacks."""
        import torch

        obs = self.builder.observe(state, goal, ranges, depth, reset=reset)
        with torch.no_grad():
            x = {k: torch.from_numpy(np.ascontiguousarray(v))[None] for k, v in obs.items()}
            a = self.model(x)[0].numpy().astype(float)
        a = np.where(np.isfinite(a), a, 0.0)
        lim = self.limits
        return np.array([np.clip(a[0], lim.v_min, lim.v_max), np.clip(a[1], -lim.w_max, lim.w_max)])


def drive(
    log: str | Path,
    scan: str | None,
    depth: str | None,
    odom: str,
    goal,
    model,
    *,
    fov_deg: float = 240.0,
    lidar_max_m: float = 4.0,
    dt_s: float = 0.1,
) -> list[dict]:
    """One row per control tick: time, odometry state and the policy's command (v, w)."""
    log = Path(log)
    spec = model.spec
    if spec.lidar and not scan:
        raise LogError(log, "--scan", f"the {spec.method} policy needs a scan topic")
    if spec.depth and not depth:
        raise LogError(log, "--depth", f"the {spec.method} policy needs a depth topic")
    topics = {"odom": odom, **({"scan": scan} if spec.lidar else {}),
              **({"depth": depth} if spec.depth else {})}  # fmt: skip
    streams = read_streams(log, topics)
    policy = PolicyStepper(model, lidar_max_m)
    goal = np.asarray(goal, float)
    rows = []
    for k, idx in enumerate(ticks(streams, dt_s)):
        state = odom_state(streams["odom"][idx["odom"]][1])
        ranges = (scan_to_beams(streams["scan"][idx["scan"]][1], log, model.num_beams, fov_deg,
                                lidar_max_m) if spec.lidar else None)  # fmt: skip
        img = (depth_to_image(streams["depth"][idx["depth"]][1], log, tuple(model.depth_shape))
               if spec.depth else None)  # fmt: skip
        v, w = policy.command(state, goal, ranges, img, reset=(k == 0))
        rows.append({"t_s": round(k * dt_s, 6), "x": state[0], "y": state[1], "yaw": state[2],
                     "v_odom": state[3], "w_odom": state[4], "v_cmd": v, "w_cmd": w})  # fmt: skip
    return rows


def write_outputs(rows: list[dict], out: str | Path, goal, title: str) -> dict[str, Path]:
    """``commands.csv`` and ``drive-log.png`` (path with the goal; commands over time)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / "commands.csv"
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    t = [r["t_s"] for r in rows]
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(10, 4), dpi=110)
    ax0.plot([r["x"] for r in rows], [r["y"] for r in rows], label="path (odometry)")
    ax0.plot(*goal, "g*", ms=14, label="goal")
    ax0.set_aspect("equal")
    ax0.set_xlabel("x (m)")
    ax0.set_ylabel("y (m)")
    ax0.legend()
    ax1.plot(t, [r["v_cmd"] for r in rows], label="policy v (m/s)")
    ax1.plot(t, [r["w_cmd"] for r in rows], label="policy w (rad/s)")
    ax1.plot(t, [r["v_odom"] for r in rows], "--", alpha=0.6, label="logged v")
    ax1.set_xlabel("t (s)")
    ax1.legend()
    fig.suptitle(title)
    fig.tight_layout()
    png = out / "drive-log.png"
    fig.savefig(png)
    plt.close(fig)
    return {"csv": csv_path, "plot": png}
