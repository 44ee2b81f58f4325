"""The simulated crowd's motion as pure numpy: episode plans and the social-force step.

No pydrake here. ``pedestrian_step`` is the reference statement of the crowd's motion, one world
or a leading batch axis; crowd_kernel.py compiles it, equal to rounding (tested against it), and
everything that moves walkers steps with the compiled copy: the ``Pedestrians`` LeafSystem
(systems/pedestrians.py), the batched training world, the teacher's forecasts and the
feasibility bound.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from crowdsteer.world.social_force import (
    SocialForceParams,
    clamp_speed,
    push_out_of_walls,
    social_acceleration,
)

PED_STATE = 6  # x, y, vx, vy, heading, waypoint index
AGENT_SIZE = 5  # x, y, vx, vy, active: the layout of every crowd system's ``agents`` output
END_STOP, END_LOOP = 0, 1
# Where pedestrians that are not in the scene wait: far beyond every sensor's range.
PARKED_XY = np.array([1.0e4, 1.0e4])
# A walker's shoulders: the disc the crowd model keeps between walkers (social force, LPS).
BODY_RADIUS_M = 0.25
# What a robot can touch: everything of a walker below the torso (0.85 m, above both robots'
# tops) is the two legs, 0.11 m either side of the centre with 0.07 m radius, so contact is the
# 0.18 m disc that holds them - the same shape the knee-height lidar sees.
CONTACT_RADIUS_M = 0.18


@dataclass
class PedestrianPlan:
    """What each pedestrian does in one episode (arrays over pedestrians; a batch of plans has
    a leading batch axis on every array)."""

    start: np.ndarray  # (N, 2) m
    routes: np.ndarray  # (N, K, 2) waypoints, padded by repeating the last
    route_len: np.ndarray  # (N,) number of real waypoints (0 for standing people)
    speed: np.ndarray  # (N,) preferred walking speed, m/s
    robot_aware: np.ndarray  # (N,) bool: yields to robots
    group: np.ndarray = field(default=None)  # (N,) int, -1 alone
    end_mode: np.ndarray = field(default=None)  # (N,) END_STOP or END_LOOP
    start_time_s: np.ndarray = field(default=None)  # (N,) stands still until then

    def __post_init__(self) -> None:
        shape = self.start.shape[:-1]
        if self.group is None:
            self.group = -np.ones(shape, int)
        if self.end_mode is None:
            self.end_mode = np.full(shape, END_STOP)
        if self.start_time_s is None:
            self.start_time_s = np.zeros(shape)

    @staticmethod
    def empty() -> PedestrianPlan:
        z = np.zeros((0, 2))
        return PedestrianPlan(
            z, np.zeros((0, 1, 2)), np.zeros(0, int), np.zeros(0), np.zeros(0, bool)
        )


def _gather_route(routes: np.ndarray, wp: np.ndarray) -> np.ndarray:
    """routes (..., N, K, 2) at waypoint index wp (..., N), clamped to the last: (..., N, 2)."""
    ix = np.minimum(wp, routes.shape[-2] - 1)[..., None, None]
    ix = np.broadcast_to(ix, (*wp.shape, 1, 2))
    return np.take_along_axis(routes, ix, axis=-2)[..., 0, :]


def pedestrian_step(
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
    """Advance the (..., N, PED_STATE) pedestrian state by ``dt`` seconds.

    ``t`` (s) is the episode time, a float or one per world (...); walls are (rects (..., W, 5),
    circles (..., C, 3)) in W, robots (..., M, 2). Leading axes are independent worlds.
    """
    s = state.copy()
    n = s.shape[-2]
    if n == 0:
        return s
    h = dt / substeps
    t = np.asarray(t, float)[..., None]
    active = np.ones(s.shape[:-1], bool)
    for k in range(substeps):
        pos, vel = s[..., 0:2], s[..., 2:4]
        wp = s[..., 5].astype(int)
        target = _gather_route(plan.routes, wp)
        to_target = target - pos
        dist = np.linalg.norm(to_target, axis=-1)
        # Advance the waypoint index when a waypoint is reached.
        reached = (dist < reach_m) & (wp < plan.route_len)
        wp = np.where(reached, wp + 1, wp)
        wrap = (wp >= plan.route_len) & (plan.end_mode == END_LOOP) & (plan.route_len > 0)
        wp = np.where(wrap, 0, wp)
        target = _gather_route(plan.routes, wp)
        to_target = target - pos
        dist = np.linalg.norm(to_target, axis=-1)
        walking = (wp < plan.route_len) & (t + k * h >= plan.start_time_s)
        e = to_target / np.maximum(dist, 1e-6)[..., None]
        desired = np.where(walking[..., None], e * plan.speed[..., None], 0.0)
        acc = social_acceleration(
            pos, vel, desired, active, plan.group, walls[0], walls[1], robot_xy,
            plan.robot_aware, params,
        )  # fmt: skip
        # People who are not walking stand still (standing people are static obstacles).
        moving = walking | (np.linalg.norm(vel, axis=-1) > 0.05)
        vel = np.where(moving[..., None], vel + acc * h, 0.0)
        vel = clamp_speed(vel, np.maximum(plan.speed * params.max_speed_factor, 0.0))
        pos = push_out_of_walls(pos + vel * h, walls[0], walls[1], params.radius_m)
        speed = np.linalg.norm(vel, axis=-1)
        heading = np.where(speed > 0.05, np.arctan2(vel[..., 1], vel[..., 0]), s[..., 4])
        s = np.concatenate([pos, vel, heading[..., None], wp[..., None].astype(float)], axis=-1)
    return s


def initial_state(plan: PedestrianPlan) -> np.ndarray:
    """State (..., N, PED_STATE) at rest at the plan's start points, facing the first waypoint."""
    s = np.zeros((*plan.start.shape[:-1], PED_STATE))
    s[..., 0:2] = plan.start
    if plan.start.shape[-2]:
        d = plan.routes[..., 0, :] - plan.start
        s[..., 4] = np.arctan2(d[..., 1], d[..., 0])
    return s


def parked_positions(count: int) -> np.ndarray:
    """Distinct far-away positions (count, 2) for absent pedestrians."""
    xy = np.tile(PARKED_XY, (count, 1))
    xy[:, 0] += 10.0 * np.arange(count)
    return xy


def parked_plan(count: int) -> PedestrianPlan:
    """A plan that keeps ``count`` pedestrians standing far outside the scene."""
    xy = parked_positions(count)
    return PedestrianPlan(
        xy, xy[:, None, :].copy(), np.zeros(count, int), np.zeros(count), np.zeros(count, bool)
    )
