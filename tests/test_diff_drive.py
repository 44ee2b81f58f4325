"""Robot motion respects its limits and has no lateral slip."""

import numpy as np
import pytest
from crowdsteer.systems.diff_drive import DiffDriveBase, diff_drive_step
from pydrake.systems.analysis import Simulator

from crowdsteer.world.robots import RobotLimits, get_profile

LIM = RobotLimits(0.0, 1.0, 0.4)


def test_velocity_and_acceleration_limits():
    s = np.zeros(5)
    s = diff_drive_step(s, np.array([5.0, 3.0]), LIM, 1.0, 2.0, 0.1)
    assert s[3] == pytest.approx(0.1)  # 1 m/s^2 for 0.1 s
    assert s[4] == pytest.approx(0.2)  # 2 rad/s^2 for 0.1 s
    for _ in range(50):
        s = diff_drive_step(s, np.array([5.0, 3.0]), LIM, 1.0, 2.0, 0.1)
    assert s[3] == pytest.approx(1.0) and s[4] == pytest.approx(0.4)
    s = diff_drive_step(s, np.array([-1.0, -9.0]), LIM, 1.0, 2.0, 0.1)
    assert s[3] == pytest.approx(0.9)  # reverse is clipped to v_min = 0, decelerating at 1 m/s^2


def test_no_lateral_slip_and_exact_arc():
    s = np.array([0.0, 0.0, 0.0, 0.5, 0.4])
    traj = [s]
    for _ in range(40):
        s = diff_drive_step(s, np.array([0.5, 0.4]), LIM, 1.0, 2.0, 0.1, substeps=1)
        traj.append(s)
    traj = np.array(traj)
    # Constant (v, w) from rest pose: a circle of radius v / w = 1.25 m centred at (0, 1.25).
    r = np.hypot(traj[:, 0], traj[:, 1] - 1.25)
    np.testing.assert_allclose(r, 1.25, atol=1e-9)
    # Lateral velocity in the body frame is zero: displacement is along the mean heading.
    d = np.diff(traj[:, :2], axis=0)
    mid = traj[:-1, 2] + 0.5 * np.diff(np.unwrap(traj[:, 2]))
    lateral = -np.sin(mid) * d[:, 0] + np.cos(mid) * d[:, 1]
    np.testing.assert_allclose(lateral, 0.0, atol=1e-9)


def test_nan_command_stops():
    s = diff_drive_step(
        np.array([0, 0, 0, 0.5, 0.0]), np.array([np.nan, np.inf]), LIM, 1.0, 2.0, 0.1
    )
    assert s[3] == pytest.approx(0.4) and s[4] == 0.0


def test_system_integrates_commands():
    dut = DiffDriveBase(get_profile("turtlebot2"), LIM, 0.1)
    sim = Simulator(dut)
    ctx = sim.get_mutable_context()
    dut.set_state(ctx, 1.0, 2.0, 0.0)
    dut.GetInputPort("command").FixValue(ctx, [1.0, 0.0])
    sim.AdvanceTo(3.0)
    # 30 updates of 4 substeps (h = 0.025 s). Ramp: v_k = 0.025 k for k = 1..40, each moving
    # v_k h, i.e. 0.025^2 * 820 = 0.5125 m; then 20 updates at 1 m/s: 2 m.
    pose = dut.GetOutputPort("pose").Eval(ctx)
    np.testing.assert_allclose(pose, [1.0 + 2.5125, 2.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(dut.GetOutputPort("velocity").Eval(ctx), [1.0, 0.0])
