"""The batched world against the Drake Diagram: same episodes, same commands, same readings.

The thresholds are the batched-world issue's: lidar within 1 cm on >= 99.5% of beams, depth
(noise off) within 3 cm on >= 98% of pixels, robots and walkers equal to 1e-6 m, and the same
events at the same tick. What differs is named in crowdsteer/batched/shapes.py (the walker's
faceted head is a prism here) and model.py (the VTK image's half-pixel principal point).
"""

from __future__ import annotations

import numpy as np
import pytest

from crowdsteer.bench.parity import (
    BatchedSide,
    DiagramSide,
    event_parity,
    noiseless,
    state_parity,
    summarize,
)
from crowdsteer.world.kinematics import go_to_goal
from crowdsteer.world.robots import RobotLimits
from crowdsteer.world.scenario import load_scenario

# Walls and boxes (narrow-static), pillars, sharp turns and walkers round corners (occluded-ped:
# partial occlusion), walkers from contact to 5 m (dense-ped, narrow-ped), several robots
# (circle: 4, train-static: 2), generated scenes (val-*).
SCENES = ["narrow-static", "occluded-ped", "dense-ped", "narrow-ped", "circle", "train-static",
          "val-dense-1", "val-chicane-0", "val-occluded-2"]  # fmt: skip
STATES = 4


@pytest.fixture(scope="module")
def states() -> dict[str, list[dict]]:
    return {name: state_parity(name, STATES, 5000 + 97 * k)["rows"]
            for k, name in enumerate(SCENES)}  # fmt: skip


def test_enough_states_and_scenes(states):
    rows = [r for v in states.values() for r in v]
    assert len(rows) >= 30 and len(states) >= 8
    near = [d for r in rows for d in r["walkers_near"]]
    # The states hold walkers from arm's length to the camera's range.
    assert min(near) < 1.0 and max(near) > 4.0


def test_lidar_within_1cm(states):
    out = summarize([r for v in states.values() for r in v], [])
    assert out["lidar_within_1cm"] >= 0.995, out
    for name, rows in states.items():
        frac = sum(r["lidar_within"] for r in rows) / sum(r["lidar_beams"] for r in rows)
        assert frac >= 0.99, (name, frac)


def test_depth_within_3cm(states):
    out = summarize([r for v in states.values() for r in v], [])
    assert out["depth_within_3cm"] >= 0.98, out
    assert out["depth_worst_state"] >= 0.95, out


def test_robots_and_walkers_equal(states):
    out = summarize([r for v in states.values() for r in v], [])
    assert out["robot_err_max_m"] <= 1e-6 and out["walker_err_max_m"] <= 1e-6, out


@pytest.mark.parametrize("name", ["dense-ped", "val-dense-0"])
def test_thirty_seconds_of_crowd(name):
    # Every tick of 30 s: the robot drives at its goal, the walkers react; float64 throughout,
    # the same functions in both worlds, so the tolerance is 1e-6 m with room to spare.
    scenario = noiseless(load_scenario(name))
    dia, bat = DiagramSide(scenario, depth=False), BatchedSide(scenario)
    dia.reset(3)
    bat.reset([3])
    lim = RobotLimits(scenario.limits.v_min, scenario.limits.v_max, scenario.limits.w_max)
    worst = 0.0
    for _ in range(300):
        a, b = dia.read(False), bat.read(False)
        worst = max(worst, float(np.abs(a.walkers - b.walkers).max()))
        worst = max(worst, float(np.abs(a.states - b.states).max()))
        cmd = np.where((a.outcome == 0)[:, None], go_to_goal(a.states, a.targets, lim), 0.0)
        dia.step(cmd)
        bat.step(cmd)
    assert worst <= 1e-6


@pytest.mark.parametrize(
    ("name", "ticks"),
    [("narrow-static", 200), ("dense-ped", 200), ("circle", 100), ("val-chicane-0", 200)],
)
def test_scripted_episodes_have_the_same_events(name, ticks):
    out = event_parity(name, range(7000, 7020), "script", max_ticks=ticks)
    assert out["equal"] == out["episodes"] == 20, out


def test_dwa_episodes_have_the_same_events():
    # DWA costs ~25-40 ms a call: two short episodes here, twenty per scenario in the slow test.
    out = event_parity("dense-ped", range(7100, 7102), "dwa", max_ticks=70)
    assert out["equal"] == out["episodes"] == 2, out


@pytest.mark.slow
@pytest.mark.parametrize("name", SCENES)
def test_dwa_episodes_have_the_same_events_twenty_seeds(name):
    out = event_parity(name, range(7100, 7120), "dwa")
    assert out["equal"] == out["episodes"] == 20, out
