"""Pure planar geometry: ray casting and distances against rectangles and circles.

Everything in the world that matters to a ground robot is upright, so the 2-D lidar plane and the
robot footprint see it as oriented rectangles (boxes) and circles (cylinders, spheres, capsules)
in the world's x-y plane. All functions are vectorized over beams and shapes and never return inf
or NaN: a beam that hits nothing reports ``max_range``.

Conventions: positions in metres in the world frame W; ``yaw`` in radians about +z.
Rectangles are ``(cx, cy, yaw, half_x, half_y)`` rows, circles ``(cx, cy, radius)`` rows.
"""

from __future__ import annotations

import functools

import numpy as np

_EPS = 1e-12


def beam_directions(yaw: float, fov_rad: float, num_beams: int) -> np.ndarray:
    """Unit directions (num_beams, 2) in W of beams spread evenly over ``fov_rad``.

    Beam 0 is the rightmost (most clockwise) beam, the last the leftmost, as for a Hokuyo scan.
    """
    local = _local_beam_directions(float(fov_rad), int(num_beams))
    c, s = np.cos(yaw), np.sin(yaw)
    # Rotating the cached body-frame fan by yaw: 4 products per beam instead of 2 trig calls.
    return np.stack([c * local[:, 0] - s * local[:, 1], s * local[:, 0] + c * local[:, 1]], axis=1)


def beam_angles(fov_rad: float, num_beams: int) -> np.ndarray:
    """Beam angles (num_beams,) in the sensor frame (rad), rightmost first."""
    return np.linspace(-fov_rad / 2.0, fov_rad / 2.0, num_beams)


def body_point_in_world(x: float, y: float, yaw: float, offset_xy) -> np.ndarray:
    """Position (2,) in W of the point ``offset_xy`` (m, body frame) of a body at (x, y, yaw)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array(
        [x + c * offset_xy[0] - s * offset_xy[1], y + s * offset_xy[0] + c * offset_xy[1]]
    )


@functools.lru_cache(maxsize=16)
def _local_beam_directions(fov_rad: float, num_beams: int) -> np.ndarray:
    angles = beam_angles(fov_rad, num_beams)
    out = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    out.flags.writeable = False
    return out


def raycast_rectangles(
    origin: np.ndarray, dirs: np.ndarray, rects: np.ndarray, max_range: float
) -> np.ndarray:
    """Distance along each beam to the nearest rectangle (slab test), capped at ``max_range``.

    ``origin`` (2,), ``dirs`` (B, 2) unit vectors, ``rects`` (R, 5). An origin inside a
    rectangle gives range 0 for every beam.
    """
    num_beams = dirs.shape[0]
    if rects.shape[0] == 0:
        return np.full(num_beams, max_range)
    c, s = np.cos(rects[:, 2]), np.sin(rects[:, 2])
    rel = origin[None, :] - rects[:, :2]
    # Origin and directions expressed in each rectangle's frame: (R,) and (R, B).
    ox = c * rel[:, 0] + s * rel[:, 1]
    oy = -s * rel[:, 0] + c * rel[:, 1]
    dx = c[:, None] * dirs[None, :, 0] + s[:, None] * dirs[None, :, 1]
    dy = -s[:, None] * dirs[None, :, 0] + c[:, None] * dirs[None, :, 1]
    t_near, t_far = _slab(ox[:, None], dx, rects[:, 3:4])
    ty_near, ty_far = _slab(oy[:, None], dy, rects[:, 4:5])
    t_near = np.maximum(t_near, ty_near)
    t_far = np.minimum(t_far, ty_far)
    hit = (t_near <= t_far) & (t_far >= 0.0)
    t = np.where(hit, np.maximum(t_near, 0.0), np.inf)
    return np.minimum(t.min(axis=0), max_range)


def _slab(o: np.ndarray, d: np.ndarray, half: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Entry and exit parameters of the ray o + t d through the slab |x| <= half."""
    parallel = np.abs(d) < _EPS
    safe_d = np.where(parallel, 1.0, d)
    t1 = (-half - o) / safe_d
    t2 = (half - o) / safe_d
    lo = np.minimum(t1, t2)
    hi = np.maximum(t1, t2)
    inside = np.abs(o) <= half
    # A beam parallel to the slab is either always inside it or never.
    lo = np.where(parallel, np.where(inside, -np.inf, np.inf), lo)
    hi = np.where(parallel, np.where(inside, np.inf, -np.inf), hi)
    return lo, hi


