"""How well do training-run checkpoints drive generated scenes they never trained on? Paired
success on a fixed held-out set of generated scenes, in the batched (training) world.

    python experiments/scripts/heldout_generalization.py --out runs/heldout \
        --checkpoint main=runs/a/checkpoints/latest.pt --checkpoint branch=runs/b/latest.pt \
        [--tight 48] [--crowd 16] [--first-seed 900000] [--episodes 2] [--seed 7000]

The held-out scenes use generator seeds from ``--first-seed`` (far above every training block's
seeds and below ``procgen.VALIDATION_SEED``, the validation suite's): ``--tight`` scenes of the
``tight`` preset then ``--crowd`` of ``crowd``, the training runs' mix. Every checkpoint drives
the same scenes with the same episode seeds (every episode of a group of scenes in one batch,
the policy's mean action, no r_c stop: ``crowdsteer evaluate --world batched``'s rules), so the
comparison is paired per (scene, episode). A measure for choosing between
branches of a training run; model selection and every reported figure stay in the Diagram.
Prints JSON: per checkpoint the success, collision and timeout rates overall and per preset;
per pair the episodes only one of the two reached the goal in, and an exact two-sided sign-test
p-value on those discordant episodes.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from crowdsteer.evaluation.metrics import sign_test_p
from crowdsteer.world.procgen import PRESETS, VALIDATION_SEED, generate


def heldout_scenes(folder: Path, tight: int, crowd: int, first_seed: int) -> list[str]:
    """Scenario files of the held-out set (written once; the same seeds give the same files)."""
    if first_seed + tight + crowd > VALIDATION_SEED:
        raise SystemExit(f"--first-seed: seeds up to {first_seed + tight + crowd} reach the "
                         f"validation suite's ({VALIDATION_SEED} up)")  # fmt: skip
    paths = []
    for j in range(tight + crowd):
        preset = "tight" if j < tight else "crowd"
        seed = first_seed + j
        path = folder / f"held-{preset}-{seed}.yaml"
        if not path.is_file():
            path = generate(seed, PRESETS[preset], name=path.stem).write(folder)
        paths.append(str(path))
    return paths


def drive_heldout(checkpoint: str, scenes: list[str], episodes: int, seed: int) -> list[dict]:
    """One row per robot-episode (scenario, episode, robot, outcome flags): every episode of
    every scene stepped in one batch per group of scenes one batched model may hold, the
    policy's mean action, episodes ending on the monitor's outcomes (goal, collision, time)."""
    from crowdsteer.batched.env import BatchedCore, BatchedEnvConfig
    from crowdsteer.batched.model import model_groups, put_model
    from crowdsteer.evaluation.batched_eval import method_driver
    from crowdsteer.world.events import Outcome
    from crowdsteer.world.scenario import load_scenario

    groups = model_groups([load_scenario(path) for path in scenes])
    rows = []
    for group in groups:
        n = len(group) * episodes
        core = BatchedCore(BatchedEnvConfig(batch=n, terminate_on_r_c=False), put_model(group))
        scene_of = np.repeat(np.arange(len(group)), episodes)
        episode_of = np.tile(np.arange(episodes), len(group))
        obs = core.reset(np.arange(n), seed + episode_of, scene_of)
        drive = method_driver("crowdsteer-cpu", checkpoint, core, group[0])
        st = core.state
        limit = int(np.ceil(max(sc.time_limit_s for sc in group) / group[0].dt_s)) + 1
        for _ in range(limit):
            if np.all(st.outcome != Outcome.RUNNING):
                break
            obs, *_ = core.step(drive(obs, st))
        for b in range(n):
            for i in range(core.num_robots):
                o = Outcome(int(st.outcome[b, i]))
                rows.append({"scenario": group[scene_of[b]].name, "episode": int(episode_of[b]),
                             "robot": i, "success": o == Outcome.GOAL,
                             "collision": o == Outcome.COLLISION,
                             "timeout": o in (Outcome.TIMEOUT, Outcome.RUNNING)})  # fmt: skip
    return rows


def rates(rows: list[dict]) -> dict:
    n = len(rows)
    return {k: round(sum(bool(r[k]) for r in rows) / n, 4) for k in ("success", "collision",
            "timeout")} | {"n": n}  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--checkpoint", action="append", required=True, help="NAME=PATH (repeatable)")
    ap.add_argument("--tight", type=int, default=48)
    ap.add_argument("--crowd", type=int, default=16)
    ap.add_argument("--first-seed", type=int, default=900_000)
    ap.add_argument("--episodes", type=int, default=2)
    ap.add_argument("--seed", type=int, default=7000)
    args = ap.parse_args()
    named = dict(item.split("=", 1) for item in args.checkpoint)
    scenes = heldout_scenes(args.out / "scenes", args.tight, args.crowd, args.first_seed)
    results: dict = {}
    for name, ckpt in named.items():
        rows = drive_heldout(ckpt, scenes, args.episodes, args.seed)
        results[name] = {(r["scenario"], r["episode"], r["robot"]): r for r in rows}
    report: dict = {"scenes": len(scenes), "episodes_per_scene": args.episodes,
                    "first_seed": args.first_seed, "checkpoints": {}, "pairs": []}  # fmt: skip
    for name, res in results.items():
        rows = list(res.values())
        by = {p: rates([r for r in rows if f"-{p}-" in r["scenario"]]) for p in ("tight", "crowd")}
        report["checkpoints"][name] = {"path": named[name], **rates(rows), **by}
    names = list(results)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            keys = results[a].keys()
            a_only = sum(results[a][k]["success"] and not results[b][k]["success"] for k in keys)
            b_only = sum(results[b][k]["success"] and not results[a][k]["success"] for k in keys)
            p = round(sign_test_p(a_only, b_only), 4)
            report["pairs"].append({"a": a, "b": b, "a_only": a_only, "b_only": b_only,
                                    "sign_test_p": p})  # fmt: skip
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
