"""Human-shaped pedestrian geometry: two legs, a torso and a head, registered with SceneGraph.

A scan at knee height sees two legs; the depth camera sees a body contour. Each pedestrian is one
SceneGraph frame moved in the ground plane by its owning system's FramePoseVector output.

The primitives (proximity role) are what the planar lidar ray-casts; the camera and Meshcat see
one low-poly mesh of the same shape (perception and illustration roles), because VTK's finely
tessellated spheres and cylinders made a 150x120 render of 18 people cost ~14 ms instead of ~3 ms.
"""

from __future__ import annotations

import numpy as np
from pydrake.geometry import (
    Box,
    Cylinder,
    FrameId,
    FramePoseVector,
    GeometryFrame,
    GeometryInstance,
    IllustrationProperties,
    MakePhongIllustrationProperties,
    Mesh,
    PerceptionProperties,
    ProximityProperties,
    SceneGraph,
    SourceId,
    Sphere,
)
from pydrake.geometry import Rgba as _Rgba
from pydrake.math import RigidTransform, RotationMatrix

from crowdsteer.paths import sdf_dir
from crowdsteer.world.crowd import BODY_RADIUS_M, CONTACT_RADIUS_M, PARKED_XY  # noqa: F401

_MESH = sdf_dir() / "pedestrian" / "pedestrian.obj"
_PARTS = (
    ("leg_left", Cylinder(0.07, 0.85), (0.0, 0.11, 0.425)),
    ("leg_right", Cylinder(0.07, 0.85), (0.0, -0.11, 0.425)),
    ("torso", Box(0.24, 0.44, 0.62), (0.0, 0.0, 1.16)),
    ("head", Sphere(0.11), (0.0, 0.0, 1.6)),
)

_PALETTE = (
    (0.75, 0.25, 0.2),
    (0.2, 0.55, 0.3),
    (0.85, 0.65, 0.2),
    (0.45, 0.3, 0.65),
    (0.25, 0.45, 0.75),
    (0.6, 0.6, 0.6),
)


def register_pedestrian_bodies(
    scene_graph: SceneGraph, source_id: SourceId, count: int, prefix: str
) -> list[FrameId]:
    """Register ``count`` pedestrian frames with their body parts; returns the frame ids."""
    frames = []
    for i in range(count):
        fid = scene_graph.RegisterFrame(source_id, GeometryFrame(f"{prefix}_{i}"))
        rgb = _PALETTE[i % len(_PALETTE)]
        for part, shape, xyz in _PARTS:
            inst = GeometryInstance(RigidTransform(list(xyz)), shape, f"{prefix}_{i}_{part}")
            gid = scene_graph.RegisterGeometry(source_id, fid, inst)
            scene_graph.AssignRole(source_id, gid, ProximityProperties())
        inst = GeometryInstance(RigidTransform(), Mesh(str(_MESH)), f"{prefix}_{i}_body")
        gid = scene_graph.RegisterGeometry(source_id, fid, inst)
        props: IllustrationProperties = MakePhongIllustrationProperties([*rgb, 1.0])
        scene_graph.AssignRole(source_id, gid, props)
        perception = PerceptionProperties()
        perception.AddProperty("phong", "diffuse", _Rgba(*rgb, 1.0))
        scene_graph.AssignRole(source_id, gid, perception)
        frames.append(fid)
    return frames


def write_poses(
    output: FramePoseVector, frames: list[FrameId], xy: np.ndarray, heading: np.ndarray
) -> None:
    """Fill ``output`` with planar poses (x, y, heading) for ``frames``."""
    output.clear()
    for fid, (x, y), th in zip(frames, xy, heading, strict=True):
        output.set_value(fid, RigidTransform(RotationMatrix.MakeZRotation(th), [x, y, 0.0]))
