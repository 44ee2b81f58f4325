"""Where in a walker encounter the student loses it: drive validation episodes with one driver
until a walker first comes near, and with the other from then on.

    python experiments/scripts/handover.py [--checkpoint PATH] [--average] [--near 4.0]
        [--modes student,labeller,student-labeller,labeller-student]
        [--categories narrow,occluded,dense] [--per-category 8] [--episodes 3] [--seed 7000]

Modes: ``student`` and ``labeller`` drive whole episodes; ``student-labeller`` lets the student
drive until a walker's centre first comes within ``--near`` metres of the robot's and the
campaign's labelling teacher from then on (are the states the student approaches in still
passable?); ``labeller-student`` the other way round (does the student pass from the
labeller's approach?). The labeller is asked for its command on every step in every mode that
uses it, so its memory of seen walkers and its turn tie-break are the same as when it labels.
A handover mode's entry ends with the time (s) a walker first came within ``--near`` in each
episode (inf: never). Episodes run in the training environment (``CrowdCore``, episodes end on
contact, not at r_c), with the validation's episode seeds. It prints each scene's outcomes per
mode (``g`` goal, ``c`` collision, ``t`` timeout) and the goals per category. A diagnosis
tool: it never selects a model.
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict

import numpy as np
import torch

from crowdsteer.learn.checkpoint import load_checkpoint, net_kwargs
from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.learn.networks import make_network
from crowdsteer.learn.samples import stack_obs
from crowdsteer.learn.teacher import Teacher
from crowdsteer.learn.train_config import load_train_config
from crowdsteer.learn.warmstart import teacher_config

RUN = "experiments/campaign/crowdsteer-cpu-campaign"
MODES = ("student", "labeller", "student-labeller", "labeller-student")


def episode(
    core: CrowdCore, model, teacher: Teacher, seed: int, mode: str, near: float
) -> tuple[str, float]:
    """One episode of robot 0 in ``mode``: the outcome's first letter and the time (s) a walker
    first came within ``near`` (inf if none did)."""
    obs = core.reset(seed)
    first, second = mode.split("-") if "-" in mode else (mode, mode)
    handed_at = np.inf
    while not core.all_done:
        if handed_at == np.inf and float(core.walker_distances()[0]) < near:
            handed_at = core.ctx.get_time()
        handed = handed_at < np.inf
        driver = second if handed else first
        label = teacher.commands()[0] if "labeller" in mode else None
        if driver == "labeller":
            act = label
        else:
            with torch.no_grad():
                act = model.mean(stack_obs([obs[0]], model.stored_keys))[0].numpy()
        obs, _, term, trunc, infos = core.step(act[None])
        if term[0] or trunc[0]:
            return infos[0]["outcome"][:1], handed_at
    return "t", handed_at


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--checkpoint", default=f"{RUN}/checkpoints/latest.pt")
    p.add_argument("--average", action="store_true", help="the checkpoint's moving average")
    p.add_argument("--near", type=float, default=4.0, help="handover distance (m, centres)")
    p.add_argument("--modes", default=",".join(MODES))
    p.add_argument("--categories", default="narrow,occluded,dense")
    p.add_argument("--per-category", type=int, default=8)
    p.add_argument("--episodes", type=int, default=3)
    p.add_argument("--seed", type=int, default=7000)
    p.add_argument("--config", default="crowdsteer-cpu-campaign")
    args = p.parse_args()
    modes = args.modes.split(",")
    if bad := [m for m in modes if m not in MODES]:
        raise SystemExit(f"--modes: unknown {bad}; choose from {', '.join(MODES)}")
    torch.set_num_threads(1)
    cfg = load_train_config(args.config)
    tcfg = teacher_config(cfg)
    data = load_checkpoint(args.checkpoint)
    weights = data["model_average"] if args.average else data["model"]
    if weights is None:
        raise SystemExit(f"{args.checkpoint}: no model_average (validation.average off?)")
    model = make_network(data["method"], **net_kwargs(data))
    model.load_state_dict(weights)
    model.eval()
    scenes = [f"val-{c}-{k}" for c in args.categories.split(",") for k in range(args.per_category)]
    goals = defaultdict(int)
    t0 = time.time()
    for name in scenes:
        core = CrowdCore(
            EnvConfig(name, reward=cfg.reward, terminate_on_r_c=False,
                      privileged=cfg.ppo.critic == "privileged")
        )  # fmt: skip
        cat = name.split("-")[1]
        teacher = Teacher(core, tcfg)
        line = []
        for mode in modes:
            ends = [episode(core, model, teacher, args.seed + k, mode, args.near)
                    for k in range(args.episodes)]  # fmt: skip
            letters = "".join(e for e, _ in ends)
            goals[cat, mode] += letters.count("g")
            line.append(f"{mode} {letters}")
            if "-" in mode:
                line.append("@" + "/".join(f"{t:.1f}" for _, t in ends))
        print(f"{name:16s} " + "  ".join(line) + f"  ({time.time() - t0:.0f} s)", flush=True)
    cats = args.categories.split(",")
    n = args.episodes * args.per_category
    for cat in cats:
        print(f"{cat:10s} " + "  ".join(f"{m} {goals[cat, m]}/{n}" for m in modes))
    print(
        "all        "
        + "  ".join(f"{m} {sum(goals[c, m] for c in cats)}/{n * len(cats)}" for m in modes)
    )


if __name__ == "__main__":
    main()
