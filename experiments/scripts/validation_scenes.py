"""Per-scene outcomes of a training run's validation points, and the scenes that changed between
them.

    python experiments/scripts/validation_scenes.py 1600 1650 [--run DIR] [--same-scenes]
        [--episodes K]

Reads ``validation/itNNNNNN/results.csv`` of the run (written by every validation; not committed,
so only points validated on this machine are there) and prints, per category, one line per scene
with each point's outcomes (``g`` goal, ``c`` collision, ``t`` timeout, one letter per episode),
then the goals per category, the walker categories (narrow, occluded, dense) and the walker-free
ones, and the scenes whose goal count differs between the first and the last point. With
``--same-scenes`` only scenes every point validated count (a suite that grew between points).
Episodes are cut to the first ``--episodes`` of each scene (default: the fewest any point ran),
so that points run with 8 and with 3 episodes per scene compare on the same seeds. A reading
aid for judging a recipe change; it never selects a model.
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections import defaultdict
from pathlib import Path

from crowdsteer.learn.validation import WALKER_CATEGORIES as WALKER


def outcomes(run: Path, iteration: int) -> dict[str, str]:
    """Scene name -> one letter per episode, in episode order."""
    path = run / "validation" / f"it{iteration:06d}" / "results.csv"
    if not path.is_file():
        sys.exit(f"{path}: no such file (this point was not validated here)")
    rows = defaultdict(list)
    with path.open() as f:
        for r in csv.DictReader(f):
            rows[r["scenario"]].append((int(r["episode"]), r["outcome"][:1]))
    return {s: "".join(o for _, o in sorted(v)) for s, v in rows.items()}


def category(scene: str) -> str:
    return scene.split("-")[1] if scene.startswith("val-") else scene


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("iterations", type=int, nargs="+")
    p.add_argument("--run", type=Path, default=Path("experiments/campaign/crowdsteer-cpu-campaign"))
    p.add_argument("--same-scenes", action="store_true")
    p.add_argument("--episodes", type=int, help="episodes per scene counted (the first K)")
    args = p.parse_args()
    points = {i: outcomes(args.run, i) for i in args.iterations}
    k = args.episodes or min(len(o) for v in points.values() for o in v.values())
    points = {i: {s: o[:k] for s, o in v.items()} for i, v in points.items()}
    scenes = sorted(set().union(*points.values()))
    if args.same_scenes:
        scenes = [s for s in scenes if all(s in o for o in points.values())]
    by_cat = defaultdict(list)
    for s in scenes:
        by_cat[category(s)].append(s)
    print(f"first {k} episodes per scene")
    print("scene".ljust(18) + "".join(f"{i:>10}" for i in args.iterations))
    totals = {i: defaultdict(int) for i in args.iterations}
    for cat in sorted(by_cat):
        for s in by_cat[cat]:
            line = s.ljust(18)
            for i, o in points.items():
                line += f"{o.get(s, '-'):>10}"
                totals[i][cat] += o.get(s, "").count("g")
            print(line)
    print()
    for cat in sorted(by_cat):
        print(f"goals {cat}".ljust(18) + "".join(f"{totals[i][cat]:>10}" for i in args.iterations))
    for name, walker in (("walker", True), ("walker-free", False)):
        row = [sum(v for c, v in totals[i].items() if (c in WALKER) == walker)
               for i in args.iterations]  # fmt: skip
        print(f"goals {name}".ljust(18) + "".join(f"{v:>10}" for v in row))
    first, last = points[args.iterations[0]], points[args.iterations[-1]]
    goals = [(s, first.get(s, "").count("g"), last.get(s, "").count("g")) for s in scenes]
    changed = [(s, a, b) for s, a, b in goals if a != b]
    print(f"\n{len(changed)} scenes changed from {args.iterations[0]} to {args.iterations[-1]}:")
    for s, a, b in changed:
        print(f"  {s}: {a} -> {b}")


if __name__ == "__main__":
    main()
