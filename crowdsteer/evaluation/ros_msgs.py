"""ROS 2 message definitions (``ros2msg`` text, dependencies appended) for the MCAP logs.

The definitions are those of ROS 2 Humble; an MCAP file carries them as its schemas, so Foxglove,
``ros2 bag`` and ``rosbags`` read the file without a ROS install. Helpers build the messages as
plain dicts in the fields' order.
"""

from __future__ import annotations

import numpy as np

_SEP = "=" * 80

_BASE = {
    "builtin_interfaces/Time": "int32 sec\nuint32 nanosec",
    "builtin_interfaces/Duration": "int32 sec\nuint32 nanosec",
    "std_msgs/Header": "builtin_interfaces/Time stamp\nstring frame_id",
    "std_msgs/ColorRGBA": "float32 r\nfloat32 g\nfloat32 b\nfloat32 a",
    "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Point": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Quaternion": "float64 x\nfloat64 y\nfloat64 z\nfloat64 w",
    "geometry_msgs/Pose": "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation",
    "geometry_msgs/PoseWithCovariance": "geometry_msgs/Pose pose\nfloat64[36] covariance",
    "geometry_msgs/Twist": "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular",
    "geometry_msgs/TwistWithCovariance": "geometry_msgs/Twist twist\nfloat64[36] covariance",
    "geometry_msgs/Transform": (
        "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation"
    ),
    "geometry_msgs/TransformStamped": (
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform"
    ),
    "sensor_msgs/RegionOfInterest": (
        "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify"
    ),
}

_TOP = {
    "sensor_msgs/msg/LaserScan": (
        "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
        "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n"
        "float32[] ranges\nfloat32[] intensities",
        ["std_msgs/Header", "builtin_interfaces/Time"],
    ),
    "sensor_msgs/msg/Image": (
        "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\n"
        "uint8 is_bigendian\nuint32 step\nuint8[] data",
        ["std_msgs/Header", "builtin_interfaces/Time"],
    ),
    "sensor_msgs/msg/CameraInfo": (
        "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\n"
        "float64[] d\nfloat64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\n"
        "uint32 binning_y\nsensor_msgs/RegionOfInterest roi",
        ["std_msgs/Header", "builtin_interfaces/Time", "sensor_msgs/RegionOfInterest"],
    ),
    "nav_msgs/msg/Odometry": (
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
        "geometry_msgs/TwistWithCovariance twist",
        [
            "std_msgs/Header",
            "builtin_interfaces/Time",
            "geometry_msgs/PoseWithCovariance",
            "geometry_msgs/Pose",
            "geometry_msgs/Point",
            "geometry_msgs/Quaternion",
            "geometry_msgs/TwistWithCovariance",
            "geometry_msgs/Twist",
            "geometry_msgs/Vector3",
        ],
    ),  # fmt: skip
    "geometry_msgs/msg/Twist": (
        "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular",
        ["geometry_msgs/Vector3"],
    ),
    "tf2_msgs/msg/TFMessage": (
        "geometry_msgs/TransformStamped[] transforms",
        [
            "geometry_msgs/TransformStamped",
            "std_msgs/Header",
            "builtin_interfaces/Time",
            "geometry_msgs/Transform",
            "geometry_msgs/Vector3",
            "geometry_msgs/Quaternion",
        ],
    ),  # fmt: skip
    "visualization_msgs/msg/MarkerArray": (
        "visualization_msgs/Marker[] markers",
        [
            "visualization_msgs/Marker",
            "std_msgs/Header",
            "builtin_interfaces/Time",
            "geometry_msgs/Pose",
            "geometry_msgs/Point",
            "geometry_msgs/Quaternion",
            "geometry_msgs/Vector3",
            "std_msgs/ColorRGBA",
            "builtin_interfaces/Duration",
        ],
    ),  # fmt: skip
}
_BASE["visualization_msgs/Marker"] = (
    "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\n"
    "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\n"
    "builtin_interfaces/Duration lifetime\nbool frame_locked\ngeometry_msgs/Point[] points\n"
    "std_msgs/ColorRGBA[] colors\nstring text\nstring mesh_resource\n"
    "bool mesh_use_embedded_materials"
)

MARKER_CUBE, MARKER_CYLINDER, MARKER_SPHERE = 1, 3, 2
MARKER_ADD, MARKER_DELETEALL = 0, 3


def definition(datatype: str) -> str:
    """The ``ros2msg`` schema text of ``datatype`` (e.g. ``sensor_msgs/msg/LaserScan``)."""
    main, deps = _TOP[datatype]
    parts = [main] + [f"{_SEP}\nMSG: {d}\n{_BASE[d]}" for d in deps]
    return "\n".join(parts)


DATATYPES = tuple(_TOP)


def stamp(t_s: float) -> dict:
    sec = int(np.floor(t_s))
    return {"sec": sec, "nanosec": int(round((t_s - sec) * 1e9)) % 1_000_000_000}


def header(t_s: float, frame: str) -> dict:
    return {"stamp": stamp(t_s), "frame_id": frame}


def quat_z(yaw: float) -> dict:
    """Unit quaternion of a rotation by ``yaw`` (rad) about +z."""
    return {"x": 0.0, "y": 0.0, "z": float(np.sin(yaw / 2)), "w": float(np.cos(yaw / 2))}


def vec(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> dict:
    return {"x": float(x), "y": float(y), "z": float(z)}


def transform(t_s: float, parent: str, child: str, xyz, q: dict) -> dict:
    return {
        "header": header(t_s, parent),
        "child_frame_id": child,
        "transform": {"translation": vec(*xyz), "rotation": q},
    }


def marker(t_s: float, frame: str, ns: str, mid: int, kind: int, xyz, scale, rgba,
           yaw: float = 0.0) -> dict:  # fmt: skip
    return {
        "header": header(t_s, frame), "ns": ns, "id": int(mid), "type": int(kind),
        "action": MARKER_ADD, "pose": {"position": vec(*xyz), "orientation": quat_z(yaw)},
        "scale": vec(*scale), "color": dict(zip("rgba", map(float, rgba), strict=True)),
        "lifetime": {"sec": 0, "nanosec": 0}, "frame_locked": False, "points": [],
        "colors": [], "text": "", "mesh_resource": "", "mesh_use_embedded_materials": False,
    }  # fmt: skip
