"""Apply a branch rule of `docs/experiments.md` to two runs' Diagram validations.

    python experiments/scripts/judge_branch.py \
        --branch runs/from-open 320 400 --line runs/floor 880 960 [--within 0.9] [--rise 5]

Each side's validations are summed: successes over all episodes and over the walker categories
(narrow, occluded, dense). The branch is **adopted** if both its sums are at least the line's;
it **runs on** if it is short of either but its overall sum is at least ``--within`` times the
line's and its last validation is above its first by at least ``--rise`` episodes; otherwise it
is **dropped**. Beside the verdict: a two-sided paired sign test over the episodes both sides ran
(the i-th branch validation paired with the i-th line validation, episodes keyed by scenario,
seed and robot), from each validation's ``results.csv`` where the run still has it
(``RUN/validation/itNNNNNN/``); a packed run keeps only ``validation.csv``, whose per-category
rates give the sums (``--per-category`` episodes each) but no pairing.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

from crowdsteer.evaluation.metrics import sign_test_p
from crowdsteer.learn.validation import WALKER_CATEGORIES as WALKER


def episodes(run: Path, it: int) -> dict[tuple[str, str, str], float] | None:
    """Success (0/1) per (scenario, seed, robot) of validation ``it``, or None if not kept."""
    path = run / "validation" / f"it{it:06d}" / "results.csv"
    if not path.exists():
        return None
    with open(path) as f:
        rows = csv.DictReader(f)
        return {(r["scenario"], r["seed"], r["robot"]): float(r["success"]) for r in rows}


def counts(run: Path, it: int, per_category: int) -> tuple[int, int]:
    """(successes, walker-category successes) of validation ``it`` of ``run``."""
    eps = episodes(run, it)
    if eps is not None:
        total = sum(eps.values())
        walker = sum(v for (s, _, _), v in eps.items() if s.split("-")[1] in WALKER)
        return round(total), round(walker)
    with open(run / "validation.csv") as f:
        rows = {int(r["iteration"]): r for r in csv.DictReader(f)}
    if it not in rows:
        raise SystemExit(f"{run / 'validation.csv'}: no validation at iteration {it}")
    row = rows[it]
    rates = {k.split("/val-")[1]: float(v) for k, v in row.items() if k.startswith("success/val-")}
    total = sum(rates.values()) * per_category
    walker = sum(rates[c] for c in WALKER) * per_category
    return round(total), round(walker)


def verdict(
    branch: list[tuple[int, int]], line: list[tuple[int, int]], within: float, rise: int
) -> str:
    """The rule's outcome from per-validation (successes, walker successes) of both sides."""
    bt, bw = sum(c[0] for c in branch), sum(c[1] for c in branch)
    lt, lw = sum(c[0] for c in line), sum(c[1] for c in line)
    if bt >= lt and bw >= lw:
        return "adopted"
    if bt >= within * lt and branch[-1][0] - branch[0][0] >= rise:
        return "runs on"
    return "dropped"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--branch", nargs="+", required=True, metavar="RUN IT")
    ap.add_argument("--line", nargs="+", required=True, metavar="RUN IT")
    ap.add_argument("--within", type=float, default=0.9)
    ap.add_argument("--rise", type=int, default=5)
    ap.add_argument("--per-category", type=int, default=16)
    args = ap.parse_args()
    (b_run, *b_its), (l_run, *l_its) = args.branch, args.line
    if not b_its or len(b_its) != len(l_its):
        raise SystemExit("--branch and --line need a run and the same number of iterations")
    b_run, l_run = Path(b_run), Path(l_run)
    b = [counts(b_run, int(i), args.per_category) for i in b_its]
    l_ = [counts(l_run, int(i), args.per_category) for i in l_its]
    for name, its, c in (("branch", b_its, b), ("line", l_its, l_)):
        per = ", ".join(f"{i}: {t} (walker {w})" for i, (t, w) in zip(its, c, strict=True))
        tot = sum(x[0] for x in c)
        print(f"{name}: {per}; sum {tot} (walker {sum(x[1] for x in c)})")
    a_only = b_only = paired = 0
    for bi, li in zip(b_its, l_its, strict=True):
        eb, el = episodes(b_run, int(bi)), episodes(l_run, int(li))
        if eb is None or el is None:
            continue
        for k in set(eb) & set(el):
            paired += 1
            a_only += eb[k] > el[k]
            b_only += el[k] > eb[k]
    if paired:
        p = sign_test_p(a_only, b_only)
        print(f"paired over {paired} episodes: branch-only {a_only}, line-only {b_only}, p {p:.3f}")
    else:
        print("paired test: no results.csv kept on one side")
    print(f"verdict: {verdict(b, l_, args.within, args.rise)}")


if __name__ == "__main__":
    main()
