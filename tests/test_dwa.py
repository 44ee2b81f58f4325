"""DWA baseline: the global plan never crosses walls; the controller reaches goals."""

from __future__ import annotations

import numpy as np
import pytest
from crowdsteer.systems.dwa import dwa_params

from crowdsteer.evaluation.episode import simulate
from crowdsteer.world.builder import build_world, static_map_of
from crowdsteer.world.dwa import (
    astar,
    occupancy_grid,
    path_is_free,
    path_length_astar,
    plan_route,
)
from crowdsteer.world.scenario import load_scenario


def test_astar_goes_around_a_wall():
    rects = np.array([[0.0, 0.0, 0.0, 0.1, 2.0]])  # wall x in [-0.1, 0.1], y in [-2, 2]
    grid = occupancy_grid(rects, np.zeros((0, 3)), (-3, 3, -3, 3), 0.2, 0.1)
    path = astar(grid, np.array([-1.0, 0.0]), np.array([1.0, 0.0]))
    assert path is not None and path_is_free(path, rects, np.zeros((0, 3)), 0.2)
    assert np.max(np.abs(path[:, 1])) > 2.0  # it had to go round an end
    assert path_length_astar(grid, np.array([-1.0, 0]), np.array([[1.0, 0]])) > 4.0


@pytest.mark.parametrize(
    "name", ["narrow-static", "occluded-ped", "train-corridor", "train-gaps-a"]
)
def test_plans_never_pass_through_walls(name):
    sc = load_scenario(name)
    sm = static_map_of(sc)
    p = dwa_params(sc, 0, sm)
    world = build_world(sc, lidar=False, depth=False)
    for seed in range(3):
        ep = world.sample(seed)
        path = plan_route(p.grid, ep.robot_poses[0][:2], ep.targets[0])
        assert path_is_free(path[1:-1], *sm, 0.15), f"{name} seed {seed}"


@pytest.mark.parametrize("name", ["empty", "narrow-static"])
def test_dwa_reaches_the_goal(name):
    _, res = simulate(load_scenario(name), 0, "dwa")
    assert res.outcome == "goal", res.summary()
    assert res.min_clearance_m[0] > 0.0


def test_shortest_path_is_smoothed_to_the_straight_line_in_the_open():
    grid = occupancy_grid(np.zeros((0, 5)), np.zeros((0, 3)), (-1, 5, -1, 5), 0.2, 0.1, 0.0)
    # The 8-connected grid path to (4, 1) is 3 + sqrt(2) = 4.41 m; the straight line is 4.12 m.
    length = path_length_astar(grid, np.array([0.0, 0.0]), np.array([[4.0, 1.0]]))
    assert length == pytest.approx(np.hypot(4.0, 1.0), abs=1e-6)


def test_dwa_crosses_an_open_plaza_and_the_recorded_crowd(tmp_path):
    """No wall bounds the plaza: the plan's grid must still cover the start and the goal (it
    used to be a 2 m square round the origin, so DWA found no path and never moved)."""
    from crowdsteer.evaluation.episode import simulate
    from crowdsteer.paths import scenarios_dir
    from crowdsteer.world.scenario import load_scenario

    text = (scenarios_dir() / "replay.yaml").read_text()
    empty = text[: text.index("recorded_crowd:")].replace("name: replay", "name: empty-plaza")
    (tmp_path / "plaza.yaml").write_text(empty)
    _, res = simulate(load_scenario(tmp_path / "plaza.yaml"), 0, "dwa")
    assert res.outcome == "goal" and res.path_length_m() > 11.0
    _, crowd = simulate(load_scenario("replay"), 700, "dwa")  # a seed where it never moved
    assert crowd.path_length_m() > 5.0
