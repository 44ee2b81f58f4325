"""Package a training run as a shipped model: a slim checkpoint and a model card, both derived
from the run's own records (never typed by hand).

    python -m crowdsteer.learn.modelcard RUN_DIR NAME [--checkpoint best.pt] [--eval EVAL_DIR]
        [--eval-command "..."] [--hardware "..."] [--notes "..."] [--float16]

writes ``models/NAME.pt`` (weights, float16 with ``--float16``, network sizes, config, counters,
history; no optimizer) and
``models/NAME.md`` (method, config, seed, env steps, wall-clock time, hardware, warm start,
evaluation numbers with the command that produced them).
"""

from __future__ import annotations

import argparse
import json
import platform
from pathlib import Path

from crowdsteer.evaluation.evaluate import format_cell
from crowdsteer.evaluation.methods import models_dir
from crowdsteer.learn.checkpoint import load_checkpoint, save_checkpoint

KEYS = ("success_rate", "collision_rate", "timeout_rate", "path_length_m", "time_s",
        "avg_velocity_m_s", "oscillations", "min_ped_distance_m")  # fmt: skip


_EXPERT_NAMES = {
    "dwa": "DWA",
    "teacher": "the privileged teacher (crowdsteer/learn/teacher.py)",
    "mixed": "the privileged teacher (scenes with walkers) and DWA (the others)",
}


def _dagger_text(pre: dict, info: dict) -> str:
    """The DAgger rounds of a warm start, with the mixed policy's goal rate in each."""
    n = int(pre.get("dagger_rounds", 0))
    if not n:
        return ""
    rates = ", ".join(
        f"{info[f'dagger{r}']['goal_rate']:.2f}" for r in range(1, n + 1) if f"dagger{r}" in info
    )
    return (
        f", then {n} DAgger rounds of {pre.get('dagger_steps')} samples (expert share "
        f"{pre.get('dagger_beta')}^round, {pre.get('dagger_epochs')} epochs each"
        + (f"; goal rate of the executed mix per round: {rates}" if rates else "")
        + ")"
    )


def _eval_table(summary: dict, method: str) -> list[str]:
    rows = ["| scenario | " + " | ".join(KEYS) + " |", "|---|" + "---|" * len(KEYS)]
    for scen, cells in summary.get(method, {}).items():
        vals = []
        for k in KEYS:
            c = cells.get(k, {})
            m = c.get("mean")
            vals.append("-" if m is None else format_cell(c))
        n = cells.get("success_rate", {}).get("n", 0)
        rows.append(f"| {scen} (n={n}) | " + " | ".join(vals) + " |")
    return rows


def _stage_text(s: dict) -> str:
    gen = s.get("generated")
    parts = [repr(s["scenarios"])] if s["scenarios"] or not gen else []
    if gen:
        parts.append(
            f"generated '{gen['preset']}' scenes, {gen['count']} per block from seed "
            f"{gen['seed']}" + (f", a new block every {gen['refresh_every']} iterations"
                                if gen.get("refresh_every") else "")
        )  # fmt: skip
    return f"{s['name']} {' + '.join(parts)} x{s['iterations']}"


def _validation_lines(rows: list[dict], chosen: int) -> list[str]:
    """The run's validation history; ``chosen``: the iteration this checkpoint is."""
    if not rows:
        return []
    cats = sorted({k for r in rows for k in r if k.startswith("success/")})
    head = ["iteration", "env steps", "episodes/scene", "success", *(c[8:] for c in cats)]
    out = ["", "## Validation during training (model selection)", "",
           "| " + " | ".join(head) + " |", "|---" * len(head) + "|"]  # fmt: skip
    for r in rows:
        it = f"**{r['iteration']}** (this)" if r["iteration"] == chosen else str(r["iteration"])
        vals = [it, str(r["env_steps"]), str(r.get("episodes", "-")), f"{r['success']:.3f}"]
        vals += [f"{r[c]:.3f}" if c in r else "-" for c in cats]
        out.append("| " + " | ".join(vals) + " |")
    return out


def _changes_lines(changes: list[dict]) -> list[str]:
    if not changes:
        return []
    out = ["", "## Recipe changes between pieces of the run (recorded at each resume)", ""]
    for c in changes:
        items = "; ".join(f"`{k}` {a!r} -> {b!r}" for k, (a, b) in c["changes"].items())
        out.append(f"- from iteration {c['iteration']}: {items}")
    return out


