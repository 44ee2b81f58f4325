"""The crowd step compiled: ``crowdsteer.world.crowd.pedestrian_step`` written as loops.

The numpy step builds (B, N, N) and (B, N, W) temporaries for every pairwise term; in a training
rollout of the batched world it was the largest part after the sensors (docs/speed.md). This
kernel walks the same arithmetic one walker at a time, term by term in the numpy step's order,
and equals it to rounding (tests/test_crowd_kernel.py: 1e-9 m a tick). It runs in one thread:
the work is small, and beside a trainer threads wait longer for a core than they save.
Rounding is not nothing: a dense crowd amplifies a 1e-15 m difference to metres within ~30 s,
so everything that moves walkers steps with this kernel: the Diagram's ``Pedestrians`` system and
the batched world (their walkers then agree exactly, tests/test_batched_parity.py), the teacher's
forecasts and the feasibility bound. The numpy step stays the readable reference.

Conventions as ``pedestrian_step``: state (B, N, 6) = x, y, vx, vy, heading, waypoint index in
W; metres, seconds, radians; every walker active (absent walkers are parked far away).
No pydrake, no torch.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numba import njit

from crowdsteer.world.crowd import END_LOOP, PedestrianPlan
from crowdsteer.world.social_force import SocialForceParams

# exp(x) is exactly 0.0 in float64 below x = -745.2: a term whose exponent is surely below this
# adds exactly nothing, so it is skipped (parked walkers, padding walls, far-away walls).
_UNDERFLOW = -750.0


@njit(cache=True, inline="always")
def _repulsion(overlap: float, strength: float, rng: float) -> float:
    return strength * math.exp(min(overlap / rng, 10.0))


@njit(cache=True, inline="always")
def _aniso(ex: float, ey: float, nx: float, ny: float, lam: float) -> float:
    cos_phi = -(ex * nx + ey * ny)
    return lam + (1.0 - lam) * (1.0 + cos_phi) / 2.0


@njit(cache=True, inline="always")
def _side(ex: float, ey: float, nx: float, ny: float) -> tuple[float, float, float]:
    """(front weight, side x, side y) of ``_evasion``: away from the other, right if dead ahead."""
    along = nx * ex + ny * ey
    front = max(-along, 0.0)
    lx, ly = nx - along * ex, ny - along * ey
    norm = math.sqrt(lx * lx + ly * ly)
    if norm > 1e-3:
        d = max(norm, 1e-9)
        return front, lx / d, ly / d
    return front, ey, -ex


@njit(cache=True)
def _acceleration(i, pos, vel, des, group, aware, rects, rect_cs, circles, robots, p, out) -> None:
    """Social-force acceleration of walker ``i`` of one world into ``out`` (2,): ``pos``, ``vel``,
    ``des`` (N, 2), ``group`` and ``aware`` (N,), walls (W, 5) with ``rect_cs`` (W, 3) = their
    cos, sin and half-diagonal, circles (C, 3), robots (M, 2)."""
    (tau, radius, a_ped, b_ped, lam, a_wall, b_wall, a_rob, b_rob, r_rob, g_rob, g_ev,
     spacing, a_group) = p  # fmt: skip
    n = pos.shape[0]
    px, py, vx, vy = pos[i, 0], pos[i, 1], vel[i, 0], vel[i, 1]
    ax, ay = (des[i, 0] - vx) / tau, (des[i, 1] - vy) / tau
    sp = math.sqrt(vx * vx + vy * vy)
    ex, ey = (vx / sp, vy / sp) if sp > 1e-6 else (0.0, 0.0)
    # Walkers: repulsion, then the sidestep, then group cohesion (the numpy step's sum order).
    rx = ry = evx = evy = gx = gy = 0.0
    for j in range(n):
        if j == i:
            continue
        dx, dy = px - pos[j, 0], py - pos[j, 1]
        dist = math.sqrt(dx * dx + dy * dy)
        m = max(dist, 1e-6)
        nx, ny = dx / m, dy / m
        if (2 * radius - dist) / b_ped > _UNDERFLOW:
            mag = _repulsion(2 * radius - dist, a_ped, b_ped) * _aniso(ex, ey, nx, ny, lam)
            rx += mag * nx
            ry += mag * ny
            front, sx, sy = _side(ex, ey, nx, ny)
            evx += mag * front * sx
            evy += mag * front * sy
        if group[i] >= 0 and group[j] == group[i]:
            stretch = max(dist - spacing, 0.0)
            gx += stretch * nx
            gy += stretch * ny
    ax, ay = ax + rx, ay + ry
    ax, ay = ax + g_ev * evx, ay + g_ev * evy
    ax, ay = ax - a_group * gx, ay - a_group * gy
    # Walls: rectangles from their nearest point (0 inside, where the push-out takes over).
    wx = wy = 0.0
    for j in range(rects.shape[0]):
        # The centre's distance less the half-diagonal bounds the distance from below.
        if (
            radius - math.hypot(px - rects[j, 0], py - rects[j, 1]) + rect_cs[j, 2]
        ) / b_wall < _UNDERFLOW:
            continue
        c, s = rect_cs[j, 0], rect_cs[j, 1]
        qx, qy = _nearest_on_rect(px, py, rects[j, 0], rects[j, 1], c, s, rects[j, 3], rects[j, 4])
        awx, awy = px - qx, py - qy
        d = math.sqrt(awx * awx + awy * awy)
        if d > 1e-9:
            mag = _repulsion(radius - d, a_wall, b_wall)
            wx += mag * (awx / d)
            wy += mag * (awy / d)
    ax, ay = ax + wx, ay + wy
    wx = wy = 0.0
    for j in range(circles.shape[0]):
        awx, awy = px - circles[j, 0], py - circles[j, 1]
        d = math.hypot(awx, awy) - circles[j, 2]
        norm = max(math.sqrt(awx * awx + awy * awy), 1e-9)
        mag = _repulsion(radius - d, a_wall, b_wall)
        wx += mag * (awx / norm)
        wy += mag * (awy / norm)
    ax, ay = ax + wx, ay + wy
    # Robots: only robot-aware walkers feel them.
    if robots.shape[0] and aware[i]:
        rx = ry = evx = evy = 0.0
        for k in range(robots.shape[0]):
            dx, dy = px - robots[k, 0], py - robots[k, 1]
            dist = math.sqrt(dx * dx + dy * dy)
            m = max(dist, 1e-6)
            nx, ny = dx / m, dy / m
            if (radius + r_rob - dist) / b_rob < _UNDERFLOW:
                continue
            mag = _repulsion(radius + r_rob - dist, a_rob, b_rob) * _aniso(ex, ey, nx, ny, lam)
            rx += mag * nx
            ry += mag * ny
            front, sx, sy = _side(ex, ey, nx, ny)
            evx += mag * front * sx
            evy += mag * front * sy
        ax, ay = ax + rx, ay + ry
        if g_rob:
            ax, ay = ax + g_rob * evx, ay + g_rob * evy
    out[0], out[1] = ax, ay


@njit(cache=True, inline="always")
def _nearest_on_rect(px, py, cx, cy, c, s, hx, hy) -> tuple[float, float]:
    rx, ry = px - cx, py - cy
    lx = min(max(c * rx + s * ry, -hx), hx)
    ly = min(max(-s * rx + c * ry, -hy), hy)
    return cx + c * lx - s * ly, cy + s * lx + c * ly


@njit(cache=True, inline="always")
def _rect_distance(px, py, cx, cy, c, s, hx, hy) -> float:
    rx, ry = px - cx, py - cy
    qx = abs(c * rx + s * ry) - hx
    qy = abs(-s * rx + c * ry) - hy
    return math.hypot(max(qx, 0.0), max(qy, 0.0)) + min(max(qx, qy), 0.0)


@njit(cache=True)
def _push_out(x, y, rects, rect_cs, circles, radius) -> tuple[float, float]:
    """``push_out_of_walls`` for one disc: rectangles tested at the incoming position, each fix
    applied to the position the previous one left; then circles likewise."""
    ox, oy = x, y
    for j in range(rects.shape[0]):
        cx, cy, hx, hy = rects[j, 0], rects[j, 1], rects[j, 3], rects[j, 4]
        if math.hypot(ox - cx, oy - cy) - rect_cs[j, 2] > radius + 1e-6:
            continue  # surely farther than ``radius``
        c, s = rect_cs[j, 0], rect_cs[j, 1]
        if _rect_distance(ox, oy, cx, cy, c, s, hx, hy) < radius:
            qx, qy = _nearest_on_rect(ox, oy, cx, cy, c, s, hx, hy)
            awx, awy = x - qx, y - qy
            norm = math.sqrt(awx * awx + awy * awy)
            if norm > 1e-9:
                d = max(norm, 1e-9)
                x, y = qx + awx / d * radius, qy + awy / d * radius
    ox, oy = x, y
    for j in range(circles.shape[0]):
        cx, cy, r = circles[j, 0], circles[j, 1], circles[j, 2]
        if math.hypot(ox - cx, oy - cy) - r < radius:
            awx, awy = x - cx, y - cy
            norm = max(math.sqrt(awx * awx + awy * awy), 1e-9)
            x, y = cx + awx / norm * (r + radius), cy + awy / norm * (r + radius)
    return x, y


@njit(cache=True)
def crowd_step(state, routes, route_len, speed, aware, group, end_mode, start_time, t, rects,
               circles, robots, dt, substeps, reach_m, p, max_speed_factor):  # fmt: skip
    """Advance (B, N, 6) walkers ``dt`` seconds; arrays as ``PedestrianPlan`` with a batch axis,
    ``t`` (B,) s, walls (B, W, 5) / (B, C, 3), robots (B, M, 2), ``p`` the force constants."""
    bsz, n = state.shape[0], state.shape[1]
    kmax = routes.shape[2]
    radius = p[1]
    h = dt / substeps
    s = state.copy()
    for b in range(bsz):
        pos = np.empty((n, 2))
        vel = np.empty((n, 2))
        des = np.empty((n, 2))
        walking = np.empty(n, np.bool_)
        acc = np.empty(2)
        rect_cs = np.empty((rects.shape[1], 3))
        for j in range(rects.shape[1]):
            rect_cs[j, 0], rect_cs[j, 1] = math.cos(rects[b, j, 2]), math.sin(rects[b, j, 2])
            rect_cs[j, 2] = math.hypot(rects[b, j, 3], rects[b, j, 4])
        for k in range(substeps):
            for i in range(n):
                pos[i, 0], pos[i, 1] = s[b, i, 0], s[b, i, 1]
                vel[i, 0], vel[i, 1] = s[b, i, 2], s[b, i, 3]
                wp = int(s[b, i, 5])
                q = min(wp, kmax - 1)
                dx, dy = routes[b, i, q, 0] - pos[i, 0], routes[b, i, q, 1] - pos[i, 1]
                if math.sqrt(dx * dx + dy * dy) < reach_m and wp < route_len[b, i]:
                    wp += 1
                if wp >= route_len[b, i] and end_mode[b, i] == END_LOOP and route_len[b, i] > 0:
                    wp = 0
                q = min(wp, kmax - 1)
                dx, dy = routes[b, i, q, 0] - pos[i, 0], routes[b, i, q, 1] - pos[i, 1]
                dist = math.sqrt(dx * dx + dy * dy)
                walking[i] = wp < route_len[b, i] and t[b] + k * h >= start_time[b, i]
                m = max(dist, 1e-6)
                if walking[i]:
                    des[i, 0], des[i, 1] = dx / m * speed[b, i], dy / m * speed[b, i]
                else:
                    des[i, 0], des[i, 1] = 0.0, 0.0
                s[b, i, 5] = wp
            for i in range(n):
                _acceleration(i, pos, vel, des, group[b], aware[b], rects[b], rect_cs, circles[b],
                              robots[b], p, acc)  # fmt: skip
                vx, vy = vel[i, 0], vel[i, 1]
                if walking[i] or math.sqrt(vx * vx + vy * vy) > 0.05:
                    vx, vy = vx + acc[0] * h, vy + acc[1] * h
                else:
                    vx, vy = 0.0, 0.0
                cap = max(speed[b, i] * max_speed_factor, 0.0)
                sp = math.sqrt(vx * vx + vy * vy)
                if sp > cap:
                    scale = cap / max(sp, 1e-9)
                    vx, vy = vx * scale, vy * scale
                x, y = _push_out(pos[i, 0] + vx * h, pos[i, 1] + vy * h, rects[b], rect_cs,
                                 circles[b], radius)  # fmt: skip
                sp = math.sqrt(vx * vx + vy * vy)
                s[b, i, 0], s[b, i, 1], s[b, i, 2], s[b, i, 3] = x, y, vx, vy
                if sp > 0.05:
                    s[b, i, 4] = math.atan2(vy, vx)
    return s


def force_constants(p: SocialForceParams) -> np.ndarray:
    """The constants ``crowd_step`` reads, in its order."""
    return np.array([
        p.tau_s, p.radius_m, p.ped_strength, p.ped_range_m, p.anisotropy, p.wall_strength,
        p.wall_range_m, p.robot_strength, p.robot_range_m, p.robot_radius_m,
        p.robot_evasion_gain, p.evasion_gain, p.group_spacing_m, p.group_strength,
    ])  # fmt: skip


def _rows(a, tail: int, lead: tuple[int, ...], dtype) -> np.ndarray:
    """``a`` with its ``tail`` trailing axes kept and the leading ones broadcast to ``lead`` and
    flattened into one: (prod(lead), *trailing), contiguous, of ``dtype``."""
    a = np.asarray(a, dtype)
    trailing = a.shape[a.ndim - tail :] if tail else ()
    flat = np.broadcast_to(a, (*lead, *trailing)).reshape(int(np.prod(lead)), *trailing)
    return np.ascontiguousarray(flat)


def pedestrian_step_compiled(
    state: np.ndarray,
    plan: PedestrianPlan,
    t: float | np.ndarray,
    walls: tuple[np.ndarray, np.ndarray],
    robot_xy: np.ndarray,
    dt: float,
    params: SocialForceParams,
    substeps: int = 1,
    reach_m: float = 0.4,
) -> np.ndarray:
    """``pedestrian_step``, compiled: the same arguments, for one world (state (N, 6)) or a
    batch (..., N, 6) whose plan, walls, robots and ``t`` carry the same leading axes (or none:
    they are shared)."""
    lead = state.shape[:-2]
    if state.shape[-2] == 0:
        return state.copy()
    i64 = np.int64
    out = crowd_step(
        _rows(state, 2, lead, float), _rows(plan.routes, 3, lead, float),
        _rows(plan.route_len, 1, lead, i64), _rows(plan.speed, 1, lead, float),
        _rows(plan.robot_aware, 1, lead, np.bool_), _rows(plan.group, 1, lead, i64),
        _rows(plan.end_mode, 1, lead, i64), _rows(plan.start_time_s, 1, lead, float),
        _rows(t, 0, lead, float), _rows(walls[0], 2, lead, float),
        _rows(walls[1], 2, lead, float), _rows(robot_xy, 2, lead, float), float(dt),
        int(substeps), float(reach_m), force_constants(params), float(params.max_speed_factor),
    )  # fmt: skip
    return out.reshape(state.shape)


@functools.cache
def load_kernel() -> None:
    """Load the compiled step now (~1 s the first time in a process, from numba's cache or
    compiling) rather than inside the first tick a caller times; once per process."""
    plan = PedestrianPlan(np.zeros((1, 2)), np.ones((1, 1, 2)), np.ones(1, int), np.ones(1),
                          np.zeros(1, bool))  # fmt: skip
    walls = (np.zeros((1, 5)), np.zeros((1, 3)))
    pedestrian_step_compiled(np.zeros((1, 6)), plan, 0.0, walls, np.zeros((1, 2)), 0.1,
                             SocialForceParams())  # fmt: skip
