"""``crowdsteer ros-bridge``: run a policy on a live robot through rosbridge (ROS 1 or ROS 2),
without a ROS install: ``roslibpy`` subscribes to the scan, depth and odometry topics over the
rosbridge websocket protocol and the policy's command goes out on ``/cmd_vel`` at the control rate.

Safety: the command is clamped to the policy's limits; a watchdog sends zero velocity whenever any
input is older than ``max_age_s`` (0.3 s) or missing, and zero velocity is sent on exit, on
SIGINT and on SIGTERM. ``--dry-run`` subscribes and computes but only logs the commands.
Messages arrive as rosbridge JSON (``uint8[]`` as base64); they are converted like a recorded
log's (crowdsteer/deploy/drive_log.py), so the policy sees what it sees in the simulator.
"""

from __future__ import annotations

import base64
import signal
import threading
import time
from types import SimpleNamespace
from urllib.parse import urlparse

import numpy as np

from crowdsteer.deploy.drive_log import PolicyStepper, depth_to_image, odom_state, scan_to_beams
from crowdsteer.errors import InputError

MAX_AGE_S = 0.3


def as_message(value):
    """A rosbridge JSON message (dicts) as attribute access, like a deserialized log message."""
    if isinstance(value, dict):
        return SimpleNamespace(**{k: as_message(v) for k, v in value.items()})
    return value


def image_bytes(data) -> bytes:
    """rosbridge sends ``uint8[]`` as base64 text (or, from some servers, a list of ints)."""
    if isinstance(data, str):
        return base64.b64decode(data)
    return bytes(data)


class BridgeController:
    """The latest messages and the policy: ``tick(now)`` gives the command to send (v, w)."""

    def __init__(self, model, goal, max_age_s: float = MAX_AGE_S, fov_deg: float = 240.0,
                 lidar_max_m: float = 4.0):  # fmt: skip
        self.model, self.goal, self.max_age_s = model, np.asarray(goal, float), max_age_s
        self.fov_deg, self.lidar_max_m = fov_deg, lidar_max_m
        self.policy = PolicyStepper(model, lidar_max_m)
        spec = model.spec
        self.roles = ("odom",) + (("scan",) if spec.lidar else ()) + (("depth",) if spec.depth
                                                                       else ())  # fmt: skip
        self._latest: dict[str, tuple[float, object]] = {}
        self._lock = threading.Lock()
        self._fresh_stack = True
        self.stale_ticks = 0

    def receive(self, role: str, message: dict, now: float) -> None:
        with self._lock:
            self._latest[role] = (now, message)

    def tick(self, now: float) -> np.ndarray:
        """The command for this control step; zeros (and new frame stacks) when an input is
        missing or older than ``max_age_s``."""
        with self._lock:
            latest = dict(self._latest)
        if any(r not in latest or now - latest[r][0] > self.max_age_s for r in self.roles):
            self.stale_ticks += 1
            self._fresh_stack = True
            return np.zeros(2)
        odom = as_message(latest["odom"][1])
        state = odom_state(odom)
        ranges = depth = None
        if "scan" in latest and self.model.spec.lidar:
            scan = as_message(latest["scan"][1])
            ranges = scan_to_beams(scan, "rosbridge", self.model.num_beams, self.fov_deg,
                                   self.lidar_max_m)  # fmt: skip
        if "depth" in latest and self.model.spec.depth:
            img = as_message(latest["depth"][1])
            img.data = image_bytes(img.data)
            depth = depth_to_image(img, "rosbridge", tuple(self.model.depth_shape))
        cmd = self.policy.command(state, self.goal, ranges, depth, reset=self._fresh_stack)
        self._fresh_stack = False
        return cmd


def twist(cmd) -> dict:
    return {"linear": {"x": float(cmd[0]), "y": 0.0, "z": 0.0},
            "angular": {"x": 0.0, "y": 0.0, "z": float(cmd[1])}}  # fmt: skip


def run_bridge(url: str, topics: dict[str, str], goal, model, *, cmd_topic: str = "/cmd_vel",
               dt_s: float = 0.1, dry_run: bool = False, duration_s: float | None = None,
               log=print, connect_timeout_s: float = 10.0) -> dict:  # fmt: skip
    """Subscribe, drive, and stop safely; returns counts (ticks, sent, stale ticks)."""
    try:
        import roslibpy
    except ImportError as exc:
        raise InputError(
            f'ros-bridge needs the robot extra (pip install ".[robot]"): {exc}'
        ) from None
    u = urlparse(url)
    if u.scheme not in ("ws", "wss") or not u.hostname:
        raise InputError(f"--url: expected ws://HOST:PORT, got {url!r}")
    ctrl = BridgeController(model, goal)
    types = {"scan": "sensor_msgs/LaserScan", "depth": "sensor_msgs/Image",
             "odom": "nav_msgs/Odometry"}  # fmt: skip
    ros = roslibpy.Ros(host=u.hostname, port=u.port or 9090, is_secure=u.scheme == "wss")
    ros.run(timeout=connect_timeout_s)
    subs = []
    for role in ctrl.roles:
        if not topics.get(role):
            raise InputError(f"--{role}: the {model.spec.method} policy needs this topic")
        t = roslibpy.Topic(ros, topics[role], types[role])
        t.subscribe(lambda msg, r=role: ctrl.receive(r, msg, time.monotonic()))
        subs.append(t)
    pub = None if dry_run else roslibpy.Topic(ros, cmd_topic, "geometry_msgs/Twist")
    if pub is not None:
        pub.advertise()
    # A plain flag, not a threading.Event: Event.set() takes a lock that the interrupted main
    # thread may be holding inside Event.wait(), and the handler would deadlock on it.
    stop = [False]

    def on_signal(_signum, _frame):
        stop[0] = True

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    counts = {"ticks": 0, "sent": 0}
    t_start = time.monotonic()
    next_tick = t_start
    try:
        while not stop[0]:
            now = time.monotonic()
            if duration_s is not None and now - t_start >= duration_s:
                break
            cmd = ctrl.tick(now)
            counts["ticks"] += 1
            if pub is not None:
                pub.publish(roslibpy.Message(twist(cmd)))
                counts["sent"] += 1
            else:
                log(f"t={now - t_start:6.2f} s  v={cmd[0]:+.3f} m/s  w={cmd[1]:+.3f} rad/s")
            next_tick += dt_s
            time.sleep(max(0.0, next_tick - time.monotonic()))  # <= one period after a signal
    finally:
        if pub is not None:  # whatever stopped the loop, the robot is left at rest
            pub.publish(roslibpy.Message(twist((0.0, 0.0))))
            counts["sent"] += 1
            time.sleep(0.2)  # let the stop reach the socket before it closes
            pub.unadvertise()
        for t in subs:
            t.unsubscribe()
        ros.close()
        for s, h in old.items():
            signal.signal(s, h)
    return {**counts, "stale_ticks": ctrl.stale_ticks}
