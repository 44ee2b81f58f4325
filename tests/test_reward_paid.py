"""The reward as the environment pays it, on real worlds, against values computed by hand.

Each test builds a small scene in the real open 16 m room (walls' inner faces at x, y = +-8 m),
drives the robot through ``CrowdCore.step`` - the path PPO and DAgger train on - and checks the
paid terms against the paper's definitions: r_g = 2.5 (d_prev - d) per step, +20 at the goal,
+10 at a waypoint (and the target moves on), r_c = -20 once the robot's centre is within 0.3 m
of an obstacle surface, r_osc = -0.1 |w| above 0.3 rad/s, r_safedist = -0.1 (0.8 - R_min) below
0.8 m.
"""

from __future__ import annotations

import numpy as np
import pytest

from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.world.crowd import CONTACT_RADIUS_M
from crowdsteer.world.reward import RewardConfig

WALL_X = 8.0  # inner face of the open room's east wall (sdf/worlds/make_worlds.py)


def _core(tmp_path, start, goal, waypoints=(), yaw=0.0, terminate=True, reward=None, extra=""):
    wp = f"    waypoints: {[list(p) for p in waypoints]}\n" if waypoints else ""
    text = (
        "name: paid\ndescription: reward test\nworld: worlds/open.sdf\ntime_limit_s: 30\n"
        "robots:\n  - profile: turtlebot2\n"
        f"    start: {{x: {start[0]}, y: {start[1]}, yaw: {yaw}}}\n"
        f"    goal: {{x: {goal[0]}, y: {goal[1]}}}\n{wp}{extra}"
    )
    path = tmp_path / "paid.yaml"
    path.write_text(text)
    reward = reward or RewardConfig()
    core = CrowdCore(EnvConfig(str(path), depth=False, reward=reward, terminate_on_r_c=terminate))
    core.reset(0)
    return core


def _step(core, v, w=0.0):
    before = core.robot_states.copy()
    _, rew, term, trunc, infos = core.step(np.array([[v, w]]))
    return before, core.robot_states.copy(), rew[0], term[0], infos[0]


def test_progress_pays_2_5_per_metre_toward_the_target(tmp_path):
    core = _core(tmp_path, (0.0, 0.0), (5.0, 0.0))
    for _ in range(12):  # past the acceleration ramp: 1 m/s is 0.1 m per step
        before, after, r, _, info = _step(core, 1.0)
    dx = after[0, 0] - before[0, 0]
    assert dx == pytest.approx(0.1, abs=1e-6)
    assert info["reward_terms"]["r_g"] == pytest.approx(2.5 * 0.1, abs=1e-5)
    assert r == pytest.approx(2.5 * 0.1, abs=1e-5)  # nothing else is paid in open space
    # Driving away from the goal costs the same rate.
    core = _core(tmp_path, (0.0, 0.0), (-5.0, 0.0))
    for _ in range(12):
        _, _, r, _, info = _step(core, 1.0)
    assert info["reward_terms"]["r_g"] == pytest.approx(-0.25, abs=1e-5)


def test_reaching_the_goal_pays_20_and_ends_the_episode(tmp_path):
    core = _core(tmp_path, (0.0, 0.0), (1.0, 0.0))
    paid = []
    for _ in range(30):
        _, after, r, term, info = _step(core, 1.0)
        paid.append(info["reward_terms"]["r_g"])
        if term:
            break
    assert term and info["outcome"] == "goal"
    assert np.linalg.norm(after[0, :2] - [1.0, 0.0]) < 0.3  # the scenario's goal tolerance
    assert paid[-1] == 20.0
    assert all(p < 1.0 for p in paid[:-1])  # progress steps before it pay a fraction of 20


