"""Episode metrics against hand-computed values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from crowdsteer.evaluation.metrics import (
    aggregate,
    cumulative_heading_change,
    episode_metrics,
    freezing_time,
    mean_jerk,
    oscillations,
    path_irregularity,
    sign_test_p,
    spl,
    stuck_step,
    wilson_interval,
)


def straight(n: int, v: float = 0.5, dt: float = 0.1) -> np.ndarray:
    t = np.arange(n + 1) * dt
    return np.column_stack([v * t, np.zeros_like(t), np.zeros_like(t), np.full_like(t, v),
                            np.zeros_like(t)])  # fmt: skip


def test_straight_success_episode():
    s = straight(40)  # 4 s at 0.5 m/s -> 2 m
    m = episode_metrics(s, np.zeros((41, 0, 5)), "goal", 4.0, 0.1, np.array([2.0, 0.0]), 2.0)
    assert m["path_length_m"] == pytest.approx(2.0)
    assert m["time_s"] == pytest.approx(4.0)
    assert m["avg_velocity_m_s"] == pytest.approx(0.5)
    assert m["spl"] == pytest.approx(1.0)
    assert m["oscillations"] == 0 and m["freezing_time_s"] == 0
    assert math.isnan(m["min_ped_distance_m"])  # no pedestrians


def test_oscillation_count_needs_sign_flip_above_threshold():
    w = np.array([0.2, -0.2, 0.2, 0.05, -0.05, -0.3, 0.3])
    # significant samples 0.2, -0.2, 0.2, -0.3, 0.3 -> 4 reversals; the 0.05 jitter is ignored
    assert oscillations(w) == 4
    # An acceleration-limited reversal passes through small values and still counts once.
    assert oscillations(np.array([0.3, 0.1, 0.0, -0.05, -0.2, -0.3])) == 1
    assert oscillations(np.array([0.05, -0.05, 0.08, -0.09])) == 0


def test_oscillations_from_heading_in_an_episode():
    dt = 0.1
    yaw = np.cumsum(np.r_[0.0, np.repeat([0.03, -0.03, 0.03], 5)])  # +-0.3 rad/s, 2 reversals
    s = np.column_stack([np.zeros((16, 2)), yaw, np.zeros((16, 2))])
    m = episode_metrics(s, np.zeros((16, 0, 5)), "goal", 1.5, dt, np.array([1.0, 0.0]))
    assert m["oscillations"] == 2


def test_heading_change_wraps():
    assert cumulative_heading_change(np.array([3.1, -3.1])) == pytest.approx(2 * math.pi - 6.2)


def test_stuck_detection_and_measurement_end():
    dt = 0.1
    s = np.vstack([straight(20), np.repeat(straight(20)[-1:], 200, axis=0)])  # moves 2 s, sits 20 s
    # From step 15 (x = 0.75 m) it never leaves the 0.25 m disc again: stuck from there.
    assert stuck_step(s[:, :2], dt) == 15
    m = episode_metrics(s, np.zeros((len(s), 0, 5)), "timeout", 22.0, dt, np.array([9.0, 0]))
    assert m["time_s"] == pytest.approx(1.5)  # measured until it got stuck
    assert m["path_length_m"] == pytest.approx(0.75)


def test_social_zones_and_min_distance():
    s = straight(2, v=0.0)  # robot sits at the origin for 3 samples
    agents = np.zeros((3, 1, 5))
    agents[:, 0, :2] = [[0.3, 0], [1.0, 0], [2.0, 0]]
    agents[:, 0, 4] = 1
    m = episode_metrics(s, agents, "collision", 0.2, 0.1, np.array([5.0, 0]))
    assert m["min_ped_distance_m"] == pytest.approx(0.3)
    assert m["intimate_frac"] == pytest.approx(1 / 3)
    assert m["personal_frac"] == pytest.approx(1 / 3)


def test_jerk_freezing_irregularity_spl():
    xy = np.array([[0, 0], [0, 0], [0, 0], [1e-3, 0]])  # third difference 1e-3 m over dt = 0.1
    assert mean_jerk(xy, 0.1) == pytest.approx(1.0)
    s = straight(4, v=0.0)
    assert freezing_time(s, 0.1) == pytest.approx(0.4)
    s2 = straight(1)
    s2[:, 2] = np.pi / 2  # facing +y while the goal is along +x
    assert path_irregularity(s2, np.array([10.0, 0.0])) == pytest.approx(np.pi / 2, abs=0.01)
    assert spl(True, 4.0, 5.0) == pytest.approx(0.8) and spl(False, 4.0, 4.0) == 0.0


def test_wilson_and_aggregate():
    lo, hi = wilson_interval(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-3) and hi == pytest.approx(0.7634, abs=1e-3)
    agg = aggregate([{"success": 1.0, "time_s": 2.0}, {"success": 0.0, "time_s": 4.0}])
    assert agg["success_rate"]["mean"] == 0.5 and agg["success_rate"]["n"] == 2
    assert agg["time_s"]["mean"] == 3.0
    lo, hi = agg["time_s"]["ci95"]
    assert lo < 3.0 < hi


def test_sign_test_exact_values():
    assert sign_test_p(0, 0) == 1.0
    assert sign_test_p(5, 0) == pytest.approx(2 / 32)  # all five discordant pairs one way
    assert sign_test_p(1, 1) == 1.0
    assert sign_test_p(22, 4) == sign_test_p(4, 22)
    assert sign_test_p(22, 4) == pytest.approx(0.000534, abs=1e-6)


def test_intervals_stay_inside_each_metrics_range():
    # Two far-apart episodes: the t-interval of the mean reaches below zero (and above 1 for a
    # fraction); the reported interval is cut to what the metric can take.
    rows = [{"path_length_m": 1.0, "spl": 0.05, "path_irregularity_rad": 3.0},
            {"path_length_m": 20.0, "spl": 0.95, "path_irregularity_rad": 0.1}]  # fmt: skip
    agg = aggregate(rows)
    lo, hi = agg["path_length_m"]["ci95"]
    assert lo == 0.0 and hi > 20.0
    assert agg["spl"]["ci95"] == [0.0, 1.0]
    lo, hi = agg["path_irregularity_rad"]["ci95"]
    assert lo == 0.0 and hi == pytest.approx(np.pi, abs=1e-4)
    # inside its range an interval is the plain t-interval
    t = aggregate([{"time_s": 10.0}, {"time_s": 11.0}, {"time_s": 12.0}])["time_s"]["ci95"]
    assert t[0] == pytest.approx(11.0 - 4.303 * 1.0 / np.sqrt(3), abs=1e-2)
