"""Simulated pedestrians: waypoint following with social forces, as a SceneGraph geometry source.

The per-episode plan (routes, speeds, behaviours) is an abstract parameter and the motion
(x, y, vx, vy, heading, waypoint index per pedestrian) is discrete state, both in the Context, so a
diagram is built once per scene and each episode only sets its Context.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from crowdsteer.systems.pedestrian_body import (
    parked_positions,
    register_pedestrian_bodies,
    write_poses,
)
from pydrake.common.value import AbstractValue
from pydrake.geometry import FramePoseVector, SceneGraph
from pydrake.systems.framework import BasicVector, Context, DiscreteValues, LeafSystem

from crowdsteer.world.social_force import (
    SocialForceParams,
    clamp_speed,
    push_out_of_walls,
    social_acceleration,
)

PED_STATE = 6  # x, y, vx, vy, heading, waypoint index
AGENT_SIZE = 5  # x, y, vx, vy, active: the layout of every crowd system's ``agents`` output
END_STOP, END_LOOP = 0, 1


@dataclass
class PedestrianPlan:
    """What each pedestrian does in one episode (arrays over pedestrians)."""

    start: np.ndarray  # (N, 2) m
    routes: np.ndarray  # (N, K, 2) waypoints, padded by repeating the last
    route_len: np.ndarray  # (N,) number of real waypoints (0 for standing people)
    speed: np.ndarray  # (N,) preferred walking speed, m/s
    robot_aware: np.ndarray  # (N,) bool: yields to robots
    group: np.ndarray = field(default=None)  # (N,) int, -1 alone
    end_mode: np.ndarray = field(default=None)  # (N,) END_STOP or END_LOOP
    start_time_s: np.ndarray = field(default=None)  # (N,) stands still until then

    def __post_init__(self) -> None:
        n = self.start.shape[0]
        if self.group is None:
            self.group = -np.ones(n, int)
        if self.end_mode is None:
            self.end_mode = np.full(n, END_STOP)
        if self.start_time_s is None:
            self.start_time_s = np.zeros(n)

    @staticmethod
    def empty() -> PedestrianPlan:
        z = np.zeros((0, 2))
        return PedestrianPlan(
            z, np.zeros((0, 1, 2)), np.zeros(0, int), np.zeros(0), np.zeros(0, bool)
        )


def pedestrian_step(
    state: np.ndarray,
    plan: PedestrianPlan,
    t: float,
    walls: tuple[np.ndarray, np.ndarray],
    robot_xy: np.ndarray,
    dt: float,
    params: SocialForceParams,
    substeps: int = 1,
    reach_m: float = 0.4,
) -> np.ndarray:
    """Advance the (N, PED_STATE) pedestrian state by ``dt`` seconds."""
    s = state.copy()
    n = s.shape[0]
    if n == 0:
        return s
    h = dt / substeps
    idx = np.arange(n)
    active = np.ones(n, bool)
    for k in range(substeps):
        pos, vel = s[:, 0:2], s[:, 2:4]
        wp = s[:, 5].astype(int)
        target = plan.routes[idx, np.minimum(wp, plan.routes.shape[1] - 1)]
        to_target = target - pos
        dist = np.linalg.norm(to_target, axis=1)
        # Advance the waypoint index when a waypoint is reached.
        reached = (dist < reach_m) & (wp < plan.route_len)
        wp = np.where(reached, wp + 1, wp)
        wrap = (wp >= plan.route_len) & (plan.end_mode == END_LOOP) & (plan.route_len > 0)
        wp = np.where(wrap, 0, wp)
        target = plan.routes[idx, np.minimum(wp, plan.routes.shape[1] - 1)]
        to_target = target - pos
        dist = np.linalg.norm(to_target, axis=1)
        walking = (wp < plan.route_len) & (t + k * h >= plan.start_time_s)
        e = to_target / np.maximum(dist, 1e-6)[:, None]
        desired = np.where(walking[:, None], e * plan.speed[:, None], 0.0)
        acc = social_acceleration(
            pos,
            vel,
            desired,
            active,
            plan.group,
            walls[0],
            walls[1],
            robot_xy,
            plan.robot_aware,
            params,
        )
        # People who are not walking stand still (standing people are static obstacles).
        moving = walking | (np.linalg.norm(vel, axis=1) > 0.05)
        vel = np.where(moving[:, None], vel + acc * h, 0.0)
        vel = clamp_speed(vel, np.maximum(plan.speed * params.max_speed_factor, 0.0))
        pos = push_out_of_walls(pos + vel * h, walls[0], walls[1], params.radius_m)
        speed = np.linalg.norm(vel, axis=1)
        heading = np.where(speed > 0.05, np.arctan2(vel[:, 1], vel[:, 0]), s[:, 4])
        s = np.column_stack([pos, vel, heading, wp])
    return s


def initial_state(plan: PedestrianPlan) -> np.ndarray:
    """State at rest at the plan's start points, facing the first waypoint."""
    n = plan.start.shape[0]
    s = np.zeros((n, PED_STATE))
    s[:, 0:2] = plan.start
    d = plan.routes[:, 0, :] - plan.start if n else np.zeros((0, 2))
    s[:, 4] = np.arctan2(d[:, 1], d[:, 0]) if n else 0.0
    return s


