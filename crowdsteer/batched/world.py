"""The batched world: B episodes of a model's scenes advanced together as arrays.

The MJX shape: ``put_model`` (model.py) once; ``reset`` fills slots of a ``State`` (leading axis
B: one episode per slot, R robots each) from episode seeds, drawn exactly as the Diagram draws
them (``sample_placed``); ``step(model, state, actions)`` advances every slot by one control
tick; ``sense(model, state)`` gives each robot's lidar ranges and depth image. The maths is the
Diagram's own: ``unicycle_step`` (DiffDriveBase), ``pedestrian_step_compiled`` (Pedestrians),
``clearance_parts`` / ``advance_waypoints`` / ``classify`` (EpisodeMonitor); the sensors are
compiled kernels (kernels.py) tested against ``Lidar2D`` and the VTK camera.

Tick semantics match the Diagram's discrete updates: robots, walkers and the monitor's latch all
update from the state at time t (walkers see the robots where they were), and outcomes, targets
and sensors are read at t + dt.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from crowdsteer.batched import kernels
from crowdsteer.batched.model import Model
from crowdsteer.batched.shapes import place
from crowdsteer.world.crowd import (
    PedestrianPlan,
    initial_state,
    parked_positions,
)
from crowdsteer.world.crowd_kernel import pedestrian_step_compiled
from crowdsteer.world.events import (
    Outcome,
    advance_waypoints_padded,
    classify,
    clearance_parts,
    pad_targets,
)
from crowdsteer.world.kinematics import unicycle_step
from crowdsteer.world.sampling import EpisodeSpec, sample_placed


@dataclass
class State:
    """Everything that changes, per slot (leading axis B) and robot (axis R)."""

    scene: np.ndarray  # (B,) index into the model's scenes
    seed: np.ndarray  # (B,) episode seed
    t: np.ndarray  # (B,) episode time, s
    robots: np.ndarray  # (B, R, 5) x, y, yaw, v, w
    outcome: np.ndarray  # (B, R) Outcome codes, as the monitor reads them now
    outcome_time: np.ndarray  # (B, R) s; nan while running
    waypoint: np.ndarray  # (B, R) index of the current target
    targets: np.ndarray  # (B, R, K, 2) waypoints then goal, padded with the goal
    num_targets: np.ndarray  # (B, R)
    walkers: np.ndarray  # (B, N, PED_STATE)
    present: np.ndarray  # (B, N) bool: a walker of the scene (the rest are parked)
    plan: PedestrianPlan  # arrays with a leading B axis
    static_clearance: np.ndarray  # (B, R) m, free distance to walls and boxes
    moving_clearance: np.ndarray  # (B, R) m, to walkers and other robots
    ticks: np.ndarray  # (B,) control steps since the reset
    episodes: list = field(default_factory=list)  # (B,) EpisodeSpec of each slot

    @property
    def batch(self) -> int:
        return int(self.scene.shape[0])

    @property
    def clearance(self) -> np.ndarray:
        return np.minimum(self.static_clearance, self.moving_clearance)

    @property
    def current_target(self) -> np.ndarray:
        """(B, R, 2) the waypoint or goal each robot is heading for."""
        ix = np.broadcast_to(self.waypoint[..., None, None], (*self.waypoint.shape, 1, 2))
        return np.take_along_axis(self.targets, ix, axis=-2)[..., 0, :]

    @property
    def goals(self) -> np.ndarray:
        ix = np.broadcast_to((self.num_targets - 1)[..., None, None], (*self.waypoint.shape, 1, 2))
        return np.take_along_axis(self.targets, ix, axis=-2)[..., 0, :]

    def agents(self) -> np.ndarray:
        """(B, N, 5) x, y, vx, vy, present: the Diagram's ``agents`` output per slot."""
        w = self.walkers
        return np.concatenate([w[..., :4], self.present[..., None].astype(float)], axis=-1)


