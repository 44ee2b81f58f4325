"""Episodes as MCAP files with ROS 2 message types, for Foxglove and ROS tools (no ROS needed).

Per control step (sim-time stamps, nanoseconds from the episode's start) for the recorded robot:
``/scan`` (``sensor_msgs/LaserScan``: the lidar's beams, rightmost first, in frame ``laser``),
``/camera/depth/image_raw`` (``sensor_msgs/Image``, 32FC1 metres, frame
``camera_depth_optical_frame``) with ``/camera/depth/camera_info``, ``/odom``
(``nav_msgs/Odometry``, ``odom`` -> ``base_link``), ``/cmd_vel`` (``geometry_msgs/Twist``, the
command sent at that step), ``/tf`` (``odom`` -> ``base_link``) and ``/walkers``
(``visualization_msgs/MarkerArray``: every pedestrian and every other robot). Once, at the start:
``/tf_static`` (``base_link`` -> ``laser``, ``camera_link`` -> optical frame), ``/walls`` and
``/goal`` markers. The world frame W is ``odom``.

Needs the ``robot`` extra: ``pip install ".[robot]"`` (``mcap``, ``mcap-ros2-support``).
"""

from __future__ import annotations

from array import array
from pathlib import Path

import numpy as np

from crowdsteer.errors import InputError
from crowdsteer.evaluation import ros_msgs as m

# REP 103 optical frame (z forward, x right, y down) from a body frame (x forward, z up)
OPTICAL_Q = {"x": -0.5, "y": 0.5, "z": -0.5, "w": 0.5}
TOPICS = {
    "/scan": "sensor_msgs/msg/LaserScan",
    "/camera/depth/image_raw": "sensor_msgs/msg/Image",
    "/camera/depth/camera_info": "sensor_msgs/msg/CameraInfo",
    "/odom": "nav_msgs/msg/Odometry",
    "/cmd_vel": "geometry_msgs/msg/Twist",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/tf_static": "tf2_msgs/msg/TFMessage",
    "/walkers": "visualization_msgs/msg/MarkerArray",
    "/walls": "visualization_msgs/msg/MarkerArray",
    "/goal": "visualization_msgs/msg/MarkerArray",
}


def _writer_class():
    try:
        from mcap_ros2.writer import Writer
    except ImportError as exc:
        raise InputError(f'--mcap needs the robot extra (pip install ".[robot]"): {exc}') from None
    return Writer


