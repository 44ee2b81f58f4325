"""An evaluation job (one method on some episodes of one scene) and what every world's runner
needs for it: the scenario as loaded for the job and the shortest path behind SPL."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Job:
    method: str
    scenario: str
    seeds: tuple[int, ...]
    indices: tuple[int, ...]
    checkpoint: str | None
    trajectories: str | None
    replay_dir: str | None  # write the Meshcat replay of episode index 0 here
    mcap_dir: str | None = None  # write every episode as MCAP here


def load_job_scenario(scenario: str, trajectories: str | None):
    from crowdsteer.world.scenario import load_scenario, replace_recorded_file

    sc = load_scenario(scenario)
    return replace_recorded_file(sc, trajectories) if trajectories else sc


_GRIDS: dict = {}


def shortest_path_m(world, robot: int, start: np.ndarray, targets: np.ndarray) -> float:
    """Geometric shortest collision-free path (m) for SPL: A* without inflation cost."""
    return scene_shortest_path_m(world.scenario, world.static_map, robot, start, targets)


def scene_shortest_path_m(scenario, static_map, robot: int, start: np.ndarray,
                          targets: np.ndarray) -> float:  # fmt: skip
    """``shortest_path_m`` from a scenario and its static map (no built world needed)."""
    from crowdsteer.systems.dwa import robot_extent
    from crowdsteer.world.dwa import occupancy_grid, path_length_astar, planning_bounds
    from crowdsteer.world.robots import get_profile

    rects, circles = static_map
    r = get_profile(scenario.robots[robot].profile).footprint_radius_m
    key = (scenario.source, r)
    if key not in _GRIDS:  # one grid per scene and robot size in this process
        bounds = planning_bounds(rects, circles, points=robot_extent(scenario))
        _GRIDS[key] = occupancy_grid(rects, circles, bounds, r, 0.05, 0.0)
    return path_length_astar(_GRIDS[key], start, targets)