def init_state(model: Model, batch: int) -> State:
    """An empty state of ``batch`` slots (every robot done); ``reset`` starts episodes."""
    r, n = model.num_robots, model.max_walkers
    parked = np.broadcast_to(parked_positions(n), (batch, n, 2))
    plan = PedestrianPlan(
        parked.copy(), parked[:, :, None, :].copy(), np.zeros((batch, n), int),
        np.zeros((batch, n)), np.zeros((batch, n), bool),
    )  # fmt: skip
    return State(
        scene=np.zeros(batch, int), seed=np.full(batch, -1), t=np.zeros(batch),
        robots=np.zeros((batch, r, 5)), outcome=np.full((batch, r), int(Outcome.TIMEOUT)),
        outcome_time=np.zeros((batch, r)), waypoint=np.zeros((batch, r), int),
        targets=np.zeros((batch, r, 1, 2)), num_targets=np.ones((batch, r), int),
        walkers=initial_state(plan), present=np.zeros((batch, n), bool), plan=plan,
        static_clearance=np.full((batch, r), np.inf), moving_clearance=np.full((batch, r), np.inf),
        ticks=np.zeros(batch, int), episodes=[None] * batch,
    )  # fmt: skip


def _fit_route_axis(state: State, k: int) -> None:
    """Grow the walkers' route axis to ``k`` waypoints (padding repeats each last waypoint)."""
    have = state.plan.routes.shape[2]
    if k > have:
        last = state.plan.routes[:, :, -1:, :]
        state.plan.routes = np.concatenate(
            [state.plan.routes, np.repeat(last, k - have, axis=2)], axis=2
        )


def _fit_target_axis(state: State, k: int) -> None:
    have = state.targets.shape[2]
    if k > have:
        last = state.targets[:, :, -1:, :]
        state.targets = np.concatenate([state.targets, np.repeat(last, k - have, axis=2)], axis=2)


def reset(model: Model, state: State, slots, seeds, scenes=None) -> list[EpisodeSpec]:
    """Start episode ``seeds[i]`` of scene ``scenes[i]`` (default 0) in slot ``slots[i]``.

    The episode is the Diagram's (``World.sample``): the same starts, goals and crowd plan. The
    monitor's first reading (waypoint, outcome at t = 0) is taken as the Diagram takes it.
    """
    slots = np.atleast_1d(np.asarray(slots, int))
    seeds = np.atleast_1d(np.asarray(seeds, int))
    scenes = np.zeros_like(slots) if scenes is None else np.atleast_1d(np.asarray(scenes, int))
    out = []
    n_max = model.max_walkers
    parked = parked_positions(n_max)
    for b, seed, k in zip(slots, seeds, scenes, strict=True):
        ep = sample_placed(model.scenarios[k], int(seed), model.static_maps[k])
        out.append(ep)
        state.episodes[b] = ep
        state.scene[b], state.seed[b], state.t[b], state.ticks[b] = k, seed, 0.0, 0
        state.robots[b] = 0.0
        state.robots[b, :, :3] = ep.robot_poses
        padded, count = pad_targets(ep.targets)
        _fit_target_axis(state, padded.shape[1])
        kk = state.targets.shape[2]
        state.targets[b] = np.concatenate(
            [padded, np.repeat(padded[:, -1:], kk - padded.shape[1], axis=1)], axis=1
        )
        state.num_targets[b] = count
        p, n = ep.pedestrians, ep.pedestrians.start.shape[0]
        _fit_route_axis(state, max(p.routes.shape[1], 1))
        kr = state.plan.routes.shape[2]
        plan = state.plan
        plan.start[b] = parked
        plan.routes[b] = parked[:, None, :]
        plan.route_len[b], plan.speed[b], plan.robot_aware[b] = 0, 0.0, False
        plan.group[b], plan.end_mode[b], plan.start_time_s[b] = -1, 0, 0.0
        if n:
            plan.start[b, :n] = p.start
            plan.routes[b, :n] = np.concatenate(
                [p.routes, np.repeat(p.routes[:, -1:], kr - p.routes.shape[1], axis=1)], axis=1
            )
            plan.route_len[b, :n], plan.speed[b, :n] = p.route_len, p.speed
            plan.robot_aware[b, :n], plan.group[b, :n] = p.robot_aware, p.group
            plan.end_mode[b, :n], plan.start_time_s[b, :n] = p.end_mode, p.start_time_s
        one = PedestrianPlan(plan.start[b], plan.routes[b], plan.route_len[b], plan.speed[b],
                             plan.robot_aware[b], plan.group[b], plan.end_mode[b],
                             plan.start_time_s[b])  # fmt: skip
        state.walkers[b] = initial_state(one)
        state.present[b] = np.arange(n_max) < n
        state.waypoint[b] = 0
        state.outcome[b] = int(Outcome.RUNNING)
        state.outcome_time[b] = np.nan
    monitor(model, state, slots)
    return out


