"""The batched world's model: every constant array of a set of scenes, built once from the
Diagram's own sources.

``put_model`` builds each scenario's Drake world (without sensors) and reads from its SceneGraph
what the Diagram's lidar, camera and monitor see: the proximity shapes cut at the lidar's height
(``PlanarScene.slice_at``), the perception shapes the VTK camera renders (boxes and cylinders of
the world and robot SDFs, and the walker mesh), and the static collision map. There is no second
definition of a scene. pydrake is imported here only, inside ``put_model``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crowdsteer.batched.shapes import (
    FAR_XY,
    bounding_discs,
    pad_vertices,
    polygon_edges,
    read_obj_parts,
    rect_vertices,
)
from crowdsteer.errors import InputError
from crowdsteer.paths import sdf_dir
from crowdsteer.world.crowd import CONTACT_RADIUS_M
from crowdsteer.world.robots import get_profile
from crowdsteer.world.scenario import Scenario
from crowdsteer.world.social_force import SocialForceParams


class UnsupportedSceneError(InputError):
    """A scene the batched world cannot express (it must then train in the Drake world)."""


@dataclass(frozen=True)
class SensorConfig:
    """The sensors of every robot of a model (one configuration for all its scenes)."""

    num_beams: int
    fov_rad: float
    lidar_max_m: float
    lidar_noise_m: float
    width: int
    height: int
    focal_px: float
    cx_px: float
    cy_px: float
    depth_min_m: float
    depth_max_m: float
    depth_noise_m: float
    near_clip_m: float = 0.05  # the Diagram camera's ClippingRange near plane
    far_clip_m: float = 10.0  # ... and its far plane (max range + 5 m)


@dataclass(frozen=True)
class Model:
    """Constant arrays of K scenes with R robots each (every scene the same robots and sensors).

    Static shapes are per scene (leading axis K), padded with far-away zero-size shapes; shapes
    that move are given in their body frame: per robot (leading axis R) and for the walker.
    """

    scenarios: tuple[Scenario, ...]
    static_maps: tuple[tuple[np.ndarray, np.ndarray], ...]  # per scene, unpadded (for sampling)
    walls_rects: np.ndarray  # (K, W, 5) collision map: crowd walls and the monitor's clearance
    walls_circles: np.ndarray  # (K, Wc, 3)
    lidar_rects: np.ndarray  # (K, Lr, 5) static shapes at the lidar's height
    lidar_circles: np.ndarray  # (K, Lc, 3)
    robot_lidar_rects: np.ndarray  # (R, Rr, 5) body frame
    robot_lidar_circles: np.ndarray  # (R, Rc, 3)
    walker_lidar_circles: np.ndarray  # (Wl, 3) walker frame (the legs)
    depth_edges: np.ndarray  # (K, P, MAX_EDGES, 3) static convex prisms
    depth_bounds: np.ndarray  # (K, P, 3)
    depth_z: np.ndarray  # (K, P, 2)
    depth_circles: np.ndarray  # (K, Q, 5) cx, cy, r, z_lo, z_hi
    robot_depth_edges: np.ndarray  # (R, Pr, MAX_EDGES, 3) body frame
    robot_depth_bounds: np.ndarray  # (R, Pr, 3) (r = 0: padding)
    robot_depth_z: np.ndarray  # (R, Pr, 2)
    robot_depth_circles: np.ndarray  # (R, Qr, 5) body frame
    walker_depth_edges: np.ndarray  # (Pw, MAX_EDGES, 3) walker frame
    walker_depth_bounds: np.ndarray  # (Pw, 3)
    walker_depth_z: np.ndarray  # (Pw, 2)
    radius: np.ndarray  # (R,) footprint radius, m
    v_min: np.ndarray  # (R,) command limits, m/s and rad/s
    v_max: np.ndarray
    w_max: np.ndarray
    max_accel: np.ndarray  # (R,) m/s^2
    max_alpha: np.ndarray  # (R,) rad/s^2
    lidar_mount: np.ndarray  # (R, 3) body frame
    camera_mount: np.ndarray  # (R, 3)
    num_walkers: np.ndarray  # (K,) walkers in each scene (the rest of N are parked)
    time_limit_s: np.ndarray  # (K,)
    goal_tol_m: np.ndarray  # (K,)
    waypoint_tol_m: np.ndarray  # (K,)
    collision_clearance_m: np.ndarray  # (K,)
    sensors: SensorConfig
    dt: float
    crowd: SocialForceParams
    ped_contact_radius_m: float = CONTACT_RADIUS_M

    @property
    def num_scenes(self) -> int:
        return len(self.scenarios)

    @property
    def num_robots(self) -> int:
        return int(self.radius.shape[0])

    @property
    def max_walkers(self) -> int:
        return int(self.num_walkers.max()) if len(self.num_walkers) else 0


def _pad(rows: list[np.ndarray], width: int, fill: np.ndarray) -> np.ndarray:
    """Stack per-scene arrays (S_k, width) into (K, max S_k, width), padding with ``fill``."""
    n = max([len(r) for r in rows] + [1])
    out = np.tile(fill, (len(rows), n, 1)).astype(float)
    for k, r in enumerate(rows):
        if len(r):
            out[k, : len(r)] = np.asarray(r, float).reshape(-1, width)
    return out


_FAR_RECT = np.array([FAR_XY, FAR_XY, 0.0, 0.0, 0.0])
_FAR_CIRCLE = np.array([FAR_XY, FAR_XY, 0.0])
_FAR_CIRCLE_Z = np.array([FAR_XY, FAR_XY, 0.0, 0.0, 0.0])


def _prisms(shapes, what: str) -> tuple[list, list]:
    """Planar-scene shapes -> (polygons [(verts (MAX_EDGES, 2), z_lo, z_hi)], circles [row 5])."""
    polys, circles = [], []
    for s in shapes:
        if s.sphere_z is not None:
            raise UnsupportedSceneError(
                f"{what}: geometry '{s.name}' is a sphere; the batched world's depth camera "
                "supports upright boxes and cylinders only (train this scene with world: drake)"
            )
        if s.kind == "rect":
            v = rect_vertices(np.array([s.x, s.y, s.yaw, s.half_x, s.half_y]))
            polys.append((pad_vertices(v), s.z_lo, s.z_hi))
        else:
            circles.append([s.x, s.y, s.half_x, s.z_lo, s.z_hi])
    return polys, circles


def _walker_depth() -> tuple[np.ndarray, np.ndarray]:
    parts = read_obj_parts(sdf_dir() / "pedestrian" / "pedestrian.obj")
    verts = np.array([pad_vertices(h) for h, _, _, _ in parts])
    return verts, np.array([[lo, hi] for _, lo, hi, _ in parts])


def model_groups(scenarios: list[Scenario]) -> list[list[Scenario]]:
    """Scenes grouped by what one batched model may hold (robots, sensors, limits, dt), in
    first-seen order."""
    out: dict = {}
    for sc in scenarios:
        key = (tuple(r.profile for r in sc.robots), sc.sensors, sc.limits, sc.dt_s)
        out.setdefault(key, []).append(sc)
    return list(out.values())


def put_model(
    scenarios: list[Scenario] | Scenario, crowd: SocialForceParams | None = None
) -> Model:
    """The model of ``scenarios`` (one or several scenes with the same robots and sensors).

    Raises ``UnsupportedSceneError`` (an ``InputError``) for a scene the batched world cannot
    express: a recorded crowd, shapes other than boxes and cylinders in the camera's view, scenes
    whose robots or sensors differ.
    """
    from pydrake.geometry import Role

    from crowdsteer.systems.planar_scene import build_planar_scene
    from crowdsteer.world.builder import build_world, static_frame_poses

    scenarios = [scenarios] if isinstance(scenarios, Scenario) else list(scenarios)
    if not scenarios:
        raise InputError("the batched world needs at least one scenario")
    first = scenarios[0]
    profiles = [get_profile(r.profile) for r in first.robots]
    per_scene: dict[str, list] = {k: [] for k in ("wr", "wc", "lr", "lc", "dp", "dc")}
    robot_lidar = robot_depth = walker_lidar = None
    maps = []
    for sc in scenarios:
        _check_compatible(sc, first)
        world = build_world(sc, lidar=False, depth=False)
        maps.append(world.static_map)
        per_scene["wr"].append(world.static_map[0])
        per_scene["wc"].append(world.static_map[1])
        n_r = world.num_robots
        h = profiles[0].lidar_xyz_m[2]
        cut = world.planar.slice_at(h)
        per_scene["lr"].append(cut.static_rects)
        per_scene["lc"].append(cut.static_circles)
        if robot_lidar is None:
            robot_lidar = [
                (cut.dyn_rects[cut.dyn_rect_frame == i], cut.dyn_circles[cut.dyn_circle_frame == i])
                for i in range(n_r)
            ]
        if walker_lidar is None and world.crowd is not None:
            walker_lidar = cut.dyn_circles[cut.dyn_circle_frame == n_r][:, [0, 1, 3]]
        robot_frames = world.planar.dynamic_frames[:n_r]
        crowd_frames = tuple(world.crowd.frames) if world.crowd is not None else ()
        seen = build_planar_scene(
            world.scene_graph.model_inspector(), robot_frames, static_frame_poses(world.plant),
            Role.kPerception, exclude_frames=crowd_frames,
        )  # fmt: skip
        statics = [s for s in seen.shapes if s.frame < 0]
        polys, circles = _prisms(statics, str(sc.source))
        per_scene["dp"].append(polys)
        per_scene["dc"].append(circles)
        if robot_depth is None:
            robot_depth = [
                _prisms([s for s in seen.shapes if s.frame == i], str(sc.source))
                for i in range(n_r)
            ]
    if walker_lidar is None:
        walker_lidar = np.zeros((0, 3))
    depth_edges, depth_bounds, depth_z = _static_prisms(per_scene["dp"])
    rv, rz, rc = _robot_prisms(robot_depth)
    wv, wz = _walker_depth()
    ls, ds = first.sensors.lidar, first.sensors.depth
    focal = ds.height / 2.0 / np.tan(np.deg2rad(ds.fov_y_deg) / 2.0)
    # CameraInfo puts the principal point at (w/2 - 0.5, h/2 - 0.5); the VTK image matches rays
    # through (w/2 - 1, h/2 - 1), half a pixel up and left (measured against renders of 150x120:
    # 99% of pixels within 3 cm against 82% at CameraInfo's point; tests/test_batched_parity.py).
    sensors = SensorConfig(
        ls.num_beams, float(np.deg2rad(ls.fov_deg)), ls.max_range_m, ls.noise_std_m,
        ds.width, ds.height, float(focal), ds.width / 2.0 - 1.0, ds.height / 2.0 - 1.0,
        ds.min_range_m, ds.max_range_m, ds.noise_std_m, 0.05, ds.max_range_m + 5.0,
    )  # fmt: skip
    lim = first.limits
    n_r = len(profiles)
    return Model(
        scenarios=tuple(scenarios),
        static_maps=tuple(maps),
        walls_rects=_pad(per_scene["wr"], 5, _FAR_RECT),
        walls_circles=_pad(per_scene["wc"], 3, _FAR_CIRCLE),
        lidar_rects=_pad(per_scene["lr"], 5, _FAR_RECT),
        lidar_circles=_pad(per_scene["lc"], 3, _FAR_CIRCLE),
        robot_lidar_rects=_pad([r for r, _ in robot_lidar], 5, _FAR_RECT),
        robot_lidar_circles=_pad([c[:, [0, 1, 3]] for _, c in robot_lidar], 3, _FAR_CIRCLE),
        walker_lidar_circles=walker_lidar,
        depth_edges=depth_edges,
        depth_bounds=depth_bounds,
        depth_z=depth_z,
        depth_circles=_pad(per_scene["dc"], 5, _FAR_CIRCLE_Z),
        robot_depth_edges=polygon_edges(rv),
        robot_depth_bounds=_bounds(rv, rz),
        robot_depth_z=rz,
        robot_depth_circles=rc,
        walker_depth_edges=polygon_edges(wv),
        walker_depth_bounds=bounding_discs(wv),
        walker_depth_z=wz,
        radius=np.array([p.footprint_radius_m for p in profiles]),
        v_min=np.full(n_r, lim.v_min),
        v_max=np.full(n_r, lim.v_max),
        w_max=np.full(n_r, lim.w_max),
        max_accel=np.array([p.max_accel_m_s2 for p in profiles]),
        max_alpha=np.array([p.max_alpha_rad_s2 for p in profiles]),
        lidar_mount=np.array([p.lidar_xyz_m for p in profiles], float),
        camera_mount=np.array([p.camera_xyz_m for p in profiles], float),
        num_walkers=np.array([sc.num_pedestrians for sc in scenarios]),
        time_limit_s=np.array([sc.time_limit_s for sc in scenarios]),
        goal_tol_m=np.array([sc.events.goal_tolerance_m for sc in scenarios]),
        waypoint_tol_m=np.array([sc.events.waypoint_tolerance_m for sc in scenarios]),
        collision_clearance_m=np.array([sc.events.collision_clearance_m for sc in scenarios]),
        sensors=sensors,
        dt=first.dt_s,
        crowd=crowd or SocialForceParams(),
    )


def _static_prisms(per_scene: list[list]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n = max([len(p) for p in per_scene] + [1])
    far = pad_vertices(rect_vertices(_FAR_RECT))
    verts = np.tile(far, (len(per_scene), n, 1, 1))
    z = np.zeros((len(per_scene), n, 2))
    for k, polys in enumerate(per_scene):
        for i, (v, lo, hi) in enumerate(polys):
            verts[k, i], z[k, i] = v, (lo, hi)
    return polygon_edges(verts), _bounds(verts, z), z


def _bounds(verts: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Bounding discs of polygons; radius 0 (never seen) for padding, whose span is empty."""
    bounds = bounding_discs(verts)
    bounds[..., 2] = np.where(z[..., 1] > z[..., 0], bounds[..., 2], 0.0)
    return bounds


