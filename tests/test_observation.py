"""Observation normalization: bounded, finite, oriented as documented."""

from __future__ import annotations

import numpy as np

from crowdsteer.world.observation import (
    FrameStack,
    goal_in_robot_frame,
    normalize_depth,
    normalize_goal,
    normalize_lidar,
    normalize_velocity,
)
from crowdsteer.world.robots import RobotLimits


def test_lidar_faulty_beams_read_as_max_range():
    r = np.array([0.0, 2.0, 4.0, 9.0, np.nan, np.inf, -np.inf, -1.0])
    out = normalize_lidar(r, 4.0)
    np.testing.assert_allclose(out, [0.0, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    assert out.dtype == np.float32


def test_depth_is_bounded_and_quantized():
    d = np.array([[0.5, 1.4, 3.2, 5.0, 7.0, np.nan, np.inf, -np.inf]], np.float32)
    out = normalize_depth(d, 1.4, 5.0)
    assert np.all((out >= 0) & (out <= 1)) and np.all(np.isfinite(out))
    np.testing.assert_allclose(out[0, [0, 1, 3, 4, 5, 6]], [0, 0, 1, 1, 1, 1])
    assert out[0, 7] == 1.0  # every non-finite pixel reads as far, -inf included
    np.testing.assert_allclose(out * 255, np.round(out * 255), atol=1e-4)


def test_goal_in_robot_frame_rotates_into_body_axes():
    # Robot at (1, 1) facing +y: a target at (1, 3) is 2 m straight ahead; (0, 1) is 1 m left.
    state = np.array([1.0, 1.0, np.pi / 2, 0, 0])
    np.testing.assert_allclose(goal_in_robot_frame(state, [1.0, 3.0]), [2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(goal_in_robot_frame(state, [0.0, 1.0]), [0.0, 1.0], atol=1e-12)
    g = normalize_goal(np.array([100.0, np.nan]))
    assert np.all(np.isfinite(g)) and g[0] == 4.0


def test_velocity_normalized_by_limits():
    out = normalize_velocity(np.array([0, 0, 0, 0.5, -0.2]), RobotLimits(0.0, 1.0, 0.4))
    np.testing.assert_allclose(out, [0.5, -0.5])


def test_frame_stack_oldest_first_and_reset_fills():
    fs = FrameStack((2,))
    fs.reset(np.array([1.0, 1.0]))
    np.testing.assert_allclose(fs.value, [[1, 1], [1, 1], [1, 1]])
    fs.push(np.array([2.0, 2.0]))
    out = fs.push(np.array([3.0, 3.0]))
    np.testing.assert_allclose(out, [[1, 1], [2, 2], [3, 3]])
