"""Collisions, goals, waypoints and timeouts, as pure functions and in the running diagram."""

import numpy as np

from crowdsteer.evaluation.episode import run_episode
from crowdsteer.world.builder import build_world
from crowdsteer.world.events import (
    Outcome,
    advance_waypoints,
    classify,
    clearance_parts,
)
from crowdsteer.world.scenario import load_scenario


def test_clearances_to_walls_people_and_robots():
    rects = np.array([[3.0, 0.0, 0.0, 0.1, 2.0]])
    agents = np.array([[0.0, 1.0, 0, 0, 1.0], [0.0, 0.3, 0, 0, 0.0]])  # second one absent
    xy = np.array([[0.0, 0.0], [0.0, -1.0]])
    static, moving = clearance_parts(
        xy, np.array([0.2, 0.2]), rects, np.zeros((0, 3)), agents, 0.25
    )
    # Robot 0: person 1 m away -> 1 - 0.2 - 0.25; robot 1 is 1 m away -> 0.6; wall 2.9 - 0.2.
    np.testing.assert_allclose(static, [2.7, 2.7])
    np.testing.assert_allclose(moving, [0.55, 0.6])
    alone = clearance_parts(xy[:1], np.array([0.2]), rects, np.zeros((0, 3)), agents[1:], 0.25)
    assert alone[1][0] == np.inf  # no walker present, no other robot


def test_monitor_alone_reports_the_clearance_and_its_two_parts():
    from crowdsteer.systems.episode_monitor import EpisodeMonitor, MonitorConfig

    rects = np.array([[3.0, 0.0, 0.0, 0.1, 2.0]])
    mon = EpisodeMonitor(2, 2, np.array([0.2, 0.2]), (rects, np.zeros((0, 3))),
                         MonitorConfig(60.0, 0.3, 0.5, 0.0, 0.25))  # fmt: skip
    ctx = mon.CreateDefaultContext()
    states = np.array([[0.0, 0.0, 0, 0, 0], [0.0, -1.0, 0, 0, 0]])
    mon.GetInputPort("robot_states").FixValue(ctx, states.ravel())
    agents = np.array([[0.0, 1.0, 0, 0, 1.0], [0.0, 0.3, 0, 0, 0.0]])
    mon.GetInputPort("agents").FixValue(ctx, agents.ravel())
    static = mon.GetOutputPort("static_clearance").Eval(ctx)
    moving = mon.GetOutputPort("moving_clearance").Eval(ctx)
    np.testing.assert_allclose(static, [2.7, 2.7])
    np.testing.assert_allclose(moving, [0.55, 0.6])
    np.testing.assert_allclose(mon.GetOutputPort("clearance").Eval(ctx), np.minimum(static, moving))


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
    from crowdsteer.evaluation.episode import make_controllers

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
    from crowdsteer.evaluation.episode import make_controllers

    sc = load_scenario("dense-ped", overrides={"time_limit_s": 5.0})
    world = build_world(sc, controllers=make_controllers("goal", sc), lidar=False, depth=False)
    a, b = run_episode(world, 3), run_episode(world, 3)
    np.testing.assert_array_equal(a.robot_states, b.robot_states)
    np.testing.assert_array_equal(a.agents, b.agents)
    c = run_episode(world, 4)
    assert not np.array_equal(a.agents, c.agents)


def test_circle_robots_meet_in_the_centre_in_the_full_diagram():
    """Four go-to-goal robots on the circle drive straight at the centre and collide with each
    other there, all four, at the same moment (robot-robot contact in the running diagram)."""
    from crowdsteer.evaluation.episode import simulate
    from crowdsteer.world.scenario import load_scenario

    _, res = simulate(load_scenario("circle"), seed=0, controller="goal", depth=False)
    assert res.robot_states.shape[1] == 4 and res.outcomes == ["collision"] * 4
    assert len(set(np.round(res.outcome_times_s, 6))) == 1
    end = res.robot_states[-1, :, :2]
    assert np.all(np.linalg.norm(end, axis=1) < 0.6)  # near the centre, not at their goals


def test_waypoints_switch_the_target_in_the_full_diagram(tmp_path):
    """A go-to-goal robot in an open room with a waypoint beside its straight line: it turns to
    the waypoint, passes within the waypoint tolerance, then reaches the goal."""
    from crowdsteer.evaluation.episode import simulate
    from crowdsteer.paths import scenarios_dir
    from crowdsteer.world.scenario import load_scenario

    text = (scenarios_dir() / "empty.yaml").read_text()
    text = text.replace("yaw: [-1.0, 1.0]}", "yaw: 0.0}").replace(
        "goal: {x: [3.0, 5.0], y: [-2.0, 2.0]}",
        "goal: {x: 4.0, y: 0.0}\n    waypoints: [[2.0, 1.5]]",
    )
    # worlds/open.sdf is found in the package data (the folder of the file has none)
    path = tmp_path / "wp.yaml"
    path.write_text(text)
    sc = load_scenario(path)
    _, res = simulate(sc, seed=0, controller="goal", lidar=False, depth=False)
    xy = res.robot_states[:, 0, :2]
    d_wp = np.linalg.norm(xy - [2.0, 1.5], axis=1)
    tol = sc.events.waypoint_tolerance_m
    assert res.outcomes == ["goal"]
    assert d_wp.min() <= tol + 0.05  # it went to the waypoint first
    assert xy[:, 1].max() > 1.0  # a straight line to the goal would keep y = 0
