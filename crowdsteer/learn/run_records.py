"""What a training run records besides its checkpoints: per-iteration episode statistics,
TensorBoard scalars, ``metrics.csv``, ``validation.csv``, the reward curve, the config
changes a resumed run makes, and a fingerprint of the code it runs."""

from __future__ import annotations

import csv
import hashlib
import json
from pathlib import Path

import numpy as np

from crowdsteer.errors import InputError
from crowdsteer.world.reward import TERMS

OUTCOMES = ("goal", "collision", "timeout")


def episode_stats(episodes: list[dict]) -> dict[str, float]:
    """Means over the episodes that ended inside one iteration (NaN when none did)."""
    n = len(episodes)
    out: dict[str, float] = {"episodes": float(n)}
    for o in OUTCOMES:
        out[f"{o}_rate"] = sum(e["outcome"] == o for e in episodes) / n if n else float("nan")
    for k in ("return", "length", *TERMS):
        out[f"ep_{k}"] = float(np.mean([e[k] for e in episodes])) if n else float("nan")
    return out


def write_reward_curve(
    history: list[dict], path: Path, title: str, validation: list[dict] | None = None
) -> Path:
    """Mean episode return per iteration (and its 10-iteration running mean once a stage is that
    long); with ``validation`` rows, a second panel of validation success per category."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows_v = validation or []
    fig, axes = plt.subplots(2 if rows_v else 1, 1, figsize=(7, 6.5 if rows_v else 4), dpi=110,
                             sharex=True, squeeze=False)  # fmt: skip
    ax = axes[0, 0]
    for s in sorted({h["stage"] for h in history}):
        rows = [h for h in history if h["stage"] == s and np.isfinite(h["ep_return"])]
        if not rows:
            continue
        its, ret = [h["iteration"] for h in rows], np.array([h["ep_return"] for h in rows])
        # markers while there are few points: a one-iteration run still shows its point
        (line,) = ax.plot(its, ret, lw=0.8, alpha=0.5 if len(rows) >= 10 else 1.0,
                          marker="o" if len(rows) < 20 else None, ms=4,
                          label=f"stage {s}: {rows[0]['stage_name']}")  # fmt: skip
        if len(rows) >= 10:
            run = np.convolve(ret, np.ones(10) / 10, mode="valid")
            ax.plot(its[9:], run, color=line.get_color(), lw=2.0, label="running mean (10)")
    if not ax.lines:
        ax.text(0.5, 0.5, "no episode has ended yet", ha="center", va="center",
                transform=ax.transAxes, color="0.4")  # fmt: skip
    ax.set_ylabel("mean episode return")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    if rows_v:
        bx = axes[1, 0]
        its = [r["iteration"] for r in rows_v]
        bx.plot(its, [r["success"] for r in rows_v], "k-o", lw=2, ms=4, label="all")
        for c in sorted({k for r in rows_v for k in r if k.startswith("success/")}):
            bx.plot(its, [r.get(c, np.nan) for r in rows_v], "-", marker=".", lw=0.9,
                    label=c.split("/", 1)[1])  # fmt: skip
        bx.set_ylabel("validation success")
        bx.set_ylim(-0.02, 1.02)
        bx.grid(alpha=0.3)
        bx.legend(fontsize=7, ncol=3)
    axes[-1, 0].set_xlabel("iteration")
    hours = compute_hours(history)
    if hours is not None:  # the run's own compute clock over the iterations, for long runs
        its, h = hours
        top = axes[0, 0].secondary_xaxis("top", functions=hours_axis(its, h))
        top.set_xticks(hour_ticks(float(h[-1])))
        top.set_xlabel("PPO compute, h (rollouts + updates)", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def compute_hours(history: list[dict]) -> tuple[np.ndarray, np.ndarray] | None:
    """(iterations, cumulative rollout + update hours at their ends), or None without timings
    or with fewer than two rows."""
    rows = [h for h in history if "rollout_s" in h and "update_s" in h]
    if len(rows) < 2:
        return None
    its = np.array([h["iteration"] for h in rows], float)
    secs = np.array([h["rollout_s"] + h["update_s"] for h in rows], float)
    return its, np.cumsum(np.nan_to_num(secs)) / 3600.0


def hours_axis(its: np.ndarray, hours: np.ndarray):
    """(iteration -> hours, hours -> iteration) through the run's compute clock, extended past
    both ends at the run's mean rate. Matplotlib lays a secondary axis out with these over the
    whole plotted range, margins included; functions that clamped at the ends would misplace
    every tick (by ~90 iterations at 33 h)."""
    its, hours = np.asarray(its, float), np.asarray(hours, float)
    rate = (hours[-1] - hours[0]) / max(its[-1] - its[0], 1e-9)

    def forward(x):
        x = np.asarray(x, float)
        y = np.interp(x, its, hours)
        return np.where(x < its[0], hours[0] + (x - its[0]) * rate,
                        np.where(x > its[-1], hours[-1] + (x - its[-1]) * rate, y))  # fmt: skip

    def inverse(y):
        y = np.asarray(y, float)
        x = np.interp(y, hours, its)
        r = max(rate, 1e-12)
        return np.where(y < hours[0], its[0] + (y - hours[0]) / r,
                        np.where(y > hours[-1], its[-1] + (y - hours[-1]) / r, x))  # fmt: skip

    return forward, inverse


def hour_ticks(end_h: float, most: int = 8) -> list[float]:
    """Round tick positions in hours from 0 to ``end_h``, no more than ``most``. Only those inside
    the run: past its last iteration :func:`hours_axis` is an extrapolation, not a measured
    clock."""
    from matplotlib.ticker import MaxNLocator

    ticks = MaxNLocator(nbins=most - 1, steps=[1, 2, 2.5, 5, 10]).tick_values(0.0, end_h)
    return [float(t) for t in ticks if 0.0 <= t <= end_h + 1e-9]


def write_tables(out: Path, history: list[dict], validation: list[dict], title: str) -> None:
    """``metrics.csv`` (one row per iteration), ``reward_curve.png`` and, once the run has
    validated, ``validation.csv`` in ``out``. Columns: every key of any row, in order of first
    appearance (a resumed run may log statistics its earlier rows lack: their cells stay empty)."""
    keys = list(dict.fromkeys(k for h in history for k in h))
    with open(out / "metrics.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for h in history:
            w.writerow({k: h.get(k) for k in keys})
    write_reward_curve(history, out / "reward_curve.png", title, validation)
    if validation:
        keys = sorted({k for r in validation for k in r}, key=lambda k: (k != "iteration", k))
        with open(out / "validation.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(validation)


def log_row(writer, row: dict) -> None:
    """One iteration's finite numbers as TensorBoard scalars, grouped by kind."""
    step = row["iteration"]
    for key, value in row.items():
        if isinstance(value, float | int) and key not in ("stage", "iteration"):
            if np.isfinite(value):
                writer.add_scalar(_tb_name(key), value, step)
    writer.flush()


