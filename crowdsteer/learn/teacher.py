"""A privileged space-time teacher: receding-horizon beam search over multi-segment (v, w)
controls of the diff-drive robot against the crowd's simulated future.

DWA scores single constant-(v, w) arcs against a scan; with w <= 0.4 rad/s no such arc leaves the
lane of a robot-blind walker closing at ~2 m/s, so DWA brakes and is walked into.
This teacher sees what the robot cannot (the pedestrians' plans and states: privileged), rolls the
crowd forward with the simulator's own social-force step, and searches sequences of piecewise-
constant commands (S-bends, wait-then-go) whose accel-limited unicycle motion keeps clear of
walls and walkers over the horizon. It is a DAgger expert and a lower bound on what the robot's
kinematics allow (what one planner achieves), not a deployable method. ``TeacherConfig``'s
``sensed_only`` and ``constant_velocity`` take part of the privilege away (only the walkers the
lidar reaches now; straight-line forecasts), so that its labels depend less on what a student
cannot sense. The search itself is ``crowdsteer.learn.planner``.

Frames: world frame W, metres, seconds, radians. Robot state rows (x, y, yaw, v, w).

    python -m crowdsteer.learn.teacher narrow-ped --episodes 10 --seed 1000
"""

from __future__ import annotations

import numpy as np

from crowdsteer.learn.planner import StaticField, TeacherConfig, plan_command
from crowdsteer.world.crowd import CONTACT_RADIUS_M
from crowdsteer.world.geometry import beam_angles, body_point_in_world, wrap_angle


def visible_walkers(
    origin: np.ndarray,
    yaw: float,
    ranges: np.ndarray,
    centres: np.ndarray,
    radius: float,
    fov_rad: float,
    max_range: float,
    tol: float = 0.15,
    view: tuple[float, float] | None = None,
) -> np.ndarray:
    """Mask (N,) of walkers (centres (N, 2) in W, body ``radius`` m) that some beam of the scan
    ``ranges`` (beam 0 rightmost, as geometry.beam_directions) taken at ``origin`` (W) with heading
    ``yaw`` (rad) reaches: the walker lies within the field of view and range and the beam's return
    is not nearer than the walker's near side by more than ``tol`` m (else a wall or another body
    hides it). ``view`` (horizontal field of view rad, range m) of a sensor looking along ``yaw``
    from about the same place (the depth camera) adds the walkers inside it whose bearing the
    scan shows clear up to them (a beam without a return counts as clear)."""
    if centres.shape[0] == 0:
        return np.zeros(0, bool)
    rel = centres - origin
    d = np.hypot(rel[:, 0], rel[:, 1])
    bearing = wrap_angle(np.arctan2(rel[:, 1], rel[:, 0]) - yaw)
    half = np.arcsin(np.clip(radius / np.maximum(d, 1e-6), 0.0, 1.0))
    angles = beam_angles(fov_rad, len(ranges))
    inside = np.abs(angles[None, :] - bearing[:, None]) <= half[:, None]  # (N, B)
    # Within the scan's range this is "the return is not nearer than the walker"; beyond it, a
    # beam that hit nothing (max range) leaves the bearing clear for a longer-ranged sensor.
    near_side = np.minimum(d - radius - tol, max_range - 1e-6)
    clear = (inside & (ranges[None, :] >= near_side[:, None])).any(axis=1)
    seen = (d - radius <= max_range) & clear
    if view is not None:
        fov, reach = view
        seen |= (np.abs(bearing) <= 0.5 * fov + half) & (d - radius <= reach) & clear
    return seen


