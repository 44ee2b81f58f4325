"""Observation normalization and frame stacking — the one place where raw sensor data becomes
what a policy sees.

A policy observation is a dict:

- ``lidar`` (F, 512) float32 in [0, 1]: ranges / max range, oldest frame first (F = ``FRAMES``,
  the paper's three, unless a network reads more; ``frames`` below). NaN, inf and
  negative readings (a faulty beam) read as "nothing within range" (1.0).
- ``depth`` (F, 120, 150) float32 in [0, 1]: (clip(d, near, far) - near) / (far - near), NaN/inf ->
  1.0 (far). Quantized to 1/255 steps (1.4 cm for 1.4-5 m, well below the paper's N(0, 0.2 m)
  noise) so that rollout buffers store depth as uint8 without changing what the policy saw.
- ``goal`` (2,) float32: the current target (waypoint or goal) in the robot frame B (x forward,
  y left), divided by ``GOAL_SCALE_M`` and clipped to [-GOAL_CLIP, GOAL_CLIP].
- ``velocity`` (2,) float32: (v / v_max, w / w_max) of the robot's current velocity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crowdsteer.world.robots import RobotLimits

FRAMES = 3
GOAL_SCALE_M = 5.0
GOAL_CLIP = 4.0
DEPTH_LEVELS = 255


@dataclass(frozen=True)
class ObservationSpec:
    """Sizes and ranges of the raw sensors behind an observation."""

    num_beams: int = 512
    lidar_max_range_m: float = 4.0
    depth_shape: tuple[int, int] = (120, 150)  # (rows, cols)
    depth_near_m: float = 1.4
    depth_far_m: float = 5.0
    limits: RobotLimits = RobotLimits()


def normalize_lidar(ranges: np.ndarray, max_range_m: float) -> np.ndarray:
    """Ranges (m) -> [0, 1]; non-finite or negative readings count as max range."""
    r = np.asarray(ranges, dtype=np.float64)
    r = np.where(np.isfinite(r) & (r >= 0.0), r, max_range_m)
    return np.clip(r / max_range_m, 0.0, 1.0).astype(np.float32)


def normalize_depth(depth: np.ndarray, near_m: float, far_m: float) -> np.ndarray:
    """Depth image (m) -> [0, 1] quantized to 1/255; non-finite pixels count as far."""
    d = np.asarray(depth, dtype=np.float32)
    d = np.where(np.isfinite(d), d, far_m)
    x = (np.clip(d, near_m, far_m) - near_m) / (far_m - near_m)
    return (np.round(x * DEPTH_LEVELS) / DEPTH_LEVELS).astype(np.float32)


def goal_in_robot_frame(state: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Target (..., 2) in W -> (..., 2) in the robot frame B (m); ``state`` is (..., 5) =
    (x, y, yaw, v, w)."""
    s = np.asarray(state, float)
    d = np.asarray(target, float) - s[..., :2]
    c, sn = np.cos(s[..., 2]), np.sin(s[..., 2])
    return np.stack([c * d[..., 0] + sn * d[..., 1], -sn * d[..., 0] + c * d[..., 1]], axis=-1)


def normalize_goal(goal_b: np.ndarray) -> np.ndarray:
    g = np.asarray(goal_b, float)
    g = np.where(np.isfinite(g), g, 0.0)
    return np.clip(g / GOAL_SCALE_M, -GOAL_CLIP, GOAL_CLIP).astype(np.float32)


def normalize_velocity(state: np.ndarray, limits: RobotLimits) -> np.ndarray:
    """(v / v_max, w / w_max) of states (..., 5), clipped to [-1.5, 1.5]."""
    s = np.asarray(state, float)
    out = np.stack([s[..., 3] / limits.v_max, s[..., 4] / limits.w_max], axis=-1)
    return np.clip(np.where(np.isfinite(out), out, 0.0), -1.5, 1.5).astype(np.float32)


class FrameStack:
    """The last ``frames`` normalized frames of a sensor; a reset fills every slot with one."""

    def __init__(self, frame_shape: tuple[int, ...], frames: int = FRAMES):
        self._buf = np.zeros((frames, *frame_shape), np.float32)
        self._filled = False

    def reset(self, frame: np.ndarray) -> None:
        self._buf[:] = frame
        self._filled = True

    def push(self, frame: np.ndarray) -> np.ndarray:
        if not self._filled:
            self.reset(frame)
        else:
            self._buf[:-1] = self._buf[1:]
            self._buf[-1] = frame
        return self._buf.copy()

    @property
    def value(self) -> np.ndarray:
        return self._buf.copy()


class ObservationBuilder:
    """Turns one robot's raw readings into policy observations, keeping the frame stacks."""

    def __init__(
        self, spec: ObservationSpec, lidar: bool = True, depth: bool = True, frames: int = FRAMES
    ):
        self.spec = spec
        self._lidar = FrameStack((spec.num_beams,), frames) if lidar else None
        self._depth = FrameStack(spec.depth_shape, frames) if depth else None

    def _frames(self, ranges, depth, reset: bool) -> dict[str, np.ndarray]:
        s = self.spec
        out = {}
        if self._lidar is not None:
            f = normalize_lidar(ranges, s.lidar_max_range_m)
            if reset:
                self._lidar.reset(f)
            out["lidar"] = self._lidar.push(f) if not reset else self._lidar.value
        if self._depth is not None:
            f = normalize_depth(depth, s.depth_near_m, s.depth_far_m)
            if reset:
                self._depth.reset(f)
            out["depth"] = self._depth.push(f) if not reset else self._depth.value
        return out

    def observe(
        self,
        state: np.ndarray,
        target: np.ndarray,
        ranges: np.ndarray | None,
        depth: np.ndarray | None,
        reset: bool = False,
    ) -> dict[str, np.ndarray]:
        """Observation for this control step; ``reset`` starts new frame stacks (episode start)."""
        out = self._frames(ranges, depth, reset)
        out["goal"] = normalize_goal(goal_in_robot_frame(state, target))
        out["velocity"] = normalize_velocity(state, self.spec.limits)
        return out


def observation_keys(lidar: bool, depth: bool) -> tuple[str, ...]:
    return (("lidar",) if lidar else ()) + (("depth",) if depth else ()) + ("goal", "velocity")
