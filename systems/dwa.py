"""The DWA baseline as the paper ran it: a global A* plan on the scenario's static map, and the
Dynamic Window Approach choosing (v, w) against the current lidar scan (maths in
crowdsteer/world/dwa.py).

Inputs ``state`` (x, y, yaw, v, w in W), ``target`` (current waypoint or goal, W) and ``ranges``
(lidar, m); output ``command``. The plan through the episode's waypoints to the goal is made at
each episode reset (``reset``) and kept in the Context as an abstract state.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from crowdsteer.world.dwa import (
    DwaParams,
    dwa_control,
    occupancy_grid,
    plan_route,
    planning_bounds,
)
from crowdsteer.world.robots import get_profile

PLAN_INFLATION_M = 0.03  # beyond the robot radius: narrow-static leaves 0.65 m gaps
PLAN_RESOLUTION_M = 0.05


def robot_extent(scenario) -> np.ndarray:
    """Corners (K, 2) of every robot's start and goal ranges and its waypoints (W, m): a plan
    must cover them even where no wall bounds the floor."""
    pts = []
    for r in scenario.robots:
        for pose in (r.start, r.goal):
            pts += [(pose.x.lo, pose.y.lo), (pose.x.hi, pose.y.hi)]
        pts += list(r.waypoints)
    return np.array(pts, float).reshape(-1, 2)


def dwa_params(scenario, robot: int, static_map) -> DwaParams:
    """DWA settings for robot ``robot`` of ``scenario`` over its static map (rects, circles)."""
    prof = get_profile(scenario.robots[robot].profile)
    rects, circles = static_map
    grid = occupancy_grid(
        rects,
        circles,
        planning_bounds(rects, circles, points=robot_extent(scenario)),
        prof.footprint_radius_m + PLAN_INFLATION_M,
        PLAN_RESOLUTION_M,
    )
    ls, lim = scenario.sensors.lidar, scenario.limits
    return DwaParams(
        grid, lim.v_min, lim.v_max, lim.w_max, prof.footprint_radius_m,
        prof.max_accel_m_s2, prof.max_alpha_rad_s2, np.deg2rad(ls.fov_deg), ls.max_range_m,
        prof.lidar_xyz_m[:2], scenario.dt_s, static_map=(rects, circles),
    )  # fmt: skip


class DwaController(LeafSystem):
    def __init__(self, params: DwaParams, num_beams: int):
        super().__init__()
        self.params = params
        self._state = self.DeclareVectorInputPort("state", 5)
        self._target = self.DeclareVectorInputPort("target", 2)
        self._ranges = self.DeclareVectorInputPort("ranges", num_beams)
        self._plan = self.DeclareAbstractState(AbstractValue.Make(np.zeros((0, 2))))
        self.DeclareVectorOutputPort("command", 2, self.CalcCommand)

    @classmethod
    def for_scenario(cls, scenario, robot: int, static_map) -> DwaController:
        """Robot ``robot``'s DWA over the scene's static map (rects, circles):
        ``world.builder.static_map_of(scenario)`` builds it."""
        return cls(dwa_params(scenario, robot, static_map), scenario.sensors.lidar.num_beams)

    def reset(self, context: Context, episode) -> None:
        """Plan from the episode's start through its waypoints to its goal."""
        i = int(self.get_name().split("_")[0].removeprefix("robot") or 0)
        path = plan_route(self.params.grid, episode.robot_poses[i][:2], episode.targets[i])
        context.get_mutable_abstract_state(self._plan).set_value(path)

    def CalcCommand(self, context: Context, output: BasicVector) -> None:
        path = context.get_abstract_state(self._plan).get_value()
        output.SetFromVector(
            dwa_control(
                self._state.Eval(context),
                self._target.Eval(context),
                self._ranges.Eval(context),
                path,
                self.params,
            )
        )
