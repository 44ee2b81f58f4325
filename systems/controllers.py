"""Controller systems: the naive go-to-goal floor, and the gate that stops finished robots."""

from __future__ import annotations

from pydrake.systems.framework import BasicVector, Context, LeafSystem

from crowdsteer.world.events import Outcome
from crowdsteer.world.kinematics import go_to_goal  # noqa: F401 (re-exported)
from crowdsteer.world.robots import RobotLimits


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