def scene_walls(model: Model, scene: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The collision map (rects (S, W, 5), circles (S, Wc, 3)) of each slot's scene."""
    return model.walls_rects[scene], model.walls_circles[scene]


def monitor(model: Model, state: State, slots: np.ndarray) -> None:
    """The EpisodeMonitor's reading for ``slots``: clearances, waypoint, outcome at time t."""
    k = state.scene[slots]
    xy = state.robots[slots, :, :2]
    static, moving = clearance_parts(
        xy, model.radius, *scene_walls(model, k), state.agents()[slots], model.ped_contact_radius_m
    )
    state.static_clearance[slots], state.moving_clearance[slots] = static, moving
    state.waypoint[slots] = advance_waypoints_padded(
        xy, state.targets[slots], state.num_targets[slots], state.waypoint[slots],
        model.waypoint_tol_m[k][:, None],
    )  # fmt: skip
    before = state.outcome[slots]
    after = classify(
        before, xy, state.goals[slots], np.minimum(static, moving), state.t[slots],
        model.time_limit_s[k][:, None], model.goal_tol_m[k][:, None],
        model.collision_clearance_m[k][:, None],
    )  # fmt: skip
    newly = (before == Outcome.RUNNING) & (after != Outcome.RUNNING)
    state.outcome_time[slots] = np.where(newly, state.t[slots][:, None], state.outcome_time[slots])
    state.outcome[slots] = after


class PartTimer:
    """Seconds spent per named part (``bench sim`` reads them): ``mark(name)`` adds the time
    since the previous mark to ``parts[name]``."""

    def __init__(self):
        import time

        self._clock = time.perf_counter
        self.parts: dict[str, float] = {}
        self._t = self._clock()

    def mark(self, name: str) -> None:
        now = self._clock()
        self.parts[name] = self.parts.get(name, 0.0) + now - self._t
        self._t = now


def step(model: Model, state: State, actions: np.ndarray, timer: PartTimer | None = None) -> State:
    """Advance every slot one control tick under commands ``actions`` (B, R, 2) = (v, w).

    Robots with an outcome get a zero command (they stop and stay, as the Diagram's gate does);
    slots whose robots are all done still advance (their walkers walk on). In place; returns
    ``state``.
    """
    a = np.asarray(actions, float).reshape(state.batch, model.num_robots, 2)
    running = state.outcome == Outcome.RUNNING
    cmd = np.where(running[..., None] & np.isfinite(a), a, 0.0)
    old_xy = state.robots[..., :2].copy()
    state.robots = unicycle_step(
        state.robots, cmd, model.v_min, model.v_max, model.w_max, model.max_accel,
        model.max_alpha, model.dt,
    )  # fmt: skip
    if timer:
        timer.mark("kinematics")
    if state.walkers.shape[1]:
        state.walkers = pedestrian_step_compiled(
            state.walkers, state.plan, state.t, scene_walls(model, state.scene), old_xy, model.dt,
            model.crowd,
        )  # fmt: skip
    state.ticks += 1
    # Time on the Diagram's tick grid (k * dt), not a running sum.
    state.t = state.ticks * model.dt
    if timer:
        timer.mark("crowd")
    monitor(model, state, np.arange(state.batch))
    if timer:
        timer.mark("events")
    return state


def _sensor_poses(state: State, mount: np.ndarray, slots: np.ndarray) -> np.ndarray:
    """(S, R, 3) world x, y, yaw of a sensor at ``mount`` (R, 3) in each robot's body frame."""
    robots = state.robots[slots]
    x, y, yaw = robots[..., 0], robots[..., 1], robots[..., 2]
    c, s = np.cos(yaw), np.sin(yaw)
    mx, my = mount[:, 0], mount[:, 1]
    return np.stack([x + c * mx - s * my, y + s * mx + c * my, yaw], axis=-1)


def _moving_lidar_shapes(model: Model, state: State):
    """Walkers' legs and robots' bodies at the lidar's height in W, with their owners."""
    b, r = state.batch, model.num_robots
    walker_pose = np.concatenate([state.walkers[..., :2], state.walkers[..., 4:5]], axis=-1)
    legs = model.walker_lidar_circles  # (Wl, 3)
    leg_xy = place(np.broadcast_to(legs[:, :2], (*walker_pose.shape[:2], *legs[:, :2].shape)),
                   walker_pose)  # fmt: skip
    leg_circles = np.concatenate(
        [leg_xy, np.broadcast_to(legs[:, 2], leg_xy.shape[:-1])[..., None]], axis=-1
    ).reshape(b, -1, 3)
    rc = model.robot_lidar_circles  # (R, Rc, 3)
    robot_pose = state.robots[..., :3]
    rc_xy = place(np.broadcast_to(rc[..., :2], (b, *rc[..., :2].shape)), robot_pose)
    robot_circles = np.concatenate(
        [rc_xy, np.broadcast_to(rc[..., 2], rc_xy.shape[:-1])[..., None]], axis=-1
    ).reshape(b, -1, 3)
    circles = np.concatenate([leg_circles, robot_circles], axis=1)
    circle_owner = np.concatenate(
        [np.full((b, leg_circles.shape[1]), -1), np.repeat(np.arange(r), rc.shape[1])[None]
         .repeat(b, 0)], axis=1,
    )  # fmt: skip
    rr = model.robot_lidar_rects  # (R, Rr, 5)
    rr_xy = place(np.broadcast_to(rr[..., :2], (b, *rr[..., :2].shape)), robot_pose)
    rects = np.concatenate(
        [rr_xy, (rr[..., 2] + robot_pose[..., 2:3])[..., None],
         np.broadcast_to(rr[..., 3:5], (b, *rr[..., 3:5].shape))], axis=-1,
    ).reshape(b, -1, 5)  # fmt: skip
    rect_owner = np.repeat(np.arange(r), rr.shape[1])[None].repeat(b, 0)
    return rects, rect_owner, circles, circle_owner


def _slots(state: State, slots) -> np.ndarray:
    return np.arange(state.batch) if slots is None else np.atleast_1d(np.asarray(slots, int))


def lidar(model: Model, state: State, slots=None) -> np.ndarray:
    """Ranges (S, R, num_beams), metres, as each robot's ``Lidar2D`` reads them now, for
    ``slots`` (default all); no noise (``sense`` adds the scenario's)."""
    sl, r = _slots(state, slots), model.num_robots
    b = len(sl)
    origins = _sensor_poses(state, model.lidar_mount, sl).reshape(-1, 3)
    rects, rect_owner, circles, circle_owner = _moving_lidar_shapes(model, state)
    slot = np.repeat(sl, r)
    s = model.sensors
    out = kernels.lidar_scans(
        origins, slot, state.scene[slot], np.tile(np.arange(r), b), model.lidar_rects,
        model.lidar_circles, rects, rect_owner, circles, circle_owner, s.fov_rad, s.num_beams,
        s.lidar_max_m,
    )  # fmt: skip
    return out.reshape(b, r, s.num_beams)


def depth_raw(model: Model, state: State, slots=None) -> np.ndarray:
    """Depth (S, R, H, W) float32 along each camera's optical axis for ``slots`` (default all),
    inf where nothing is seen (before the range constants and noise of ``DepthPostprocess``)."""
    sl, r = _slots(state, slots), model.num_robots
    b = len(sl)
    poses = _sensor_poses(state, model.camera_mount, sl).reshape(-1, 3)
    cams = np.concatenate([poses, np.tile(model.camera_mount[:, 2], b)[:, None]], axis=1)
    walker_pose = np.ascontiguousarray(state.walkers[..., [0, 1, 4]])
    slot = np.repeat(sl, r)
    s = model.sensors
    out = kernels.depth_images(
        cams, slot, state.scene[slot], np.tile(np.arange(r), b), model.depth_edges,
        model.depth_bounds, model.depth_z, model.depth_circles, walker_pose, state.present,
        model.walker_depth_edges, model.walker_depth_bounds, model.walker_depth_z,
        np.ascontiguousarray(state.robots[..., :3]), model.robot_depth_edges,
        model.robot_depth_bounds, model.robot_depth_z, model.robot_depth_circles, s.width,
        s.height, s.focal_px, s.cx_px, s.cy_px, s.near_clip_m, s.far_clip_m,
    )  # fmt: skip
    return out.reshape(b, r, s.height, s.width)


def _normal_quantiles() -> np.ndarray:
    from scipy.special import ndtri

    return ndtri((np.arange(1 << 16) + 0.5) / (1 << 16))


NORMAL_QUANTILES = _normal_quantiles()


def noise_keys(state: State, robots: int, stream: int, slots=None) -> np.ndarray:
    """(S * R,) uint64 keys of one noise stream per image: episode seed, robot, tick, stream."""
    sl = _slots(state, slots)
    seed = np.repeat(state.seed[sl].astype(np.uint64), robots)
    tick = np.repeat(state.ticks[sl].astype(np.uint64), robots)
    robot = np.tile(np.arange(robots, dtype=np.uint64), len(sl))
    with np.errstate(over="ignore"):
        return (
            (seed * np.uint64(0x9E3779B97F4A7C15))
            ^ (tick << np.uint64(20))
            ^ (robot << np.uint64(8))
            ^ np.uint64(stream)
        )


def sense(
    model: Model, state: State, noise: bool = True, slots=None, timer: PartTimer | None = None
) -> tuple[np.ndarray, ...]:
    """Each robot's readings now, for ``slots`` (default all, S of them): lidar ranges
    (S, R, beams) m, depth (S, R, H, W) float32 m in
    [min, max] as ``DepthPostprocess`` outputs it, and the depth's uint8 observation levels.

    With ``noise`` the scenario's noise is added: depth N(0, std) per pixel from a counter-based
    stream keyed by (episode seed, robot, tick), drawn through a table of 2^16 normal quantiles
    (values beyond +-4.3 sigma are cut, below the clip to [min, max] anyway); lidar N(0, std)
    per beam, as ``add_range_noise``.
    """
    s = model.sensors
    ranges = lidar(model, state, slots)
    if noise and s.lidar_noise_m > 0.0:
        from crowdsteer.world.geometry import add_range_noise

        rng = np.random.default_rng([int(state.seed.sum()), int(state.ticks.sum()), 7])
        ranges = add_range_noise(ranges, s.lidar_noise_m, rng, s.lidar_max_m)
    if timer:
        timer.mark("lidar")
    raw = depth_raw(model, state, slots)
    b, r = raw.shape[:2]
    keys = noise_keys(state, r, 11, slots)
    std = s.depth_noise_m if noise else 0.0
    metres, levels = kernels.postprocess_depth(
        raw.reshape(b * r, s.height, s.width),
        keys,
        NORMAL_QUANTILES,
        s.depth_min_m,
        s.depth_max_m,
        std,
    )
    shape = (b, r, s.height, s.width)
    if timer:
        timer.mark("depth")
    return ranges, metres.reshape(shape), levels.reshape(shape)
