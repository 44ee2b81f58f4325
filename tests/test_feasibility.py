"""The clairvoyant reachability bound: exact on hand-made grids, and on a real scenario."""

import numpy as np

from crowdsteer.evaluation.feasibility import (
    clairvoyant_reach_time,
    dilate,
    disc_offsets,
    reach_time,
)


def test_dilation_by_one_step_moves():
    m = np.zeros((5, 5), bool)
    m[2, 2] = True
    assert dilate(m, disc_offsets(1.0, slack=0.0)).sum() == 5  # the cell and its 4 neighbours
    assert dilate(m, disc_offsets(1.0)).sum() == 9  # with the half-cell slack, diagonals too
    m[0, 0] = True  # growth at the border is clipped, never wrapped
    assert not dilate(m, disc_offsets(1.0))[4, 4]


def test_open_corridor_takes_distance_over_speed_and_a_wall_blocks_it():
    free = np.ones((20, 3), bool)
    goal = np.zeros_like(free)
    goal[19, 1] = True
    t = reach_time((free for _ in range(100)), (0, 1), goal, disc_offsets(1.0), 0.1)
    assert abs(t - 1.9) < 1e-9  # 19 cells at one cell per step
    shut = free.copy()
    shut[10, :] = False
    assert reach_time((shut for _ in range(100)), (0, 1), goal, disc_offsets(1.0), 0.1) is None


def test_a_blocker_that_passes_only_delays_the_robot():
    goal = np.zeros((20, 3), bool)
    goal[19, 1] = True

    def masks():
        for k in range(100):
            free = np.ones((20, 3), bool)
            if k < 30:
                free[10, :] = False  # a crowd fills the corridor for steps 1-30, then is gone
            yield free

    t = reach_time(masks(), (0, 1), goal, disc_offsets(1.0), 0.1)
    assert abs(t - 4.0) < 1e-9  # waits at x = 9, enters x = 10 at step 31, x = 19 at step 40


def test_static_scenario_bound_is_the_free_travel_time():
    # Narrow-Static has no pedestrians: the bound is the detour through both gaps (~7 m less the
    # 0.3 m goal tolerance) at up to 1.1 m/s (the optimistic grid); DWA takes 21.6 s.
    t = clairvoyant_reach_time("narrow-static", 1000)
    assert t is not None and 5.5 < t < 8.0
