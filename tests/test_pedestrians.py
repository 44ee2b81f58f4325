"""Simulated pedestrians reach their waypoints, keep apart, stand, and yield only if aware."""

import numpy as np
from crowdsteer.systems.pedestrians import (
    PedestrianPlan,
    Pedestrians,
    initial_state,
    pedestrian_step,
)
from pydrake.geometry import SceneGraph
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from crowdsteer.world.social_force import SocialForceParams

NO_WALLS = (np.zeros((0, 5)), np.zeros((0, 3)))
P = SocialForceParams()


def _plan(starts, routes, speed=1.3, aware=False, **kw):
    n = len(starts)
    routes = np.array(routes, float).reshape(n, -1, 2)
    return PedestrianPlan(
        np.array(starts, float),
        routes,
        np.full(n, routes.shape[1]),
        np.full(n, speed),
        np.full(n, aware),
        **kw,
    )


def _run(plan, seconds, walls=NO_WALLS, robots=np.zeros((0, 2))):
    s = initial_state(plan)
    out = [s]
    for k in range(int(seconds / 0.1)):
        s = pedestrian_step(s, plan, 0.1 * k, walls, robots, 0.1, P)
        out.append(s)
    return np.array(out)


def test_reaches_waypoints_in_order_at_walking_speed():
    plan = _plan([[0, 0]], [[[5, 0], [5, 5]]])
    traj = _run(plan, 12.0)
    assert np.linalg.norm(traj[-1, 0, :2] - [5, 5]) < 0.5
    assert traj[-1, 0, 5] == 2  # both waypoints done
    speeds = np.linalg.norm(traj[:, 0, 2:4], axis=1)
    assert speeds.max() <= 1.3 * P.max_speed_factor + 1e-9
    assert np.median(speeds[10:50]) > 1.1


def test_two_walkers_head_on_keep_apart():
    plan = _plan([[0, 0.05], [8, -0.05]], [[[8, 0.05]], [[0, -0.05]]])
    traj = _run(plan, 10.0)
    d = np.linalg.norm(traj[:, 0, :2] - traj[:, 1, :2], axis=1)
    assert d.min() > 2 * P.radius_m * 0.8
    assert np.linalg.norm(traj[-1, 0, :2] - [8, 0.05]) < 0.6  # and both still get there


def test_standing_people_stay_and_walls_hold():
    plan = _plan([[1, 0]], [[[1, 0]]], speed=0.0)
    plan.route_len[:] = 0
    traj = _run(plan, 5.0)
    np.testing.assert_allclose(traj[:, 0, :2], [[1, 0]] * len(traj))
    walls = (np.array([[3.0, 0.0, 0.0, 0.1, 3.0]]), np.zeros((0, 3)))
    walker = _plan([[0, 0]], [[[6, 0]]])
    traj = _run(walker, 8.0, walls)
    assert traj[:, 0, 0].max() < 2.9 - P.radius_m + 0.05  # never walks through the wall


def test_robot_aware_yields_robot_blind_does_not():
    robot = np.array([[3.0, 0.0]])
    blind = _run(_plan([[0, 0]], [[[6, 0]]], aware=False), 3.0, robots=robot)
    aware = _run(_plan([[0, 0]], [[[6, 0]]], aware=True), 3.0, robots=robot)
    d_blind = np.linalg.norm(blind[:, 0, :2] - robot, axis=1).min()
    d_aware = np.linalg.norm(aware[:, 0, :2] - robot, axis=1).min()
    assert d_blind < 0.1  # walks straight through where the robot is
    assert d_aware > 0.4


def test_pairs_stay_together():
    plan = _plan([[0, 0], [0, 0.7]], [[[10, 0]], [[10, 0.7]]], group=np.array([0, 0]))
    plan.speed[:] = [1.4, 1.0]
    traj = _run(plan, 6.0)
    d = np.linalg.norm(traj[:, 0, :2] - traj[:, 1, :2], axis=1)
    assert d.max() < 1.5


def test_system_state_lives_in_context():
    builder = DiagramBuilder()
    sg = builder.AddSystem(SceneGraph())
    dut = builder.AddSystem(Pedestrians(sg, 2, 1, NO_WALLS))
    builder.Connect(dut.GetOutputPort("geometry_pose"), sg.get_source_pose_port(dut.source_id))
    builder.ExportInput(dut.GetInputPort("robot_states"), "robots")
    diagram = builder.Build()
    sim = Simulator(diagram)
    ctx = sim.get_mutable_context()
    diagram.GetInputPort("robots").FixValue(ctx, np.array([50.0, 50, 0, 0, 0]))
    dut.set_plan(
        dut.GetMyMutableContextFromRoot(ctx), _plan([[0, 0], [0, 3]], [[[4, 0]], [[4, 3]]])
    )
    sim.AdvanceTo(2.0)
    agents = dut.GetOutputPort("agents").Eval(dut.GetMyContextFromRoot(ctx)).reshape(2, 5)
    assert np.all(agents[:, 0] > 1.5) and np.all(agents[:, 4] == 1.0)


def test_robot_aware_walkers_pass_a_robot_about_as_close_as_people_pass_each_other():
    """Dense-Ped's walkers made robot-aware against a robot driving straight at 0.5 m/s: the
    10th percentile of their closest approaches is near the recorded people's (0.70-0.80 m in
    the ETH/UCY files; measured 0.82 m for seeds 0-3) and few of them touch the robot. With the
    former robot interaction it was 0.54 m with a mode at contact."""
    from crowdsteer.evaluation.calibration import simulated_passing_distances

    d = simulated_passing_distances("dense-ped", range(4))
    assert len(d) >= 40
    assert 0.65 <= np.percentile(d, 10) <= 1.0
    assert np.mean(d < 0.45) < 0.04
