"""Is a training run's validation still improving? Least-squares slope of validation success
against the run's compute hours, from a given iteration on.

    python experiments/scripts/walker_trend.py [--run DIR] [--since 650 1100 1450]
        [--categories narrow occluded dense] [--warm-start-h 0.23]

Reads the run's committed ``metrics.csv`` and ``validation.csv``. Compute hours at a validation
point = the warm start + every PPO iteration's rollout and update seconds before it + every
validation's seconds up to and including it (the main line only; dropped branches' records are
elsewhere). The success of a point is the mean over ``--categories`` of their success rates.
Prints, per ``--since``, the number of points, the hours they span, the slope per 10 h with its
standard error (ordinary least squares, residual variance), and the mean. A reading aid: the
suite grew during the campaign (18 scenes x 8 episodes, then 48 x 3 from iteration 1560), so the
per-category rates of different points rest on different scene sets.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np

from crowdsteer.learn.run_records import compute_hours
from crowdsteer.learn.validation import WALKER_CATEGORIES

RUN = Path("experiments/campaign/crowdsteer-cpu-campaign")


def trend(hours: np.ndarray, success: np.ndarray) -> tuple[float, float]:
    """(slope, its standard error) of ``success`` against ``hours`` by ordinary least squares."""
    a = np.vstack([hours, np.ones_like(hours)]).T
    coef = np.linalg.lstsq(a, success, rcond=None)[0]
    resid = success - a @ coef
    cov = resid @ resid / (len(hours) - 2) * np.linalg.inv(a.T @ a)
    return float(coef[0]), float(np.sqrt(cov[0, 0]))


def points(run: Path, categories: list[str], warm_h: float) -> tuple[np.ndarray, ...]:
    """(iterations, compute hours, success) of every validation point of ``run``."""
    with open(run / "metrics.csv") as f:
        rows = [{k: float(r[k]) for k in ("iteration", "rollout_s", "update_s")}
                for r in csv.DictReader(f)]  # fmt: skip
    ppo_its, ppo_h = compute_hours(rows)  # cumulative hours at the end of each iteration
    with open(run / "validation.csv") as f:
        val = list(csv.DictReader(f))
    its, hrs, succ = [], [], []
    val_s = 0.0
    for r in val:
        it = int(r["iteration"])
        val_s += float(r["seconds"])
        rates = [r.get(f"success/val-{c}", "") for c in categories]
        if any(x == "" for x in rates):  # a category the suite did not have yet
            continue
        its.append(it)  # validation at ``it`` follows PPO iterations 0 .. it - 1
        hrs.append(warm_h + float(np.interp(it - 1, ppo_its, ppo_h)) + val_s / 3600.0)
        succ.append(float(np.mean([float(x) for x in rates])))
    return np.array(its), np.array(hrs), np.array(succ)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--run", type=Path, default=RUN)
    ap.add_argument("--since", type=int, nargs="+", default=[650, 1100, 1450])
    ap.add_argument("--categories", nargs="+", default=list(WALKER_CATEGORIES))
    ap.add_argument("--warm-start-h", type=float, default=0.23)
    args = ap.parse_args()
    its, hrs, succ = points(args.run, args.categories, args.warm_start_h)
    print(f"categories {' '.join(args.categories)}; {len(its)} validation points")
    for lo in args.since:
        keep = its >= lo
        if keep.sum() < 3:
            print(f"from {lo}: fewer than 3 points")
            continue
        slope, se = trend(hrs[keep], succ[keep])
        span = f"{hrs[keep][0]:.1f}-{hrs[keep][-1]:.1f} h"
        print(
            f"from {lo}: {keep.sum()} points, {span}, slope {10 * slope:+.3f} +- "
            f"{10 * se:.3f} per 10 h, mean {succ[keep].mean():.3f}"
        )


if __name__ == "__main__":
    main()
