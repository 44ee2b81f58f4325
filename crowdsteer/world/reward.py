"""The paper's reward, r = r_g + r_c + r_osc + r_safedist, as named, separately computed terms.

Decisions where the paper is silent or ambiguous (all configurable in ``RewardConfig``):
- r_g: ``r_waypoint`` when within ``waypoint_tol_m`` of the *current* intermediate waypoint (then
  the episode's waypoint index moves on, so it is paid once per waypoint), ``r_goal`` within
  ``goal_tol_m`` of the goal, otherwise ``progress_gain`` x (decrease of the distance to the goal).
  Goal takes precedence over a waypoint in the same step.
- r_c: ``r_collision`` when the distance from the robot centre to the nearest obstacle surface is
  below ``collision_dist_m`` (the paper's 0.3 m, measured like the paper from the robot position;
  for a Turtlebot, radius 0.177 m, that is 0.123 m of free space). ``collision_dist_static_m``
  (default None: the same 0.3 m) sets another distance for walls and boxes: a centred Turtlebot
  in a 0.65 m gap is 0.325 m from each side, so under the paper's 0.3 m it has 2.5 cm of slack.
- r_osc: -``osc_gain`` |w| when |w| > ``osc_threshold_rad_s``.
- r_safedist: -``safedist_gain`` |R_Smax - R_min| with R_min the smallest lidar range of the
  step, applied only while R_min < R_Smax (otherwise the term would punish open space).
  R_Smax = 0.8 m by default: about a personal-space radius (1.2 m) minus the body radius.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crowdsteer.world.config_fields import spec


@dataclass(frozen=True)
class RewardConfig:
    r_waypoint: float = 10.0
    waypoint_tol_m: float = 0.1
    r_goal: float = 20.0
    goal_tol_m: float = 0.1
    progress_gain: float = 2.5
    r_collision: float = -20.0
    collision_dist_m: float = 0.3
    # walls and boxes; None: collision_dist_m
    collision_dist_static_m: float | None = spec(None, 0.0, 1.0, lo_open=True, unit="m")
    osc_gain: float = 0.1
    osc_threshold_rad_s: float = 0.3
    safedist_gain: float = 0.1
    safe_dist_max_m: float = 0.8  # R_Smax
    use_osc: bool = True  # False for the crowdsteer-no-osc ablation (Table 2)


TERMS = ("r_g", "r_c", "r_osc", "r_safedist")


def goal_term(
    prev_xy: np.ndarray,
    xy: np.ndarray,
    goal: np.ndarray,
    waypoint: np.ndarray | None,
    cfg: RewardConfig,
) -> float:
    """r_g for one step; ``waypoint`` is the current intermediate waypoint or None."""
    d_goal = float(np.linalg.norm(xy - goal))
    if d_goal < cfg.goal_tol_m:
        return cfg.r_goal
    if waypoint is not None and float(np.linalg.norm(xy - waypoint)) < cfg.waypoint_tol_m:
        return cfg.r_waypoint
    return cfg.progress_gain * (float(np.linalg.norm(prev_xy - goal)) - d_goal)


def _out(x: np.ndarray) -> float | np.ndarray:
    """A float for one robot, the array for a batch (the terms take either)."""
    return float(x) if np.ndim(x) == 0 else x


def collision_term(
    obstacle_dist_m: float | np.ndarray,
    cfg: RewardConfig,
    static_dist_m: float | np.ndarray = float("inf"),
) -> float | np.ndarray:
    """r_c from the distance (m) between the robot position and the nearest obstacle surface.

    With ``cfg.collision_dist_static_m`` set, ``obstacle_dist_m`` is the distance to the nearest
    moving obstacle (walker, other robot) and ``static_dist_m`` the distance to walls and boxes,
    each held to its own threshold; otherwise ``obstacle_dist_m`` covers everything. Takes floats
    or arrays over robots.
    """
    d, ds = np.asarray(obstacle_dist_m, float), np.asarray(static_dist_m, float)
    static_lim = cfg.collision_dist_static_m
    if static_lim is None:
        near = np.minimum(d, ds) < cfg.collision_dist_m
    else:
        near = (d < cfg.collision_dist_m) | (ds < static_lim)
    return _out(np.where(near, cfg.r_collision, 0.0))


def oscillation_term(w_rad_s: float | np.ndarray, cfg: RewardConfig) -> float | np.ndarray:
    """r_osc: penalizes large angular velocity commands."""
    w = np.abs(np.asarray(w_rad_s, float))
    if not cfg.use_osc:
        return _out(np.zeros_like(w))
    return _out(np.where(w <= cfg.osc_threshold_rad_s, 0.0, -cfg.osc_gain * w))


def safedist_term(min_range_m: float | np.ndarray, cfg: RewardConfig) -> float | np.ndarray:
    """r_safedist from the smallest lidar range (m) of the step."""
    r = np.asarray(min_range_m, float)
    pay = -cfg.safedist_gain * np.abs(cfg.safe_dist_max_m - r)
    return _out(np.where(r >= cfg.safe_dist_max_m, 0.0, pay))


def reward_terms(
    prev_xy: np.ndarray,
    xy: np.ndarray,
    goal: np.ndarray,
    waypoint: np.ndarray | None,
    obstacle_dist_m: float,
    w_rad_s: float,
    min_range_m: float,
    cfg: RewardConfig,
) -> dict[str, float]:
    """All four terms by name; the reward is their sum."""
    return {
        "r_g": goal_term(prev_xy, xy, goal, waypoint, cfg),
        "r_c": collision_term(obstacle_dist_m, cfg),
        "r_osc": oscillation_term(w_rad_s, cfg),
        "r_safedist": safedist_term(min_range_m, cfg),
    }


def goal_term_from_events(
    reached_goal: bool | np.ndarray,
    reached_waypoint: bool | np.ndarray,
    prev_xy: np.ndarray,
    xy: np.ndarray,
    target: np.ndarray,
    cfg: RewardConfig,
) -> float | np.ndarray:
    """r_g as the environment pays it, from the episode monitor's events (one robot, or arrays
    over robots with positions (..., 2)).

    The monitor decides "reached" with the scenario's tolerances (``events`` in the scenario file;
    0.3 m goal / 0.5 m waypoint by default), not the paper's 0.1 m: at 1 m/s and 0.1 s control
    steps a 0.1 m disc is easily stepped over, so the paper's tolerance would pay the bonus by luck.
    Progress is measured toward ``target``, the waypoint or goal that was current before the step,
    so a route with waypoints pays for following it rather than for cutting toward the goal.
    """
    t = np.asarray(target, float)
    d0 = np.linalg.norm(np.asarray(prev_xy, float) - t, axis=-1)
    d1 = np.linalg.norm(np.asarray(xy, float) - t, axis=-1)
    progress = cfg.progress_gain * (d0 - d1)
    paid = np.where(reached_goal, cfg.r_goal, np.where(reached_waypoint, cfg.r_waypoint, progress))
    return _out(paid)
