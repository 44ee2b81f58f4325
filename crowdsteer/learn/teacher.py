"""A privileged space-time teacher: receding-horizon beam search over multi-segment (v, w)
controls of the diff-drive robot against the crowd's simulated future.

DWA scores single constant-(v, w) arcs against a scan; with w <= 0.4 rad/s no such arc leaves the
lane of a robot-blind walker closing at ~2 m/s, so DWA brakes and is walked into.
This teacher sees what the robot cannot (the pedestrians' plans and states: privileged), rolls the
crowd forward with the simulator's own social-force step, and searches sequences of piecewise-
constant commands (S-bends, wait-then-go) whose accel-limited unicycle motion keeps clear of
walls and walkers over the horizon. It is a DAgger expert and a lower bound on what the robot's
kinematics allow (what one planner achieves), not a deployable method. ``TeacherConfig``'s
``sensed_only`` and ``constant_velocity`` take part of the privilege away (only the walkers the
lidar reaches now; straight-line forecasts), so that its labels depend less on what a student
cannot sense.

Frames: world frame W, metres, seconds, radians. Robot state rows (x, y, yaw, v, w).

    python -m crowdsteer.learn.teacher narrow-ped --episodes 10 --seed 1000
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from crowdsteer.evaluation.lps import clearance_grid
from crowdsteer.systems.pedestrian_body import CONTACT_RADIUS_M
from crowdsteer.world.geometry import beam_angles, body_point_in_world, wrap_angle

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


def visible_walkers(
    origin: np.ndarray,
    yaw: float,
    ranges: np.ndarray,
    centres: np.ndarray,
    radius: float,
    fov_rad: float,
    max_range: float,
    tol: float = 0.15,
    view: tuple[float, float] | None = None,
) -> np.ndarray:
    """Mask (N,) of walkers (centres (N, 2) in W, body ``radius`` m) that some beam of the scan
    ``ranges`` (beam 0 rightmost, as geometry.beam_directions) taken at ``origin`` (W) with heading
    ``yaw`` (rad) reaches: the walker lies within the field of view and range and the beam's return
    is not nearer than the walker's near side by more than ``tol`` m (else a wall or another body
    hides it). ``view`` (horizontal field of view rad, range m) of a sensor looking along ``yaw``
    from about the same place (the depth camera) adds the walkers inside it whose bearing the
    scan shows clear up to them (a beam without a return counts as clear)."""
    if centres.shape[0] == 0:
        return np.zeros(0, bool)
    rel = centres - origin
    d = np.hypot(rel[:, 0], rel[:, 1])
    bearing = wrap_angle(np.arctan2(rel[:, 1], rel[:, 0]) - yaw)
    half = np.arcsin(np.clip(radius / np.maximum(d, 1e-6), 0.0, 1.0))
    angles = beam_angles(fov_rad, len(ranges))
    inside = np.abs(angles[None, :] - bearing[:, None]) <= half[:, None]  # (N, B)
    # Within the scan's range this is "the return is not nearer than the walker"; beyond it, a
    # beam that hit nothing (max range) leaves the bearing clear for a longer-ranged sensor.
    near_side = np.minimum(d - radius - tol, max_range - 1e-6)
    clear = (inside & (ranges[None, :] >= near_side[:, None])).any(axis=1)
    seen = (d - radius <= max_range) & clear
    if view is not None:
        fov, reach = view
        seen |= (np.abs(bearing) <= 0.5 * fov + half) & (d - radius <= reach) & clear
    return seen


class Teacher:
    """The teacher's commands for every robot of a ``CrowdCore`` (reads its privileged state)."""

    def __init__(self, core, cfg: TeacherConfig = TeacherConfig()):
        from crowdsteer.systems.dwa import _bounds, robot_extent
        from crowdsteer.systems.pedestrians import Pedestrians
        from crowdsteer.world.robots import get_profile

        self.core, self.cfg = core, cfg
        sc = core.scenario
        rects, circles = core.world.static_map
        bounds = _bounds(rects, circles, points=robot_extent(sc))
        by_radius = {float(r): StaticField(rects, circles, bounds, float(r)) for r in core.radii}
        self.fields = [by_radius[float(r)] for r in core.radii]
        self.profiles = [get_profile(r.profile) for r in sc.robots]
        crowd = core.world.crowd
        self.crowd = crowd if isinstance(crowd, Pedestrians) else None
        if crowd is not None and self.crowd is None:
            check_teacher_scenario(sc)
        self.horizon = int(sum(round(s / core.dt) for s in cfg.segments_s))
        self._forecast = None  # (plan, time, states (H, N, PED_STATE)) of the last forecast
        self._last_seen: tuple = (None, {})  # (episode, {robot: time (N,) each walker was seen})
        cam = sc.sensors.depth
        hfov = 2.0 * np.arctan(np.tan(np.deg2rad(cam.fov_y_deg) / 2.0) * cam.width / cam.height)
        self._depth_view = (float(hfov), cam.max_range_m)  # the camera's (horizontal fov, range)

    def predict_crowd(self) -> np.ndarray:
        """Walker centres (H, N, 2) at steps 1..H, robots held where they are now."""
        from crowdsteer.systems.pedestrians import pedestrian_step

        if self.crowd is None or self.crowd.count == 0:
            return np.zeros((self.horizon, 0, 2))
        core = self.core
        ctx = core.world._sub(self.crowd, core.ctx)
        state = self.crowd.states(ctx).copy()
        plan = core.episode.pedestrians
        t = core.ctx.get_time()
        robots = core.robot_states[:, :2]

        def step(st: np.ndarray, k: int) -> np.ndarray:
            return pedestrian_step(
                st, plan, t + k * core.dt, self.crowd._walls, robots, core.dt, self.crowd._params
            )

        # Robot-blind walkers ignore the robots, so the last forecast is still exact one step
        # later whenever the crowd went where it said: shift it and extend it by one step.
        c = self._forecast
        if (
            c is not None
            and c[0] is plan
            and abs(c[1] + core.dt - t) < 1e-9
            and not plan.robot_aware.any()
            and np.array_equal(c[2][0], state)
        ):
            full = np.concatenate([c[2][1:], step(c[2][-1], self.horizon - 1)[None]])
        else:
            full = np.empty((self.horizon, *state.shape))
            for k in range(self.horizon):
                state = full[k] = step(state, k)
        self._forecast = (plan, t, full)
        return full[:, :, :2].copy()

    def commands(self, robots: np.ndarray | None = None) -> np.ndarray:
        """(R, 2) commands; robots that are done, or not in the mask ``robots`` (R,), get
        zeros."""
        core = self.core
        states = core.robot_states
        steps = np.arange(1, self.horizon + 1)[:, None, None] * core.dt
        rolled = None if self.cfg.constant_velocity else self.predict_crowd()
        out = np.zeros((core.num_robots, 2))
        todo = ~core.done if robots is None else ~core.done & robots
        for i in np.flatnonzero(todo):
            walkers = self._walkers_for(i, steps, rolled)
            others = [j for j in range(core.num_robots) if j != i]
            s = states[others]
            vel = s[:, 3:4] * np.column_stack([np.cos(s[:, 2]), np.sin(s[:, 2])])
            robots = s[None, :, :2] + steps * vel[None]  # constant-velocity guess
            obstacles = np.concatenate([walkers, robots], axis=1)
            radii = np.concatenate(
                [np.full(walkers.shape[1], CONTACT_RADIUS_M), core.radii[others]]
            )
            p = self.profiles[i]
            out[i], _ = plan_command(
                states[i], self._remaining_targets(i), self.fields[i], obstacles, radii,
                core.limits, p.max_accel_m_s2, p.max_alpha_rad_s2, core.dt, self.cfg,
                core.scenario.events.goal_tolerance_m, core.scenario.events.waypoint_tolerance_m,
            )  # fmt: skip
        return out

    def _walkers_for(self, i: int, steps: np.ndarray, rolled: np.ndarray | None) -> np.ndarray:
        """Walker centres (H, n, 2) robot ``i`` plans against: ``rolled`` (the crowd model's
        forecast) or a constant-velocity one, of every walker or of those its lidar sees now."""
        if self.crowd is None or self.crowd.count == 0:
            return np.zeros((self.horizon, 0, 2))
        core = self.core
        ped = self.crowd.states(core.world._sub(self.crowd, core.ctx))
        seen = np.ones(ped.shape[0], bool)
        if self.cfg.sensed_only:
            x, y, yaw = core.robot_states[i, :3]
            origin = body_point_in_world(x, y, yaw, self.profiles[i].lidar_xyz_m)
            lidar = core.scenario.sensors.lidar
            seen = visible_walkers(
                origin, float(yaw), np.asarray(core.raw_readings[2][i]), ped[:, :2],
                CONTACT_RADIUS_M, np.deg2rad(lidar.fov_deg), lidar.max_range_m,
                view=self._depth_view if self.cfg.depth_view else None,
            )  # fmt: skip
            if self.cfg.memory_s > 0.0:
                seen = self._remembered(i, seen)
        if rolled is not None:
            return rolled[:, seen]
        return ped[None, seen, :2] + steps * ped[None, seen, 2:4]

    def _remembered(self, i: int, seen: np.ndarray) -> np.ndarray:
        """``seen`` (N,) or-ed with the walkers robot ``i`` saw within ``cfg.memory_s`` s of
        this episode (a new episode, or time running backwards, forgets all)."""
        t = self.core.ctx.get_time()
        episode, times = self._last_seen
        if episode is not self.core.episode:
            episode, times = self.core.episode, {}
            self._last_seen = (episode, times)
        last = times.get(i)
        if last is None or last.shape != seen.shape or np.any(last > t + 1e-9):
            last = times[i] = np.full(seen.shape, -np.inf)
        last[seen] = t
        return t - last <= self.cfg.memory_s + 1e-9

    def _remaining_targets(self, i: int) -> np.ndarray:
        targets = self.core.episode.targets[i]
        current = self.core.raw_readings[1][i]
        k = int(np.argmin(np.linalg.norm(targets - current, axis=1)))
        return targets[k:]


