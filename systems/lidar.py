"""2-D lidar from SceneGraph geometry: analytic, vectorized ray casting of the planar scene."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from crowdsteer.systems.planar_scene import PlanarScene
from pydrake.geometry import QueryObject
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from crowdsteer.world.geometry import (  # noqa: F401 (add_range_noise re-exported)
    add_range_noise,
    beam_directions,
    body_point_in_world,
    raycast_circles,
    raycast_rectangles,
)


@dataclass(frozen=True)
class LidarConfig:
    """A Hokuyo-like planar scanner (the paper's): 512 beams over 240 deg, 4 m."""

    num_beams: int = 512
    fov_deg: float = 240.0
    max_range_m: float = 4.0
    noise_std_m: float = 0.0


def scan(
    origin_xy: np.ndarray,
    yaw: float,
    rects: np.ndarray,
    circles: np.ndarray,
    cfg: LidarConfig,
) -> np.ndarray:
    """Ranges (num_beams,) in metres from ``origin_xy`` (W) with heading ``yaw``."""
    dirs = beam_directions(yaw, np.deg2rad(cfg.fov_deg), cfg.num_beams)
    # Shapes entirely beyond the maximum range cannot be hit: drop them before the (S, B) work.
    if circles.shape[0]:
        reach = np.hypot(*(circles[:, :2] - origin_xy).T) - circles[:, 2]
        circles = circles[reach <= cfg.max_range_m]
    if rects.shape[0]:
        reach = np.hypot(*(rects[:, :2] - origin_xy).T) - np.hypot(rects[:, 3], rects[:, 4])
        rects = rects[reach <= cfg.max_range_m]
    r = raycast_rectangles(origin_xy, dirs, rects, cfg.max_range_m)
    return np.minimum(r, raycast_circles(origin_xy, dirs, circles, cfg.max_range_m))


class Lidar2D(LeafSystem):
    """Planar lidar mounted on a moving frame.

    Input ``geometry_query`` (SceneGraph QueryObject). Output ``ranges`` (num_beams,), metres,
    every entry in [0, max_range]. The sensor sees every shape of ``scene`` cut at the mount height
    except those on its own frame. Parameter ``noise_seed`` (in the Context) seeds the noise of each
    scan together with the scan's step index, so a seed reproduces the scans of an episode.
    """

    def __init__(
        self,
        scene: PlanarScene,
        mount_frame: int,
        mount_xyz_m: tuple[float, float, float],
        cfg: LidarConfig = LidarConfig(),
        dt: float = 0.1,
    ):
        super().__init__()
        self._cfg = cfg
        self._dt = dt
        self._scene = scene
        self._frame = mount_frame
        self._mount = np.asarray(mount_xyz_m, float)
        self._shapes = scene.slice_at(float(mount_xyz_m[2])).without_frame(mount_frame)
        self._query_port = self.DeclareAbstractInputPort("geometry_query", _query_model_value())
        self._seed_index = self.DeclareNumericParameter(BasicVector([0.0]))
        self.DeclareVectorOutputPort("ranges", cfg.num_beams, self.CalcScan)

    @property
    def config(self) -> LidarConfig:
        return self._cfg

    def set_noise_seed(self, context: Context, seed: int) -> None:
        context.get_mutable_numeric_parameter(self._seed_index).SetAtIndex(0, float(seed))

    def CalcScan(self, context: Context, output: BasicVector) -> None:
        query: QueryObject = self._query_port.Eval(context)
        poses = self._scene.frame_poses(query)
        x, y, yaw = poses[self._frame]
        origin = body_point_in_world(x, y, yaw, self._mount)
        rects, circles = self._shapes.in_world(poses)
        ranges = scan(origin, yaw, rects, circles, self._cfg)
        if self._cfg.noise_std_m > 0.0:
            seed = int(context.get_numeric_parameter(self._seed_index).GetAtIndex(0))
            step = int(round(context.get_time() / self._dt))
            rng = np.random.default_rng([seed, step, 7])
            ranges = add_range_noise(ranges, self._cfg.noise_std_m, rng, self._cfg.max_range_m)
        output.SetFromVector(ranges)


def _query_model_value():
    from pydrake.common.value import AbstractValue

    return AbstractValue.Make(QueryObject())
