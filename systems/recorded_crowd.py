"""Replay of a recorded crowd (ETH/UCY format) as a SceneGraph geometry source.

Positions are a function of time: the recording at ``t_record = t + time_offset_s``, rotated by
``yaw`` and shifted by ``offset`` into the world. Pedestrians appear and leave as recorded; a slot
with nobody in it is parked far outside the scene.
"""

from __future__ import annotations

import numpy as np
from crowdsteer.systems.pedestrian_body import register_pedestrian_bodies, write_poses
from pydrake.common.value import AbstractValue
from pydrake.geometry import FramePoseVector, SceneGraph
from pydrake.systems.framework import BasicVector, Context, LeafSystem, ValueProducer

from crowdsteer.world.crowd import AGENT_SIZE, parked_positions
from crowdsteer.world.trajectories import RecordedCrowdData


class RecordedCrowd(LeafSystem):
    """Recorded pedestrians. Outputs ``geometry_pose`` and ``agents`` (slots x AGENT_SIZE).

    Numeric parameter (in the Context): [time_offset_s, offset_x_m, offset_y_m, yaw_rad].
    """

    def __init__(self, scene_graph: SceneGraph, data: RecordedCrowdData):
        super().__init__()
        self._data = data
        self._n = data.num_slots
        self._source_id = scene_graph.RegisterSource("recorded_crowd")
        self._frames = register_pedestrian_bodies(scene_graph, self._source_id, self._n, "rec")
        self._parked = parked_positions(self._n)
        self._param_index = self.DeclareNumericParameter(BasicVector(np.zeros(4)))
        deps = {self.time_ticket(), self.all_parameters_ticket()}
        # Both outputs read one sample of the recording per context.
        self._sample = self.DeclareCacheEntry(
            "sample",
            ValueProducer(
                allocate=lambda: AbstractValue.Make((None, None, None)),
                calc=lambda ctx, v: v.set_value(self._compute(ctx)),
            ),
            deps,
        )
        self.DeclareAbstractOutputPort(
            "geometry_pose",
            lambda: AbstractValue.Make(FramePoseVector()),
            self.CalcFramePoses,
            prerequisites_of_calc=deps,
        )
        self.DeclareVectorOutputPort(
            "agents", self._n * AGENT_SIZE, self.CalcAgents, prerequisites_of_calc=deps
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

    @property
    def data(self) -> RecordedCrowdData:
        return self._data

    def set_placement(
        self, context: Context, time_offset_s: float, offset_xy: tuple[float, float], yaw: float
    ) -> None:
        context.get_mutable_numeric_parameter(self._param_index).SetFromVector(
            [time_offset_s, offset_xy[0], offset_xy[1], yaw]
        )

    def agents_at(self, context: Context) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World positions (S, 2), velocities (S, 2) and presence (S,) at the context's time."""
        return self._sample.Eval(context)

    def _compute(self, context: Context) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t0, ox, oy, yaw = context.get_numeric_parameter(self._param_index).get_value()
        return self.placed_sample(context.get_time() + t0, (ox, oy), yaw)

    def placed_sample(
        self, t_rec: float, offset_xy, yaw: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World positions, velocities and presence at recording time ``t_rec`` (s) for a
        placement (offset (m), yaw (rad)); absent slots at their parking spots."""
        pos, vel, present = self._data.sample(t_rec)
        ox, oy = offset_xy
        c, s = np.cos(yaw), np.sin(yaw)
        R = np.array([[c, -s], [s, c]])
        pos = pos @ R.T + np.array([ox, oy])
        vel = vel @ R.T
        pos[~present] = self._parked[~present]
        vel[~present] = 0.0
        return pos, vel, present

    def CalcFramePoses(self, context: Context, output: AbstractValue) -> None:
        pos, vel, _ = self.agents_at(context)
        heading = np.arctan2(vel[:, 1], vel[:, 0])
        write_poses(output.get_mutable_value(), self._frames, pos, heading)

    def CalcAgents(self, context: Context, output: BasicVector) -> None:
        pos, vel, present = self.agents_at(context)
        output.SetFromVector(np.column_stack([pos, vel, present.astype(float)]).ravel())