class DiagramCore:
    """The view of a built ``World`` and its running context that ``Teacher`` reads (the same
    names as ``env.CrowdCore``), so that the teacher can drive evaluation episodes through the
    world's exported ``robot{i}_command`` ports."""

    def __init__(self, world):
        from crowdsteer.learn.env import scenario_limits
        from crowdsteer.world.robots import get_profile

        self.world, self.scenario = world, world.scenario
        self.num_robots = world.num_robots
        self.dt = self.scenario.dt_s
        self.limits = scenario_limits(self.scenario)
        self.radii = np.array(
            [get_profile(r.profile).footprint_radius_m for r in self.scenario.robots]
        )
        d = world.diagram
        self._states = d.GetOutputPort("robot_states")
        self._targets = d.GetOutputPort("target")
        self._outcome = d.GetOutputPort("outcome")
        self._ranges = [
            d.GetOutputPort(f"robot{i}_ranges") if d.HasOutputPort(f"robot{i}_ranges") else None
            for i in range(self.num_robots)
        ]
        self.ctx = None
        self.episode = None

    def bind(self, ctx, episode) -> None:
        """Read from ``ctx`` (the world's root context) during ``episode`` from now on."""
        self.ctx, self.episode = ctx, episode

    @property
    def robot_states(self) -> np.ndarray:
        return self._states.Eval(self.ctx).reshape(self.num_robots, 5).copy()

    @property
    def done(self) -> np.ndarray:
        from crowdsteer.evaluation.events import Outcome

        return self._outcome.Eval(self.ctx).astype(int) != Outcome.RUNNING

    @property
    def raw_readings(self) -> tuple[np.ndarray, np.ndarray, list]:
        targets = self._targets.Eval(self.ctx).reshape(self.num_robots, 2).copy()
        ranges = [None if p is None else p.Eval(self.ctx).copy() for p in self._ranges]
        return self.robot_states, targets, ranges


