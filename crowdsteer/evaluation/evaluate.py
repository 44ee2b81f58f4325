"""``crowdsteer evaluate``: every method on every scenario with the same episode seeds, in parallel
processes, resumable; writes results.csv, summary.json, table1.md (table2.md for the oscillation
ablation; categories.md and categories.json, success per scene category and overall, for more than
one scene), trajectory plots and one Meshcat HTML replay per method x scenario.

Episode k of every (method, scenario) pair uses seed ``seed + k``. Each finished episode is saved
atomically as ``DIR/episodes/<method>__<scenario>__<k>.json``; ``--resume`` reuses those and runs
only the missing ones. Summaries are computed from the saved rows in a fixed order, so the same
seeds and checkpoints give the same summary.json however the work was split.
"""

from __future__ import annotations

import csv
import json
import math
import multiprocessing as mp
import os
from pathlib import Path

import numpy as np

from crowdsteer.errors import InputError
from crowdsteer.evaluation.jobs import Job, shortest_path_m
from crowdsteer.evaluation.jobs import load_job_scenario as _load
from crowdsteer.evaluation.metrics import aggregate, episode_metrics
from crowdsteer.procs import exit_with_parent

PAPER_TABLE1 = {  # Table 1 of the paper: metric -> method -> scenario
    "success_rate": {
        "dwa": [1, 0.1, 0.5, 0.0], "depth": [0.85, 0.55, 0.2, 0.2],
        "lidar": [1, 0.0, 0.0, 0.0], "crowdsteer": [1, 1, 0.9, 0.67],
    },
    "path_length_m": {
        "dwa": [6.33, 14.86, 27.2, 7.46], "depth": [6.18, 16.30, 25.7, 14.95],
        "lidar": [6.86, 6.16, 13.63, 9.17], "crowdsteer": [6.44, 15.51, 27.18, 16.58],
    },
    "time_s": {
        "dwa": [20.9, 44.1, 60.4, 25.72], "depth": [58.7, 43.6, 78.20, 90.73],
        "lidar": [106.93, 13.76, 28.025, 38.05], "crowdsteer": [34.04, 41.48, 70.54, 64.9],
    },
    "avg_velocity_m_s": {
        "dwa": [0.30, 0.34, 0.45, 0.29], "depth": [0.11, 0.37, 0.33, 0.16],
        "lidar": [0.06, 0.44, 0.48, 0.23], "crowdsteer": [0.20, 0.37, 0.39, 0.26],
    },
}  # fmt: skip
PAPER_SCENARIOS = ["narrow-static", "narrow-ped", "occluded-ped", "dense-ped"]
PAPER_TABLE2 = {"empty": (9.8, 2.0), "static-obstacle": (9.0, 2.0)}  # oscillations w/o, with


def run_job(job: Job) -> list[dict]:
    """Episodes of one (method, scenario) pair; returns one row per robot-episode."""
    from crowdsteer.evaluation.episode import make_commander, make_controllers, run_episode
    from crowdsteer.evaluation.methods import sensors_for
    from crowdsteer.evaluation.viz import decorate_replay, make_meshcat, write_meshcat_html
    from crowdsteer.world.builder import build_world

    scenario = _load(job.scenario, job.trajectories)
    rows = []

    def build(meshcat=None):
        ctrls = make_controllers(job.method, scenario, job.checkpoint)
        lidar, depth = sensors_for(ctrls)
        if job.mcap_dir is not None:  # the log carries both sensors whatever the method uses
            lidar = depth = True
        return build_world(
            scenario, lidar=lidar, depth=depth, controllers=ctrls or None, meshcat=meshcat
        )

    world = build()
    for seed, idx in zip(job.seeds, job.indices, strict=True):
        replay = job.replay_dir is not None and idx == 0
        w = build(make_meshcat()) if replay else world
        recorder = None
        if job.mcap_dir is not None:
            from crowdsteer.evaluation.mcap_log import McapRecorder

            recorder = McapRecorder(Path(job.mcap_dir) / f"{_safe(job.method)}__"
                                    f"{_safe(scenario.name)}__{idx}.mcap", w)  # fmt: skip
        try:
            res = run_episode(w, seed, replay, make_commander(job.method, w), recorder)
        finally:
            if recorder is not None:
                recorder.close()
        if replay:
            decorate_replay(w, res)
            name = f"{_safe(job.method)}__{_safe(scenario.name)}.html"
            write_meshcat_html(w.meshcat, Path(job.replay_dir) / name)
        ep = world.sample(seed)
        for i in range(world.num_robots):
            shortest = shortest_path_m(world, i, ep.robot_poses[i][:2], ep.targets[i])
            m = episode_metrics(
                res.robot_states[:, i], res.agents, res.outcomes[i], res.outcome_times_s[i],
                res.dt, res.goals[i], shortest,
            )  # fmt: skip
            rows.append(
                {"method": job.method, "scenario": scenario.name, "episode": idx, "seed": seed,
                 "robot": i, "outcome": res.outcomes[i], "shortest_path_m": shortest, **m,
                 "trajectory": res.robot_states[:, i, :3].round(4).tolist(),
                 "agents": res.agents[:, :, [0, 1, 4]].round(3).tolist() if idx == 0 and i == 0
                 else None}
            )  # fmt: skip
    return rows