def plain(d: dict) -> dict:
    """Tuples as lists, as a stored config holds them."""
    return json.loads(json.dumps(d, default=str))


def config_diff(old: dict, new: dict, prefix: str = "") -> dict[str, list]:
    """Dotted field -> [old, new] for every leaf of two config dicts that differs (the config
    file's path, ``source``, is not a setting)."""
    out: dict[str, list] = {}
    for k in sorted(set(old) | set(new)):
        if not prefix and k == "source":
            continue
        a, b = old.get(k), new.get(k)
        if isinstance(a, dict) and isinstance(b, dict):
            out |= config_diff(a, b, f"{prefix}{k}.")
        elif a != b:
            out[f"{prefix}{k}"] = [a, b]
    return out


PPO_STATS = ("policy_loss", "value_loss", "entropy", "kl", "beta", "clip_frac", "bc_loss",
             "bc_weight", "log_std_v", "log_std_w", "label_loss", "label_weight", "label_buffer",
             "labelled_frac", "label_reversal_agree", "label_continuation_agree")  # fmt: skip


def _tb_name(key: str) -> str:
    if key.startswith("ep_r_"):
        return f"reward_terms/{key[3:]}"
    if key.startswith("ep_") or key.endswith("_rate") or key == "episodes":
        return f"episode/{key}"
    if key in PPO_STATS:
        return f"ppo/{key}"
    return f"speed/{key}"


class SourceChangedError(InputError):
    """The package's sources changed under a running training process."""


def source_digest(root: Path | None = None) -> str:
    """SHA-256 over the package's Python sources (``root``: the ``crowdsteer`` folder). Worker
    processes are spawned afresh for every block of generated scenes and import the package
    from disk, so an edit to it under a running campaign would reach its workers unrecorded."""
    root = Path(root) if root is not None else Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for f in sorted(root.rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(f.read_bytes())
    return h.hexdigest()
