"""Collisions, goals, waypoints and timeouts, as pure functions and in the running diagram."""

import numpy as np

from crowdsteer.episode import run_episode
from crowdsteer.events import Outcome, advance_waypoints, classify, clearances
from crowdsteer.scenario import load_scenario
from crowdsteer.world import build_world


def test_clearances_to_walls_people_and_robots():
    rects = np.array([[3.0, 0.0, 0.0, 0.1, 2.0]])
    agents = np.array([[0.0, 1.0, 0, 0, 1.0], [0.0, 0.3, 0, 0, 0.0]])  # second one absent
    xy = np.array([[0.0, 0.0], [0.0, -1.0]])
    c = clearances(xy, np.array([0.2, 0.2]), rects, np.zeros((0, 3)), agents, 0.25)
    # Robot 0: person 1 m away -> 1 - 0.2 - 0.25; robot 1 is 1 m away -> 0.6; wall 2.9 - 0.2.
    np.testing.assert_allclose(c, [0.55, 0.6])


def test_classify_latches_and_prefers_collision():
    status = np.array([Outcome.RUNNING, Outcome.GOAL, Outcome.RUNNING, Outcome.RUNNING])
    xy = np.array([[0, 0], [5, 5], [1, 1], [3, 3]], float)
    goals = np.array([[0, 0.1], [9, 9], [1, 1.1], [9, 9]], float)
    clear = np.array([-0.01, -1.0, 0.5, 0.5])
    out = classify(status, xy, goals, clear, 10.0, 10.0, 0.3, 0.0)
    assert list(out) == [Outcome.COLLISION, Outcome.GOAL, Outcome.GOAL, Outcome.TIMEOUT]


def test_waypoints_advance_in_order():
    targets = [np.array([[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])]
    idx = advance_waypoints(np.array([[1.1, 0.0]]), targets, np.array([0]), 0.3)
    assert idx[0] == 1
    idx = advance_waypoints(np.array([[3.0, 0.0]]), targets, idx, 0.3)
    assert idx[0] == 1  # skipping ahead does not count the next waypoint
    idx = advance_waypoints(np.array([[2.0, 0.0]]), targets, np.array([2]), 0.3)
    assert idx[0] == 2  # never past the goal


def test_episodes_end_in_goal_collision_and_timeout():
    from crowdsteer.episode import make_controllers

    sc = load_scenario("empty")
    world = build_world(sc, controllers=make_controllers("goal", sc), lidar=False, depth=False)
    assert run_episode(world, 0).outcome == "goal"
    sc = load_scenario("static-obstacle")
    world = build_world(sc, controllers=make_controllers("goal", sc), lidar=False, depth=False)
    res = run_episode(world, 0)
    assert res.outcome == "collision" and res.min_clearance_m[0] <= 0.0
    assert 2.0 < res.path_length_m() < 3.0  # hit the box face at x = 2.7
    sc = load_scenario("empty", overrides={"time_limit_s": 1.0})
    world = build_world(sc, controllers=make_controllers("goal", sc), lidar=False, depth=False)
    res = run_episode(world, 0)
    assert res.outcome == "timeout" and res.steps == 10


def test_same_seed_same_trajectories():
    from crowdsteer.episode import make_controllers

    sc = load_scenario("dense-ped", overrides={"time_limit_s": 5.0})
    world = build_world(sc, controllers=make_controllers("goal", sc), lidar=False, depth=False)
    a, b = run_episode(world, 3), run_episode(world, 3)
    np.testing.assert_array_equal(a.robot_states, b.robot_states)
    np.testing.assert_array_equal(a.agents, b.agents)
    c = run_episode(world, 4)
    assert not np.array_equal(a.agents, c.agents)
