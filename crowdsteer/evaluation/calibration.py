"""How close people pass each other in recorded crowds, and how close simulated robot-aware
walkers pass a robot: the two distributions that calibrating the walkers' robot interaction
should bring together.

Recorded passings: every pair of people seen at the same time whose closest approach is under
``max_m`` while both walk (>= ``min_speed`` m/s) and not together (their relative speed at the
closest approach >= ``min_rel_speed`` m/s, which leaves out groups walking side by side); the
distance is centre to centre (m) at the closest approach, sampled every ``dt`` s.

Simulated passings: robot-aware walkers of a scene meet a robot driving straight at 0.5 m/s
(no steering); the distance from the robot's centre to each walker's at its closest approach.

    python -m crowdsteer.evaluation.calibration --out docs/passing-distances.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from crowdsteer.world.trajectories import RecordedCrowdData, hermite_eval


def recorded_passing_distances(
    data: RecordedCrowdData, dt: float = 0.1, max_m: float = 3.0, min_speed: float = 0.3,
    min_rel_speed: float = 0.5,
) -> np.ndarray:  # fmt: skip
    """Closest-approach distances (m) of passing pairs of people in ``data``."""
    apps = data.appearances
    out = []
    for a in range(len(apps)):
        for b in range(a + 1, len(apps)):
            pa, pb = apps[a], apps[b]
            if pa.ped_id == pb.ped_id:
                continue
            t0, t1 = max(pa.start, pb.start), min(pa.end, pb.end)
            if t1 - t0 < 1.0:
                continue
            ts = np.arange(t0, t1, dt)
            xa, va = zip(*(hermite_eval(pa, t) for t in ts), strict=True)
            xb, vb = zip(*(hermite_eval(pb, t) for t in ts), strict=True)
            xa, va, xb, vb = map(np.array, (xa, va, xb, vb))
            d = np.linalg.norm(xa - xb, axis=1)
            k = int(np.argmin(d))
            if d[k] >= max_m or k in (0, len(ts) - 1):  # no closest approach inside the overlap
                continue
            if min(np.linalg.norm(va[k]), np.linalg.norm(vb[k])) < min_speed:
                continue
            if np.linalg.norm(va[k] - vb[k]) < min_rel_speed:
                continue
            out.append(d[k])
    return np.array(out)


def simulated_passing_distances(
    scenario: str = "dense-ped",
    seeds=range(8),
    speed: float = 0.5,
    max_m: float = 3.0,
    params=None,
) -> np.ndarray:
    """Closest approach (m, centre to centre) of each robot-aware walker to a robot driving
    straight at ``speed`` through ``scenario`` (its walkers all made robot-aware)."""
    from crowdsteer.learn.env import CrowdCore, EnvConfig
    from crowdsteer.world.scenario import load_scenario

    sc = load_scenario(scenario)
    overrides = {"pedestrians": [{**g, "robot_aware": True} for g in _raw_groups(sc.source)]}
    core = CrowdCore(EnvConfig(scenario, lidar=True, depth=False, terminate_on_r_c=False,
                               overrides=overrides))  # fmt: skip
    if params is not None:  # another social-force parameter set for the walkers
        core.world.crowd.params = params
    agents_port = core.world.diagram.GetOutputPort("agents")
    out = []
    for seed in seeds:
        core.reset(int(seed))
        n = core.world.crowd.count
        best = np.full(n, np.inf)
        while not core.all_done:
            core.step(np.array([[speed, 0.0]]))
            a = agents_port.Eval(core.ctx).reshape(n, 5)
            r = core.robot_states[0, :2]
            d = np.where(a[:, 4] > 0.5, np.linalg.norm(a[:, :2] - r, axis=1), np.inf)
            best = np.minimum(best, d)
        out += [x for x in best if x < max_m]
    return np.array(out)


def _raw_groups(source: str) -> list[dict]:
    import yaml

    return list(yaml.safe_load(Path(source).read_text()).get("pedestrians", []))


def main(argv: list[str] | None = None) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from crowdsteer.paths import data_dir

    p = argparse.ArgumentParser(
        prog="python -m crowdsteer.evaluation.calibration", description=__doc__
    )
    p.add_argument("--recordings", nargs="+", default=[str(data_dir() / "eth_ucy" /
                                                            "biwi_eth.txt")])  # fmt: skip
    p.add_argument("--scenario", default="dense-ped")
    p.add_argument("--seeds", type=int, default=8)
    p.add_argument("--out", type=Path, required=True)
    a = p.parse_args(argv)
    rec = {
        Path(f).stem: recorded_passing_distances(RecordedCrowdData.load(f)) for f in a.recordings
    }
    sim = simulated_passing_distances(a.scenario, range(a.seeds))
    fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
    bins = np.linspace(0, 3, 31)
    for name, d in rec.items():
        ax.hist(
            d,
            bins,
            density=True,
            histtype="step",
            lw=2,
            label=f"recorded people, {name} (n={len(d)}, median {np.median(d):.2f} m)",
        )
    ax.hist(sim, bins, density=True, histtype="step", lw=2, ls="--",
            label=f"simulated robot-aware walkers vs a robot at 0.5 m/s, {a.scenario} "
                  f"(n={len(sim)}, median {np.median(sim):.2f} m)")  # fmt: skip
    ax.set_xlabel("closest approach, centre to centre (m)")
    ax.set_ylabel("density")
    ax.legend(fontsize=7)
    fig.tight_layout()
    a.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.out)
    for name, d in rec.items():
        print(
            f"{name}: n={len(d)} median {np.median(d):.3f} m, 10th pct {np.percentile(d, 10):.3f}"
        )
    print(
        f"simulated: n={len(sim)} median {np.median(sim):.3f} m, "
        f"10th pct {np.percentile(sim, 10):.3f}"
    )
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
