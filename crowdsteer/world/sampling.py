"""Per-episode randomization: every random draw of an episode comes from its seed, here."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crowdsteer.world.crowd import END_LOOP, END_STOP, PedestrianPlan
from crowdsteer.world.geometry import min_distance
from crowdsteer.world.robots import get_profile
from crowdsteer.world.scenario import PedestrianGroupSpec, Pose2, Range, Scenario, ScenarioError

_MAX_TRIES = 200
DEFAULT_SPACING_M = 0.6  # least centre distance between spawned pedestrians (scenario default)


@dataclass
class EpisodeSpec:
    """Everything random about one episode."""

    seed: int
    robot_poses: np.ndarray  # (R, 3) x, y, yaw
    targets: list[np.ndarray]  # per robot (K_i, 2): waypoints then goal
    pedestrians: PedestrianPlan
    recorded_time_offset_s: float = 0.0

    @property
    def goals(self) -> np.ndarray:
        return np.array([t[-1] for t in self.targets])


def _draw(rng: np.random.Generator, r: Range) -> float:
    return float(r.lo) if r.lo == r.hi else float(rng.uniform(r.lo, r.hi))


def _free(xy: np.ndarray, walls: tuple[np.ndarray, np.ndarray], radius: float) -> bool:
    return bool(min_distance(xy[None, :], *walls)[0] > radius)


class PlacementError(ScenarioError):
    """A seed whose random draws left no free spot for a robot or walker (a crowded region, not a
    broken file): ``World.sample`` then draws again from a seed derived from it."""


def _draw_free_point(
    rng: np.random.Generator,
    pose: Pose2,
    walls,
    radius: float,
    others: list[np.ndarray],
    spacing: float | list[float],
    what: str,
    scenario: Scenario,
) -> np.ndarray:
    """A uniform draw from ``pose``'s box, clear of walls by ``radius`` and at least
    ``spacing`` (one value, or one per point) from every point of ``others``."""
    gaps = [spacing] * len(others) if np.isscalar(spacing) else spacing
    for _ in range(_MAX_TRIES):
        p = np.array([_draw(rng, pose.x), _draw(rng, pose.y)])
        if _free(p, walls, radius) and all(
            np.linalg.norm(p - o) >= g for o, g in zip(others, gaps, strict=True)
        ):
            return p
    raise PlacementError(
        scenario.source,
        what,
        f"no free position found in {_MAX_TRIES} draws (region inside walls?)",
    )


def sample_episode(
    scenario: Scenario, seed: int, walls: tuple[np.ndarray, np.ndarray]
) -> EpisodeSpec:
    """Draw robot starts/goals and the crowd for episode ``seed`` (same seed, same episode)."""
    rng = np.random.default_rng(seed)
    poses, targets, placed = [], [], []
    for i, rs in enumerate(scenario.robots):
        radius = get_profile(rs.profile).footprint_radius_m
        spacing = 2.5 * radius
        start = _draw_free_point(
            rng, rs.start, walls, radius, placed, spacing, f"robots[{i}].start", scenario
        )
        placed.append(start)
        goal = _draw_free_point(rng, rs.goal, walls, radius, [], 0.0, f"robots[{i}].goal", scenario)
        yaw = _draw(rng, rs.start.yaw)
        if rs.face_goal:
            d = (np.array(rs.waypoints[0]) if rs.waypoints else goal) - start
            yaw += float(np.arctan2(d[1], d[0]))
        poses.append([start[0], start[1], yaw])
        targets.append(np.array([*rs.waypoints, goal], float).reshape(-1, 2))
    plan = _sample_crowd(scenario, rng, walls, np.array(placed))
    offset = 0.0
    if scenario.recorded_crowd is not None:
        offset = _draw(rng, scenario.recorded_crowd.time_offset_s)
    return EpisodeSpec(seed, np.array(poses), targets, plan, offset)


RESAMPLE_TRIES = 20  # seeds tried by ``sample_placed`` before a placement error stands


def sample_placed(
    scenario: Scenario, seed: int, walls: tuple[np.ndarray, np.ndarray]
) -> EpisodeSpec:
    """The episode of ``seed``. Where its draws find no free spot (crowded generated scenes),
    seeds derived from it are tried, up to ``RESAMPLE_TRIES`` in all, before the error stands;
    a seed that samples is never changed, so frozen scenes keep their episodes."""
    for k in range(RESAMPLE_TRIES):
        try:
            return sample_episode(
                scenario, seed if k == 0 else (seed * 7919 + k) % (2**31 - 1), walls
            )
        except PlacementError:
            if k == RESAMPLE_TRIES - 1:
                raise
    raise AssertionError("unreachable")


def _sample_crowd(
    scenario: Scenario, rng: np.random.Generator, walls, robot_xy: np.ndarray
) -> PedestrianPlan:
    starts, routes, speeds, aware, groups, ends, t0 = [], [], [], [], [], [], []
    next_group = 0
    for gi, g in enumerate(scenario.pedestrians):
        first = len(starts)  # this group's first walker
        row_x = _draw(rng, g.spawn_x)
        row_y = np.linspace(g.spawn_y.lo, g.spawn_y.hi, g.count)
        for k in range(g.count):
            in_pair = k < 2 * g.pairs
            if g.layout == "row":
                # A rank of people across the corridor: the gaps are fixed by construction.
                start = np.array([row_x, row_y[k]])
                if in_pair and k % 2 == 1:
                    route, speed = routes[-1] + (start - starts[-1]), speeds[-1]
                else:
                    route = _route(g, rng, start)
                    speed = max(0.0, rng.normal(g.speed_mean, g.speed_std))
            elif in_pair and k % 2 == 1:
                # The partner walks beside the first member, on the same route shifted sideways.
                start = _beside(starts[-1], routes[-1][0], walls)
                route = routes[-1] + (start - starts[-1])
                speed = speeds[-1]
            else:
                # The group's own spacing applies within the group (a file of walkers); everyone
                # else, robots included, only needs the default room.
                others = starts + list(robot_xy)
                own = [g.spawn_spacing_m if j >= first else DEFAULT_SPACING_M
                       for j in range(len(starts))]  # fmt: skip
                gaps = own + [DEFAULT_SPACING_M] * len(robot_xy)
                start = _draw_free_point(
                    rng,
                    Pose2(g.spawn_x, g.spawn_y),
                    walls,
                    0.3,
                    others,
                    gaps,
                    f"pedestrians[{gi}].spawn",
                    scenario,
                )
                route = _route(g, rng, start)
                speed = max(0.0, rng.normal(g.speed_mean, g.speed_std))
            starts.append(start)
            routes.append(route)
            speeds.append(0.0 if g.behaviour == "stand" else speed)
            aware.append(g.robot_aware)
            groups.append(next_group + k // 2 if in_pair else -1)
            ends.append(END_LOOP if g.end == "loop" else END_STOP)
            t0.append(_draw(rng, g.start_time_s))
        next_group += g.pairs
    n = len(starts)
    if n == 0:
        return PedestrianPlan.empty()
    k_max = max(len(r) for r in routes)
    padded = np.array([np.vstack([r, np.repeat(r[-1:], k_max - len(r), 0)]) for r in routes])
    lens = np.array([len(r) if s > 0 else 0 for r, s in zip(routes, speeds, strict=True)])
    return PedestrianPlan(
        np.array(starts),
        padded,
        lens,
        np.array(speeds),
        np.array(aware),
        np.array(groups),
        np.array(ends),
        np.array(t0),
    )


def _route(g: PedestrianGroupSpec, rng: np.random.Generator, start: np.ndarray) -> np.ndarray:
    if g.behaviour == "stand" or not g.route:
        return start[None, :].copy()
    pts = np.array(g.route, float)
    if g.layout == "row":
        # Each member of a rank keeps its lane: the route is shifted sideways (along y).
        pts[:, 1] += start[1] - g.spawn_y.mid
    if g.route_jitter_m > 0:
        pts = pts + rng.uniform(-g.route_jitter_m, g.route_jitter_m, pts.shape)
    if g.route_start == "ahead":
        # Join the route at the first point nearer its end than the spawn (the draws above
        # are the same either way, so the rest of the episode is too).
        to_end = np.linalg.norm(pts - pts[-1], axis=1)
        pts = pts[int(np.argmax(to_end < np.linalg.norm(start - pts[-1]))) :]
    return pts


def _beside(start: np.ndarray, first_wp: np.ndarray, walls) -> np.ndarray:
    d = first_wp - start
    n = np.array([-d[1], d[0]]) / max(np.linalg.norm(d), 1e-9)
    for side in (1.0, -1.0):
        p = start + side * 0.7 * n
        if _free(p, walls, 0.3):
            return p
    return start + 0.7 * n
