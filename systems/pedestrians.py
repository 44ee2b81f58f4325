"""Simulated pedestrians: waypoint following with social forces, as a SceneGraph geometry source.

The per-episode plan (routes, speeds, behaviours) is an abstract parameter and the motion
(x, y, vx, vy, heading, waypoint index per pedestrian) is discrete state, both in the Context, so a
diagram is built once per scene and each episode only sets its Context.
"""

from __future__ import annotations

import time

import numpy as np
from crowdsteer.systems.pedestrian_body import register_pedestrian_bodies, write_poses
from pydrake.common.value import AbstractValue
from pydrake.geometry import FramePoseVector, SceneGraph
from pydrake.systems.framework import BasicVector, Context, DiscreteValues, LeafSystem

from crowdsteer.world.crowd import (  # noqa: F401 (re-exported: the crowd's names)
    AGENT_SIZE,
    END_LOOP,
    END_STOP,
    PED_STATE,
    PedestrianPlan,
    initial_state,
    parked_plan,
    pedestrian_step,
)
from crowdsteer.world.crowd_kernel import load_kernel, pedestrian_step_compiled
from crowdsteer.world.social_force import SocialForceParams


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
        self.params = params  # the social-force parameters (calibration sets them)
        self._dt = dt
        if count:
            load_kernel()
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

    @property
    def walls(self) -> tuple[np.ndarray, np.ndarray]:
        """The static shapes (rects, circles) the walkers avoid."""
        return self._walls

    def Update(self, context: Context, discrete_state: DiscreteValues) -> None:
        if self._n == 0:
            return
        t0 = time.perf_counter()
        plan = context.get_abstract_parameter(self._plan_index).get_value()
        robots = self._robot_port.Eval(context).reshape(-1, 5)[:, :2]
        new = pedestrian_step_compiled(
            self.states(context),
            plan,
            context.get_time(),
            self._walls,
            robots,
            self._dt,
            self.params,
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
