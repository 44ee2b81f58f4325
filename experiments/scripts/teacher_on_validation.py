"""The campaign's labelling teacher (sensed-only, its margins) on the validation episodes: the
success its students imitate, per scene, on the seeds `train` validates with. ``--scenes`` runs
other scenarios (to diagnose a labeller, never to select a model).

    python experiments/scripts/teacher_on_validation.py [--episodes 4] [--seed 7000]
        [--scenes val-narrow-0,...]   (default: the validation suite, val-*)
        [--wall-margin M]             (override the config's teacher_wall_margin_m, m)
        [--constant-velocity]         (extrapolate seen walkers at their current velocity
                                       instead of the crowd model's forecast)
        [--memory S]                  (teacher_memory_s override: seen walkers kept S s)
        [--depth-view]                (teacher_depth_view: also walkers in the camera's view)
        [--turn-change-weight W]      (teacher_turn_change_weight override, m per w range)
        [--pass-side-weight W]        (teacher_pass_side_weight override, m per body passed
                                       on its wrong side: keep right)
        [--wall-comfort M]            (teacher_wall_comfort_m override: soft cost below M m
                                       of wall clearance)
        [--ped-margin M]              (teacher_margin_m override: clearance kept to walkers)
        [--v-change-weight W]         (teacher_v_change_weight override, m per v_max of a
                                       first command's v away from the current v)

Besides outcomes it prints, per scene, how often the labeller's consecutive commands flip the
sign of w (|w| > 5% of w_max both times) and change v by more than a quarter of v_max: the
inconsistency a student that regresses its labels averages over.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np

from crowdsteer.evaluation.episode import run_episode
from crowdsteer.learn.teacher import TeacherCommander
from crowdsteer.learn.train_config import load_train_config
from crowdsteer.learn.warmstart import teacher_config
from crowdsteer.world.builder import build_world
from crowdsteer.world.geometry import min_distance
from crowdsteer.world.scenario import expand_scenarios, load_scenario


class _Recording(TeacherCommander):
    """The teacher as the episode's controller, keeping robot 0's commands."""

    def __init__(self, world, cfg):
        super().__init__(world, cfg)
        self.log: list[np.ndarray] = []  # the current episode's commands
        self.path: list[np.ndarray] = []  # and robot 0's positions (m, world frame)

    def commands(self) -> np.ndarray:
        out = super().commands()
        self.log.append(out[0].copy())
        self.path.append(self.core.robot_states[0, :2])
        return out


def _inconsistency(episodes: list[np.ndarray], limits) -> tuple[float, float]:
    """Shares of consecutive command pairs (over all ``episodes``, each (T, 2)) that flip the
    sign of w, and that change v by more than v_max / 4."""
    flips = jumps = pairs = 0
    for c in episodes:
        if len(c) < 2:
            continue
        w = c[:, 1] / limits.w_max
        turn = np.abs(w) > 0.05
        flips += int(np.sum(turn[1:] & turn[:-1] & (np.sign(w[1:]) != np.sign(w[:-1]))))
        jumps += int(np.sum(np.abs(np.diff(c[:, 0])) > 0.25 * limits.v_max))
        pairs += len(c) - 1
    return flips / max(pairs, 1), jumps / max(pairs, 1)


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--episodes", type=int, default=4)
    p.add_argument("--seed", type=int, default=7000)
    p.add_argument("--config", default="crowdsteer-cpu-campaign")
    p.add_argument("--scenes", default=",".join(expand_scenarios(["val-*"])),
                   help="comma-separated scenario names")  # fmt: skip
    p.add_argument("--wall-margin", type=float, help="teacher_wall_margin_m override (m)")
    p.add_argument(
        "--constant-velocity",
        action="store_true",
        help="teacher_constant_velocity override: no forecast of where walkers go",
    )
    p.add_argument("--memory", type=float, help="teacher_memory_s override (s)")
    p.add_argument("--depth-view", action="store_true", help="teacher_depth_view override")
    p.add_argument("--turn-change-weight", type=float, help="teacher_turn_change_weight override")
    p.add_argument("--pass-side-weight", type=float, help="teacher_pass_side_weight override")
    p.add_argument("--wall-comfort", type=float, help="teacher_wall_comfort_m override (m)")
    p.add_argument("--ped-margin", type=float, help="teacher_margin_m override (m)")
    p.add_argument("--v-change-weight", type=float, help="teacher_v_change_weight override")
    args = p.parse_args()
    tcfg = teacher_config(load_train_config(args.config))
    if args.wall_margin is not None:
        tcfg = dataclasses.replace(tcfg, wall_margin_m=args.wall_margin)
    if args.memory is not None:
        tcfg = dataclasses.replace(tcfg, memory_s=args.memory)
    if args.depth_view:
        tcfg = dataclasses.replace(tcfg, depth_view=True)
    if args.constant_velocity:
        tcfg = dataclasses.replace(tcfg, constant_velocity=True)
    if args.turn_change_weight is not None:
        tcfg = dataclasses.replace(tcfg, turn_change_weight=args.turn_change_weight)
    if args.pass_side_weight is not None:
        tcfg = dataclasses.replace(tcfg, pass_side_weight=args.pass_side_weight)
    if args.wall_comfort is not None:
        tcfg = dataclasses.replace(tcfg, wall_comfort_m=args.wall_comfort)
    if args.ped_margin is not None:
        tcfg = dataclasses.replace(tcfg, ped_margin_m=args.ped_margin)
    if args.v_change_weight is not None:
        tcfg = dataclasses.replace(tcfg, v_change_weight=args.v_change_weight)
    out = {}
    for name in args.scenes.split(","):
        world = build_world(load_scenario(name), lidar=True, depth=False)
        commander = _Recording(world, tcfg)
        t0 = time.perf_counter()
        outcomes, logs, least = [], [], []
        rects, circles = world.static_map
        for k in range(args.episodes):
            commander.log, commander.path = [], []
            outcomes.append(run_episode(world, args.seed + k, False, commander).outcomes[0])
            logs.append(np.array(commander.log))
            gaps = min_distance(np.array(commander.path), rects, circles)
            least.append(float(gaps.min()) - commander.core.radii[0])
        flips, jumps = _inconsistency(logs, commander.core.limits)
        out[name] = outcomes
        print(name, outcomes, f"w flips {flips:.3f}, v jumps {jumps:.3f} per step,",
              f"least wall clearance {np.median(least):.3f} m,",
              f"{time.perf_counter() - t0:.0f} s", flush=True)  # fmt: skip
    goals = sum(o == "goal" for v in out.values() for o in v)
    print(json.dumps({"teacher": vars(tcfg) if hasattr(tcfg, "__dict__") else str(tcfg),
                      "goal": goals, "episodes": sum(map(len, out.values())), "outcomes": out},
                     default=str))  # fmt: skip


if __name__ == "__main__":
    main()
