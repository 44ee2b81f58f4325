"""Classical planning maths for the DWA baseline: occupancy grid, A* global plan, DWA scoring.

Frames: everything in the world frame W, metres and radians.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np

from crowdsteer.world.geometry import min_distance, wrap_angle
from crowdsteer.world.kinematics import arc_displacement
from crowdsteer.world.lps import clearance_grid


@dataclass(frozen=True)
class Grid:
    """Cells whose centre is closer than the inflation radius to a wall are blocked."""

    blocked: np.ndarray  # (nx, ny) bool
    xs: np.ndarray
    ys: np.ndarray
    resolution: float
    cost: np.ndarray | None = None  # (nx, ny) >= 1: multiplier of a step into the cell

    def index(self, p: np.ndarray) -> tuple[int, int]:
        i = int(np.clip(np.rint((p[0] - self.xs[0]) / self.resolution), 0, len(self.xs) - 1))
        j = int(np.clip(np.rint((p[1] - self.ys[0]) / self.resolution), 0, len(self.ys) - 1))
        return i, j

    def point(self, ij: tuple[int, int]) -> np.ndarray:
        return np.array([self.xs[ij[0]], self.ys[ij[1]]])


def occupancy_grid(
    rects: np.ndarray,
    circles: np.ndarray,
    bounds: tuple[float, float, float, float],
    inflate_m: float,
    resolution: float = 0.1,
    cost_gain: float | None = None,
) -> Grid:
    """Grid over ``bounds`` (x0, x1, y0, y1) with obstacles inflated by ``inflate_m``.

    ``cost_gain`` (default ``COST_GAIN``) weights the inflation cost; 0 gives geometric shortest
    paths (as SPL needs).
    """
    dist, xs, ys = clearance_grid(rects, circles, bounds, resolution)
    gain = COST_GAIN if cost_gain is None else cost_gain
    # Costmap-style inflation cost: steps near walls cost more, so plans run down gap centres.
    cost = 1.0 + gain * np.clip((COST_RANGE_M - (dist - inflate_m)) / COST_RANGE_M, 0.0, 1.0)
    return Grid(dist <= inflate_m, xs, ys, resolution, cost)


COST_GAIN = 4.0
COST_RANGE_M = 0.4

_MOVES = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


def astar(grid: Grid, start: np.ndarray, goal: np.ndarray) -> np.ndarray | None:
    """Shortest 8-connected path (K, 2) of cell centres from ``start`` to ``goal``; None if none.

    Blocked start/goal cells are allowed (a robot may start inside the inflation margin).
    """
    s, g = grid.index(start), grid.index(goal)
    nx, ny = grid.blocked.shape
    open_heap = [(0.0, 0.0, s)]
    came: dict = {s: None}
    cost = {s: 0.0}
    while open_heap:
        _, c, cur = heapq.heappop(open_heap)
        if cur == g:
            path = []
            while cur is not None:
                path.append(grid.point(cur))
                cur = came[cur]
            return np.array(path[::-1])
        if c > cost[cur]:
            continue
        for di, dj in _MOVES:
            n = (cur[0] + di, cur[1] + dj)
            if not (0 <= n[0] < nx and 0 <= n[1] < ny) or (grid.blocked[n] and n != g):
                continue
            step = 1.4142135 if di and dj else 1.0
            nc = c + step * (grid.cost[n] if grid.cost is not None else 1.0)
            if nc < cost.get(n, np.inf):
                cost[n] = nc
                came[n] = cur
                h = float(np.hypot(n[0] - g[0], n[1] - g[1]))
                heapq.heappush(open_heap, (nc + h, nc, n))
    return None


def lookahead_point(path: np.ndarray, xy: np.ndarray, distance_m: float) -> np.ndarray:
    """The path point ``distance_m`` along the path beyond the point nearest to ``xy``."""
    k = int(np.argmin(np.linalg.norm(path - xy, axis=1)))
    seg = np.linalg.norm(np.diff(path[k:], axis=0), axis=1)
    along = np.concatenate([[0.0], np.cumsum(seg)])
    j = int(np.searchsorted(along, distance_m))
    return path[min(k + j, len(path) - 1)]


MIN_CLEARANCE_M = 0.01  # no arc may come closer than this, whatever the robot's situation


@dataclass(frozen=True)
class DwaConfig:
    horizon_s: float = 2.0
    sim_dt_s: float = 0.1
    v_samples: int = 7
    w_samples: int = 15
    heading_weight: float = 1.0
    clearance_weight: float = 0.6
    velocity_weight: float = 0.4
    clearance_cap_m: float = 1.0
    safety_margin_m: float = 0.05
    lookahead_m: float = 0.8
    path_weight: float = 2.0  # per metre between an arc's end and the global path (ROS path bias)


def rollout_arcs(state: np.ndarray, v: np.ndarray, w: np.ndarray, cfg: DwaConfig) -> np.ndarray:
    """Positions (S, T, 2) and final yaw (S,) of constant-(v, w) arcs from ``state`` (x, y, yaw)."""
    steps = int(round(cfg.horizon_s / cfg.sim_dt_s))
    t = cfg.sim_dt_s * np.arange(1, steps + 1)
    yaw = state[2] + w[:, None] * t[None, :]
    # Exact unicycle arcs (the robot base's, world/kinematics.py); straight lines where w is ~0.
    dx, dy = arc_displacement(state[2], yaw, v[:, None], w[:, None], t, eps=1e-6)
    x, y = state[0] + dx, state[1] + dy
    return np.stack([x, y], axis=-1), yaw[:, -1]


def dwa_command(
    state: np.ndarray,
    obstacles: np.ndarray,
    aim: np.ndarray,
    radius_m: float,
    window: tuple[float, float, float, float],
    cfg: DwaConfig,
    decel_m_s2: float = 1.0,
    path: np.ndarray | None = None,
    static_map: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """Best admissible (v, w) in ``window`` (v_lo, v_hi, w_lo, w_hi) toward ``aim``.

    ``obstacles`` (M, 2) are lidar hit points in W. An arc is admissible when the robot can
    brake to a stop (at ``decel_m_s2``) before it first comes within radius + safety margin of
    an obstacle (Fox et al. 1997); stopping arcs (v = 0) are admissible unless already in contact.
    If none is, the robot turns in place toward ``aim``.
    """
    v_lo, v_hi, w_lo, w_hi = window
    vv, ww = np.meshgrid(
        np.linspace(v_lo, v_hi, cfg.v_samples),
        np.linspace(w_lo, w_hi, cfg.w_samples),
        indexing="ij",
    )
    v, w = vv.ravel(), ww.ravel()
    pts, yaw_end = rollout_arcs(state, v, w, cfg)
    steps = pts.shape[1]
    d = np.full(pts.shape[:2], np.inf)
    now = np.inf
    if obstacles.shape[0]:
        d = np.linalg.norm(pts[:, :, None, :] - obstacles[None, None, :, :], axis=-1).min(axis=2)
        d = d - radius_m  # (S, T) clearance along each arc
        now = float(np.min(np.linalg.norm(obstacles - state[:2], axis=1))) - radius_m
    if static_map is not None:
        # The costmap's static layer: walls the scan cannot see (behind the 240 deg field of view).
        ds = min_distance(pts.reshape(-1, 2), *static_map).reshape(d.shape) - radius_m
        d = np.minimum(d, ds)
        now = min(now, float(min_distance(state[None, :2], *static_map)[0]) - radius_m)
    if np.isfinite(now):
        clear = d.min(axis=1)
        # Already inside the margin (e.g. squeezed in a gap): arcs that get no closer are allowed.
        hit = (d < min(cfg.safety_margin_m, now - 0.002)) | (d < MIN_CLEARANCE_M)
        first = np.where(hit.any(axis=1), hit.argmax(axis=1), steps)
        t_hit = first * cfg.sim_dt_s
        ok = (v * t_hit >= v**2 / (2 * decel_m_s2) + 1e-3) | ((v < 1e-3) & (first > 0))
        ok &= first > 0
    else:
        clear = np.full(v.shape, cfg.clearance_cap_m)
        ok = np.ones(v.shape, bool)
    end = pts[:, -1]
    bearing = np.arctan2(aim[1] - end[:, 1], aim[0] - end[:, 0])
    heading = 1.0 - np.abs(wrap_angle(bearing - yaw_end)) / np.pi
    score = (
        cfg.heading_weight * heading
        + cfg.clearance_weight * np.clip(clear, 0.0, cfg.clearance_cap_m) / cfg.clearance_cap_m
        + cfg.velocity_weight * v / max(v_hi, 1e-6)
    )
    if path is not None and len(path):
        off = np.linalg.norm(end[:, None, :] - path[None, :, :], axis=-1).min(axis=1)
        score = score - cfg.path_weight * off
    if not np.any(ok):
        turn = np.sign(wrap_angle(np.arctan2(aim[1] - state[1], aim[0] - state[0]) - state[2]))
        return np.array([0.0, w_hi if turn >= 0 else w_lo])
    k = int(np.argmax(np.where(ok, score, -np.inf)))
    return np.array([v[k], w[k]])


def scan_points(
    state: np.ndarray,
    ranges: np.ndarray,
    fov_rad: float,
    max_range_m: float,
    mount_xy: tuple[float, float] = (0.0, 0.0),
    stride: int = 2,
) -> np.ndarray:
    """Lidar hits (M, 2) in W; no-hit (max-range) and non-finite beams are dropped."""
    r = np.asarray(ranges, float)[::stride]
    n = len(ranges)
    ang = np.linspace(-fov_rad / 2, fov_rad / 2, n)[::stride] + state[2]
    keep = np.isfinite(r) & (r < max_range_m - 1e-3) & (r >= 0.0)
    c, s = np.cos(state[2]), np.sin(state[2])
    ox = state[0] + c * mount_xy[0] - s * mount_xy[1]
    oy = state[1] + s * mount_xy[0] + c * mount_xy[1]
    return np.column_stack([ox + r[keep] * np.cos(ang[keep]), oy + r[keep] * np.sin(ang[keep])])


@dataclass(frozen=True)
class DwaParams:
    """Everything DWA needs about one robot and its lidar (units: m, s, rad)."""

    grid: Grid
    v_min: float
    v_max: float
    w_max: float
    radius_m: float
    accel_m_s2: float
    alpha_rad_s2: float
    lidar_fov_rad: float
    lidar_max_range_m: float
    lidar_mount_xy: tuple[float, float]
    dt: float = 0.1
    cfg: DwaConfig = DwaConfig()
    static_map: tuple[np.ndarray, np.ndarray] | None = None  # walls as (rects, circles)


def plan_route(grid: Grid, start: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """A* through ``targets`` in order; a leg with no path falls back to a straight line."""
    pts, cur = [np.asarray(start, float)[None]], np.asarray(start, float)
    for t in np.asarray(targets, float).reshape(-1, 2):
        leg = astar(grid, cur, t)
        pts.append(leg if leg is not None else np.array([cur, t]))
        pts.append(t[None])
        cur = t
    return np.vstack(pts)


def segment_free(grid: Grid, a: np.ndarray, b: np.ndarray) -> bool:
    """True when no blocked cell lies on the segment a-b (sampled at half the resolution)."""
    n = max(2, int(np.ceil(np.linalg.norm(b - a) / (grid.resolution / 2))) + 1)
    for p in np.linspace(a, b, n)[1:-1]:
        if grid.blocked[grid.index(p)]:
            return False
    return True


def shortcut(grid: Grid, path: np.ndarray) -> np.ndarray:
    """Greedy line-of-sight smoothing: 8-connected grid paths overestimate lengths by up to 8%."""
    out, i = [path[0]], 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and not segment_free(grid, path[i], path[j]):
            j -= 1
        out.append(path[j])
        i = j
    return np.array(out)


def path_length_astar(grid: Grid, start: np.ndarray, targets: np.ndarray) -> float:
    """Length (m) of the shortest path through ``targets`` (A*, then line-of-sight smoothing);
    inf if a leg has none."""
    total, cur = 0.0, np.asarray(start, float)
    for t in np.asarray(targets, float).reshape(-1, 2):
        leg = astar(grid, cur, t)
        if leg is None:
            return float("inf")
        pts = np.vstack([cur[None], leg[1:-1], t[None]]) if len(leg) > 2 else np.array([cur, t])
        pts = shortcut(grid, pts)
        total += float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
        cur = t
    return total


def dwa_control(
    state: np.ndarray, target: np.ndarray, ranges: np.ndarray, path: np.ndarray, p: DwaParams
) -> np.ndarray:
    """One DWA step: aim along the global ``path``, score arcs against the scan, clip to limits."""
    state = np.asarray(state, float)
    target = np.asarray(target, float)
    if len(path) == 0:
        path = np.array([state[:2], target])
    cfg = p.cfg
    aim = lookahead_point(path, state[:2], cfg.lookahead_m)
    if np.linalg.norm(target - state[:2]) < cfg.lookahead_m:
        aim = target
    obstacles = scan_points(state, ranges, p.lidar_fov_rad, p.lidar_max_range_m, p.lidar_mount_xy)
    v, w = (state[3], state[4]) if np.all(np.isfinite(state[3:5])) else (0.0, 0.0)
    window = (
        max(p.v_min, v - p.accel_m_s2 * p.dt),
        min(p.v_max, v + p.accel_m_s2 * p.dt),
        max(-p.w_max, w - p.alpha_rad_s2 * p.dt),
        min(p.w_max, w + p.alpha_rad_s2 * p.dt),
    )
    near = path[np.linalg.norm(path - state[:2], axis=1) < 3.0]
    cmd = dwa_command(
        state, obstacles, aim, p.radius_m, window, cfg, p.accel_m_s2, near, p.static_map
    )
    return np.array([np.clip(cmd[0], p.v_min, p.v_max), np.clip(cmd[1], -p.w_max, p.w_max)])


def path_is_free(path: np.ndarray, rects: np.ndarray, circles: np.ndarray, radius: float) -> bool:
    """True when every path point keeps ``radius`` from the walls (a test helper for plans)."""
    return bool(np.all(min_distance(path, rects, circles) > radius))


def planning_bounds(rects: np.ndarray, circles: np.ndarray, pad: float = 1.0, points=None):
    """Planning-grid bounds (x0, x1, y0, y1): the shapes, ``points`` (K, 2) and the origin,
    padded by ``pad``. An open floor (no walls) is bounded by the points alone."""
    pts = [np.zeros((1, 2))]
    if points is not None and len(points):
        pts.append(np.asarray(points, float).reshape(-1, 2))
    if rects.shape[0]:
        r = np.hypot(rects[:, 3], rects[:, 4])
        pts += [rects[:, :2] - r[:, None], rects[:, :2] + r[:, None]]
    if circles.shape[0]:
        pts += [circles[:, :2] - circles[:, 2:3], circles[:, :2] + circles[:, 2:3]]
    p = np.vstack(pts)
    lo, hi = p.min(axis=0) - pad, p.max(axis=0) + pad
    # Open floors have far-away walls only: cap the grid to keep planning cheap.
    lo, hi = np.maximum(lo, -40.0), np.minimum(hi, 40.0)
    return (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]))
