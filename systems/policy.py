"""A trained policy as a Drake controller: sensor readings in, (v, w) out.

Drop a CrowdSteer policy into any diagram::

    from crowdsteer.learn.checkpoint import load_policy
    from crowdsteer.systems.policy import PolicyController
    ctrl = builder.AddSystem(PolicyController(load_policy("models/crowdsteer-cpu.pt"), limits))
    # inputs: state (x, y, yaw, v, w; W), target (x, y; W), ranges (m), depth (rows x cols, m)
    # output: command (v m/s, w rad/s)

The frame stacks (the last ``model.frames`` lidar scans and depth images, normalized; the paper's
three) live in the Context
as discrete state, updated once per control period; the command at time t uses the stack whose
newest frame is the reading at t, exactly like the training environment's observations.
"""

from __future__ import annotations

import numpy as np
import torch
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import (
    BasicVector,
    Context,
    DiscreteValues,
    LeafSystem,
    ValueProducer,
)

from crowdsteer.world.observation import (
    FRAMES,
    goal_in_robot_frame,
    normalize_depth,
    normalize_goal,
    normalize_lidar,
    normalize_velocity,
)
from crowdsteer.world.robots import RobotLimits


class PolicyController(LeafSystem):
    """Runs ``model`` (an ``ActorCritic``) on the observation; its mean action is the command.

    Non-finite readings are normalized away (see crowdsteer/world/observation.py) and the command is
    clipped to ``limits``, so faulty sensors can never produce a command outside the robot's range.
    """

    def __init__(
        self,
        model,
        limits: RobotLimits,
        dt: float = 0.1,
        lidar_max_range_m: float = 4.0,
        depth_range_m: tuple[float, float] = (1.4, 5.0),
    ):
        super().__init__()
        self._model = model.eval()
        self._limits = limits
        self._max_range = lidar_max_range_m
        self._near, self._far = depth_range_m
        spec = model.spec
        self._state = self.DeclareVectorInputPort("state", 5)
        self._target = self.DeclareVectorInputPort("target", 2)
        beams = model.num_beams if spec.lidar else 0
        rows, cols = model.depth_shape if spec.depth else (0, 0)
        self._beams, self._rows, self._cols = beams, rows, cols
        self._ranges = self.DeclareVectorInputPort("ranges", beams) if spec.lidar else None
        self._depth = (
            self.DeclareAbstractInputPort(
                "depth", AbstractValue.Make(np.zeros((rows, cols), np.float32))
            )
            if spec.depth
            else None
        )
        self._n = n = getattr(model, "frames", FRAMES)
        size = 1 + n * (beams + rows * cols)  # [filled flag, lidar stack, depth stack]
        self._stack = self.DeclareDiscreteState(size)
        # The command and the periodic stack update both need this step's normalized frames:
        # one evaluation per context (the depth image alone is 18,000 pixels).
        self._frames = self.DeclareCacheEntry(
            "frames",
            ValueProducer(
                allocate=lambda: AbstractValue.Make((None, None)),
                calc=lambda ctx, v: v.set_value(self._compute_frames(ctx)),
            ),
            {self.all_sources_ticket()},
        )
        self.DeclarePeriodicDiscreteUpdateEvent(dt, 0.0, self._update)
        self.DeclareVectorOutputPort("command", 2, self.CalcCommand)

    def reset(self, context: Context, episode=None) -> None:
        """Forget the frame stacks (called by World.reset at each episode start)."""
        context.get_mutable_discrete_state(self._stack).SetZero()

    def _frames_now(self, context: Context) -> tuple[np.ndarray | None, np.ndarray | None]:
        """The stacks with the current readings as newest frame (oldest first), cached."""
        return self._frames.Eval(context)

    def _compute_frames(self, context: Context) -> tuple[np.ndarray | None, np.ndarray | None]:
        x = context.get_discrete_state(self._stack).value()
        filled = x[0] > 0.5
        b, px, n = self._beams, self._rows * self._cols, self._n
        lid = dep = None
        if self._ranges is not None:
            cur = normalize_lidar(self._ranges.Eval(context), self._max_range)
            old = x[1 : 1 + n * b].reshape(n, b)
            lid = np.vstack([old[1:], cur[None]]) if filled else np.repeat(cur[None], n, 0)
        if self._depth is not None:
            img = np.asarray(self._depth.Eval(context)).reshape(self._rows, self._cols)
            cur = normalize_depth(img, self._near, self._far)
            off = 1 + n * b
            old = x[off : off + n * px].reshape(n, self._rows, self._cols)
            dep = np.concatenate([old[1:], cur[None]]) if filled else np.repeat(cur[None], n, 0)
        return lid, dep

    def _update(self, context: Context, discrete_state: DiscreteValues) -> None:
        lid, dep = self._frames_now(context)
        parts = [np.ones(1)]
        if lid is not None:
            parts.append(lid.ravel())
        if dep is not None:
            parts.append(dep.ravel())
        discrete_state.set_value(self._stack, np.concatenate(parts))

    def observation(self, context: Context) -> dict[str, np.ndarray]:
        """The policy observation at this context (same layout as the training environment's)."""
        state = self._state.Eval(context)
        lid, dep = self._frames_now(context)
        obs = {
            "goal": normalize_goal(goal_in_robot_frame(state, self._target.Eval(context))),
            "velocity": normalize_velocity(state, self._limits),
        }
        if lid is not None:
            obs["lidar"] = lid.astype(np.float32)
        if dep is not None:
            obs["depth"] = dep.astype(np.float32)
        return obs

    def CalcCommand(self, context: Context, output: BasicVector) -> None:
        obs = self.observation(context)
        with torch.no_grad():
            x = {k: torch.from_numpy(np.ascontiguousarray(v))[None] for k, v in obs.items()}
            a = self._model(x)[0].numpy().astype(float)
        lim = self._limits
        a = np.where(np.isfinite(a), a, 0.0)
        output.SetFromVector(
            [np.clip(a[0], lim.v_min, lim.v_max), np.clip(a[1], -lim.w_max, lim.w_max)]
        )