class TeacherCommander:
    """Drives every robot of a controller-less ``World`` with the teacher: ``reset(ctx,
    episode)`` at the start of an episode, then ``commands()`` (R, 2) before each step."""

    def __init__(self, world, cfg: TeacherConfig = TeacherConfig()):
        self.core = DiagramCore(world)
        self.teacher = Teacher(self.core, cfg)

    def reset(self, ctx, episode) -> None:
        self.core.bind(ctx, episode)

    def commands(self) -> np.ndarray:
        return self.teacher.commands()


def check_teacher_scenario(scenario) -> None:
    """Raise ScenarioError when the teacher cannot forecast ``scenario``'s crowd."""
    from crowdsteer.world.scenario import ScenarioError

    if scenario.recorded_crowd is not None:
        raise ScenarioError(
            scenario.source,
            "recorded_crowd",
            "the teacher forecasts simulated pedestrians only; a recorded crowd has no model to "
            "roll forward (use a scene with 'pedestrians')",
        )


def main() -> None:
    import argparse
    import time

    from crowdsteer.learn.env import CrowdCore, EnvConfig

    p = argparse.ArgumentParser(description="Evaluate the privileged teacher on a scenario.")
    p.add_argument("scenario")
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--ped-margin", type=float, default=TeacherConfig.ped_margin_m, help="m")
    p.add_argument("--wall-margin", type=float, default=TeacherConfig.wall_margin_m, help="m")
    p.add_argument("--sensed-only", action="store_true", help="plan against seen walkers only")
    p.add_argument("--constant-velocity", action="store_true", help="walkers keep their velocity")
    p.add_argument("--memory", type=float, default=0.0, help="s a seen walker is remembered")
    p.add_argument("--depth-view", action="store_true", help="also walkers the camera sees")
    a = p.parse_args()
    core = CrowdCore(EnvConfig(scenario=a.scenario, depth=False, terminate_on_r_c=False))
    cfg = TeacherConfig(
        ped_margin_m=a.ped_margin, wall_margin_m=a.wall_margin, sensed_only=a.sensed_only,
        constant_velocity=a.constant_velocity, memory_s=a.memory, depth_view=a.depth_view,
    )  # fmt: skip
    teacher = Teacher(core, cfg)
    counts: dict[str, int] = {}
    for seed in range(a.seed, a.seed + a.episodes):
        core.reset(seed)
        t0, calls, outcome = time.perf_counter(), 0, "running"
        while not core.all_done:
            _, _, _, _, infos = core.step(teacher.commands())
            calls += 1
            outcome = infos[0]["outcome"] if infos[0]["active"] else outcome
        ms = 1e3 * (time.perf_counter() - t0) / max(calls, 1)
        counts[outcome] = counts.get(outcome, 0) + 1
        print(f"{a.scenario} seed {seed}: {outcome} at {calls * core.dt:.1f} s ({ms:.0f} ms/step)")
    print(f"{a.scenario}: teacher outcomes {counts} over {a.episodes} episodes")


if __name__ == "__main__":
    main()