def _column_sum(path: Path, keys: tuple[str, ...]) -> float:
    """Sum of the ``keys`` columns over the rows of CSV ``path`` (0 if there is no such file)."""
    import csv

    if not path.is_file():
        return 0.0
    with path.open() as f:
        return sum(float(r[k]) for r in csv.DictReader(f) for k in keys)


def _metrics_rows(run: Path, iterations: int) -> list[dict]:
    """The first ``iterations`` rows of the run's ``metrics.csv`` as a history (numbers as
    floats): what a validation snapshot, which carries no history, was trained through."""
    import csv

    path = run / "metrics.csv"
    if not path.is_file():
        return []
    with path.open() as f:
        rows = [r for r in csv.DictReader(f) if int(r["iteration"]) < iterations]
    out = []
    for r in rows:
        row = {}
        for k, v in r.items():
            try:
                row[k] = float(v)
            except ValueError:
                row[k] = v
        out.append(row)
    return out


def branch_compute(run: Path) -> list[tuple[str, float, float]]:
    """(name, PPO seconds, validation seconds) of each dropped branch of a run: the records of a
    line the run went back from, kept under ``RUN/branches/NAME/`` as the run's own
    ``metrics.csv`` (rollout_s + update_s per iteration) and ``validation.csv`` (seconds)."""
    folders = sorted(p for p in (run / "branches").glob("*") if p.is_dir())
    return [
        (f.name, _column_sum(f / "metrics.csv", ("rollout_s", "update_s")),
         _column_sum(f / "validation.csv", ("seconds",)))
        for f in folders
    ]  # fmt: skip


def package(
    run: Path,
    name: str,
    eval_dir: Path | None = None,
    eval_method: str | None = None,
    eval_command: str = "",
    hardware: str = "",
    notes: str = "",
    checkpoint: str = "latest.pt",
    float16: bool = False,
) -> tuple[Path, Path]:
    """``checkpoint``: which of the run's checkpoints ships (``best.pt``: the best validated).
    ``float16``: store the weights rounded to float16 (half the bytes; loading copies them into
    the float32 network), so that evaluations must be of the stored file.
    Long because it is the card itself: its lines in reading order."""
    data = load_checkpoint(run / "checkpoints" / checkpoint)
    history = data.get("history", []) or _metrics_rows(run, data["counters"]["iteration"])
    slim = {
        k: data[k]
        for k in ("method", "net", "model", "config", "counters", "pretrain_info", "weights")
        if k in data
    }
    # A snapshot's history read from metrics.csv goes into the card, not the file (~1 MB).
    slim["history"] = data.get("history", [])
    if float16:
        slim["model"] = {k: v.half() if v.is_floating_point() else v
                         for k, v in slim["model"].items()}  # fmt: skip
    for k in ("validation", "config_changes"):
        slim[k] = data.get(k, [])
    pt = save_checkpoint(models_dir() / f"{name}.pt", slim)
    cfg = data["config"]
    c = data["counters"]
    wall = sum(h["rollout_s"] + h["update_s"] for h in history)
    val_s = sum(v.get("seconds", 0.0) for v in data.get("validation", []))
    warm_s = float(data.get("pretrain_info", {}).get("seconds", 0.0))
    hours = (wall + val_s + warm_s) / 3600
    pre = cfg.get("pretrain", {})
    lines = [
        f"# Model card: `{name}`",
        "",
        f"- Architecture: `{data['method']}` (see `crowdsteer/learn/networks.py`)",
        f"- Training config: `{Path(cfg.get('source', '')).name}` (full copy in the checkpoint)",
        f"- Initial weights: `{cfg['init_checkpoint']}`"
        if cfg.get("init_checkpoint")
        else "- Initial weights: random (seeded)",
        f"- Seed: {cfg['seed']}; workers: {cfg['workers']} ({cfg['backend']})",
        f"- PPO iterations: {c['iteration']}; env steps (robot-steps) in PPO: {c['env_steps']}",
        "- Warm start: "
        + (
            f"behaviour cloning of {_EXPERT_NAMES[pre.get('expert', 'dwa')]} on "
            f"{pre.get('scenarios') or 'the first stage'} "
            f"({c.get('pretrain_samples', pre.get('steps'))} expert samples, "
            f"{pre.get('epochs')} epochs, action noise {pre.get('action_noise')})"
            + _dagger_text(pre, data.get("pretrain_info", {}))
            if pre.get("steps")
            else "from the initial weights above (see the notes)"
            if cfg.get("init_checkpoint")
            else "none (random weights; labelled by the reference policy below)"
            if cfg.get("ppo", {}).get("anchor_coef")
            else "none (pure PPO, the paper's path)"
        ),
        f"- Reward: r_osc {'on' if cfg['reward'].get('use_osc', True) else 'OFF (ablation)'}",
        *_reference_lines(cfg),
        f"- Critic: {_critic(cfg)} (at the end of the run)",
        f"- Weights: {data.get('weights', 'the policy at that iteration')}"
        + (
            "; stored rounded to float16 (run in float32 after loading; the evaluation below is "
            "of the stored weights, the validation table of the run's float32 ones)"
            if float16
            else ""
        ),
        ("- Stages: " if c["iteration"] else "- Stages (configured, none run; warm start only): ")
        + ", ".join(_stage_text(s) for s in cfg["stages"]),
        f"- Wall-clock time of the PPO iterations: {wall / 60:.1f} min "
        "(rollouts + updates; the warm start and process start-up come on top)",
        f"- Accounted compute in all: {hours:.2f} h = PPO iterations {wall / 3600:.2f} h + "
        f"validation {val_s / 3600:.2f} h + warm start {warm_s / 3600:.2f} h",
        *_branch_lines(run, hours),
        f"- Hardware: {hardware or platform.machine() + ', CPU'}",
        f"- Last iteration: mean return {history[-1]['ep_return']:.2f}, "
        f"success {history[-1]['goal_rate']:.2f} (stochastic policy, training scenes)"
        if history
        else "- No PPO iterations",
        "",
        f"This checkpoint had {hours:.1f} h of CPU training, not the paper's 6 GPU days: treat "
        "it as what this recipe reaches at that budget, not as the paper's policy.",
    ]
    # The whole run's validation history: a best.pt written before its own row was added (or
    # long before the run ended) holds only part of it.
    rows = data.get("validation", [])
    latest = run / "checkpoints" / "latest.pt"
    if checkpoint != "latest.pt" and latest.is_file():
        rows = load_checkpoint(latest).get("validation", rows)
    lines += _validation_lines(rows, c["iteration"])
    lines += _changes_lines(data.get("config_changes", []))
    if notes:
        lines += ["", notes]
    if eval_dir is not None:
        summary = json.loads((eval_dir / "summary.json").read_text())
        lines += ["", "## Evaluation (mean [95% CI], deterministic mean action)", ""]
        if eval_command:
            lines += ["```", eval_command, "```", ""]
        lines += _eval_table(summary, eval_method or name)
    md = models_dir() / f"{name}.md"
    md.write_text("\n".join(lines) + "\n")
    return pt, md


