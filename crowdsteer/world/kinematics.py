"""The differential-drive (unicycle) step as pure numpy, for one robot or a batch.

A wheeled base on flat ground does not slip sideways: v and w ramp toward the command within the
profile's acceleration limits and each substep integrates the exact circular arc. The Diagram's
``DiffDriveBase`` (systems/diff_drive.py) and the batched world (crowdsteer/batched/) both call
``unicycle_step``; no pydrake here.
"""

from __future__ import annotations

import numpy as np

from crowdsteer.world.robots import RobotLimits

STATE_SIZE = 5  # x, y, yaw, v, w


def unicycle_step(
    state: np.ndarray,
    command: np.ndarray,
    v_min: float | np.ndarray,
    v_max: float | np.ndarray,
    w_max: float | np.ndarray,
    max_accel: float | np.ndarray,
    max_alpha: float | np.ndarray,
    dt: float,
    substeps: int = 4,
) -> np.ndarray:
    """Advance states (..., 5) = (x m, y m, yaw rad, v m/s, w rad/s) in W by ``dt`` seconds
    under commands (..., 2) = (v, w).

    Commands are clipped to [v_min, v_max] and [-w_max, w_max]; v and w move toward them at most
    ``max_accel`` m/s^2 and ``max_alpha`` rad/s^2. Non-finite commands are treated as zero (stop).
    Limits broadcast against the leading axes (one per robot of a batch, or scalars).
    """
    s = np.asarray(state, float)
    c = np.asarray(command, float)[..., :2]
    c = np.where(np.isfinite(c), c, 0.0)
    v_cmd = np.minimum(np.maximum(c[..., 0], v_min), v_max)
    w_cmd = np.minimum(np.maximum(c[..., 1], -np.asarray(w_max)), w_max)
    h = dt / substeps
    dv, dw = np.asarray(max_accel) * h, np.asarray(max_alpha) * h
    x, y, th, v, w = (s[..., k] for k in range(STATE_SIZE))
    for _ in range(substeps):
        v = v + np.minimum(np.maximum(v_cmd - v, -dv), dv)
        w = w + np.minimum(np.maximum(w_cmd - w, -dw), dw)
        th_new = th + w * h
        dx, dy = arc_displacement(th, th_new, v, w, h)
        x, y, th = x + dx, y + dy, th_new
    th = (th + np.pi) % (2.0 * np.pi) - np.pi
    return np.stack([x, y, th, v, w], axis=-1)


def arc_displacement(
    yaw: np.ndarray, yaw_end: np.ndarray, v: np.ndarray, w: np.ndarray, t, eps: float = 1e-9
) -> tuple[np.ndarray, np.ndarray]:
    """Displacement (dx, dy) in W (m) of the exact circular arc driven at constant (v m/s,
    w rad/s) for ``t`` s from heading ``yaw`` to ``yaw_end`` = yaw + w t; a straight segment
    where |w| < ``eps``. Broadcasts (the DWA's candidate arcs at many times use it too)."""
    straight = np.abs(w) < eps
    w_safe = np.where(straight, 1.0, w)
    dx = np.where(straight, v * t * np.cos(yaw), v / w_safe * (np.sin(yaw_end) - np.sin(yaw)))
    dy = np.where(straight, v * t * np.sin(yaw), -v / w_safe * (np.cos(yaw_end) - np.cos(yaw)))
    return dx, dy


def diff_drive_step(
    state: np.ndarray,
    command: np.ndarray,
    limits: RobotLimits,
    max_accel: float,
    max_alpha: float,
    dt: float,
    substeps: int = 4,
) -> np.ndarray:
    """``unicycle_step`` with the limits of a ``RobotLimits``."""
    return unicycle_step(
        state, command, limits.v_min, limits.v_max, limits.w_max, max_accel, max_alpha, dt,
        substeps,
    )  # fmt: skip


def go_to_goal(
    state: np.ndarray,
    target: np.ndarray,
    limits: RobotLimits,
    k_heading: float = 1.5,
    slow_radius_m: float = 1.0,
) -> np.ndarray:
    """(v, w) that turns toward ``target`` and drives at it, slowing inside ``slow_radius_m``.

    ``state`` is (..., 5) = (x, y, yaw, v, w) in W, ``target`` (..., 2). Ignores every obstacle:
    the floor the others must beat.
    """
    s = np.asarray(state, float)
    d = np.asarray(target, float) - s[..., :2]
    dist = np.hypot(d[..., 0], d[..., 1])
    err = (np.arctan2(d[..., 1], d[..., 0]) - s[..., 2] + np.pi) % (2.0 * np.pi) - np.pi
    w = np.clip(k_heading * err, -limits.w_max, limits.w_max)
    v = limits.v_max * np.maximum(np.cos(err), 0.0) ** 2 * np.minimum(1.0, dist / slow_radius_m)
    return np.stack([np.clip(v, limits.v_min, limits.v_max), w], axis=-1)
