"""One control step is one tick of every discrete system, however long the episode."""

from __future__ import annotations

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import LeafSystem

from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.world.builder import advance_one_step


class _TickCounter(LeafSystem):
    def __init__(self, dt: float):
        super().__init__()
        self._n = self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(dt, 0.0, self._tick)

    def _tick(self, context, state) -> None:
        state.set_value(self._n, context.get_discrete_state(self._n).value() + 1.0)


def _ticks_per_call(step, calls: int, dt: float = 0.1) -> np.ndarray:
    sim = Simulator(_TickCounter(dt))
    sim.Initialize()
    counts = []
    for _ in range(calls):
        step(sim, dt)
        counts.append(sim.get_context().get_discrete_state(0).value()[0])
    return np.diff(np.concatenate([[0.0], counts]))


def test_advance_one_step_runs_exactly_one_tick_per_call():
    ticks = _ticks_per_call(advance_one_step, 3000)
    assert np.all(ticks == 1.0), np.flatnonzero(ticks != 1.0)


def test_accumulated_time_target_does_drift_off_the_tick_grid():
    # The form advance_one_step replaces; if Drake ever makes it exact this test says so.
    def naive(sim, dt):
        sim.AdvanceTo(sim.get_context().get_time() + dt)

    assert np.any(_ticks_per_call(naive, 3000) != 1.0)


def test_core_time_stays_on_the_tick_grid():
    core = CrowdCore(EnvConfig(scenario="empty", depth=False))
    core.reset(0)
    for k in range(1, 201):
        core.step(np.array([[0.5, 0.0]]))
        if core.all_done:
            break
        assert round(core.ctx.get_time() / core.dt) == k
