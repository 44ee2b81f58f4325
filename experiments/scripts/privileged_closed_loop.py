"""Drive validation episodes with an actor that reads the simulator's state: would a student
that knew the nearby walkers' true positions and velocities, fitted to the same labels, cross
the crowds its sensor twin fails in?

    python experiments/scripts/privileged_closed_loop.py --model DIR/privileged.pt
        [--scenes val-narrow-0,...] [--categories narrow,occluded,dense] [--per-category 8]
        [--episodes 3] [--seed 7000] [--compare experiments/campaign/.../validation/it001650]

``--model`` is a privileged MLP written by ``privileged_actor_fit.py --save``. Each step it
gets the asymmetric critic's privileged vector (``crowdsteer/learn/privileged.py``: goal,
velocity, the lidar min-pooled to 64 sectors, the six nearest agents' true positions and
velocities), computed from the world's ports by the training environment's own function, and its
mean action (sigmoid / tanh of its output, as the sensor actor's) goes to the robot's command
input. Episodes run through the evaluation's own ``run_episode`` (monitor outcomes, the scene's
time limit, the same episode seeds as ``crowdsteer evaluate --seed``), in a world built with the
lidar and no depth camera. It prints one line per scene (``g`` goal, ``c`` collision, ``t``
timeout per episode) beside the outcomes in ``--compare``'s ``results.csv`` (a validation point
of the sensor actor), then the goals per category. One process; a diagnosis tool, it never
selects a model.
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from privileged_actor_fit import PrivilegedActor  # noqa: E402

from crowdsteer.evaluation.episode import run_episode  # noqa: E402
from crowdsteer.learn.networks import squash  # noqa: E402
from crowdsteer.learn.privileged import present_agents, privileged_vectors  # noqa: E402
from crowdsteer.learn.teacher import DiagramCore  # noqa: E402
from crowdsteer.world.builder import build_world  # noqa: E402
from crowdsteer.world.scenario import load_scenario  # noqa: E402


class PrivilegedCommander:
    """Commands (R, 2) for every robot of a controller-less world from the privileged MLP."""

    def __init__(self, world, model: PrivilegedActor, scale: torch.Tensor):
        self.core = DiagramCore(world)
        d = world.diagram
        self._agents = d.GetOutputPort("agents") if d.HasOutputPort("agents") else None
        self.model, self.scale = model, scale
        self.max_range = world.scenario.sensors.lidar.max_range_m

    def reset(self, ctx, episode) -> None:
        self.core.bind(ctx, episode)

    def commands(self) -> np.ndarray:
        states, targets, ranges = self.core.raw_readings
        walkers = (
            np.zeros((0, 4)) if self._agents is None
            else present_agents(self._agents.Eval(self.core.ctx))
        )  # fmt: skip
        lim = self.core.limits
        feats = privileged_vectors(states, targets, ranges, walkers, lim.v_max, lim.w_max,
                                   self.max_range)  # fmt: skip
        with torch.no_grad():
            raw = self.model.pre_squash({"privileged": torch.from_numpy(np.stack(feats))})
        return squash(raw, self.scale).numpy().astype(float)


def compare_outcomes(folder: Path | None) -> dict[str, str]:
    if folder is None:
        return {}
    rows = defaultdict(list)
    with (folder / "results.csv").open() as f:
        for r in csv.DictReader(f):
            rows[r["scenario"]].append((int(r["episode"]), r["outcome"][:1]))
    return {s: "".join(o for _, o in sorted(v)) for s, v in rows.items()}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--model", required=True, help="a privileged fit (privileged_actor_fit --save)")
    p.add_argument("--scenes", default="", help="comma-separated scenes (else --categories)")
    p.add_argument("--categories", default="narrow,occluded,dense")
    p.add_argument("--per-category", type=int, default=8)
    p.add_argument("--episodes", type=int, default=3)
    p.add_argument("--seed", type=int, default=7000)
    p.add_argument("--compare", help="a validation folder with the sensor actor's results.csv")
    args = p.parse_args()
    torch.set_num_threads(1)
    saved = torch.load(args.model, weights_only=False)
    model = PrivilegedActor(zero_velocity=bool(saved["zero_velocity"]))
    model.load_state_dict(saved["state_dict"])
    model.eval()
    scenes = [s for s in args.scenes.split(",") if s] or [
        f"val-{c}-{k}" for c in args.categories.split(",") for k in range(args.per_category)
    ]
    other = compare_outcomes(Path(args.compare) if args.compare else None)
    goals, others = defaultdict(int), defaultdict(int)
    t0 = time.time()
    for name in scenes:
        world = build_world(load_scenario(name), lidar=True, depth=False)
        letters = ""
        for k in range(args.episodes):
            res = run_episode(world, args.seed + k, commander=PrivilegedCommander(
                world, model, saved["scale"]))  # fmt: skip
            letters += res.outcomes[0][:1]
        cat = name.split("-")[1]
        goals[cat] += letters.count("g")
        ref = other.get(name, "")[: args.episodes]
        others[cat] += ref.count("g")
        print(f"{name:16s} privileged {letters}  sensor {ref or '-'}  ({time.time() - t0:.0f} s)",
              flush=True)  # fmt: skip
    for cat in goals:
        n = args.episodes * sum(1 for s in scenes if s.split("-")[1] == cat)
        print(f"{cat:10s} privileged {goals[cat]}/{n}  sensor {others[cat]}/{n}")
    n = args.episodes * len(scenes)
    print(f"all        privileged {sum(goals.values())}/{n}  sensor {sum(others.values())}/{n}")


if __name__ == "__main__":
    main()
