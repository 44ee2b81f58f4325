"""The teacher's planner: receding-horizon beam search over sequences of piecewise-constant
(v, w) commands of an accel-limited unicycle against walls and predicted bodies.

``StaticField`` holds one scene's wall clearance and geodesic cost-to-go for a robot radius;
``unicycle_rollout`` integrates command sequences; ``plan_command`` returns the first command of
the cheapest sequence. ``TeacherConfig`` sets the search (levels, horizon, beam), its margins and
costs, and how much the teacher in ``crowdsteer.learn.teacher`` may know of the crowd.

Frames: world frame W, metres, seconds, radians. Robot state rows (x, y, yaw, v, w).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from crowdsteer.world.lps import clearance_grid

FIELD_RES_M = 0.1


@dataclass(frozen=True)
class TeacherConfig:
    segments_s: tuple[float, ...] = (0.5, 1.0, 1.5, 2.0, 2.0)  # horizon 7 s
    v_levels: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0)  # fractions of v_max
    w_levels: tuple[float, ...] = (-1.0, -0.5, 0.0, 0.5, 1.0)  # fractions of w_max
    beam: int = 30  # best sequences kept per level, besides the best few per first command
    per_first: int = 2  # so that a swerve whose payoff lies beyond the level survives pruning
    ped_margin_m: float = 0.02  # kept beyond touching a walker or another robot
    wall_margin_m: float = 0.01
    comfort_m: float = 0.35  # clearance to walkers below which a soft cost applies
    comfort_weight: float = 1.0  # metres of progress per metre of intrusion
    # A soft cost for walls and boxes (off at 0), in metres of progress per metre-second spent
    # inside ``wall_comfort_m`` of clearance: with a hard margin of a few cm, which tight gaps
    # need, labels skim every corner they pass, and a student's few cm of error on such a path
    # end in contact; this keeps labelled paths centred where the room allows.
    wall_comfort_m: float = 0.0
    wall_comfort_weight: float = 1.0
    heading_weight: float = 0.3
    hit_cost: float = 100.0
    # Near-ties between swerving left and right flip the label from one step to the next, and a
    # regression averages the two: this cost (m per full w range) of a first command's turn rate
    # away from the robot's current one keeps the teacher on the side it has started to take.
    turn_change_weight: float = 0.0
    # The same (m per v_max) for a first command's v away from the robot's current v: the
    # best sequence changes from step to step among near-equals, and its v with it.
    v_change_weight: float = 0.0
    # Near-ties between passing a walker on its left and on its right are the same averaging
    # across similar states: this cost (m per body) of each walker or robot that a sequence
    # passes within ``pass_range_m`` of clearance on the wrong side (the body on the robot's
    # right, relative to their relative motion: a keep-right convention) decides them alike.
    pass_side_weight: float = 0.0
    pass_range_m: float = 1.0
    # Less privilege, so that labels depend more on what a student's three frames can tell:
    # plan only against the walkers the lidar reaches now (in range, in the field of view, not
    # hidden behind a nearer hit), and/or extrapolate walkers at their current velocity instead of
    # rolling the crowd's own model forward.
    sensed_only: bool = False
    constant_velocity: bool = False
    # With ``sensed_only``: also plan against the walkers the lidar reached within the last
    # ``memory_s`` seconds (of the steps the teacher was asked at), so that a walker hidden for a
    # moment by another one or by a corner is not forgotten.
    memory_s: float = 0.0
    # With ``sensed_only``: also the walkers inside the depth camera's view out to its range
    # (5 m against the lidar's 4 m) where the scan shows nothing nearer on their bearing.
    depth_view: bool = False


class StaticField:
    """Walls and geodesic distances of one scene for a robot of ``radius`` (m).

    ``clear`` is the distance to the nearest wall at 5 cm cells; ``cost_to_go(target)`` is the
    8-connected shortest-path length (m) to ``target`` over cells where the robot fits."""

    def __init__(self, rects: np.ndarray, circles: np.ndarray, bounds, radius: float):
        self.radius = radius
        self.clear, self.xs, self.ys = clearance_grid(rects, circles, bounds, 0.05)
        self._clear_capped = np.minimum(self.clear, 1e3)  # no walls: inf, which 0 * inf spoils
        step = int(round(FIELD_RES_M / 0.05))
        self._free = self.clear[::step, ::step] >= radius
        self._fx, self._fy = self.xs[::step], self.ys[::step]
        self._fields: dict[tuple[float, float], np.ndarray] = {}
        self._graph = _grid_graph(self._free)

    @staticmethod
    def _lookup(xs: np.ndarray, ys: np.ndarray, grid: np.ndarray, pts: np.ndarray) -> np.ndarray:
        res = xs[1] - xs[0]
        i = np.clip(np.rint((pts[..., 0] - xs[0]) / res).astype(int), 0, len(xs) - 1)
        j = np.clip(np.rint((pts[..., 1] - ys[0]) / res).astype(int), 0, len(ys) - 1)
        return grid[i, j]

    def wall_clearance(self, pts: np.ndarray) -> np.ndarray:
        """Free distance (m) between the robot's footprint at centres ``pts`` (..., 2) and the
        nearest wall, bilinear between 5 cm cells (a nearest-cell lookup is off by up to 3.5 cm,
        a quarter of the room a 0.65 m gap leaves a Turtlebot)."""
        res = self.xs[1] - self.xs[0]
        fx = np.clip((pts[..., 0] - self.xs[0]) / res, 0.0, len(self.xs) - 1.000001)
        fy = np.clip((pts[..., 1] - self.ys[0]) / res, 0.0, len(self.ys) - 1.000001)
        i, j = fx.astype(int), fy.astype(int)
        ax, ay = fx - i, fy - j
        g, ny = self._clear_capped.ravel(), len(self.ys)
        k = i * ny + j  # flat indices: np.take is several times faster than g[i, j]
        top = g.take(k) * (1 - ax) + g.take(k + ny) * ax
        bottom = g.take(k + 1) * (1 - ax) + g.take(k + ny + 1) * ax
        return top * (1 - ay) + bottom * ay - self.radius

    def cost_to_go(self, target: np.ndarray) -> np.ndarray:
        key = (round(float(target[0]), 3), round(float(target[1]), 3))
        if key not in self._fields:
            nx, ny = self._free.shape
            i = int(np.clip(np.rint((target[0] - self._fx[0]) / FIELD_RES_M), 0, nx - 1))
            j = int(np.clip(np.rint((target[1] - self._fy[0]) / FIELD_RES_M), 0, ny - 1))
            self._fields[key] = dijkstra(self._graph, indices=i * ny + j).reshape(nx, ny)
        return self._fields[key]

    def distance(self, target: np.ndarray, pts: np.ndarray) -> np.ndarray:
        """Geodesic distance (m) from ``pts`` (..., 2) to ``target``; inf where walls block."""
        return self._lookup(self._fx, self._fy, self.cost_to_go(target), pts)


def _grid_graph(free: np.ndarray):
    """Sparse 8-connected graph over free cells (edge weights in metres)."""
    nx, ny = free.shape
    idx = np.arange(nx * ny).reshape(nx, ny)
    rows, cols, wts = [], [], []
    for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
        a = free[max(-di, 0) : nx - max(di, 0), max(-dj, 0) : ny - max(dj, 0)]
        b = free[max(di, 0) : nx + min(di, 0), max(dj, 0) : ny + min(dj, 0)]
        ok = a & b
        ia = idx[max(-di, 0) : nx - max(di, 0), max(-dj, 0) : ny - max(dj, 0)][ok]
        ib = idx[max(di, 0) : nx + min(di, 0), max(dj, 0) : ny + min(dj, 0)][ok]
        w = FIELD_RES_M * np.hypot(di, dj)
        rows += [ia, ib]
        cols += [ib, ia]
        wts += [np.full(ia.size, w)] * 2
    r, c = np.concatenate(rows), np.concatenate(cols)
    return coo_matrix((np.concatenate(wts), (r, c)), shape=(nx * ny, nx * ny)).tocsr()


def unicycle_rollout(
    start: np.ndarray,
    cmd: np.ndarray,
    steps: int,
    dt: float,
    accel: float,
    alpha: float,
    substeps: int = 4,
) -> tuple[np.ndarray, np.ndarray]:
    """Accel-limited unicycle motion of states ``start`` (M, 5) under commands ``cmd`` (M, 2)
    held for ``steps`` steps of ``dt`` s: positions (M, steps, 2) and the final states (M, 5).

    The ramp and substeps are the robot base's (systems/diff_drive.diff_drive_step); midpoint
    headings stand in for its exact arcs (sub-millimetre apart per substep)."""
    x, y, th, v, w = (start[:, k].copy() for k in range(5))
    out = np.empty((start.shape[0], steps, 2))
    h = dt / substeps
    dv, dw, half = accel * h, alpha * h, 0.5 * h
    v_cmd, w_cmd = cmd[:, 0], cmd[:, 1]
    # Preallocated buffers and in-place ufuncs: at ~2,000 rows numpy's per-call overhead and
    # temporaries are much of the cost. Each operation is the plain expression's, in the same
    # order, so the result is bit for bit the same.
    lo, hi, tmp, vh = (np.empty_like(v) for _ in range(4))
    mid, trig = np.empty(v.shape, np.float32), np.empty(v.shape, np.float32)
    # Once a speed equals its command the ramp leaves it there; every row gets there within
    # ceil(gap / step) ramp steps, one more covers rounding.
    ramp_v, ramp_w = _ramp_steps(v_cmd - v, dv), _ramp_steps(w_cmd - w, dw)
    for k in range(steps):
        for _ in range(substeps):
            if ramp_v > 0:  # one ramp step toward the command: min(max(v_cmd, v - dv), v + dv)
                np.maximum(v_cmd, np.subtract(v, dv, out=lo), out=lo)
                np.minimum(lo, np.add(v, dv, out=hi), out=v)
                ramp_v -= 1
            if ramp_w > 0:
                np.maximum(w_cmd, np.subtract(w, dw, out=lo), out=lo)
                np.minimum(lo, np.add(w, dw, out=hi), out=w)
                ramp_w -= 1
            # Trig in float32, which numpy vectorises (float64 costs ~8x here); the heading and
            # positions stay float64, so the path moves < 1 um over the 7 s horizon.
            np.add(th, np.multiply(w, half, out=tmp), out=tmp)
            mid[...] = tmp
            np.multiply(v, h, out=vh)
            x += np.multiply(vh, np.cos(mid, out=trig), out=tmp)
            y += np.multiply(vh, np.sin(mid, out=trig), out=tmp)
            th += np.multiply(w, h, out=tmp)
        out[:, k, 0], out[:, k, 1] = x, y
    return out, np.column_stack([x, y, th, v, w])


def _ramp_steps(gap: np.ndarray, step: float) -> int:
    """Ramp steps of ``step`` after which every speed ``gap`` away has reached its command (one
    more than the largest gap needs, for rounding; none without a ramp: it is then the identity)."""
    return int(np.ceil(np.abs(gap).max(initial=0.0) / step)) + 1 if step > 0 else 0


def plan_command(
    state: np.ndarray,
    targets: np.ndarray,
    field: StaticField,
    obstacles: np.ndarray,
    radii: np.ndarray,
    limits,
    accel: float,
    alpha: float,
    dt: float,
    cfg: TeacherConfig = TeacherConfig(),
    goal_tol: float = 0.3,
    wp_tol: float = 0.5,
) -> tuple[np.ndarray, float]:
    """The first command (v, w) of the best control sequence, and that sequence's cost.

    ``targets`` (K, 2): the robot's current target then the remaining ones (goal last).
    ``obstacles`` (H, N, 2): predicted centres of walkers and other robots at steps 1..H;
    ``radii`` (N,) their radii. Cost (m): geodesic distance still to go at the horizon (or minus
    the distance the robot could have driven after reaching its current target), plus heading and
    comfort terms; a sequence that hits something costs ``hit_cost`` more the earlier it hits.
    One function on purpose: the beam's segments (expand, roll out, check contacts, prune)
    share a dozen arrays of the search, which pieces would pass back and forth each segment.
    """
    cmds = np.array(
        [(fv * limits.v_max, fw * limits.w_max) for fv in cfg.v_levels for fw in cfg.w_levels]
    )
    rest = np.sum(np.linalg.norm(np.diff(targets, axis=0), axis=1)) if len(targets) > 1 else 0.0
    tol = goal_tol if len(targets) == 1 else wp_tol
    nodes = np.asarray(state, float)[None, :5]
    first = np.zeros((1, 2))
    first_id = np.zeros(1, int)
    hit_at = np.full(1, np.inf)  # step of first contact
    reach_at = np.full(1, np.inf)  # step the current target is reached
    discomfort = np.zeros(1)
    wall_discomfort = np.zeros(1)
    n_bodies = obstacles.shape[1]
    sides = cfg.pass_side_weight > 0.0 and n_bodies > 0
    if sides:  # per sequence and body: the closest clearance so far and the side it is on
        closest = np.full((1, n_bodies), np.inf)
        side = np.zeros((1, n_bodies))
        # Body velocities (H, N, 2) for the relative motion; step 0 is ``obstacles[0]``'s.
        if obstacles.shape[0] > 1:
            body_vel = np.gradient(obstacles, dt, axis=0)
        else:
            body_vel = np.zeros_like(obstacles)
    t0 = 0
    for seg_s in cfg.segments_s:
        n = int(round(seg_s / dt))
        m = nodes.shape[0]
        start = np.repeat(nodes, len(cmds), axis=0)
        cmd = np.tile(cmds, (m, 1))
        pts, nodes = unicycle_rollout(start, cmd, n, dt, accel, alpha)
        first = np.repeat(first, len(cmds), axis=0) if t0 else cmd.copy()
        first_id = np.repeat(first_id, len(cmds)) if t0 else np.arange(len(cmds))
        hit_at = np.repeat(hit_at, len(cmds))
        reach_at = np.repeat(reach_at, len(cmds))
        discomfort = np.repeat(discomfort, len(cmds))
        wall_discomfort = np.repeat(wall_discomfort, len(cmds))
        if sides:
            closest = np.repeat(closest, len(cmds), axis=0)
            side = np.repeat(side, len(cmds), axis=0)
        steps = np.arange(t0 + 1, t0 + n + 1)
        wall = field.wall_clearance(pts)
        if cfg.wall_comfort_m:
            # Integrated, not the worst point: a robot that starts close to a wall is already
            # at its worst, and only the time it stays there tells sequences apart.
            wall_discomfort = wall_discomfort + dt * np.clip(cfg.wall_comfort_m - wall, 0.0,
                                                             None).sum(axis=1)  # fmt: skip
        clear = wall - cfg.wall_margin_m
        # x and y apart, one (M, n) pass per body: numpy reduces slowly over short last axes.
        px, py = pts[..., 0], pts[..., 1]
        if obstacles.shape[1]:
            at = np.minimum(steps, obstacles.shape[0]) - 1  # held at the last forecast step
            obs = obstacles[at]  # (n, N, 2)
            ped = np.full(px.shape, np.inf)
            if sides:
                rvel = np.gradient(pts, dt, axis=1) if n > 1 else np.zeros_like(pts)
                bvel = body_vel[at]  # (n, N, 2)
                rows = np.arange(px.shape[0])
            for j in range(obs.shape[1]):
                dx, dy = px - obs[None, :, j, 0], py - obs[None, :, j, 1]
                dj = np.sqrt(dx * dx + dy * dy) - (radii[j] + field.radius)
                np.minimum(ped, dj, out=ped)
                if sides:
                    k = dj.argmin(axis=1)
                    nearer = dj[rows, k] < closest[:, j]
                    # Which side of the robot the body is on at the closest approach, relative
                    # to their relative motion u: u x (body - robot), + on the left.
                    ux = rvel[rows, k, 0] - bvel[k, j, 0]
                    uy = rvel[rows, k, 1] - bvel[k, j, 1]
                    cross = uy * dx[rows, k] - ux * dy[rows, k]
                    closest[:, j] = np.where(nearer, dj[rows, k], closest[:, j])
                    side[:, j] = np.where(nearer, np.sign(cross), side[:, j])
            clear = np.minimum(clear, ped - cfg.ped_margin_m)
            intrusion = np.clip(cfg.comfort_m - ped, 0.0, None).max(axis=1)
            discomfort = np.maximum(discomfort, intrusion)
        hit = clear < 0.0
        seg_hit = np.where(hit.any(axis=1), steps[hit.argmax(axis=1)], np.inf)
        hit_at = np.minimum(hit_at, seg_hit)
        dx, dy = px - targets[0, 0], py - targets[0, 1]
        dist_t = np.sqrt(dx * dx + dy * dy) <= tol
        seg_reach = np.where(dist_t.any(axis=1), steps[dist_t.argmax(axis=1)], np.inf)
        reach_at = np.minimum(reach_at, seg_reach)
        t0 += n
        cost = _cost(nodes, targets, rest, field, hit_at, reach_at, discomfort, t0, dt, limits, cfg)
        if cfg.wall_comfort_m:
            cost = cost + cfg.wall_comfort_weight * wall_discomfort
        # Ties (the ramp makes several first commands end alike): prefer faster, then straighter,
        # so the label a student learns is not an artefact of the command order.
        cost = cost + 1e-3 * (1.0 - first[:, 0] / limits.v_max + np.abs(first[:, 1]) / limits.w_max)
        if cfg.turn_change_weight:
            cost = cost + cfg.turn_change_weight * np.abs(first[:, 1] - state[4]) / (
                2.0 * limits.w_max
            )
        if cfg.v_change_weight:
            cost = cost + cfg.v_change_weight * np.abs(first[:, 0] - state[3]) / limits.v_max
        if sides:
            wrong = (closest < cfg.pass_range_m) & (side < 0.0)
            cost = cost + cfg.pass_side_weight * wrong.sum(axis=1)
        keep = _prune(cost, first_id, cfg.beam, cfg.per_first)
        nodes, first, first_id, hit_at = nodes[keep], first[keep], first_id[keep], hit_at[keep]
        reach_at, discomfort = reach_at[keep], discomfort[keep]
        wall_discomfort = wall_discomfort[keep]
        if sides:
            closest, side = closest[keep], side[keep]
        best = float(cost[keep[0]])
    return first[0], best


def _prune(cost: np.ndarray, group: np.ndarray, beam: int, per_group: int) -> np.ndarray:
    """Indices of the ``beam`` cheapest plus the ``per_group`` cheapest of every group, cheapest
    first."""
    order = np.lexsort((cost, group))
    g = group[order]
    rank = np.arange(len(g)) - np.searchsorted(g, g, side="left")
    chosen = np.zeros(len(cost), bool)
    chosen[order[rank < per_group]] = True
    chosen[np.argsort(cost, kind="stable")[:beam]] = True
    idx = np.flatnonzero(chosen)
    return idx[np.argsort(cost[idx], kind="stable")]


def _cost(nodes, targets, rest, field, hit_at, reach_at, discomfort, t_end, dt, limits, cfg):
    to_go = field.distance(targets[0], nodes[:, :2])
    ahead = nodes[:, :2] + 0.3 * np.column_stack([np.cos(nodes[:, 2]), np.sin(nodes[:, 2])])
    d_ahead = field.distance(targets[0], ahead)
    ok = np.isfinite(d_ahead) & np.isfinite(to_go)
    # -1 when facing the way to go, +1 facing away or a wall
    slope = np.where(ok, np.clip((d_ahead - np.where(ok, to_go, 0.0)) / 0.3, -1.0, 1.0), 1.0)
    to_go = np.where(np.isfinite(to_go), to_go, 1e3)
    reached = np.isfinite(reach_at)
    cost = np.where(reached, -limits.v_max * (t_end - reach_at) * dt, to_go) + rest
    cost = cost + cfg.heading_weight * (1.0 + slope) * ~reached
    cost = cost + cfg.comfort_weight * discomfort
    late = np.where(np.isfinite(hit_at), t_end - hit_at + 1, 0.0)
    return cost + np.where(np.isfinite(hit_at), cfg.hit_cost, 0.0) + cfg.hit_cost * late * dt
