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
    """Free distances (..., R) in metres between each robot's footprint and (walls and boxes,
    moving bodies: walkers and the other robots); inf where there is none of a kind.

    ``agents`` (..., N, 5) rows x, y, vx, vy, active; robots are discs of ``robot_radius``
    (..., R). Negative values mean overlap. Leading axes are independent worlds.
    """
    n = robot_xy.shape[-2]
    static = min_distance(robot_xy, static_rects, static_circles) - robot_radius
    moving = np.full(robot_xy.shape[:-1], np.inf)
    if agents.shape[-2]:
        d = np.linalg.norm(robot_xy[..., :, None, :] - agents[..., None, :, :2], axis=-1)
        d = np.where(agents[..., None, :, 4] > 0.5, d, np.inf)
        moving = d.min(axis=-1) - robot_radius - ped_radius
    if n > 1:
        d = np.linalg.norm(robot_xy[..., :, None, :] - robot_xy[..., None, :, :], axis=-1)
        rr = np.asarray(robot_radius)
        d = d - rr[..., :, None] - rr[..., None, :]
        eye = np.arange(n)
        d[..., eye, eye] = np.inf
        moving = np.minimum(moving, d.min(axis=-1))
    return static, moving


def nearest_pedestrian_distance(robot_xy: np.ndarray, agents: np.ndarray) -> np.ndarray:
    """Centre-to-centre distance (R,) to the nearest present pedestrian (inf if none)."""
    act = agents[agents[:, 4] > 0.5] if agents.shape[0] else agents
    if act.shape[0] == 0:
        return np.full(robot_xy.shape[0], np.inf)
    return np.linalg.norm(robot_xy[:, None, :] - act[None, :, :2], axis=-1).min(axis=1)


def pad_targets(
    targets: list[np.ndarray], k_max: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Per-robot target lists (K_i, 2) as one array (R, K, 2), padded with each robot's goal,
    and their counts (R,)."""
    k_max = max(len(t) for t in targets) if k_max is None else k_max
    out = np.array([np.vstack([t, np.repeat(t[-1:], k_max - len(t), 0)]) for t in targets])
    return out.reshape(len(targets), k_max, 2), np.array([len(t) for t in targets])


def advance_waypoints_padded(
    robot_xy: np.ndarray, targets: np.ndarray, count: np.ndarray, index: np.ndarray, tol: float
) -> np.ndarray:
    """``advance_waypoints`` over padded targets (..., R, K, 2) with counts (..., R)."""
    ix = np.broadcast_to(index[..., None, None], (*index.shape, 1, 2))
    current = np.take_along_axis(targets, ix, axis=-2)[..., 0, :]
    move = (index < count - 1) & (np.linalg.norm(robot_xy - current, axis=-1) < tol)
    return np.where(move, index + 1, index)


def advance_waypoints(
    robot_xy: np.ndarray, targets: list[np.ndarray], index: np.ndarray, tol: float
) -> np.ndarray:
    """Waypoint index per robot after this step: moves on when within ``tol`` of the current one.

    ``targets[i]`` (K_i, 2) is robot i's intermediate waypoints followed by its goal; the index
    never passes the goal.
    """
    padded, count = pad_targets(targets)
    return advance_waypoints_padded(robot_xy, padded, count, np.asarray(index, int), tol)


def classify(
    status: np.ndarray,
    robot_xy: np.ndarray,
    goals: np.ndarray,
    clearance: np.ndarray,
    t: float | np.ndarray,
    time_limit: float,
    goal_tol: float,
    collision_clearance: float,
) -> np.ndarray:
    """New outcome per robot (..., R); an outcome, once reached, is kept. ``t`` (s) is a float
    or one time per world (...).

    Collision wins over goal in the same step (touching something at the goal is a collision).
    """
    running = status == Outcome.RUNNING
    hit = running & (clearance <= collision_clearance)
    running = running & ~hit
    at_goal = running & (np.linalg.norm(robot_xy - goals, axis=-1) < goal_tol)
    running = running & ~at_goal
    late = running & (np.asarray(t, float)[..., None] >= time_limit - 1e-9)
    out = np.where(hit, Outcome.COLLISION, status)
    out = np.where(at_goal, Outcome.GOAL, out)
    return np.where(late, Outcome.TIMEOUT, out).astype(np.asarray(status).dtype)
