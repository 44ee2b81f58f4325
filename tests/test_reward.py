"""Each reward term against hand-computed values."""

import numpy as np
import pytest

from crowdsteer.world.reward import (
    RewardConfig,
    collision_term,
    goal_term,
    oscillation_term,
    reward_terms,
    safedist_term,
)

CFG = RewardConfig()
G = np.array([5.0, 0.0])


def test_goal_term_progress_waypoint_goal():
    # Moving from 5 m to 4.6 m from the goal: 2.5 * 0.4 = 1.0.
    assert goal_term(np.array([0.0, 0.0]), np.array([0.4, 0.0]), G, None, CFG) == pytest.approx(1.0)
    # Moving away is negative progress.
    assert goal_term(np.array([0.4, 0.0]), np.array([0.0, 0.0]), G, None, CFG) == pytest.approx(
        -1.0
    )
    wp = np.array([2.0, 0.0])
    assert goal_term(np.array([1.9, 0.0]), np.array([1.95, 0.0]), G, wp, CFG) == 10.0
    assert goal_term(np.array([4.8, 0.0]), np.array([4.95, 0.0]), G, wp, CFG) == 20.0


def test_collision_oscillation_safedist():
    assert collision_term(0.29, CFG) == -20.0 and collision_term(0.31, CFG) == 0.0
    assert collision_term(1.0, CFG, static_dist_m=0.29) == -20.0  # one 0.3 m for everything
    split = RewardConfig(collision_dist_static_m=0.2)
    assert collision_term(1.0, split, static_dist_m=0.25) == 0.0
    assert collision_term(1.0, split, static_dist_m=0.19) == -20.0
    assert collision_term(0.29, split, static_dist_m=5.0) == -20.0
    assert oscillation_term(0.3, CFG) == 0.0
    assert oscillation_term(-0.4, CFG) == pytest.approx(-0.04)
    assert oscillation_term(0.4, RewardConfig(use_osc=False)) == 0.0
    assert safedist_term(0.5, CFG) == pytest.approx(-0.1 * 0.3)
    assert safedist_term(2.0, CFG) == 0.0


def test_terms_are_named_and_sum():
    t = reward_terms(np.zeros(2), np.array([0.4, 0.0]), G, None, 0.2, 0.4, 0.5, CFG)
    assert set(t) == {"r_g", "r_c", "r_osc", "r_safedist"}
    assert sum(t.values()) == pytest.approx(1.0 - 20.0 - 0.04 - 0.03)
