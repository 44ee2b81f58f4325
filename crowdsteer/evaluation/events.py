"""Episode events as pure functions: clearances, collisions, waypoints, goal, timeout."""

from __future__ import annotations

from enum import IntEnum

import numpy as np

from crowdsteer.world.geometry import min_distance


class Outcome(IntEnum):
    """Episode outcome of one robot; RUNNING until one of the others happens."""

    RUNNING = 0
    GOAL = 1
    COLLISION = 2
    TIMEOUT = 3

    @property
    def label(self) -> str:
        return self.name.lower()


def clearance_parts(
    robot_xy: np.ndarray,
    robot_radius: np.ndarray,
    static_rects: np.ndarray,
    static_circles: np.ndarray,
    agents: np.ndarray,
    ped_radius: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Free distances (R,) in metres between each robot's footprint and (walls and boxes, moving
    bodies: walkers and the other robots); inf where there is none of a kind.

    ``agents`` (N, 5) rows x, y, vx, vy, active; robots are discs of ``robot_radius`` (R,).
    Negative values mean overlap.
    """
    n = robot_xy.shape[0]
    static = min_distance(robot_xy, static_rects, static_circles) - robot_radius
    moving = np.full(n, np.inf)
    if agents.shape[0]:
        act = agents[agents[:, 4] > 0.5]
        if act.shape[0]:
            d = np.linalg.norm(robot_xy[:, None, :] - act[None, :, :2], axis=-1)
            moving = d.min(axis=1) - robot_radius - ped_radius
    if n > 1:
        d = np.linalg.norm(robot_xy[:, None, :] - robot_xy[None, :, :], axis=-1)
        d = d - robot_radius[:, None] - robot_radius[None, :]
        np.fill_diagonal(d, np.inf)
        moving = np.minimum(moving, d.min(axis=1))
    return static, moving


def nearest_pedestrian_distance(robot_xy: np.ndarray, agents: np.ndarray) -> np.ndarray:
    """Centre-to-centre distance (R,) to the nearest present pedestrian (inf if none)."""
    act = agents[agents[:, 4] > 0.5] if agents.shape[0] else agents
    if act.shape[0] == 0:
        return np.full(robot_xy.shape[0], np.inf)
    return np.linalg.norm(robot_xy[:, None, :] - act[None, :, :2], axis=-1).min(axis=1)


def advance_waypoints(
    robot_xy: np.ndarray, targets: list[np.ndarray], index: np.ndarray, tol: float
) -> np.ndarray:
    """Waypoint index per robot after this step: moves on when within ``tol`` of the current one.

    ``targets[i]`` (K_i, 2) is robot i's intermediate waypoints followed by its goal; the index
    never passes the goal.
    """
    new = index.copy()
    for i, pts in enumerate(targets):
        k = int(new[i])
        if k < len(pts) - 1 and np.linalg.norm(robot_xy[i] - pts[k]) < tol:
            new[i] = k + 1
    return new


def classify(
    status: np.ndarray,
    robot_xy: np.ndarray,
    goals: np.ndarray,
    clearance: np.ndarray,
    t: float,
    time_limit: float,
    goal_tol: float,
    collision_clearance: float,
) -> np.ndarray:
    """New outcome per robot; an outcome, once reached, is kept.

    Collision wins over goal in the same step (touching something at the goal is a collision).
    """
    out = status.copy()
    running = out == Outcome.RUNNING
    hit = running & (clearance <= collision_clearance)
    out[hit] = Outcome.COLLISION
    running &= ~hit
    at_goal = running & (np.linalg.norm(robot_xy - goals, axis=1) < goal_tol)
    out[at_goal] = Outcome.GOAL
    running &= ~at_goal
    if t >= time_limit - 1e-9:
        out[running] = Outcome.TIMEOUT
    return out