def test_crossing_a_waypoint_pays_10_and_switches_the_target(tmp_path):
    core = _core(tmp_path, (0.0, 0.0), (4.0, 0.0), waypoints=[(1.5, 0.0)])
    assert np.allclose(core.raw_readings[1][0], [1.5, 0.0])
    paid = []
    for _ in range(40):
        _, after, r, term, info = _step(core, 1.0)
        paid.append(info["reward_terms"]["r_g"])
        if paid[-1] == 10.0:
            break
    assert paid[-1] == 10.0 and not term
    assert np.linalg.norm(after[0, :2] - [1.5, 0.0]) < 0.5  # the waypoint tolerance
    assert np.allclose(core.raw_readings[1][0], [4.0, 0.0])  # now heading for the goal
    _, after2, _, _, info = _step(core, 1.0)
    # Progress is now measured toward the goal.
    gained = np.linalg.norm(after[0, :2] - [4, 0]) - np.linalg.norm(after2[0, :2] - [4, 0])
    assert info["reward_terms"]["r_g"] == pytest.approx(2.5 * gained, abs=1e-6)
    assert paid.count(10.0) == 1


def test_collision_term_fires_at_the_papers_0_3_m(tmp_path):
    core = _core(tmp_path, (6.8, 0.0), (6.8, 5.0))  # facing the east wall, goal elsewhere
    fired_at = None
    for _ in range(60):
        _, after, r, term, info = _step(core, 0.3)
        gap = WALL_X - after[0, 0]  # robot centre to the wall surface
        rc = info["reward_terms"]["r_c"]
        assert rc == (-20.0 if gap < 0.3 else 0.0), (gap, rc)
        if rc:
            fired_at = gap
            break
    assert fired_at is not None and 0.27 < fired_at < 0.3
    assert term and info["outcome"] == "collision"


def _first_r_c(core, target_x: float) -> float:
    """Drive +x at 0.3 m/s; the centre's distance (m) to ``target_x`` when r_c first fires."""
    for _ in range(80):
        _, after, _, term, info = _step(core, 0.3)
        if info["reward_terms"]["r_c"]:
            assert term and info["reward_terms"]["r_c"] == -20.0
            return target_x - after[0, 0]
    raise AssertionError("r_c never fired")


def test_a_static_r_c_distance_applies_to_walls_only(tmp_path):
    # collision_dist_static_m: walls fire at 0.2 m, walkers (standing one here) still at 0.3 m.
    cfg = RewardConfig(collision_dist_static_m=0.2)
    wall = _first_r_c(_core(tmp_path, (6.8, 0.0), (6.8, 5.0), reward=cfg), WALL_X)
    assert 0.17 < wall < 0.2
    person = "pedestrians:\n  - {count: 1, behaviour: stand, spawn: {x: 3.0, y: 0.0}}\n"
    core = _core(tmp_path, (1.5, 0.0), (1.5, 5.0), reward=cfg, extra=person)
    surface = 3.0 - CONTACT_RADIUS_M  # the walker's contact disc
    assert 0.27 < _first_r_c(core, surface) < 0.3


def test_oscillation_term_is_minus_0_1_w_above_0_3(tmp_path):
    core = _core(tmp_path, (0.0, 0.0), (5.0, 0.0))
    assert _step(core, 0.0, 0.4)[4]["reward_terms"]["r_osc"] == pytest.approx(-0.04)
    assert _step(core, 0.0, -0.35)[4]["reward_terms"]["r_osc"] == pytest.approx(-0.035)
    assert _step(core, 0.0, 0.25)[4]["reward_terms"]["r_osc"] == 0.0


def test_safedist_term_from_the_nearest_lidar_return(tmp_path):
    # Facing north 0.5 m from the east wall: the nearest return is the wall, 0.5 m to the right.
    core = _core(tmp_path, (7.5, 0.0), (7.5, 5.0), yaw=np.pi / 2)
    _, after, _, _, info = _step(core, 0.0)
    r_min = float(np.min(core.raw_readings[2][0]))
    assert r_min == pytest.approx(0.5, abs=0.01)
    assert info["reward_terms"]["r_safedist"] == pytest.approx(-0.1 * (0.8 - r_min), abs=1e-9)
    # Out in the open nothing is within 0.8 m: no penalty.
    core = _core(tmp_path, (0.0, 0.0), (5.0, 0.0))
    assert _step(core, 0.0)[4]["reward_terms"]["r_safedist"] == 0.0