def _safe(name: str) -> str:
    """A file-name part from a method or scenario name (no folders, no '..')."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name).strip(".") or "_"


def _episode_file(out: Path, method: str, scenario: str, idx: int) -> Path:
    """``scenario`` is a scenario's name; no part of the path comes from user text unsanitized."""
    return out / "episodes" / f"{_safe(method)}__{_safe(scenario)}__{idx}.json"


def scenario_names(scenarios: list[str], trajectories: str | None = None) -> list[str]:
    """The ``name`` of each scenario (shipped name or file): results are keyed by it. Two
    scenarios of one name in a run would overwrite each other's results, so that is refused."""
    from crowdsteer.world.scenario import ScenarioError

    names = [_load(s, trajectories).name for s in scenarios]
    for s, n in zip(scenarios, names, strict=True):
        if names.count(n) > 1:
            raise ScenarioError(s, "name", f"another scenario of this run is also named {n!r}")
    return names


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def evaluate(
    methods: list[str],
    scenarios: list[str],
    episodes: int,
    seed: int,
    out: Path,
    workers: int = 1,
    checkpoints: dict[str, str] | None = None,
    trajectories: str | None = None,
    resume: bool = False,
    replays: bool = True,
    progress: bool = True,
    ablation: str | None = None,
    mcap_dir: str | Path | None = None,
    world: str = "drake",
) -> dict:
    """Run (or resume) the evaluation and write every output file; returns the summary.

    ``world``: ``drake`` (the Diagram: Table 1, validation and every shipped figure) or
    ``batched`` (crowdsteer/batched/: the training world, for measuring the sim-to-sim gap; no
    replays or MCAP there)."""
    if world not in ("drake", "batched"):
        raise InputError(f"--world: unknown world '{world}' (drake, batched)")
    if world == "batched":
        if mcap_dir is not None:
            raise InputError("--mcap needs --world drake (the batched world has no ROS sensors)")
        replays = False
    from tqdm import tqdm

    checkpoints = checkpoints or {}
    out = Path(out)
    names = scenario_names(scenarios, trajectories)
    key = dict(zip(scenarios, names, strict=True))
    jobs = []
    chunk = max(1, math.ceil(episodes / max(1, 2 * workers)))
    for m in methods:
        for s in scenarios:
            todo = [k for k in range(episodes)
                    if not (resume and _episode_file(out, m, key[s], k).is_file())]  # fmt: skip
            for c in range(0, len(todo), chunk):
                idx = tuple(todo[c : c + chunk])
                jobs.append(
                    Job(m, s, tuple(seed + k for k in idx), idx, checkpoints.get(m), trajectories,
                        str(out / "replays") if replays and 0 in idx else None,
                        str(mcap_dir) if mcap_dir is not None else None)
                )  # fmt: skip
    bar = tqdm(total=sum(len(j.indices) for j in jobs), unit="ep", disable=not progress)

    def save(rows: list[dict]) -> None:
        by_ep: dict = {}
        for r in rows:
            by_ep.setdefault((r["method"], r["scenario"], r["episode"]), []).append(r)
        for (m, s, k), rs in by_ep.items():
            _write_atomic(_episode_file(out, m, s, k), json.dumps(rs))
        bar.update(len(by_ep))

    if world == "batched":  # one job a (method, scene) pair: its episodes step together
        from crowdsteer.evaluation.batched_eval import merge_jobs, run_job_batched

        for j in merge_jobs(jobs):
            save(run_job_batched(j))
    elif workers <= 1 or len(jobs) <= 1:
        for j in jobs:
            save(run_job(j))
    else:
        with mp.get_context("spawn").Pool(
            workers, initializer=exit_with_parent, initargs=(os.getpid(),)
        ) as pool:
            for rows in pool.imap_unordered(run_job, jobs):
                save(rows)
    bar.close()
    return write_outputs(out, methods, names, episodes, trajectories, ablation, sources=scenarios)