def _robot_prisms(per_robot: list) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n_p = max([len(p) for p, _ in per_robot] + [1])
    n_c = max([len(c) for _, c in per_robot] + [1])
    far = pad_vertices(rect_vertices(_FAR_RECT))
    verts = np.tile(far, (len(per_robot), n_p, 1, 1))
    z = np.zeros((len(per_robot), n_p, 2))
    circles = np.tile(_FAR_CIRCLE_Z, (len(per_robot), n_c, 1))
    for r, (polys, circ) in enumerate(per_robot):
        for i, (v, lo, hi) in enumerate(polys):
            verts[r, i], z[r, i] = v, (lo, hi)
        if circ:
            circles[r, : len(circ)] = circ
    return verts, z, circles


def _check_compatible(sc: Scenario, first: Scenario) -> None:
    src = str(sc.source)
    if sc.recorded_crowd is not None:
        raise UnsupportedSceneError(
            f"{src}: recorded crowds are not in the batched world; use world: drake for this scene"
        )
    same = (
        [r.profile for r in sc.robots] == [r.profile for r in first.robots]
        and sc.sensors == first.sensors
        and sc.limits == first.limits
        and sc.dt_s == first.dt_s
    )
    if not same:
        raise UnsupportedSceneError(
            f"{src}: one batched model holds scenes with the same robots, sensors, limits and "
            f"time step as its first ({first.source}); build a model per kind of scene"
        )
