"""Depth camera: Drake RgbdSensor rendered by RenderEngineVtk, plus a post-processing system.

The Orbbec Astra has about 60 deg x 49.5 deg field of view; the paper uses 150x120 images and the
valid range 1.4-5 m. Drake marks pixels closer than the minimum as 0 and farther than the maximum
as +inf; ``DepthPostprocess`` maps them to documented constants (``TOO_CLOSE -> min_range``,
``TOO_FAR / no return -> max_range``) and adds Gaussian noise on request, so every pixel it
outputs is finite and inside [min_range, max_range].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    FrameId,
    MakeRenderEngineVtk,
    RenderCameraCore,
    RenderEngineVtkParams,
    SceneGraph,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import BasicVector, Context, DiagramBuilder, LeafSystem
from pydrake.systems.sensors import CameraInfo, ImageDepth32F, RgbdSensor

RENDERER_NAME = "crowdsteer_vtk"


@dataclass(frozen=True)
class DepthCameraConfig:
    """Astra-like intrinsics and the paper's range and noise."""

    width: int = 150
    height: int = 120
    fov_y_deg: float = 49.5
    min_range_m: float = 1.4
    max_range_m: float = 5.0
    noise_std_m: float = 0.0  # the paper trains with 0.2


def postprocess_depth(
    raw: np.ndarray, cfg: DepthCameraConfig, rng: np.random.Generator | None
) -> np.ndarray:
    """Map out-of-range pixels to constants and add noise; result in [min, max] (float32)."""
    d = np.asarray(raw, dtype=np.float32)
    too_far = ~np.isfinite(d) | (d > cfg.max_range_m)
    too_close = np.isfinite(d) & (d < cfg.min_range_m)
    d = np.where(too_far, cfg.max_range_m, np.where(too_close, cfg.min_range_m, d))
    if rng is not None and cfg.noise_std_m > 0.0:
        d = d + rng.normal(0.0, cfg.noise_std_m, d.shape).astype(np.float32)
    return np.clip(d, cfg.min_range_m, cfg.max_range_m).astype(np.float32)


def ensure_renderer(scene_graph: SceneGraph) -> str:
    """Add the headless VTK render engine (EGL) once per SceneGraph."""
    if not scene_graph.HasRenderer(RENDERER_NAME):
        scene_graph.AddRenderer(RENDERER_NAME, MakeRenderEngineVtk(RenderEngineVtkParams()))
    return RENDERER_NAME


def make_depth_camera(cfg: DepthCameraConfig) -> DepthRenderCamera:
    intrinsics = CameraInfo(cfg.width, cfg.height, np.deg2rad(cfg.fov_y_deg))
    core = RenderCameraCore(
        RENDERER_NAME, intrinsics, ClippingRange(0.05, cfg.max_range_m + 5.0), RigidTransform()
    )
    return DepthRenderCamera(core, DepthRange(cfg.min_range_m, cfg.max_range_m))


def camera_pose_in_parent(xyz: tuple[float, float, float]) -> RigidTransform:
    """X_PC for a camera at ``xyz`` looking along the parent's +x (camera: +z fwd, +y down)."""
    R_PC = RotationMatrix(np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]))
    return RigidTransform(R_PC, list(xyz))


class DepthPostprocess(LeafSystem):
    """Input ``depth_image`` (ImageDepth32F); output ``depth`` (H, W) float32 numpy array.

    Numeric parameter ``noise_seed``: with the step index it seeds each frame's noise.
    """

    def __init__(self, cfg: DepthCameraConfig, dt: float = 0.1):
        super().__init__()
        self._cfg = cfg
        self._dt = dt
        self.render_count = 0  # diagnostics only: how often the image was pulled (benchmarks)
        self._image_port = self.DeclareAbstractInputPort(
            "depth_image", AbstractValue.Make(ImageDepth32F(cfg.width, cfg.height))
        )
        self._seed_index = self.DeclareNumericParameter(BasicVector([0.0]))
        blank = np.full((cfg.height, cfg.width), cfg.max_range_m, np.float32)
        self.DeclareAbstractOutputPort(
            "depth", lambda: AbstractValue.Make(blank.copy()), self.CalcDepth
        )

    @property
    def config(self) -> DepthCameraConfig:
        return self._cfg

    def set_noise_seed(self, context: Context, seed: int) -> None:
        context.get_mutable_numeric_parameter(self._seed_index).SetAtIndex(0, float(seed))

    def CalcDepth(self, context: Context, output: AbstractValue) -> None:
        self.render_count += 1
        image = self._image_port.Eval(context)
        rng = None
        if self._cfg.noise_std_m > 0.0:
            seed = int(context.get_numeric_parameter(self._seed_index).GetAtIndex(0))
            rng = np.random.default_rng([seed, int(round(context.get_time() / self._dt)), 11])
        raw = np.asarray(image.data)[:, :, 0]
        output.set_value(postprocess_depth(raw, self._cfg, rng))


def add_depth_camera(
    builder: DiagramBuilder,
    scene_graph: SceneGraph,
    parent_frame: FrameId,
    xyz_in_parent: tuple[float, float, float],
    cfg: DepthCameraConfig,
    name: str,
    dt: float = 0.1,
) -> tuple[RgbdSensor, DepthPostprocess]:
    """Mount a depth-only RgbdSensor on ``parent_frame`` and its post-processor."""
    ensure_renderer(scene_graph)
    depth_cam = make_depth_camera(cfg)
    color_cam = ColorRenderCamera(depth_cam.core(), False)
    sensor = builder.AddSystem(
        RgbdSensor(parent_frame, camera_pose_in_parent(xyz_in_parent), color_cam, depth_cam)
    )
    sensor.set_name(f"{name}_rgbd")
    builder.Connect(scene_graph.get_query_output_port(), sensor.query_object_input_port())
    post = builder.AddSystem(DepthPostprocess(cfg, dt))
    post.set_name(f"{name}_depth")
    builder.Connect(sensor.depth_image_32F_output_port(), post.get_input_port(0))
    return sensor, post
