"""Soak test: many simulator steps and episode resets of one diagram, watching resident memory.

``crowdsteer bench soak [--steps 50000] [--resets 2000] [--json]`` drives ``dense-ped`` with both
sensors (the go-to-goal floor in the loop), resets every ``steps / resets`` steps (and at every
episode end), and reports resident memory at start, after warm-up (the first 5% of the steps:
VTK pipelines, caches) and at the end, plus every exception raised on the way.
"""

from __future__ import annotations

import resource
import time
import traceback

import numpy as np


def rss_mb() -> float:
    """Current resident set size (MB) from /proc (Linux); peak RSS elsewhere."""
    try:
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[1])
        return pages * resource.getpagesize() / 2**20
    except OSError:
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def soak(
    scenario: str = "dense-ped", steps: int = 50_000, resets: int = 2_000, seed: int = 0
) -> dict:
    from crowdsteer.learn.env import CrowdCore, EnvConfig
    from crowdsteer.systems.controllers import go_to_goal

    rss0 = rss_mb()
    core = CrowdCore(EnvConfig(scenario, lidar=True, depth=True, terminate_on_r_c=False))
    every = max(1, steps // max(resets, 1))
    warm = max(1, steps // 20)
    failures: list[str] = []
    rss_warm = None
    t0 = time.perf_counter()
    core.reset(seed)
    n_resets = 1  # the first episode start counts as a reset too
    since = 0
    for k in range(steps):
        try:
            if since >= every or core.all_done:
                core.reset(seed + n_resets)
                n_resets += 1
                since = 0
            states, targets, _ = core.raw_readings
            acts = np.array([go_to_goal(states[i], targets[i], core.limits)
                             for i in range(core.num_robots)])  # fmt: skip
            obs, *_ = core.step(acts)
            if not all(np.all(np.isfinite(v)) for o in obs for v in o.values()):
                failures.append(f"step {k}: non-finite observation")
            since += 1
        except Exception:  # a soak test records every failure and goes on
            failures.append(f"step {k}: {traceback.format_exc(limit=3)}")
            core.reset(seed + 10_000 + k)
            since = 0
        if k + 1 == warm:
            rss_warm = rss_mb()
    rss_end = rss_mb()
    base = rss_warm or rss0
    return {
        "scenario": scenario,
        "steps": steps,
        "resets": n_resets,
        "wall_s": round(time.perf_counter() - t0, 1),
        "rss_start_mb": round(rss0, 1),
        "rss_after_warmup_mb": round(base, 1),
        "rss_end_mb": round(rss_end, 1),
        "growth_after_warmup_pct": round(100.0 * (rss_end - base) / base, 2),
        "failures": len(failures),
        "first_failures": failures[:3],
        "targets": {"failures": 0, "growth_after_warmup_pct": 5.0},
    }
