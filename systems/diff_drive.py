"""Differential-drive robot: a MultibodyPlant model from SDFormat moved by a kinematic base.

The plant holds each robot's links and geometry on a PlanarJoint (x, y, yaw). A wheeled base on
flat ground does not slip sideways, so the motion is the unicycle model: ``DiffDriveBase`` keeps
(x, y, yaw, v, w) in its discrete state, ramps the measured velocity toward the commanded one
within the profile's acceleration limits, and integrates the exact arc. Its ``positions`` output
drives the plant's generalized positions through ``MultibodyPositionToGeometryPose``, so
SceneGraph, the depth camera and Meshcat see the SDF geometry where the base says it is.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex, PlanarJoint, RigidBody
from pydrake.systems.framework import BasicVector, Context, DiscreteValues, LeafSystem

from crowdsteer.paths import sdf_dir
from crowdsteer.world.kinematics import STATE_SIZE, diff_drive_step  # noqa: F401 (re-exported)
from crowdsteer.world.robots import RobotLimits, RobotProfile


class DiffDriveBase(LeafSystem):
    """Kinematic differential-drive base.

    Input ``command``: (v m/s, w rad/s). Outputs ``pose`` (x, y, yaw in W), ``velocity``
    (measured v, w), ``state`` (x, y, yaw, v, w) and ``positions`` (the PlanarJoint's q).
    Discrete state (x, y, yaw, v, w) updated every ``dt`` s. Outputs depend on the state only,
    so fixing the command never invalidates the sensors downstream.
    """

    def __init__(self, profile: RobotProfile, limits: RobotLimits, dt: float = 0.1):
        super().__init__()
        self._profile = profile
        self._limits = limits
        self._dt = dt
        self._command_port = self.DeclareVectorInputPort("command", 2)
        self._state_index = self.DeclareDiscreteState(STATE_SIZE)
        self.DeclarePeriodicDiscreteUpdateEvent(dt, 0.0, self.Update)
        deps = {self.xd_ticket()}
        self.DeclareVectorOutputPort("pose", 3, self.CalcPose, prerequisites_of_calc=deps)
        self.DeclareVectorOutputPort("velocity", 2, self.CalcVelocity, prerequisites_of_calc=deps)
        self.DeclareVectorOutputPort("positions", 3, self.CalcPose, prerequisites_of_calc=deps)
        self.DeclareVectorOutputPort(
            "state", STATE_SIZE, self.CalcState, prerequisites_of_calc=deps
        )

    @property
    def profile(self) -> RobotProfile:
        return self._profile

    @property
    def limits(self) -> RobotLimits:
        return self._limits

    def set_state(self, context: Context, x: float, y: float, yaw: float) -> None:
        """Place the robot at rest at (x, y, yaw)."""
        context.SetDiscreteState(self._state_index, [x, y, yaw, 0.0, 0.0])

    def get_state(self, context: Context) -> np.ndarray:
        return context.get_discrete_state(self._state_index).value().copy()

    def Update(self, context: Context, discrete_state: DiscreteValues) -> None:
        state = context.get_discrete_state(self._state_index).value()
        command = self._command_port.Eval(context)
        p = self._profile
        new = diff_drive_step(
            state, command, self._limits, p.max_accel_m_s2, p.max_alpha_rad_s2, self._dt
        )
        discrete_state.set_value(self._state_index, new)

    def CalcPose(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(context.get_discrete_state(self._state_index).value()[:3])

    def CalcState(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(context.get_discrete_state(self._state_index).value())

    def CalcVelocity(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(context.get_discrete_state(self._state_index).value()[3:])


def add_robot_model(
    plant: MultibodyPlant, profile: RobotProfile, name: str
) -> tuple[ModelInstanceIndex, RigidBody, PlanarJoint]:
    """Parse the profile's SDF into ``plant`` as model ``name`` on a world PlanarJoint."""
    sdf = sdf_dir() / "robots" / profile.sdf
    parser = Parser(plant, name)
    (instance,) = parser.AddModels(file_name=str(sdf))
    body = plant.GetBodyByName("base_link", instance)
    joint = plant.AddJoint(
        PlanarJoint(f"{name}_planar", plant.world_frame(), body.body_frame(), [0.0, 0.0, 0.0])
    )
    return instance, body, joint