def _reference_lines(cfg: dict) -> list[str]:
    """The reference policy of ``ppo.anchor_coef`` (an anchor, or a teacher to distil)."""
    ppo = cfg.get("ppo", {})
    if not ppo.get("anchor_coef"):
        return []
    ref = ppo.get("anchor_checkpoint") or cfg.get("init_checkpoint")
    return [
        f"- Reference policy: every PPO sample labelled with the mean action of `{ref}`, "
        f"fitted with weight {ppo['anchor_coef']} (`ppo.anchor_coef`, learn/anchor.py)"
    ]


def _critic(cfg: dict) -> str:
    """The stored config's critic (``network.critic``; ``ppo.critic`` before 2026-12-20)."""
    return cfg.get("network", cfg.get("ppo", {})).get("critic", "sensors")


def _branch_lines(run: Path, hours: float) -> list[str]:
    """The dropped branches' compute, so that the card accounts for every hour of the run."""
    branches = branch_compute(run)
    if not branches:
        return []
    parts = [f"`{n}` {(a + b) / 3600:.2f} h (PPO {a / 3600:.2f} h + validation {b / 3600:.2f} h)"
             for n, a, b in branches]  # fmt: skip
    total = hours + sum(a + b for _, a, b in branches) / 3600
    return [
        "- Dropped branches of the run (records under `branches/`; not in these weights): "
        + "; ".join(parts)
        + f". With them the run's compute is {total:.2f} h"
    ]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path)
    p.add_argument("name")
    p.add_argument("--eval", type=Path)
    p.add_argument("--eval-method")
    p.add_argument("--eval-command", default="")
    p.add_argument("--hardware", default="")
    p.add_argument("--notes", default="")
    p.add_argument("--checkpoint", default="latest.pt", help="of the run's checkpoints/ folder")
    p.add_argument(
        "--float16",
        action="store_true",
        help="store the weights as float16 (evaluate the written file afterwards)",
    )
    a = p.parse_args()
    for f in package(a.run, a.name, a.eval, a.eval_method, a.eval_command, a.hardware, a.notes,
                     a.checkpoint, a.float16):  # fmt: skip
        print(f"wrote {f}")


if __name__ == "__main__":
    main()