def raycast_circles(
    origin: np.ndarray, dirs: np.ndarray, circles: np.ndarray, max_range: float
) -> np.ndarray:
    """Distance along each beam to the nearest circle, capped at ``max_range``.

    ``circles`` (C, 3). An origin inside a circle gives range 0.
    """
    num_beams = dirs.shape[0]
    if circles.shape[0] == 0:
        return np.full(num_beams, max_range)
    rel = origin[None, :] - circles[:, :2]  # (C, 2)
    b = rel @ dirs.T  # (C, B): d . (o - c)
    cc = np.sum(rel * rel, axis=1) - circles[:, 2] ** 2  # (C,)
    disc = b * b - cc[:, None]
    sq = np.sqrt(np.maximum(disc, 0.0))
    t_enter = -b - sq
    t_exit = -b + sq
    inside = cc[:, None] <= 0.0
    hit = (disc >= 0.0) & (t_exit >= 0.0)
    t = np.where(inside, 0.0, np.where(hit & (t_enter >= 0.0), t_enter, np.inf))
    return np.minimum(t.min(axis=0), max_range)


def distance_to_rectangles(points: np.ndarray, rects: np.ndarray) -> np.ndarray:
    """Signed distance (..., P, R) from points (..., P, 2) to rectangles (..., R, 5); negative
    inside. Leading axes (a batch of worlds) broadcast."""
    if rects.shape[-2] == 0:
        return np.full((*points.shape[:-1], 0), np.inf)
    c, s = np.cos(rects[..., None, :, 2]), np.sin(rects[..., None, :, 2])
    rel = points[..., :, None, :] - rects[..., None, :, :2]
    lx = c * rel[..., 0] + s * rel[..., 1]
    ly = -s * rel[..., 0] + c * rel[..., 1]
    qx = np.abs(lx) - rects[..., None, :, 3]
    qy = np.abs(ly) - rects[..., None, :, 4]
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
    inside = np.minimum(np.maximum(qx, qy), 0.0)
    return outside + inside


def distance_to_circles(points: np.ndarray, circles: np.ndarray) -> np.ndarray:
    """Signed distance (..., P, C) from points (..., P, 2) to circles (..., C, 3); negative
    inside."""
    if circles.shape[-2] == 0:
        return np.full((*points.shape[:-1], 0), np.inf)
    rel = points[..., :, None, :] - circles[..., None, :, :2]
    return np.hypot(rel[..., 0], rel[..., 1]) - circles[..., None, :, 2]


def nearest_on_rectangles(points: np.ndarray, rects: np.ndarray) -> np.ndarray:
    """Closest boundary-or-interior point (..., P, R, 2) of each rectangle to each point."""
    c, s = np.cos(rects[..., None, :, 2]), np.sin(rects[..., None, :, 2])
    hx, hy = rects[..., None, :, 3], rects[..., None, :, 4]
    rel = points[..., :, None, :] - rects[..., None, :, :2]
    lx = np.clip(c * rel[..., 0] + s * rel[..., 1], -hx, hx)
    ly = np.clip(-s * rel[..., 0] + c * rel[..., 1], -hy, hy)
    wx = rects[..., None, :, 0] + c * lx - s * ly
    wy = rects[..., None, :, 1] + s * lx + c * ly
    return np.stack([wx, wy], axis=-1)


def min_distance(points: np.ndarray, rects: np.ndarray, circles: np.ndarray) -> np.ndarray:
    """Signed distance (..., P) from each point to the nearest of all shapes (inf if none)."""
    d = np.full(points.shape[:-1], np.inf)
    if rects.shape[-2]:
        d = np.minimum(d, distance_to_rectangles(points, rects).min(axis=-1))
    if circles.shape[-2]:
        d = np.minimum(d, distance_to_circles(points, circles).min(axis=-1))
    return d


def transform_local_shapes(
    frame_xy_yaw: np.ndarray, frame_index: np.ndarray, local: np.ndarray
) -> np.ndarray:
    """Place shapes given in moving frames into W.

    ``frame_xy_yaw`` (F, 3) frame poses in W; ``local`` (S, >=3) rows whose first three entries
    are (x, y, yaw) in frame ``frame_index[s]``; remaining columns are copied.
    """
    out = local.copy()
    if local.shape[0] == 0:
        return out
    fx, fy, fyaw = (frame_xy_yaw[frame_index, k] for k in range(3))
    c, s = np.cos(fyaw), np.sin(fyaw)
    out[:, 0] = fx + c * local[:, 0] - s * local[:, 1]
    out[:, 1] = fy + s * local[:, 0] + c * local[:, 1]
    out[:, 2] = local[:, 2] + fyaw
    return out


def wrap_angle(a: np.ndarray | float) -> np.ndarray | float:
    """Wrap angles to [-pi, pi)."""
    return (np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi


def add_range_noise(
    ranges: np.ndarray, std: float, rng: np.random.Generator, max_range: float
) -> np.ndarray:
    """Gaussian range noise, kept inside [0, max_range]; max-range (no-hit) beams stay max."""
    if std <= 0.0:
        return ranges
    noisy = ranges + rng.normal(0.0, std, ranges.shape)
    return np.where(ranges >= max_range, max_range, np.clip(noisy, 0.0, max_range))
