"""The privileged observation of an asymmetric critic: what the simulator knows and no sensor
tells, for the value function only (the actor keeps the paper's observation).

Per robot, float32 (``PRIVILEGED_DIM``): the goal and the velocity normalized as in the actor's
observation (``crowdsteer.world.observation``); the normalized lidar min-pooled to ``BEAMS``
sectors; and the ``AGENTS`` nearest other agents (walkers and robots) within ``RANGE_M``:
position in the robot frame B (/5 m), velocity in B (/1.5 m/s) and a presence flag, nearest
first, zeros where there are fewer. An MLP over these costs a fraction of the sensor CNNs,
which the PPO update then runs only for the actor.
"""

from __future__ import annotations

import numpy as np

from crowdsteer.world.observation import (
    goal_in_robot_frame,
    normalize_goal,
    normalize_lidar,
    normalize_velocity,
)
from crowdsteer.world.robots import RobotLimits

BEAMS = 64
AGENTS = 6
RANGE_M = 8.0
PRIVILEGED_DIM = 2 + 2 + BEAMS + 5 * AGENTS


def _sector_starts(num_beams: int) -> np.ndarray:
    """First beam of each of the ``BEAMS`` sectors, split as ``np.array_split`` splits."""
    q, r = divmod(num_beams, BEAMS)
    return np.cumsum([0] + [q + 1] * r + [q] * (BEAMS - r - 1))


def privileged_features(
    state: np.ndarray, target: np.ndarray, ranges: np.ndarray, others: np.ndarray,
    v_max: float, w_max: float, max_range_m: float,
) -> np.ndarray:  # fmt: skip
    """``state`` (x, y, yaw, v, w) in W; ``target`` (2,) in W; ``ranges`` (num_beams,) m;
    ``others`` (N, 4): x, y, vx, vy in W of the other agents present."""
    o = np.asarray(others, float).reshape(-1, 4)
    return privileged_batch(
        np.asarray(state, float)[None], np.asarray(target, float)[None],
        np.asarray(ranges, float)[None], o[None], np.ones((1, len(o)), bool), v_max, w_max,
        max_range_m,
    )[0]  # fmt: skip


def privileged_batch(
    states: np.ndarray, targets: np.ndarray, ranges: np.ndarray, others: np.ndarray,
    present: np.ndarray, v_max: float, w_max: float, max_range_m: float,
) -> np.ndarray:  # fmt: skip
    """``privileged_features`` of M robots at once: ``states`` (M, 5), ``targets`` (M, 2),
    ``ranges`` (M, beams), ``others`` (M, K, 4) with ``present`` (M, K) marking real rows."""
    s = np.asarray(states, float)
    goal = normalize_goal(goal_in_robot_frame(s, targets))
    vel = normalize_velocity(s, RobotLimits(v_max=v_max, w_max=w_max))
    lidar = np.minimum.reduceat(
        normalize_lidar(ranges, max_range_m), _sector_starts(ranges.shape[-1]), axis=-1
    )
    m = s.shape[0]
    agents = np.zeros((m, AGENTS, 5))
    if others.shape[1]:
        c, sn = np.cos(s[:, 2])[:, None], np.sin(s[:, 2])[:, None]
        rx, ry = others[..., 0] - s[:, 0:1], others[..., 1] - s[:, 1:2]
        rel = np.stack([c * rx + sn * ry, -sn * rx + c * ry], axis=-1)  # W -> B
        vx, vy = others[..., 2], others[..., 3]
        rv = np.stack([c * vx + sn * vy, -sn * vx + c * vy], axis=-1)
        d = np.where(present, np.linalg.norm(rel, axis=-1), np.inf)
        order = np.argsort(d, axis=1)[:, :AGENTS]
        k = order.shape[1]
        ok = (np.take_along_axis(d, order, axis=1) <= RANGE_M)[..., None]
        pick = order[..., None].repeat(2, axis=-1)
        agents[:, :k, :2] = np.where(ok, np.take_along_axis(rel, pick, axis=1) / 5.0, 0.0)
        agents[:, :k, 2:4] = np.where(ok, np.take_along_axis(rv, pick, axis=1) / 1.5, 0.0)
        agents[:, :k, 4] = ok[..., 0]
    out = np.concatenate([goal, vel, lidar, agents.reshape(m, -1)], axis=-1)
    return np.clip(np.nan_to_num(out), -10.0, 10.0).astype(np.float32)


def present_agents(agents: np.ndarray) -> np.ndarray:
    """The crowd's ``agents`` port value (N x (x, y, vx, vy, present) in W, flat) -> (n, 4)
    x, y, vx, vy of the agents present."""
    a = np.asarray(agents).reshape(-1, 5)
    return a[a[:, 4] > 0.5, :4]


def privileged_vectors(
    states: np.ndarray, targets: np.ndarray, ranges: list[np.ndarray], walkers: np.ndarray,
    v_max: float, w_max: float, max_range_m: float,
) -> list[np.ndarray]:  # fmt: skip
    """One :func:`privileged_features` vector per robot of ``states`` (R, 5) in W: its others
    are the ``walkers`` (n, 4) and every other robot, moving at its v along its heading."""
    vel = states[:, 3:4] * np.column_stack([np.cos(states[:, 2]), np.sin(states[:, 2])])
    robots = np.column_stack([states[:, :2], vel])
    return [
        privileged_features(
            states[i],
            targets[i],
            ranges[i],
            np.vstack([walkers, np.delete(robots, i, axis=0)]),
            v_max,
            w_max,
            max_range_m,
        )  # fmt: skip
        for i in range(len(states))
    ]
