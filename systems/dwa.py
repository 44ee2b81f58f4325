"""The DWA baseline as the paper ran it: a global A* plan on the scenario's static map, and the
Dynamic Window Approach choosing (v, w) against the current lidar scan.

Inputs ``state`` (x, y, yaw, v, w in W), ``target`` (current waypoint or goal, W) and ``ranges``
(lidar, m); output ``command``. The plan through the episode's waypoints to the goal is made at
each episode reset (``reset``) and kept in the Context as an abstract state.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from crowdsteer.planning import (
    DwaConfig,
    Grid,
    astar,
    dwa_command,
    lookahead_point,
    occupancy_grid,
    scan_points,
)
from crowdsteer.robots import RobotLimits, get_profile

PLAN_INFLATION_M = 0.1  # extra margin beyond the robot radius for the global plan


def _bounds(rects: np.ndarray, circles: np.ndarray, pad: float = 1.0):
    pts = [np.zeros((1, 2))]
    if rects.shape[0]:
        r = np.hypot(rects[:, 3], rects[:, 4])
        pts += [rects[:, :2] - r[:, None], rects[:, :2] + r[:, None]]
    if circles.shape[0]:
        pts += [circles[:, :2] - circles[:, 2:3], circles[:, :2] + circles[:, 2:3]]
    p = np.vstack(pts)
    lo, hi = p.min(axis=0) - pad, p.max(axis=0) + pad
    # Open floors have far-away walls only: cap the grid to keep planning cheap.
    lo, hi = np.maximum(lo, -40.0), np.minimum(hi, 40.0)
    return (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]))


class DwaController(LeafSystem):
    def __init__(
        self,
        grid: Grid,
        limits: RobotLimits,
        radius_m: float,
        accel: tuple[float, float],
        lidar_fov_rad: float,
        lidar_max_range_m: float,
        lidar_mount_xy: tuple[float, float],
        num_beams: int,
        dt: float = 0.1,
        cfg: DwaConfig = DwaConfig(),
    ):
        super().__init__()
        self._grid, self._limits, self._radius = grid, limits, radius_m
        self._accel, self._dt, self._cfg = accel, dt, cfg
        self._fov, self._max_range, self._mount = lidar_fov_rad, lidar_max_range_m, lidar_mount_xy
        self._state = self.DeclareVectorInputPort("state", 5)
        self._target = self.DeclareVectorInputPort("target", 2)
        self._ranges = self.DeclareVectorInputPort("ranges", num_beams)
        self._plan = self.DeclareAbstractState(AbstractValue.Make(np.zeros((0, 2))))
        self.DeclareVectorOutputPort("command", 2, self.CalcCommand)

    @classmethod
    def for_scenario(cls, scenario, robot: int, static_map=None) -> DwaController:
        """A controller for robot ``robot`` of ``scenario`` (static map from its world)."""
        if static_map is None:
            static_map = _static_map(scenario)
        prof = get_profile(scenario.robots[robot].profile)
        lim = scenario.limits
        rects, circles = static_map
        grid = occupancy_grid(
            rects, circles, _bounds(rects, circles), prof.footprint_radius_m + PLAN_INFLATION_M
        )
        ls = scenario.sensors.lidar
        return cls(
            grid,
            RobotLimits(lim.v_min, lim.v_max, lim.w_max),
            prof.footprint_radius_m,
            (prof.max_accel_m_s2, prof.max_alpha_rad_s2),
            np.deg2rad(ls.fov_deg),
            ls.max_range_m,
            prof.lidar_xyz_m[:2],
            ls.num_beams,
            scenario.dt_s,
        )

    def plan(self, start: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """A* through ``targets`` in order; a leg with no path falls back to a straight line."""
        pts, cur = [np.asarray(start, float)[None]], np.asarray(start, float)
        for t in np.asarray(targets, float).reshape(-1, 2):
            leg = astar(self._grid, cur, t)
            pts.append(leg if leg is not None else np.array([cur, t]))
            pts.append(t[None])
            cur = t
        return np.vstack(pts)

    def reset(self, context: Context, episode) -> None:
        i = int(self.get_name().split("_")[0].removeprefix("robot") or 0)
        start = episode.robot_poses[i][:2]
        context.get_mutable_abstract_state(self._plan).set_value(
            self.plan(start, episode.targets[i])
        )

    def CalcCommand(self, context: Context, output: BasicVector) -> None:
        state = np.asarray(self._state.Eval(context), float)
        target = np.asarray(self._target.Eval(context), float)
        path = context.get_abstract_state(self._plan).get_value()
        if len(path) == 0:
            path = np.array([state[:2], target])
        aim = lookahead_point(path, state[:2], self._cfg.lookahead_m)
        if np.linalg.norm(target - state[:2]) < self._cfg.lookahead_m:
            aim = target
        obstacles = scan_points(
            state, self._ranges.Eval(context), self._fov, self._max_range, self._mount
        )
        lim, (acc, alpha), dt = self._limits, self._accel, self._dt
        v, w = (state[3], state[4]) if np.all(np.isfinite(state[3:5])) else (0.0, 0.0)
        window = (
            max(lim.v_min, v - acc * dt),
            min(lim.v_max, v + acc * dt),
            max(-lim.w_max, w - alpha * dt),
            min(lim.w_max, w + alpha * dt),
        )
        cmd = dwa_command(state, obstacles, aim, self._radius, window, self._cfg, acc)
        output.SetFromVector(
            [np.clip(cmd[0], lim.v_min, lim.v_max), np.clip(cmd[1], -lim.w_max, lim.w_max)]
        )


def _static_map(scenario) -> tuple[np.ndarray, np.ndarray]:
    """The scenario world's static footprint, from a sensorless build of its diagram."""
    from crowdsteer.world import build_world

    return build_world(scenario, lidar=False, depth=False).static_map