class McapRecorder:
    """Records robot ``robot`` of a running ``World`` into ``path``; ``start`` once after the
    reset, ``record(ctx, command)`` after every step, ``close`` at the end."""

    def __init__(self, path: str | Path, world, robot: int = 0):
        from crowdsteer.world.robots import get_profile

        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.world, self.robot = world, robot
        self.profile = get_profile(world.scenario.robots[robot].profile)
        self._file = open(self.path, "wb")  # noqa: SIM115 - closed in close()
        self._w = _writer_class()(self._file)
        self._schemas = {dt: self._w.register_msgdef(dt, m.definition(dt)) for dt in m.DATATYPES}
        d = world.diagram
        self._state = d.GetOutputPort("robot_states")
        self._ranges = _port(d, f"robot{robot}_ranges")
        self._depth = _port(d, f"robot{robot}_depth")
        self._agents = _port(d, "agents")
        sensors = world.scenario.sensors
        self._lidar, self._cam = sensors.lidar, sensors.depth
        self.counts: dict[str, int] = {}

    def _put(self, topic: str, msg: dict, t_s: float) -> None:
        ns = int(round(t_s * 1e9))
        schema = self._schemas[TOPICS[topic]]
        self._w.write_message(topic, schema, msg, log_time=ns, publish_time=ns)
        self.counts[topic] = self.counts.get(topic, 0) + 1

    def start(self, ctx, episode) -> None:
        t = ctx.get_time()
        p = self.profile
        static = [
            m.transform(t, "base_link", "laser", p.lidar_xyz_m, m.quat_z(0.0)),
            m.transform(t, "base_link", "camera_link", p.camera_xyz_m, m.quat_z(0.0)),
            m.transform(t, "camera_link", "camera_depth_optical_frame", (0, 0, 0), OPTICAL_Q),
        ]
        self._put("/tf_static", {"transforms": static}, t)
        rects, circles = self.world.static_map
        walls = [m.marker(t, "odom", "walls", k, m.MARKER_CUBE, (r[0], r[1], 0.5),
                          (2 * r[3], 2 * r[4], 1.0), (0.6, 0.6, 0.65, 1.0), r[2])
                 for k, r in enumerate(rects)]  # fmt: skip
        walls += [m.marker(t, "odom", "pillars", k, m.MARKER_CYLINDER, (c[0], c[1], 0.5),
                           (2 * c[2], 2 * c[2], 1.0), (0.6, 0.6, 0.65, 1.0))
                  for k, c in enumerate(circles)]  # fmt: skip
        self._put("/walls", {"markers": walls}, t)
        g = episode.goals[self.robot]
        goal = m.marker(t, "odom", "goal", 0, m.MARKER_CYLINDER, (g[0], g[1], 0.01),
                        (0.6, 0.6, 0.02), (0.1, 0.8, 0.2, 0.8))  # fmt: skip
        self._put("/goal", {"markers": [goal]}, t)

    def record(self, ctx, command: np.ndarray) -> None:
        t = ctx.get_time()
        states = self._state.Eval(ctx).reshape(-1, 5)
        x, y, yaw, v, w = states[self.robot]
        q = m.quat_z(yaw)
        zero36 = [0.0] * 36
        self._put("/odom", {
            "header": m.header(t, "odom"), "child_frame_id": "base_link",
            "pose": {"pose": {"position": m.vec(x, y), "orientation": q}, "covariance": zero36},
            "twist": {"twist": {"linear": m.vec(v), "angular": m.vec(0, 0, w)},
                      "covariance": zero36},
        }, t)  # fmt: skip
        tf = m.transform(t, "odom", "base_link", (x, y, 0.0), q)
        self._put("/tf", {"transforms": [tf]}, t)
        self._put("/cmd_vel", {"linear": m.vec(command[0]), "angular": m.vec(0, 0, command[1])},
                  t)  # fmt: skip
        if self._ranges is not None:
            self._put("/scan", self.scan_message(t, self._ranges.Eval(ctx)), t)
        if self._depth is not None:
            depth = np.asarray(self._depth.Eval(ctx), np.float32)
            self._put("/camera/depth/image_raw", depth_image(t, depth), t)
            self._put("/camera/depth/camera_info", self.camera_info(t), t)
        self._put("/walkers", {"markers": self._walker_markers(ctx, t, states)}, t)

    def scan_message(self, t: float, ranges: np.ndarray) -> dict:
        ls = self._lidar
        fov = np.deg2rad(ls.fov_deg)
        return {
            "header": m.header(t, "laser"), "angle_min": -fov / 2, "angle_max": fov / 2,
            "angle_increment": fov / (ls.num_beams - 1), "time_increment": 0.0,
            "scan_time": float(self.world.scenario.dt_s), "range_min": 0.0,
            "range_max": float(ls.max_range_m),
            "ranges": array("f", np.asarray(ranges, np.float32).tobytes()), "intensities": [],
        }  # fmt: skip

    def camera_info(self, t: float) -> dict:
        c = self._cam
        f = (c.height / 2.0) / np.tan(np.deg2rad(c.fov_y_deg) / 2.0)
        cx, cy = c.width / 2.0 - 0.5, c.height / 2.0 - 0.5
        return {
            "header": m.header(t, "camera_depth_optical_frame"), "height": c.height,
            "width": c.width, "distortion_model": "plumb_bob", "d": [0.0] * 5,
            "k": [f, 0, cx, 0, f, cy, 0, 0, 1], "r": [1.0, 0, 0, 0, 1, 0, 0, 0, 1],
            "p": [f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0], "binning_x": 0, "binning_y": 0,
            "roi": {"x_offset": 0, "y_offset": 0, "height": 0, "width": 0,
                    "do_rectify": False},
        }  # fmt: skip

    def _walker_markers(self, ctx, t: float, states: np.ndarray) -> list[dict]:
        out = [{**m.marker(t, "odom", "walkers", 0, m.MARKER_CUBE, (0, 0, 0), (1, 1, 1),
                           (0, 0, 0, 0)), "action": m.MARKER_DELETEALL}]  # fmt: skip
        if self._agents is not None:
            for k, a in enumerate(self._agents.Eval(ctx).reshape(-1, 5)):
                if a[4] > 0.5:  # present
                    out.append(m.marker(t, "odom", "walkers", k + 1, m.MARKER_CYLINDER,
                                        (a[0], a[1], 0.85), (0.5, 0.5, 1.7),
                                        (0.9, 0.45, 0.1, 1.0)))  # fmt: skip
        for i, s in enumerate(states):
            if i != self.robot:
                out.append(m.marker(t, "odom", "robots", i, m.MARKER_CYLINDER,
                                    (s[0], s[1], 0.25), (0.36, 0.36, 0.5),
                                    (0.2, 0.4, 0.9, 1.0)))  # fmt: skip
        return out

    def close(self) -> None:
        self._w.finish()
        self._file.close()


def depth_image(t: float, depth: np.ndarray) -> dict:
    """A 32FC1 ``sensor_msgs/Image`` of ``depth`` (H, W) metres, little-endian rows."""
    h, w = depth.shape
    data = np.ascontiguousarray(depth, dtype="<f4")
    return {
        "header": m.header(t, "camera_depth_optical_frame"), "height": h, "width": w,
        "encoding": "32FC1", "is_bigendian": 0, "step": 4 * w,
        "data": data.tobytes(),
    }  # fmt: skip


def _port(diagram, name: str):
    return diagram.GetOutputPort(name) if diagram.HasOutputPort(name) else None