class Teacher:
    """The teacher's commands for every robot of a ``CrowdCore`` (reads its privileged state)."""

    def __init__(self, core, cfg: TeacherConfig = TeacherConfig()):
        from crowdsteer.systems.dwa import robot_extent
        from crowdsteer.systems.pedestrians import Pedestrians
        from crowdsteer.world.dwa import planning_bounds
        from crowdsteer.world.robots import get_profile

        self.core, self.cfg = core, cfg
        sc = core.scenario
        rects, circles = core.world.static_map
        bounds = planning_bounds(rects, circles, points=robot_extent(sc))
        by_radius = {float(r): StaticField(rects, circles, bounds, float(r)) for r in core.radii}
        self.fields = [by_radius[float(r)] for r in core.radii]
        self.profiles = [get_profile(r.profile) for r in sc.robots]
        crowd = core.world.crowd
        self.crowd = crowd if isinstance(crowd, Pedestrians) else None
        if crowd is not None and self.crowd is None:
            check_teacher_scenario(sc)
        self.horizon = int(sum(round(s / core.dt) for s in cfg.segments_s))
        self._forecast = None  # (plan, time, states (H, N, PED_STATE)) of the last forecast
        self._last_seen: tuple = (None, {})  # (episode, {robot: time (N,) each walker was seen})
        cam = sc.sensors.depth
        hfov = 2.0 * np.arctan(np.tan(np.deg2rad(cam.fov_y_deg) / 2.0) * cam.width / cam.height)
        self._depth_view = (float(hfov), cam.max_range_m)  # the camera's (horizontal fov, range)

    def predict_crowd(self) -> np.ndarray:
        """Walker centres (H, N, 2) at steps 1..H, robots held where they are now."""
        # Looked up at call time (a test counts the calls); the Diagram's own crowd step, so a
        # forecast of robot-blind walkers is exact.
        from crowdsteer.world import crowd_kernel

        if self.crowd is None or self.crowd.count == 0:
            return np.zeros((self.horizon, 0, 2))
        core = self.core
        ctx = core.world._sub(self.crowd, core.ctx)
        state = self.crowd.states(ctx).copy()
        plan = core.episode.pedestrians
        t = core.ctx.get_time()
        robots = core.robot_states[:, :2]

        def step(st: np.ndarray, k: int) -> np.ndarray:
            return crowd_kernel.pedestrian_step_compiled(
                st, plan, t + k * core.dt, self.crowd.walls, robots, core.dt, self.crowd.params
            )

        # Robot-blind walkers ignore the robots, so the last forecast is still exact one step
        # later whenever the crowd went where it said: shift it and extend it by one step.
        c = self._forecast
        if (
            c is not None
            and c[0] is plan
            and abs(c[1] + core.dt - t) < 1e-9
            and not plan.robot_aware.any()
            and np.array_equal(c[2][0], state)
        ):
            full = np.concatenate([c[2][1:], step(c[2][-1], self.horizon - 1)[None]])
        else:
            full = np.empty((self.horizon, *state.shape))
            for k in range(self.horizon):
                state = full[k] = step(state, k)
        self._forecast = (plan, t, full)
        return full[:, :, :2].copy()

    def commands(self, robots: np.ndarray | None = None) -> np.ndarray:
        """(R, 2) commands; robots that are done, or not in the mask ``robots`` (R,), get
        zeros."""
        core = self.core
        states = core.robot_states
        steps = np.arange(1, self.horizon + 1)[:, None, None] * core.dt
        rolled = None if self.cfg.constant_velocity else self.predict_crowd()
        out = np.zeros((core.num_robots, 2))
        todo = ~core.done if robots is None else ~core.done & robots
        for i in np.flatnonzero(todo):
            walkers = self._walkers_for(i, steps, rolled)
            others = [j for j in range(core.num_robots) if j != i]
            s = states[others]
            vel = s[:, 3:4] * np.column_stack([np.cos(s[:, 2]), np.sin(s[:, 2])])
            robots = s[None, :, :2] + steps * vel[None]  # constant-velocity guess
            obstacles = np.concatenate([walkers, robots], axis=1)
            radii = np.concatenate(
                [np.full(walkers.shape[1], CONTACT_RADIUS_M), core.radii[others]]
            )
            p = self.profiles[i]
            out[i], _ = plan_command(
                states[i], self._remaining_targets(i), self.fields[i], obstacles, radii,
                core.limits, p.max_accel_m_s2, p.max_alpha_rad_s2, core.dt, self.cfg,
                core.scenario.events.goal_tolerance_m, core.scenario.events.waypoint_tolerance_m,
            )  # fmt: skip
        return out

    def _walkers_for(self, i: int, steps: np.ndarray, rolled: np.ndarray | None) -> np.ndarray:
        """Walker centres (H, n, 2) robot ``i`` plans against: ``rolled`` (the crowd model's
        forecast) or a constant-velocity one, of every walker or of those its lidar sees now."""
        if self.crowd is None or self.crowd.count == 0:
            return np.zeros((self.horizon, 0, 2))
        core = self.core
        ped = self.crowd.states(core.world._sub(self.crowd, core.ctx))
        seen = np.ones(ped.shape[0], bool)
        if self.cfg.sensed_only:
            x, y, yaw = core.robot_states[i, :3]
            origin = body_point_in_world(x, y, yaw, self.profiles[i].lidar_xyz_m)
            lidar = core.scenario.sensors.lidar
            seen = visible_walkers(
                origin, float(yaw), np.asarray(core.raw_readings[2][i]), ped[:, :2],
                CONTACT_RADIUS_M, np.deg2rad(lidar.fov_deg), lidar.max_range_m,
                view=self._depth_view if self.cfg.depth_view else None,
            )  # fmt: skip
            if self.cfg.memory_s > 0.0:
                seen = self._remembered(i, seen)
        if rolled is not None:
            return rolled[:, seen]
        return ped[None, seen, :2] + steps * ped[None, seen, 2:4]

    def _remembered(self, i: int, seen: np.ndarray) -> np.ndarray:
        """``seen`` (N,) or-ed with the walkers robot ``i`` saw within ``cfg.memory_s`` s of
        this episode (a new episode, or time running backwards, forgets all)."""
        t = self.core.ctx.get_time()
        episode, times = self._last_seen
        if episode is not self.core.episode:
            episode, times = self.core.episode, {}
            self._last_seen = (episode, times)
        last = times.get(i)
        if last is None or last.shape != seen.shape or np.any(last > t + 1e-9):
            last = times[i] = np.full(seen.shape, -np.inf)
        last[seen] = t
        return t - last <= self.cfg.memory_s + 1e-9

    def _remaining_targets(self, i: int) -> np.ndarray:
        targets = self.core.episode.targets[i]
        current = self.core.raw_readings[1][i]
        k = int(np.argmin(np.linalg.norm(targets - current, axis=1)))
        return targets[k:]


