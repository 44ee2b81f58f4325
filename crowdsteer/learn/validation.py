"""Model selection during training: the validation suite (``validation`` block of the config)
run on the current weights or their moving average, and the ``best.pt`` it keeps.

``ValidationMixin`` is a part of :class:`crowdsteer.learn.train.Trainer` (it uses the trainer's
counters, checkpoints and ``payload``); it lives here so that the trainer's file holds the PPO
loop alone.
"""

from __future__ import annotations

import time

import numpy as np

from crowdsteer.learn.checkpoint import copy_atomic, save_checkpoint


def best_validation(rows: list[dict], row: dict) -> float:
    """The best mean success among earlier validation ``rows`` over the same scene categories
    and episodes per scene as ``row`` (-1 if none): a suite that grew, or one run with more
    seeds per scene (which adds other, not equally hard, episodes), is not compared with the
    old one."""

    def kind(r: dict) -> tuple:
        return frozenset(k for k in r if k.startswith("success/")), r.get("episodes")

    return max((r["success"] for r in rows if kind(r) == kind(row)), default=-1.0)


class ValidationMixin:
    """The trainer's validation runs and ``best.pt``."""

    def _validation_due(self) -> bool:
        every = self.cfg.validation.every
        return bool(every) and self.counters["iteration"] % every == 0

    def _validation_pending(self) -> bool:
        """A resumed run whose last iteration was due a validation that never finished."""
        it = self.counters["iteration"]
        return (
            it > 0 and self._validation_due() and all(r["iteration"] != it for r in self.validation)
        )

    def validate(self, writer=None) -> dict:
        """Evaluate the current weights on the validation scenes; keeps ``best.pt``."""
        from crowdsteer.evaluation.evaluate import evaluate, scene_category

        v, it = self.cfg.validation, self.counters["iteration"]
        self._check_source("validation's workers")
        self.save()
        snap = self.ckpt_dir / f"val-{it:06d}.pt"
        if self.average is None:
            copy_atomic(self.latest, snap)
        else:
            save_checkpoint(snap, self._validated_payload())
        t0 = time.perf_counter()
        summary = evaluate(
            [f"policy:{snap}"], list(v.scenarios), v.episodes, v.seed,
            self.out / "validation" / f"it{it:06d}", workers=max(1, self.cfg.workers),
            replays=False, progress=False,
        )  # fmt: skip
        per = {s: summary[f"policy:{snap}"][s]["success_rate"]["mean"] for s in v.scenarios}
        cats: dict[str, list[float]] = {}
        for s, x in per.items():
            cats.setdefault(scene_category(s), []).append(x)
        row = {
            "iteration": it,
            "env_steps": self.counters["env_steps"],
            "episodes": v.episodes,
            "success": float(np.mean(list(per.values()))),
            **{f"success/{c}": float(np.mean(xs)) for c, xs in sorted(cats.items())},
            "seconds": time.perf_counter() - t0,
        }
        self.validation.append(row)
        best = best_validation(self.validation[:-1], row)
        if row["success"] > best:  # the snapshot's weights, with its own validation row
            self.counters["best_validation_iteration"] = it
            save_checkpoint(self.ckpt_dir / "best.pt", self._validated_payload())
        snap.unlink(missing_ok=True)
        self.save()
        if writer is not None:
            for key, value in row.items():
                if key.startswith("success"):
                    writer.add_scalar(f"validation/{key}", value, it)
            writer.flush()
        if not self.quiet:
            print(f"validation at iteration {it}: {row}")
        return row

    def _validated_payload(self) -> dict:
        """The checkpoint of what validation evaluates: the current weights, or their average
        (``validation.average``) as ``model``, with the current ones kept as ``model_current``."""
        data = self.payload()
        if self.average is not None:
            decay = self.cfg.validation.average
            data = {**data, "model": self.average, "model_current": data["model"],
                    "weights": f"moving average, decay {decay} per iteration"}  # fmt: skip
        return data
