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
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

from crowdsteer.evaluation.episode import run_episode
from crowdsteer.learn.teacher import TeacherCommander
from crowdsteer.learn.train import teacher_config
from crowdsteer.learn.train_config import load_train_config
from crowdsteer.world.builder import build_world
from crowdsteer.world.scenario import expand_scenarios, load_scenario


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
    out = {}
    for name in args.scenes.split(","):
        world = build_world(load_scenario(name), lidar=True, depth=False)
        commander = TeacherCommander(world, tcfg)
        t0 = time.perf_counter()
        outcomes = [run_episode(world, args.seed + k, False, commander).outcomes[0]
                    for k in range(args.episodes)]  # fmt: skip
        out[name] = outcomes
        print(name, outcomes, f"{time.perf_counter() - t0:.0f} s", flush=True)
    goals = sum(o == "goal" for v in out.values() for o in v)
    print(json.dumps({"teacher": vars(tcfg) if hasattr(tcfg, "__dict__") else str(tcfg),
                      "goal": goals, "episodes": sum(map(len, out.values())), "outcomes": out},
                     default=str))  # fmt: skip


if __name__ == "__main__":
    main()
