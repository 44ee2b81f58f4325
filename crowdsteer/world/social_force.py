"""Social-force pedestrian dynamics (Helbing & Molnar 1995; Helbing et al. 2000), vectorized.

Accelerations are per unit mass (m/s^2). Pedestrians are discs of ``radius`` (m); walls are the
static map's rectangles and circles (geometry.py conventions).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crowdsteer.world.geometry import (
    distance_to_circles,
    distance_to_rectangles,
    nearest_on_rectangles,
)


@dataclass(frozen=True)
class SocialForceParams:
    """Interaction constants; defaults follow Helbing et al. with Moussaid-style ranges."""

    tau_s: float = 0.5  # relaxation time toward the desired velocity
    radius_m: float = 0.25  # body radius
    ped_strength: float = 4.5  # A, m/s^2 (Moussaid et al. 2009 fit)
    ped_range_m: float = 0.35  # B
    anisotropy: float = 0.35  # lambda: weight of interactions from behind
    wall_strength: float = 10.0
    wall_range_m: float = 0.1
    # Robot-aware walkers only: repulsion from a robot and a sidestep when it is ahead, set so
    # that their closest approaches to a robot driving straight at them match how close people
    # pass each other in the ETH/UCY recordings (10th percentile ~0.8 m; docs/experiments.md,
    # python -m crowdsteer.evaluation.calibration). They were 3.0 / 0.4 / no sidestep: a mode at
    # contact.
    robot_strength: float = 5.0
    robot_range_m: float = 0.6
    robot_radius_m: float = 0.25
    robot_evasion_gain: float = 0.75
    evasion_gain: float = 1.5  # sidestep strength for people ahead (keeps right when head-on)
    group_spacing_m: float = 0.7
    group_strength: float = 2.0
    max_speed_factor: float = 1.3  # speed cap as a multiple of the preferred speed


def _exp_repulsion(overlap: np.ndarray, strength: float, rng: float) -> np.ndarray:
    # Clip so that deep overlaps stay finite; the hard projection handles those.
    return strength * np.exp(np.minimum(overlap / rng, 10.0))


def _unit(v: np.ndarray) -> np.ndarray:
    """Rows of ``v`` (..., N, 2) scaled to unit length; zero rows stay zero."""
    n = np.sqrt(v[..., 0] ** 2 + v[..., 1] ** 2)[..., None]
    return np.divide(v, n, out=np.zeros_like(v), where=n > 1e-6)


def _anisotropic_weight(e: np.ndarray, n_from_other: np.ndarray, lam: float) -> np.ndarray:
    """Weight lam + (1 - lam)(1 + cos phi)/2; phi between own heading ``e`` (unit, (..., N, 2))
    and the direction to the other."""
    cos_phi = -(
        e[..., :, None, 0] * n_from_other[..., 0] + e[..., :, None, 1] * n_from_other[..., 1]
    )
    return lam + (1.0 - lam) * (1.0 + cos_phi) / 2.0


def social_acceleration(
    pos: np.ndarray,
    vel: np.ndarray,
    desired_vel: np.ndarray,
    active: np.ndarray,
    group: np.ndarray,
    wall_rects: np.ndarray,
    wall_circles: np.ndarray,
    robot_pos: np.ndarray,
    robot_aware: np.ndarray,
    p: SocialForceParams = SocialForceParams(),
) -> np.ndarray:
    """Acceleration (..., N, 2) of each pedestrian.

    ``active`` (..., N) bool: inactive pedestrians neither move nor push. ``group`` (..., N) int,
    -1 for none: members of a group are pulled back to ``group_spacing_m`` from each other.
    ``robot_aware`` (..., N) bool: only those pedestrians are repelled by the robots at
    ``robot_pos`` (..., M, 2); robot-blind pedestrians leave all avoidance to the robot.
    Leading axes are a batch of independent worlds (walls (..., W, 5) and (..., C, 3) each).
    """
    n = pos.shape[-2]
    acc = (desired_vel - vel) / p.tau_s
    if n == 0:
        return acc
    e = _unit(vel)
    # Pedestrian-pedestrian repulsion.
    diff = pos[..., :, None, :] - pos[..., None, :, :]
    dist = np.sqrt(diff[..., 0] ** 2 + diff[..., 1] ** 2)
    eye = np.arange(n)
    dist[..., eye, eye] = np.inf
    pair = active[..., :, None] & active[..., None, :]
    nvec = diff / np.maximum(dist, 1e-6)[..., None]
    mag = _exp_repulsion(2 * p.radius_m - dist, p.ped_strength, p.ped_range_m)
    mag *= _anisotropic_weight(e, nvec, p.anisotropy)
    mag = np.where(pair & np.isfinite(dist), mag, 0.0)
    acc += np.einsum("...ij,...ijk->...ik", mag, nvec)
    acc += _evasion(e, nvec, mag, p.evasion_gain)
    # Group cohesion: only pulls when partners drift apart.
    same = (group[..., :, None] == group[..., None, :]) & (group[..., :, None] >= 0) & pair
    stretch = np.where(same & np.isfinite(dist), np.maximum(dist - p.group_spacing_m, 0.0), 0.0)
    acc -= p.group_strength * np.sum(stretch[..., None] * nvec, axis=-2)
    # Walls.
    acc += _wall_acceleration(pos, wall_rects, wall_circles, p)
    # Robots.
    if robot_pos.shape[-2]:
        rd = pos[..., :, None, :] - robot_pos[..., None, :, :]
        rdist = np.sqrt(rd[..., 0] ** 2 + rd[..., 1] ** 2)
        rn = rd / np.maximum(rdist, 1e-6)[..., None]
        rmag = _exp_repulsion(
            p.radius_m + p.robot_radius_m - rdist, p.robot_strength, p.robot_range_m
        )
        rmag *= _anisotropic_weight(e, rn, p.anisotropy)
        rmag = np.where(robot_aware[..., :, None], rmag, 0.0)
        acc += np.einsum("...ij,...ijk->...ik", rmag, rn)
        if p.robot_evasion_gain:
            acc += _evasion(e, rn, rmag, p.robot_evasion_gain)
    return np.where(active[..., None], acc, 0.0)


def _evasion(e: np.ndarray, nvec: np.ndarray, mag: np.ndarray, gain: float) -> np.ndarray:
    """Sidestep away from people ahead: plain repulsion only brakes in head-on encounters.

    The push is perpendicular to the walking direction, away from the other person, and to the
    right when they are dead ahead (people keep right).
    """
    ei = e[..., :, None, :]
    along = nvec[..., 0] * ei[..., 0] + nvec[..., 1] * ei[..., 1]  # n points from j to i
    front = np.maximum(-along, 0.0)  # > 0 when j is ahead of i
    lateral = nvec - along[..., None] * ei
    norm = np.sqrt(lateral[..., 0] ** 2 + lateral[..., 1] ** 2)[..., None]
    right = np.stack([e[..., 1], -e[..., 0]], axis=-1)[..., :, None, :]
    side = np.where(norm > 1e-3, lateral / np.maximum(norm, 1e-9), right)
    return gain * np.einsum("...ij,...ijk->...ik", mag * front, side)


def _wall_acceleration(
    pos: np.ndarray, rects: np.ndarray, circles: np.ndarray, p: SocialForceParams
) -> np.ndarray:
    acc = np.zeros_like(pos)
    if rects.shape[-2]:
        # Distance from the nearest point (0 inside a wall, where push_out_of_walls takes over).
        away = pos[..., :, None, :] - nearest_on_rectangles(pos, rects)
        d = np.sqrt(away[..., 0] ** 2 + away[..., 1] ** 2)
        n = np.divide(away, d[..., None], out=np.zeros_like(away), where=d[..., None] > 1e-9)
        mag = _exp_repulsion(p.radius_m - d, p.wall_strength, p.wall_range_m)
        acc += np.einsum("...ij,...ijk->...ik", mag, n)
    if circles.shape[-2]:
        d = distance_to_circles(pos, circles)
        away = pos[..., :, None, :] - circles[..., None, :, :2]
        n = away / np.maximum(np.linalg.norm(away, axis=-1, keepdims=True), 1e-9)
        mag = _exp_repulsion(p.radius_m - d, p.wall_strength, p.wall_range_m)
        acc += np.sum(mag[..., None] * n, axis=-2)
    return acc


def clamp_speed(vel: np.ndarray, max_speed: np.ndarray) -> np.ndarray:
    """Scale each velocity (..., N, 2) down to at most ``max_speed`` (..., N)."""
    speed = np.linalg.norm(vel, axis=-1)
    scale = np.where(speed > max_speed, max_speed / np.maximum(speed, 1e-9), 1.0)
    return vel * scale[..., None]


def push_out_of_walls(
    pos: np.ndarray, rects: np.ndarray, circles: np.ndarray, radius: float
) -> np.ndarray:
    """Move discs (..., N, 2) that penetrate a wall back to touching it (keeps bodies out of
    walls). Walls are taken in their order, each against the position the previous one left."""
    out = pos.copy()
    if rects.shape[-2]:
        d = distance_to_rectangles(out, rects)
        near = nearest_on_rectangles(out, rects)
        for j in np.nonzero(np.any(d < radius, axis=tuple(range(d.ndim - 1))))[0]:
            away = out - near[..., j, :]
            norm = np.linalg.norm(away, axis=-1, keepdims=True)
            # A centre inside the box (norm 0) stays; outside it is pushed along the normal.
            fix = (d[..., j] < radius)[..., None] & (norm > 1e-9)
            out = np.where(fix, near[..., j, :] + away / np.maximum(norm, 1e-9) * radius, out)
    if circles.shape[-2]:
        d = distance_to_circles(out, circles)
        for j in np.nonzero(np.any(d < radius, axis=tuple(range(d.ndim - 1))))[0]:
            c = circles[..., j, None, :]
            away = out - c[..., :2]
            norm = np.maximum(np.linalg.norm(away, axis=-1, keepdims=True), 1e-9)
            fix = (d[..., j] < radius)[..., None]
            out = np.where(fix, c[..., :2] + away / norm * (c[..., 2:3] + radius), out)
    return out