class Pedestrians(LeafSystem):
    """A crowd of simulated pedestrians.

    Input ``robot_states`` (num_robots x 5: x, y, yaw, v, w). Outputs ``geometry_pose``
    (FramePoseVector for SceneGraph) and ``agents`` (N x AGENT_SIZE, flattened). Walls (the
    static map's rectangles and circles) are fixed at construction.
    """

    def __init__(
        self,
        scene_graph: SceneGraph,
        count: int,
        num_robots: int,
        walls: tuple[np.ndarray, np.ndarray],
        params: SocialForceParams = SocialForceParams(),
        dt: float = 0.1,
    ):
        super().__init__()
        self._n = count
        self._walls = walls
        self._params = params
        self._dt = dt
        self.update_seconds = 0.0  # diagnostics for benchmarks only; never read by the model
        self._source_id = scene_graph.RegisterSource("pedestrians")
        self._frames = register_pedestrian_bodies(scene_graph, self._source_id, count, "ped")
        self._robot_port = self.DeclareVectorInputPort("robot_states", 5 * num_robots)
        self._plan_index = self.DeclareAbstractParameter(AbstractValue.Make(PedestrianPlan.empty()))
        self._state_index = self.DeclareDiscreteState(count * PED_STATE)
        self.DeclarePeriodicDiscreteUpdateEvent(dt, 0.0, self.Update)
        deps = {self.xd_ticket()}
        self.DeclareAbstractOutputPort(
            "geometry_pose",
            lambda: AbstractValue.Make(FramePoseVector()),
            self.CalcFramePoses,
            prerequisites_of_calc=deps,
        )
        self.DeclareVectorOutputPort(
            "agents", count * AGENT_SIZE, self.CalcAgents, prerequisites_of_calc=deps
        )

    @property
    def source_id(self):
        return self._source_id

    @property
    def frames(self):
        return list(self._frames)

    @property
    def count(self) -> int:
        return self._n

    def set_plan(self, context: Context, plan: PedestrianPlan) -> None:
        """Install an episode's plan and put everyone at their start."""
        if plan.start.shape[0] != self._n:
            raise ValueError(f"plan has {plan.start.shape[0]} pedestrians, system has {self._n}")
        context.get_mutable_abstract_parameter(self._plan_index).set_value(plan)
        context.SetDiscreteState(self._state_index, initial_state(plan).ravel())

    def states(self, context: Context) -> np.ndarray:
        return context.get_discrete_state(self._state_index).value().reshape(self._n, PED_STATE)

    def Update(self, context: Context, discrete_state: DiscreteValues) -> None:
        if self._n == 0:
            return
        t0 = time.perf_counter()
        plan = context.get_abstract_parameter(self._plan_index).get_value()
        robots = self._robot_port.Eval(context).reshape(-1, 5)[:, :2]
        new = pedestrian_step(
            self.states(context),
            plan,
            context.get_time(),
            self._walls,
            robots,
            self._dt,
            self._params,
        )
        discrete_state.set_value(self._state_index, new.ravel())
        self.update_seconds += time.perf_counter() - t0

    def CalcFramePoses(self, context: Context, output: AbstractValue) -> None:
        s = self.states(context)
        write_poses(output.get_mutable_value(), self._frames, s[:, :2], s[:, 4])

    def CalcAgents(self, context: Context, output: BasicVector) -> None:
        s = self.states(context)
        agents = np.column_stack([s[:, :4], np.ones(self._n)])
        output.SetFromVector(agents.ravel())


def parked_plan(count: int) -> PedestrianPlan:
    """A plan that keeps ``count`` pedestrians standing far outside the scene."""
    xy = parked_positions(count)
    return PedestrianPlan(
        xy, xy[:, None, :].copy(), np.zeros(count, int), np.zeros(count), np.zeros(count, bool)
    )
