"""A clairvoyant upper bound on success: could *any* robot of the scenario's size and top speed
reach the goal in time, knowing every pedestrian's future path?

The bound ignores the diff-drive's turn-rate limit (the robot is a holonomic disc) and replays the
crowd with the robot invisible to it, so it holds for scenes of robot-blind walkers (the test
scenarios): there the crowd's future does not depend on the robot. Reachability is propagated on a
grid: the set of cells the robot can occupy at step t+1 is the set at step t grown by
``v_max * dt`` and cut by the cells free at t+1.

    python -m crowdsteer.evaluation.feasibility narrow-ped --seed 1000 --episodes 10
"""

from __future__ import annotations

import sys
import time

import numpy as np


def disc_offsets(radius_cells: float, slack: float = 0.5) -> list[tuple[int, int]]:
    """Grid offsets within ``radius_cells + slack`` of the origin (the one-step move set).

    The half-cell slack keeps the bound optimistic: without it a move between grid directions is
    shorter than ``v_max * dt`` and the grid robot is slower than the real one off the axes."""
    r = radius_cells + slack
    n = int(r)
    return [(i, j) for i in range(-n, n + 1) for j in range(-n, n + 1)
            if i * i + j * j <= r * r + 1e-9]  # fmt: skip


def dilate(mask: np.ndarray, offsets: list[tuple[int, int]]) -> np.ndarray:
    """Boolean dilation of a 2-D mask by the offsets (cells beyond the border are dropped)."""
    out = np.zeros_like(mask)
    nx, ny = mask.shape
    for i, j in offsets:
        out[max(i, 0) : nx + min(i, 0), max(j, 0) : ny + min(j, 0)] |= mask[
            max(-i, 0) : nx + min(-i, 0), max(-j, 0) : ny + min(-j, 0)
        ]
    return out


def reach_time(free_masks, start: tuple[int, int], goal: np.ndarray, offsets, dt: float):
    """First time (s) at which the reachable set meets ``goal``, or None if it never does.

    ``free_masks`` yields the free-cell mask after each step of ``dt`` seconds; the robot starts in
    cell ``start`` at time 0 and may stay or move to any offset cell per step."""
    reach = np.zeros_like(goal)
    reach[start] = True
    for k, free in enumerate(free_masks, start=1):
        reach = dilate(reach, offsets) & free
        if not reach.any():
            return None
        if (reach & goal).any():
            return k * dt
    return None


def clairvoyant_reach_time(name: str, seed: int, res: float = 0.05) -> float | None:
    """The bound for episode ``seed`` of scenario ``name`` (robot 0; time in s or None)."""
    from crowdsteer.world.builder import build_world
    from crowdsteer.world.crowd import CONTACT_RADIUS_M, initial_state
    from crowdsteer.world.crowd_kernel import pedestrian_step_compiled
    from crowdsteer.world.dwa import planning_bounds
    from crowdsteer.world.lps import clearance_grid
    from crowdsteer.world.robots import get_profile
    from crowdsteer.world.scenario import load_scenario

    sc = load_scenario(name)
    world = build_world(sc, lidar=False, depth=False)
    rects, circles = world.static_map
    radius = get_profile(sc.robots[0].profile).footprint_radius_m
    clearance, xs, ys = clearance_grid(
        rects, circles, planning_bounds(rects, circles, pad=0.0), res
    )
    static_free = clearance >= radius
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    cells = np.column_stack([gx.ravel(), gy.ravel()])
    ep = world.sample(seed)
    start, goal_xy = ep.robot_poses[0, :2], ep.goals[0]
    goal = np.hypot(gx - goal_xy[0], gy - goal_xy[1]) <= sc.events.goal_tolerance_m
    crowd, plan = world.crowd, ep.pedestrians

    def masks():
        state = initial_state(plan) if crowd is not None else np.zeros((0, 6))
        nobody = np.array([[1e4, 1e4]])  # robot-blind: the crowd never sees the robot
        for k in range(int(round(sc.time_limit_s / sc.dt_s))):
            if len(state):
                state = pedestrian_step_compiled(
                    state, plan, k * sc.dt_s, crowd.walls, nobody, sc.dt_s, crowd.params
                )
                d = np.linalg.norm(cells[:, None, :] - state[None, :, :2], axis=-1).min(axis=1)
                yield static_free & (d >= radius + CONTACT_RADIUS_M).reshape(gx.shape)
            else:
                yield static_free

    start_cell = (int(np.argmin(np.abs(xs - start[0]))), int(np.argmin(np.abs(ys - start[1]))))
    offsets = disc_offsets(sc.limits.v_max * sc.dt_s / res)
    return reach_time(masks(), start_cell, goal, offsets, sc.dt_s)


def main(argv: list[str] | None = None) -> int:
    from crowdsteer.cli_args import COUNT, SEED, Parser
    from crowdsteer.errors import InputError

    first = __doc__.split("\n\n")[0].replace("\n", " ")
    p = Parser(prog="python -m crowdsteer.evaluation.feasibility", description=first)
    p.add_argument("scenario", help="shipped scenario name or path to a scenario YAML file")
    p.add_argument("--seed", type=SEED, default=1000, help="episode k uses seed S + k")
    p.add_argument("--episodes", type=COUNT, default=10, help="episodes (seeds) to check")
    a = p.parse_args(argv)
    hits, t_all = 0, time.perf_counter()
    try:
        for k, s in enumerate(range(a.seed, a.seed + a.episodes)):
            t0 = time.perf_counter()
            t = clairvoyant_reach_time(a.scenario, s)
            hits += t is not None
            what = f"reachable at {t:.1f} s" if t is not None else "not reachable"
            print(f"[{k + 1}/{a.episodes}] {a.scenario} seed {s}: {what} "
                  f"({time.perf_counter() - t0:.0f} s)", flush=True)  # fmt: skip
    except InputError as exc:
        print(f"{p.prog}: error: {exc}", file=sys.stderr)
        return 2
    print(f"{a.scenario}: clairvoyant bound {hits / a.episodes:.2f} ({hits} of {a.episodes} "
          f"episodes reachable; {time.perf_counter() - t_all:.0f} s in all)")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