def load_rows(out: Path, methods, scenarios, episodes) -> list[dict]:
    rows = []
    for m in methods:
        for s in scenarios:
            for k in range(episodes):
                f = _episode_file(out, m, s, k)
                if not f.is_file():
                    raise FileNotFoundError(f"missing episode result {f}")
                rows.extend(json.loads(f.read_text()))
    return rows


METRIC_ORDER = [
    "success", "collision", "timeout", "path_length_m", "time_s", "avg_velocity_m_s",
    "oscillations", "min_ped_distance_m", "intimate_frac", "personal_frac", "spl",
    "heading_change_rad", "path_irregularity_rad", "mean_jerk_m_s3", "freezing_time_s",
]  # fmt: skip


def write_outputs(
    out: Path,
    methods,
    scenarios,
    episodes,
    trajectories=None,
    ablation: str | None = None,
    sources: list[str] | None = None,
) -> dict:
    """Summary, tables and plots from the episode files; ``scenarios`` are names, ``sources``
    the shipped names or files they were loaded from (default: the names)."""
    rows = load_rows(out, methods, scenarios, episodes)
    summary: dict = {}
    for m in methods:
        for s in scenarios:
            sel = [{k: r[k] for k in METRIC_ORDER} for r in rows
                   if r["method"] == m and r["scenario"] == s]  # fmt: skip
            summary.setdefault(m, {})[s] = aggregate(sel)
    _write_atomic(out / "summary.json", json.dumps(summary, indent=1, sort_keys=True))
    cols = ["method", "scenario", "episode", "seed", "robot", "outcome", "shortest_path_m",
            *METRIC_ORDER]  # fmt: skip
    with open(out / "results.csv.tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: r[k] for k in cols})
    os.replace(out / "results.csv.tmp", out / "results.csv")
    _write_atomic(out / "table1.md", table1(summary, methods, scenarios))
    if len(scenarios) > 1:
        by_cat = category_summary(rows, methods, scenarios)
        _write_atomic(out / "categories.json", json.dumps(by_cat, indent=1, sort_keys=True))
        _write_atomic(out / "categories.md", categories_table(by_cat, methods))
    if ablation == "oscillation" or "crowdsteer-no-osc" in methods:
        _write_atomic(out / "table2.md", table2(summary, methods, scenarios))
    plot_all(out, rows, methods, scenarios, trajectories, sources)
    return summary


def scene_category(name: str) -> str:
    """A scene's category: its name without a trailing ``-<number>`` (``val-narrow-2`` ->
    ``val-narrow``); other names are their own category."""
    head, _, tail = name.rpartition("-")
    return head if head and tail.isdigit() else name


RATES = ("success", "collision", "timeout")
OVERALL = "overall"


def category_summary(rows: list[dict], methods, scenarios) -> dict:
    """method -> category -> rate metric -> {"mean", "ci95", "n"} over the pooled episodes of
    the category's scenes (Wilson intervals), plus ``overall`` over every scene."""
    out: dict = {}
    cats = {s: scene_category(s) for s in scenarios}
    for m in methods:
        mine = [r for r in rows if r["method"] == m and r["scenario"] in cats]
        groups: dict[str, list[dict]] = {}
        for r in mine:
            groups.setdefault(cats[r["scenario"]], []).append({k: r[k] for k in RATES})
        out[m] = {c: aggregate(g) for c, g in sorted(groups.items())}
        out[m][OVERALL] = aggregate([{k: r[k] for k in RATES} for r in mine])
    return out


def categories_table(by_cat: dict, methods) -> str:
    """Success per scene category and overall, mean [95% CI] (n episodes)."""
    cats = [c for c in next(iter(by_cat.values())) if c != OVERALL] + [OVERALL]
    lines = ["# Success by scene category, mean [95% CI] (episodes)", "",
             "| Method | " + " | ".join(cats) + " |", "|---|" + "---|" * len(cats)]  # fmt: skip
    for m in methods:
        rates = [by_cat[m][c]["success_rate"] for c in cats]
        cells = [f"{format_cell(r)} ({r['n']})" for r in rates]
        lines.append(f"| {method_label(m)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def format_cell(cell: dict | None) -> str:
    """A summary cell as "mean [lo, hi]" with two decimals ("-" when there is no value)."""
    if not cell or cell.get("mean") is None:
        return "-"
    lo, hi = cell["ci95"]
    m = _2f(cell["mean"])
    return f"{m} [{_2f(lo)}, {_2f(hi)}]" if lo is not None else m


def _2f(x: float) -> str:
    """Two decimals without a "-0.00" (an interval bound of -1e-17 is zero)."""
    return f"{round(x, 2) + 0.0:.2f}"


def _paper_key(method: str) -> str | None:
    if method in ("crowdsteer", "crowdsteer-cpu"):
        return "crowdsteer"
    if method in ("depth", "depth-cpu"):
        return "depth"
    return method if method in ("dwa", "lidar") else None


TEACHER_LABEL = "teacher: privileged reference (knows every walker's future), not a method"


def method_label(method: str) -> str:
    """A method's name as tables print it; the teacher's says what it is."""
    return TEACHER_LABEL if method == "teacher" else method


def table1(summary: dict, methods, scenarios) -> str:
    lines = ["# Table 1 (reproduced): ours, mean [95% CI]; the paper's value in parentheses", "",
             "| Metric | Method | " + " | ".join(scenarios) + " |",
             "|---|---|" + "---|" * len(scenarios)]  # fmt: skip
    names = {"success_rate": "Success rate", "path_length_m": "Trajectory length (m)",
             "time_s": "Mean time (s)", "avg_velocity_m_s": "Avg velocity (m/s)"}  # fmt: skip
    for key, label in names.items():
        for m in methods:
            cells = []
            for s in scenarios:
                c = format_cell(summary[m][s].get(key))
                pk = _paper_key(m)
                if pk and s in PAPER_SCENARIOS:
                    c += f" ({PAPER_TABLE1[key][pk][PAPER_SCENARIOS.index(s)]})"
                cells.append(c)
            lines.append(f"| {label} | {method_label(m)} | " + " | ".join(cells) + " |")
    lines += ["", "Failed episodes are measured until the collision or until the robot is stuck "
              "(see crowdsteer/evaluation/metrics.py), as in the paper."]  # fmt: skip
    return "\n".join(lines) + "\n"


def table2(summary: dict, methods, scenarios) -> str:
    lines = ["# Table 2 (reproduced): oscillations per episode, mean [95% CI]", "",
             "| Scenario | " + " | ".join(methods) + " | paper without / with r_osc |",
             "|---|" + "---|" * (len(methods) + 1)]  # fmt: skip
    for s in scenarios:
        paper = PAPER_TABLE2.get(s)
        cells = [format_cell(summary[m][s].get("oscillations")) for m in methods]
        ref = f"{paper[0]} / {paper[1]}" if paper else "-"
        lines.append(f"| {s} | " + " | ".join(cells) + f" | {ref} |")
    return "\n".join(lines) + "\n"


def plot_all(
    out: Path, rows: list[dict], methods, scenarios, trajectories=None, sources=None
) -> None:
    """One PNG per scenario: every method's episode-0 path(s) over the map, pedestrians faded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from crowdsteer.evaluation.viz import ROBOT_COLORS, draw_static_map, present_runs
    from crowdsteer.world.builder import build_world

    (out / "plots").mkdir(parents=True, exist_ok=True)
    for s, src in zip(scenarios, sources or scenarios, strict=True):
        world = build_world(_load(src, trajectories), lidar=False, depth=False)
        fig, ax = plt.subplots(figsize=(8, 6), dpi=110)
        draw_static_map(ax, world.static_map)
        ep0 = [r for r in rows if r["scenario"] == s and r["episode"] == 0]
        if ep0 and ep0[0].get("agents") is not None:
            agents = np.array(ep0[0]["agents"])
            for j in range(agents.shape[1]):
                for a in present_runs(agents[:, j, :2], agents[:, j, 2] > 0.5):
                    ax.plot(a[:, 0], a[:, 1], color="#999999", alpha=0.35, lw=0.8)
        for mi, m in enumerate(methods):
            for r in (r for r in ep0 if r["method"] == m):
                t = np.array(r["trajectory"])
                ax.plot(t[:, 0], t[:, 1], color=ROBOT_COLORS[mi % len(ROBOT_COLORS)], lw=2,
                        label=f"{m} ({r['outcome']})" if r["robot"] == 0 else None)  # fmt: skip
                ax.plot(*t[0, :2], "o", color=ROBOT_COLORS[mi % len(ROBOT_COLORS)])
        ax.set_aspect("equal")
        ax.set_title(f"{s}, episode 0")
        ax.legend(loc="best", fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "plots" / f"{_safe(s)}.png")
        plt.close(fig)
