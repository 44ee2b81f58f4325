"""Episode monitor: collisions, waypoints, goal and timeout of every robot, as a LeafSystem."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from crowdsteer.systems.pedestrian_body import CONTACT_RADIUS_M
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import (
    BasicVector,
    Context,
    DiscreteValues,
    LeafSystem,
    ValueProducer,
)

from crowdsteer.world.events import Outcome, advance_waypoints, classify, clearance_parts

MONITOR_STATE = 3  # per robot: outcome, waypoint index, outcome time


@dataclass
class MonitorTargets:
    """Per robot: intermediate waypoints then the goal, (K_i, 2) in W."""

    targets: list[np.ndarray]

    @property
    def goals(self) -> np.ndarray:
        return np.array([t[-1] for t in self.targets]).reshape(-1, 2)


@dataclass(frozen=True)
class MonitorConfig:
    time_limit_s: float = 60.0
    goal_tolerance_m: float = 0.3
    waypoint_tolerance_m: float = 0.5
    collision_clearance_m: float = 0.0
    pedestrian_radius_m: float = CONTACT_RADIUS_M


class EpisodeMonitor(LeafSystem):
    """Inputs ``robot_states`` (R x 5) and ``agents`` (N x 5). Outputs per robot:
    ``outcome`` (Outcome codes), ``clearance`` (m), ``target`` (current waypoint or goal, x y),
    and the clearance's two parts, ``static_clearance`` (to walls and boxes) and
    ``moving_clearance`` (to walkers and the other robots; inf where there are none), m.

    The outputs combine the latched discrete state with the current configuration, so an event is
    visible in the same step it happens; the latch keeps it (and the waypoint progress) afterwards.
    """

    def __init__(
        self,
        num_robots: int,
        num_agents: int,
        robot_radius: np.ndarray,
        static_footprint: tuple[np.ndarray, np.ndarray],
        cfg: MonitorConfig,
        dt: float = 0.1,
    ):
        super().__init__()
        self._r = num_robots
        self._radius = np.asarray(robot_radius, float)
        self._static = static_footprint
        self._cfg = cfg
        self._robot_port = self.DeclareVectorInputPort("robot_states", 5 * num_robots)
        self._agent_port = self.DeclareVectorInputPort("agents", 5 * num_agents)
        default = MonitorTargets([np.zeros((1, 2)) for _ in range(num_robots)])
        self._targets_index = self.DeclareAbstractParameter(AbstractValue.Make(default))
        self._state_index = self.DeclareDiscreteState(num_robots * MONITOR_STATE)
        self.DeclarePeriodicDiscreteUpdateEvent(dt, 0.0, self.Update)
        # The outputs and the update share one evaluation per context (a cache entry).
        self._events = self.DeclareCacheEntry(
            "events",
            ValueProducer(allocate=lambda: AbstractValue.Make((None,) * 5), calc=self._calc_events),
            {self.all_sources_ticket()},
        )
        self.DeclareVectorOutputPort("outcome", num_robots, self.CalcOutcome)
        self.DeclareVectorOutputPort("clearance", num_robots, self.CalcClearance)
        self.DeclareVectorOutputPort("target", 2 * num_robots, self.CalcTarget)
        for k, name in ((3, "static_clearance"), (4, "moving_clearance")):
            self.DeclareVectorOutputPort(
                name, num_robots, lambda ctx, out, k=k: out.SetFromVector(self._events_now(ctx)[k])
            )

    @property
    def config(self) -> MonitorConfig:
        return self._cfg

    def set_targets(self, context: Context, targets: MonitorTargets) -> None:
        context.get_mutable_abstract_parameter(self._targets_index).set_value(targets)
        context.SetDiscreteState(self._state_index, np.zeros(self._r * MONITOR_STATE))

    def _evaluate(self, context: Context) -> tuple[np.ndarray, ...]:
        latched = context.get_discrete_state(self._state_index).value().reshape(self._r, -1)
        robots = self._robot_port.Eval(context).reshape(self._r, 5)
        agents = (
            self._agent_port.Eval(context).reshape(-1, 5)
            if self._agent_port.HasValue(context)
            else np.zeros((0, 5))
        )
        targets = context.get_abstract_parameter(self._targets_index).get_value()
        xy = robots[:, :2]
        static, moving = clearance_parts(
            xy, self._radius, *self._static, agents, self._cfg.pedestrian_radius_m
        )
        clear = np.minimum(static, moving)
        wp = advance_waypoints(
            xy, targets.targets, latched[:, 1].astype(int), self._cfg.waypoint_tolerance_m
        )
        c = self._cfg
        outcome = classify(
            latched[:, 0].astype(int),
            xy,
            targets.goals,
            clear,
            context.get_time(),
            c.time_limit_s,
            c.goal_tolerance_m,
            c.collision_clearance_m,
        )
        return outcome, clear, wp, static, moving

    def _calc_events(self, context: Context, value: AbstractValue) -> None:
        value.set_value(self._evaluate(context))

    def _events_now(self, context: Context) -> tuple[np.ndarray, ...]:
        return self._events.Eval(context)

    def Update(self, context: Context, discrete_state: DiscreteValues) -> None:
        latched = context.get_discrete_state(self._state_index).value().reshape(self._r, -1)
        outcome, _, wp = self._events_now(context)[:3]
        t = np.where(
            (latched[:, 0] == Outcome.RUNNING) & (outcome != Outcome.RUNNING),
            context.get_time(),
            latched[:, 2],
        )
        discrete_state.set_value(self._state_index, np.column_stack([outcome, wp, t]).ravel())

    def CalcOutcome(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(self._events_now(context)[0].astype(float))

    def CalcClearance(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(self._events_now(context)[1])

    def CalcTarget(self, context: Context, output: BasicVector) -> None:
        wp = self._events_now(context)[2]
        targets = context.get_abstract_parameter(self._targets_index).get_value().targets
        output.SetFromVector(np.concatenate([targets[i][wp[i]] for i in range(self._r)]))
