"""Controller systems: the naive go-to-goal floor, and the gate that stops finished robots."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from crowdsteer.world.events import Outcome
from crowdsteer.world.geometry import wrap_angle
from crowdsteer.world.robots import RobotLimits


def go_to_goal(
    state: np.ndarray,
    target: np.ndarray,
    limits: RobotLimits,
    k_heading: float = 1.5,
    slow_radius_m: float = 1.0,
) -> np.ndarray:
    """(v, w) that turns toward ``target`` and drives at it, slowing inside ``slow_radius_m``.

    ``state`` is (x, y, yaw, v, w) in W. Ignores every obstacle: the floor the others must beat.
    """
    d = np.asarray(target, float) - state[:2]
    dist = float(np.hypot(*d))
    err = float(wrap_angle(np.arctan2(d[1], d[0]) - state[2]))
    w = float(np.clip(k_heading * err, -limits.w_max, limits.w_max))
    v = limits.v_max * max(np.cos(err), 0.0) ** 2 * min(1.0, dist / slow_radius_m)
    return np.array([float(np.clip(v, limits.v_min, limits.v_max)), w])


class GoToGoal(LeafSystem):
    """Inputs ``state`` (5) and ``target`` (2, W); output ``command`` (v, w)."""

    def __init__(self, limits: RobotLimits):
        super().__init__()
        self._limits = limits
        self._state = self.DeclareVectorInputPort("state", 5)
        self._target = self.DeclareVectorInputPort("target", 2)
        self.DeclareVectorOutputPort("command", 2, self.CalcCommand)

    def CalcCommand(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(
            go_to_goal(self._state.Eval(context), self._target.Eval(context), self._limits)
        )


class CommandGate(LeafSystem):
    """Passes ``command`` while robot ``index``'s ``outcome`` is RUNNING, else commands a stop."""

    def __init__(self, num_robots: int, index: int):
        super().__init__()
        self._index = index
        self._command = self.DeclareVectorInputPort("command", 2)
        self._outcome = self.DeclareVectorInputPort("outcome", num_robots)
        self.DeclareVectorOutputPort("command", 2, self.CalcCommand)

    def CalcCommand(self, context: Context, output: BasicVector) -> None:
        if int(self._outcome.Eval(context)[self._index]) == Outcome.RUNNING:
            output.SetFromVector(self._command.Eval(context))
        else:
            output.SetFromVector([0.0, 0.0])
