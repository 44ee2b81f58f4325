"""Where a student parts from its labeller: drive episodes with the student's mean action and ask
the campaign's labelling teacher, at every step, what it would command in the same state.

    python experiments/scripts/student_vs_labeller.py [--checkpoint PATH] [--episodes 4]
        [--seed 7000] [--scenes val-pinch-0,...] [--config crowdsteer-cpu-campaign]
        [--ped-margin M] [--average]

Per episode it prints the outcome (the training environment's; episodes end on contact, not
at r_c, as in evaluation), the median |v - v_label| and |w - w_label| over the episode and
over its last 2 s, the share of steps where the student turns the other way than the label
(both |w| above 10% of w_max), and the mean v of student and label where the wall clearance
is under 0.25 m; and where a walker's centre is within 3 m, the mean v of both, the median
|w - w_label| and the share of turns the other way. A diagnosis tool: it never selects a model.
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np
import torch

from crowdsteer.learn.checkpoint import load_checkpoint, net_kwargs
from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.learn.networks import make_network
from crowdsteer.learn.samples import stack_obs
from crowdsteer.learn.teacher import Teacher
from crowdsteer.learn.train_config import load_train_config
from crowdsteer.learn.warmstart import teacher_config
from crowdsteer.world.geometry import min_distance

RUN = "experiments/campaign/crowdsteer-cpu-campaign"


def episode(core: CrowdCore, model, teacher: Teacher, seed: int) -> dict:
    """One episode of robot 0 driven by ``model``'s mean action; the labels alongside."""
    obs = core.reset(seed)
    rects, circles = core.world.static_map
    rows = []  # (v, w, v_label, w_label, wall clearance m, nearest walker centre m)
    info = {"outcome": "timeout"}
    while not core.all_done:
        label = teacher.commands()[0]
        with torch.no_grad():
            act = model.mean(stack_obs([obs[0]], model.stored_keys))[0].numpy()
        x = core.robot_states[0, :2][None]
        wall = float(min_distance(x, rects, circles)[0]) - float(core.radii[0])
        rows.append((*act, *label, wall, float(core.walker_distances()[0])))
        obs, _, term, trunc, infos = core.step(act[None])
        if term[0] or trunc[0]:
            info = infos[0]
            break
    return {"outcome": info["outcome"], "rows": np.array(rows)}


def summary(rows: np.ndarray, dt: float, w_max: float) -> str:
    dv, dw = np.abs(rows[:, 0] - rows[:, 2]), np.abs(rows[:, 1] - rows[:, 3])
    last = max(1, int(round(2.0 / dt)))
    turn = (np.abs(rows[:, 1]) > 0.1 * w_max) & (np.abs(rows[:, 3]) > 0.1 * w_max)
    flips = np.sign(rows[turn, 1]) != np.sign(rows[turn, 3])
    other_way = float(flips.mean()) if turn.any() else 0.0
    near = rows[:, 4] < 0.25
    v_near = (
        f"v near walls {rows[near, 0].mean():.2f} vs label {rows[near, 2].mean():.2f} "
        f"({near.sum()} steps)"
        if near.any()
        else "never within 0.25 m of a wall"
    )
    walker = rows[:, 5] < 3.0
    w_near = "no walker within 3 m"
    if walker.any():
        t = turn & walker
        w_near = (
            f"walker within 3 m: {walker.sum()} steps, v {rows[walker, 0].mean():.2f} vs label "
            f"{rows[walker, 2].mean():.2f}, |dw| {np.median(dw[walker]):.2f}, other way "
            f"{float((np.sign(rows[t, 1]) != np.sign(rows[t, 3])).mean()) if t.any() else 0:.2f}"
        )
    return (
        f"{w_near}; "
        f"|dv| {np.median(dv):.2f} (last 2 s {np.median(dv[-last:]):.2f}), "
        f"|dw| {np.median(dw):.2f} (last 2 s {np.median(dw[-last:]):.2f}), "
        f"turns the other way {other_way:.2f}, {v_near}"
    )


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--checkpoint", default=f"{RUN}/checkpoints/best.pt")
    p.add_argument("--episodes", type=int, default=4)
    p.add_argument("--seed", type=int, default=7000)
    p.add_argument("--scenes", default="val-pinch-0,val-pinch-1,val-pinch-2")
    p.add_argument("--config", default="crowdsteer-cpu-campaign")
    p.add_argument("--ped-margin", type=float, help="teacher_margin_m override (m)")
    p.add_argument(
        "--average",
        action="store_true",
        help="drive with a training checkpoint's moving average (what validation runs)",
    )
    args = p.parse_args()
    cfg = load_train_config(args.config)
    tcfg = teacher_config(cfg)
    if args.ped_margin is not None:
        tcfg = dataclasses.replace(tcfg, ped_margin_m=args.ped_margin)
    data = load_checkpoint(args.checkpoint)
    weights = data["model"]
    if args.average:
        if data.get("model_average") is None:
            raise SystemExit(f"{args.checkpoint}: no model_average (validation.average off?)")
        weights = data["model_average"]
    for name in args.scenes.split(","):
        core = CrowdCore(
            EnvConfig(name, reward=cfg.reward, terminate_on_r_c=False,
                      privileged=cfg.ppo.critic == "privileged")
        )  # fmt: skip
        lim = core.limits
        model = make_network(data["method"], **net_kwargs(data))
        model.load_state_dict(weights)
        model.eval()
        teacher = Teacher(core, tcfg)
        for k in range(args.episodes):
            ep = episode(core, model, teacher, args.seed + k)
            print(name, args.seed + k, ep["outcome"], f"{len(ep['rows'])} steps,",
                  summary(ep["rows"], core.dt, lim.w_max), flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
