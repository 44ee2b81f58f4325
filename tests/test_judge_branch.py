"""The branch-rule arithmetic of ``experiments/scripts/judge_branch.py``."""

import csv
import importlib.util
from pathlib import Path

_PATH = Path(__file__).resolve().parents[1] / "experiments" / "scripts" / "judge_branch.py"
_spec = importlib.util.spec_from_file_location("judge_branch", _PATH)
judge = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(judge)


def test_verdict_adopts_runs_on_and_drops():
    line = [(39, 12), (57, 21)]  # 96 successes, 33 walker
    assert judge.verdict([(48, 17), (48, 16)], line, 0.9, 5) == "adopted"
    # short on walker, within 0.9 overall and rising by 5 or more: one more look
    assert judge.verdict([(40, 10), (50, 12)], line, 0.9, 5) == "runs on"
    # within 0.9 but not rising
    assert judge.verdict([(45, 10), (45, 12)], line, 0.9, 5) == "dropped"
    # rising but short of 0.9 of the line
    assert judge.verdict([(30, 10), (50, 12)], line, 0.9, 5) == "dropped"


def test_counts_from_results_and_from_rates_agree(tmp_path):
    cats = ["chicane", "dense", "narrow", "occluded", "pinch", "static"]
    out = tmp_path / "validation" / "it000080"
    out.mkdir(parents=True)
    rows, rates = [], {}
    for ci, cat in enumerate(cats):
        wins = 0
        for scene in range(8):
            for ep in range(2):
                win = int((scene + ep + ci) % 3 == 0)
                wins += win
                rows.append({"scenario": f"val-{cat}-{scene}", "seed": 7000 + ep, "robot": 0,
                             "success": float(win)})  # fmt: skip
        rates[f"success/val-{cat}"] = wins / 16
    with open(out / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    from_results = judge.counts(tmp_path, 80, 16)
    (out / "results.csv").unlink()
    with open(tmp_path / "validation.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["iteration", *rates])
        w.writeheader()
        w.writerow({"iteration": 80, **rates})
    assert judge.counts(tmp_path, 80, 16) == from_results
    walker = sum(r["success"] for r in rows if r["scenario"].split("-")[1] in judge.WALKER)
    assert from_results == (sum(r["success"] for r in rows), walker)
