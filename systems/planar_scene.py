"""The planar view of a SceneGraph: every upright shape as a rectangle or circle in the x-y plane.

SceneGraph has no ray-cast query, so the lidar and the collision monitor read the shapes once, at
build time, from the SceneGraph inspector, and at run time only fetch the poses of the frames that
move (robots and pedestrians). Frames that move are assumed to move in the ground plane (z = 0,
rotation about +z only), which holds for every system in this project.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.geometry import (
    Box,
    Capsule,
    Cylinder,
    FrameId,
    GeometrySet,
    HalfSpace,
    QueryObject,
    Role,
    SceneGraphInspector,
    Sphere,
)
from pydrake.math import RigidTransform

from crowdsteer.errors import InputError
from crowdsteer.world.geometry import transform_local_shapes


class UnsupportedGeometryError(InputError):
    """A shape the planar ray caster cannot represent exactly."""


@dataclass(frozen=True)
class _Shape:
    kind: str  # "rect" or "circle"
    frame: int  # index into PlanarScene.dynamic_frames, -1 for static
    x: float
    y: float
    yaw: float
    half_x: float  # rect half extents, or circle radius (half_x) for circles
    half_y: float
    z_lo: float
    z_hi: float
    sphere_z: float | None = None  # centre height of a spherical end (radius varies with z)
    name: str = ""

    def radius_at(self, z: float) -> float:
        if self.sphere_z is None:
            return self.half_x
        dz = z - self.sphere_z
        return float(np.sqrt(max(self.half_x**2 - dz**2, 0.0)))


@dataclass
class PlanarShapes:
    """Shapes cut at one height: world-frame static arrays and frame-local dynamic arrays."""

    static_rects: np.ndarray  # (R, 5) cx, cy, yaw, hx, hy
    static_circles: np.ndarray  # (C, 3) cx, cy, r
    dyn_rects: np.ndarray  # (R', 5) in the frame's coordinates
    dyn_rect_frame: np.ndarray  # (R',) int
    dyn_circles: np.ndarray  # (C', 4) x, y, 0, r in the frame's coordinates
    dyn_circle_frame: np.ndarray  # (C',) int

    def in_world(self, frame_xy_yaw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """All rectangles (N, 5) and circles (M, 3) in W for the given frame poses (F, 3)."""
        rects = self.static_rects
        circles = self.static_circles
        if self.dyn_rects.shape[0]:
            moved = transform_local_shapes(frame_xy_yaw, self.dyn_rect_frame, self.dyn_rects)
            rects = np.concatenate([rects, moved])
        if self.dyn_circles.shape[0]:
            moved = transform_local_shapes(frame_xy_yaw, self.dyn_circle_frame, self.dyn_circles)
            circles = np.concatenate([circles, moved[:, [0, 1, 3]]])
        return rects, circles

    def without_frame(self, frame: int) -> PlanarShapes:
        """The same shapes less those attached to dynamic frame ``frame`` (e.g. the sensor's own
        robot body)."""
        kr = self.dyn_rect_frame != frame
        kc = self.dyn_circle_frame != frame
        return PlanarShapes(
            self.static_rects,
            self.static_circles,
            self.dyn_rects[kr],
            self.dyn_rect_frame[kr],
            self.dyn_circles[kc],
            self.dyn_circle_frame[kc],
        )


@dataclass
class PlanarScene:
    """All upright shapes with a given role, split into static and frame-attached ones."""

    dynamic_frames: list[FrameId]
    shapes: list[_Shape] = field(default_factory=list)

    def slice_at(self, z: float) -> PlanarShapes:
        """Cross-section in the horizontal plane at height ``z`` (m), as the lidar sees it."""
        return self._collect(lambda s: s.z_lo <= z <= s.z_hi, lambda s: s.radius_at(z))

    def footprint(self, z_lo: float, z_hi: float) -> PlanarShapes:
        """Ground projection of the shapes overlapping the height band [z_lo, z_hi] (m)."""
        return self._collect(lambda s: s.z_hi >= z_lo and s.z_lo <= z_hi, lambda s: s.half_x)

    def _collect(self, keep, radius) -> PlanarShapes:
        sr, sc, dr, drf, dc, dcf = [], [], [], [], [], []
        for s in self.shapes:
            if not keep(s):
                continue
            if s.kind == "rect":
                row = [s.x, s.y, s.yaw, s.half_x, s.half_y]
                (sr if s.frame < 0 else dr).append(row)
                if s.frame >= 0:
                    drf.append(s.frame)
            else:
                r = radius(s)
                if r <= 0.0:
                    continue
                if s.frame < 0:
                    sc.append([s.x, s.y, r])
                else:
                    dc.append([s.x, s.y, 0.0, r])
                    dcf.append(s.frame)
        return PlanarShapes(
            np.array(sr, float).reshape(-1, 5),
            np.array(sc, float).reshape(-1, 3),
            np.array(dr, float).reshape(-1, 5),
            np.array(drf, int),
            np.array(dc, float).reshape(-1, 4),
            np.array(dcf, int),
        )

    def frame_poses(self, query: QueryObject) -> np.ndarray:
        """(F, 3) planar poses (x, y, yaw) in W of the dynamic frames, from a QueryObject."""
        # One 3x4 matrix per frame: the translation()/rotation() accessors cost a pybind object
        # each, about half of this function's time at a dozen frames per lidar scan.
        m = np.array([query.GetPoseInWorld(fid).GetAsMatrix34() for fid in self.dynamic_frames])
        if m.size == 0:
            return np.empty((0, 3))
        return np.column_stack((m[:, 0, 3], m[:, 1, 3], np.arctan2(m[:, 1, 0], m[:, 0, 0])))


def _is_upright(X: RigidTransform, tol: float = 1e-6) -> bool:
    return abs(X.rotation().matrix()[2, 2] - 1.0) < tol


def build_planar_scene(
    inspector: SceneGraphInspector,
    dynamic_frames: list[FrameId],
    static_frame_poses: dict[FrameId, RigidTransform],
    role: Role = Role.kPerception,
    exclude_frames: tuple[FrameId, ...] = (),
) -> PlanarScene:
    """Read every geometry with ``role`` and convert it to planar shapes.

    ``static_frame_poses`` gives X_WF of frames that never move (anchored geometry uses the world
    frame, which need not be listed). Raises UnsupportedGeometryError naming the geometry for
    shapes that cannot be represented (meshes, ellipsoids, tilted boxes or cylinders). Geometry
    on ``exclude_frames`` is skipped (the batched world reads the walkers' mesh itself).
    """
    scene = PlanarScene(dynamic_frames=list(dynamic_frames))
    frame_index = {fid: i for i, fid in enumerate(dynamic_frames)}
    world = inspector.world_frame_id()
    for gid in inspector.GetGeometryIds(GeometrySet(inspector.GetAllGeometryIds()), role):
        name = inspector.GetName(gid)
        fid = inspector.GetFrameId(gid)
        if fid in exclude_frames:
            continue
        X_FG = inspector.GetPoseInFrame(gid)
        if fid in frame_index:
            idx, X = frame_index[fid], X_FG
        else:
            idx = -1
            X_WF = RigidTransform() if fid == world else static_frame_poses.get(fid)
            if X_WF is None:
                raise UnsupportedGeometryError(
                    f"geometry '{name}' is on a frame that is neither static nor a known moving "
                    "frame; the planar scene cannot place it"
                )
            X = X_WF.multiply(X_FG)
        shape = _convert(inspector.GetShape(gid), X, idx, name)
        if shape is not None:
            scene.shapes.append(shape)
    return scene


def _convert(shape, X: RigidTransform, frame: int, name: str) -> _Shape | None:
    p = X.translation()
    R = X.rotation().matrix()
    yaw = float(np.arctan2(R[1, 0], R[0, 0]))
    base = dict(frame=frame, x=float(p[0]), y=float(p[1]), yaw=yaw, name=name)
    if isinstance(shape, HalfSpace):
        # A horizontal half space is the ground: never in the scan plane, never a footprint.
        if _is_upright(X):
            return None
        raise UnsupportedGeometryError(f"geometry '{name}': only a horizontal HalfSpace is allowed")
    if isinstance(shape, Sphere):
        r = shape.radius()
        return _Shape(
            "circle", half_x=r, half_y=r, z_lo=p[2] - r, z_hi=p[2] + r, sphere_z=float(p[2]), **base
        )
    if not _is_upright(X):
        raise UnsupportedGeometryError(
            f"geometry '{name}' ({type(shape).__name__}) is tilted; the planar lidar supports "
            "only upright boxes, cylinders and capsules"
        )
    if isinstance(shape, Box):
        hx, hy, hz = shape.width() / 2, shape.depth() / 2, shape.height() / 2
        return _Shape("rect", half_x=hx, half_y=hy, z_lo=p[2] - hz, z_hi=p[2] + hz, **base)
    if isinstance(shape, Cylinder):
        r, hz = shape.radius(), shape.length() / 2
        return _Shape("circle", half_x=r, half_y=r, z_lo=p[2] - hz, z_hi=p[2] + hz, **base)
    if isinstance(shape, Capsule):
        # Treated as its cylinder plus full-radius ends: exact in the straight part, which is
        # where the scan plane cuts the capsules used here.
        r, hz = shape.radius(), shape.length() / 2 + shape.radius()
        return _Shape("circle", half_x=r, half_y=r, z_lo=p[2] - hz, z_hi=p[2] + hz, **base)
    raise UnsupportedGeometryError(
        f"geometry '{name}' is a {type(shape).__name__}, which the planar lidar cannot ray-cast; "
        "use Box, Cylinder, Sphere or Capsule, or remove its perception role"
    )
