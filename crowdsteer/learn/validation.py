"""Model selection during training: the validation suite (``validation`` block of the config)
and the rule for ``best.pt``.

``Validator`` decides when a validation is due and evaluates one snapshot of the weights in the
Drake Diagram; the trainer writes the snapshot and ``best.pt`` (``Trainer.validate``).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from crowdsteer.learn.train_config import ValidationConfig

# The validation suite's categories with walkers in them (``val-narrow-*`` etc.): the ones a
# crowd-crossing policy is judged on when a branch rule counts "walker" episodes.
WALKER_CATEGORIES = ("narrow", "occluded", "dense")


def best_validation(rows: list[dict], row: dict) -> float:
    """The best mean success among earlier validation ``rows`` over the same scene categories
    and episodes per scene as ``row`` (-1 if none): a suite that grew, or one run with more
    seeds per scene (which adds other, not equally hard, episodes), is not compared with the
    old one."""

    def kind(r: dict) -> tuple:
        return frozenset(k for k in r if k.startswith("success/")), r.get("episodes")

    return max((r["success"] for r in rows if kind(r) == kind(row)), default=-1.0)


class Validator:
    """The run's validation suite: when it is due and what one run of it measured."""

    def __init__(self, cfg: ValidationConfig, out: Path, workers: int, quiet: bool = False):
        self.cfg, self.out, self.workers, self.quiet = cfg, Path(out), max(1, workers), quiet

    def due(self, iteration: int) -> bool:
        return bool(self.cfg.every) and iteration % self.cfg.every == 0

    def pending(self, iteration: int, rows: list[dict]) -> bool:
        """A resumed run whose last iteration was due a validation that never finished."""
        return (
            iteration > 0 and self.due(iteration) and all(r["iteration"] != iteration for r in rows)
        )

    def evaluate(self, snapshot: Path, iteration: int, env_steps: int) -> dict:
        """The validation row of the policy checkpoint ``snapshot``: mean success over the
        scenes and per scene category, episodes per scene, seconds taken."""
        from crowdsteer.evaluation.evaluate import evaluate, scene_category

        v = self.cfg
        t0 = time.perf_counter()
        summary = evaluate(
            [f"policy:{snapshot}"], list(v.scenarios), v.episodes, v.seed,
            self.out / "validation" / f"it{iteration:06d}", workers=self.workers,
            replays=False, progress=False,
        )  # fmt: skip
        per = {s: summary[f"policy:{snapshot}"][s]["success_rate"]["mean"] for s in v.scenarios}
        cats: dict[str, list[float]] = {}
        for s, x in per.items():
            cats.setdefault(scene_category(s), []).append(x)
        return {
            "iteration": iteration,
            "env_steps": env_steps,
            "episodes": v.episodes,
            "success": float(np.mean(list(per.values()))),
            **{f"success/{c}": float(np.mean(xs)) for c, xs in sorted(cats.items())},
            "seconds": time.perf_counter() - t0,
        }

    def log(self, row: dict, writer=None) -> None:
        if writer is not None:
            for key, value in row.items():
                if key.startswith("success"):
                    writer.add_scalar(f"validation/{key}", value, row["iteration"])
            writer.flush()
        if not self.quiet:
            print(f"validation at iteration {row['iteration']}: {row}")


def validated_payload(payload: dict, average: dict | None, decay: float) -> dict:
    """The checkpoint of what validation evaluates: ``payload``'s weights, or their moving
    ``average`` (``validation.average`` = ``decay``) as ``model`` with the current ones kept as
    ``model_current``."""
    if average is None:
        return payload
    return {**payload, "model": average, "model_current": payload["model"],
            "weights": f"moving average, decay {decay} per iteration"}  # fmt: skip


TRAINING_ONLY = ("optimizer", "history", "torch_rng", "model_average", "model_current")


def policy_payload(payload: dict) -> dict:
    """``payload`` without what only resuming training needs (optimizer state, per-iteration
    history, RNG state, the other set of weights): a checkpoint to evaluate or ship."""
    return {k: v for k, v in payload.items() if k not in TRAINING_ONLY}