class DiagramCore:
    """The view of a built ``World`` and its running context that ``Teacher`` reads (the same
    names as ``env.CrowdCore``), so that the teacher can drive evaluation episodes through the
    world's exported ``robot{i}_command`` ports."""

    def __init__(self, world):
        from crowdsteer.world.robots import get_profile, scenario_limits

        self.world, self.scenario = world, world.scenario
        self.num_robots = world.num_robots
        self.dt = self.scenario.dt_s
        self.limits = scenario_limits(self.scenario)
        self.radii = np.array(
            [get_profile(r.profile).footprint_radius_m for r in self.scenario.robots]
        )
        d = world.diagram
        self._states = d.GetOutputPort("robot_states")
        self._targets = d.GetOutputPort("target")
        self._outcome = d.GetOutputPort("outcome")
        self._ranges = [
            d.GetOutputPort(f"robot{i}_ranges") if d.HasOutputPort(f"robot{i}_ranges") else None
            for i in range(self.num_robots)
        ]
        self.ctx = None
        self.episode = None

    def bind(self, ctx, episode) -> None:
        """Read from ``ctx`` (the world's root context) during ``episode`` from now on."""
        self.ctx, self.episode = ctx, episode

    @property
    def robot_states(self) -> np.ndarray:
        return self._states.Eval(self.ctx).reshape(self.num_robots, 5).copy()

    @property
    def done(self) -> np.ndarray:
        from crowdsteer.world.events import Outcome

        return self._outcome.Eval(self.ctx).astype(int) != Outcome.RUNNING

    @property
    def raw_readings(self) -> tuple[np.ndarray, np.ndarray, list]:
        targets = self._targets.Eval(self.ctx).reshape(self.num_robots, 2).copy()
        ranges = [None if p is None else p.Eval(self.ctx).copy() for p in self._ranges]
        return self.robot_states, targets, ranges


class TeacherCommander:
    """Drives every robot of a controller-less ``World`` with the teacher: ``reset(ctx,
    episode)`` at the start of an episode, then ``commands()`` (R, 2) before each step."""

    def __init__(self, world, cfg: TeacherConfig = TeacherConfig()):
        self.core = DiagramCore(world)
        self.teacher = Teacher(self.core, cfg)

    def reset(self, ctx, episode) -> None:
        self.core.bind(ctx, episode)

    def commands(self) -> np.ndarray:
        return self.teacher.commands()


def check_teacher_scenario(scenario) -> None:
    """Raise ScenarioError when the teacher cannot forecast ``scenario``'s crowd."""
    from crowdsteer.world.scenario import ScenarioError

    if scenario.recorded_crowd is not None:
        raise ScenarioError(
            scenario.source,
            "recorded_crowd",
            "the teacher forecasts simulated pedestrians only; a recorded crowd has no model to "
            "roll forward (use a scene with 'pedestrians')",
        )


def main() -> None:
    import argparse
    import time

    from crowdsteer.learn.env import CrowdCore, EnvConfig

    p = argparse.ArgumentParser(description="Evaluate the privileged teacher on a scenario.")
    p.add_argument("scenario")
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--ped-margin", type=float, default=TeacherConfig.ped_margin_m, help="m")
    p.add_argument("--wall-margin", type=float, default=TeacherConfig.wall_margin_m, help="m")
    p.add_argument("--sensed-only", action="store_true", help="plan against seen walkers only")
    p.add_argument("--constant-velocity", action="store_true", help="walkers keep their velocity")
    p.add_argument("--memory", type=float, default=0.0, help="s a seen walker is remembered")
    p.add_argument("--depth-view", action="store_true", help="also walkers the camera sees")
    a = p.parse_args()
    core = CrowdCore(EnvConfig(scenario=a.scenario, depth=False, terminate_on_r_c=False))
    cfg = TeacherConfig(
        ped_margin_m=a.ped_margin, wall_margin_m=a.wall_margin, sensed_only=a.sensed_only,
        constant_velocity=a.constant_velocity, memory_s=a.memory, depth_view=a.depth_view,
    )  # fmt: skip
    teacher = Teacher(core, cfg)
    counts: dict[str, int] = {}
    for seed in range(a.seed, a.seed + a.episodes):
        core.reset(seed)
        t0, calls, outcome = time.perf_counter(), 0, "running"
        while not core.all_done:
            _, _, _, _, infos = core.step(teacher.commands())
            calls += 1
            outcome = infos[0]["outcome"] if infos[0]["active"] else outcome
        ms = 1e3 * (time.perf_counter() - t0) / max(calls, 1)
        counts[outcome] = counts.get(outcome, 0) + 1
        print(f"{a.scenario} seed {seed}: {outcome} at {calls * core.dt:.1f} s ({ms:.0f} ms/step)")
    print(f"{a.scenario}: teacher outcomes {counts} over {a.episodes} episodes")


if __name__ == "__main__":
    main()
