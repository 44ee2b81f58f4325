"""Parity of the batched world with the Drake Diagram: the same episodes, commands and readings.

``state_parity`` drives both worlds through the same episodes with the same commands and, at
sampled ticks, compares every robot's lidar scan (fraction of beams within 1 cm), depth image
with noise off (fraction of pixels within 3 cm), robot and walker states. ``event_parity`` runs
whole episodes in both, driven by a scripted command sequence or by DWA on each world's own
lidar, and compares each robot's outcome and the tick it came at. ``crowdsteer bench parity``
prints both as JSON and writes side-by-side images of the worst state.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from crowdsteer.batched import init_state, put_model, reset, sense, step
from crowdsteer.batched.world import lidar
from crowdsteer.world.builder import advance_one_step, build_world
from crowdsteer.world.events import Outcome
from crowdsteer.world.kinematics import go_to_goal
from crowdsteer.world.robots import RobotLimits, scenario_limits
from crowdsteer.world.scenario import Scenario, load_scenario

LIDAR_TOL_M, DEPTH_TOL_M = 0.01, 0.03


def noiseless(scenario: Scenario) -> Scenario:
    """The scenario with both sensors' noise off (parity compares the noiseless readings)."""
    s = scenario.sensors
    sensors = replace(s, lidar=replace(s.lidar, noise_std_m=0.0),
                      depth=replace(s.depth, noise_std_m=0.0))  # fmt: skip
    return replace(scenario, sensors=sensors)


@dataclass
class Reading:
    """What both worlds report at one tick: (R, 5) states, (N, 4) walkers, (R,) outcomes,
    (R, 2) targets, (R, beams) ranges, (R, H, W) depth or None."""

    states: np.ndarray
    walkers: np.ndarray
    outcome: np.ndarray
    targets: np.ndarray
    ranges: np.ndarray
    depth: np.ndarray | None


class DiagramSide:
    """The Drake world driven through its exported command inputs."""

    def __init__(self, scenario: Scenario, depth: bool):
        self.world = build_world(scenario, lidar=True, depth=depth)
        self.sim = self.world.make_simulator()
        self.ctx = self.sim.get_mutable_context()
        d, r = self.world.diagram, range(self.world.num_robots)
        self.cmd = [d.GetInputPort(f"robot{i}_command") for i in r]
        self.ranges = [d.GetOutputPort(f"robot{i}_ranges") for i in r]
        self.depth = [d.GetOutputPort(f"robot{i}_depth") for i in r] if depth else None
        self.agents = d.GetOutputPort("agents") if d.HasOutputPort("agents") else None
        self.dt = scenario.dt_s

    def reset(self, seed: int):
        episode = self.world.sample(seed)
        self.world.reset(self.ctx, episode)
        self.sim.Initialize()
        for p in self.cmd:
            p.FixValue(self.ctx, np.zeros(2))
        return episode

    def step(self, cmds: np.ndarray) -> None:
        for p, c in zip(self.cmd, cmds, strict=True):
            p.FixValue(self.ctx, np.asarray(c, float))
        advance_one_step(self.sim, self.dt)

    def read(self, with_depth: bool) -> Reading:
        d, r = self.world.diagram, self.world.num_robots
        walkers = (self.agents.Eval(self.ctx).reshape(-1, 5)[:, :4] if self.agents is not None
                   else np.zeros((0, 4)))  # fmt: skip
        depth = None
        if with_depth and self.depth is not None:
            depth = np.array([p.Eval(self.ctx) for p in self.depth])
        return Reading(
            d.GetOutputPort("robot_states").Eval(self.ctx).reshape(r, 5).copy(), walkers.copy(),
            d.GetOutputPort("outcome").Eval(self.ctx).astype(int),
            d.GetOutputPort("target").Eval(self.ctx).reshape(r, 2).copy(),
            np.array([p.Eval(self.ctx) for p in self.ranges]), depth,
        )  # fmt: skip


class BatchedSide:
    """The batched world, B slots of the same scenario (one episode per slot)."""

    def __init__(self, scenario: Scenario, batch: int = 1):
        self.model = put_model(scenario)
        self.state = init_state(self.model, batch)

    def reset(self, seeds) -> None:
        seeds = np.atleast_1d(seeds)
        reset(self.model, self.state, np.arange(len(seeds)), seeds)

    def step(self, cmds: np.ndarray) -> None:
        step(self.model, self.state, cmds.reshape(self.state.batch, -1, 2))

    def read(self, with_depth: bool, slot: int = 0) -> Reading:
        st = self.state
        if with_depth:
            ranges, depth, _ = sense(self.model, st, noise=False)
            depth = depth[slot]
        else:
            ranges, depth = lidar(self.model, st), None
        n = int(st.present[slot].sum())
        return Reading(st.robots[slot].copy(), st.walkers[slot, :n, :4].copy(),
                       st.outcome[slot].copy(), st.current_target[slot].copy(), ranges[slot],
                       depth)  # fmt: skip


def scripted_commands(rng: np.random.Generator, limits: RobotLimits, robots: int, ticks: int,
                      hold: int = 10) -> np.ndarray:  # fmt: skip
    """(ticks, robots, 2) piecewise-constant random commands inside (and beyond) the limits."""
    n = -(-ticks // hold)
    v = rng.uniform(limits.v_min - 0.2, limits.v_max + 0.2, (n, robots))
    w = rng.uniform(-limits.w_max * 1.5, limits.w_max * 1.5, (n, robots))
    return np.repeat(np.stack([v, w], axis=-1), hold, axis=0)[:ticks]


def _compare(a: Reading, b: Reading) -> dict:
    lid = np.abs(a.ranges - b.ranges) <= LIDAR_TOL_M
    out = {
        "lidar_beams": int(lid.size), "lidar_within": int(lid.sum()),
        "robot_err_m": float(np.abs(a.states - b.states).max()),
        "walker_err_m": float(np.abs(a.walkers - b.walkers).max()) if a.walkers.size else 0.0,
        "walkers_near": _walker_distances(a),
    }  # fmt: skip
    if a.depth is not None and b.depth is not None:
        dep = np.abs(a.depth - b.depth) <= DEPTH_TOL_M
        out |= {"depth_pixels": int(dep.size), "depth_within": int(dep.sum())}
    return out


def _walker_distances(r: Reading) -> list[float]:
    if not r.walkers.size:
        return []
    d = np.linalg.norm(r.walkers[None, :, :2] - r.states[:, None, :2], axis=-1).min(axis=0)
    return sorted(float(x) for x in d[d < 5.0])


def state_parity(name: str, states: int, seed: int, max_ticks: int = 80) -> dict:
    """Compare ``states`` ticks of episodes ``seed, seed + 1, ...`` of scenario ``name`` (a go-
    to-goal drive with noise, so the robots meet walls and walkers); one state per episode at a
    tick drawn in [0, max_ticks]. Returns totals, per-state rows and the worst state's images."""
    scenario = noiseless(load_scenario(name))
    dia, bat = DiagramSide(scenario, depth=True), BatchedSide(scenario)
    lim, rng = scenario_limits(scenario), np.random.default_rng(seed)
    rows, worst = [], None
    for k in range(states):
        dia.reset(seed + k)
        bat.reset([seed + k])
        at = int(rng.integers(0, max_ticks + 1))
        for _ in range(at):
            a = dia.read(False)
            cmd = go_to_goal(a.states, a.targets, lim) + rng.normal(
                0.0, [0.15, 0.25], (len(a.states), 2)
            )
            cmd = np.where((a.outcome == Outcome.RUNNING)[:, None], cmd, 0.0)
            dia.step(cmd)
            bat.step(cmd)
        a, b = dia.read(True), bat.read(True)
        row = {"scenario": name, "seed": seed + k, "tick": at, **_compare(a, b)}
        rows.append(row)
        frac = row["depth_within"] / row["depth_pixels"]
        if worst is None or frac < worst[0]:
            worst = (frac, row, a.depth, b.depth)
    return {"rows": rows, "worst": worst}


def event_parity(name: str, seeds, driver: str = "script", max_ticks: int | None = None) -> dict:
    """Whole episodes of ``seeds`` in both worlds under the same driver ("script": seeded
    random commands; "dwa": the DWA baseline on each world's own scan). Equal when every robot's
    outcome and outcome tick agree."""
    scenario = noiseless(load_scenario(name))
    seeds = list(seeds)
    dia, bat = DiagramSide(scenario, depth=False), BatchedSide(scenario, len(seeds))
    limit = int(np.ceil(scenario.time_limit_s / scenario.dt_s))
    ticks = limit if max_ticks is None else min(limit, max_ticks)
    r = dia.world.num_robots
    drivers = _drivers(scenario, dia.world.static_map, driver, r)
    # Diagram side, one episode after another.
    ref = []
    for seed in seeds:
        episode = dia.reset(seed)
        drive = drivers(episode, np.random.default_rng([seed, 17]), ticks)
        first = np.full(r, -1)
        for t in range(ticks + 1):
            a = dia.read(False)
            newly = (a.outcome != Outcome.RUNNING) & (first < 0)
            first[newly] = t
            if np.all(a.outcome != Outcome.RUNNING) or t == ticks:
                break
            dia.step(np.where((a.outcome == Outcome.RUNNING)[:, None], drive(t, a), 0.0))
        ref.append((a.outcome.copy(), first.copy()))
    # Batched side, every episode in one batch.
    bat.reset(seeds)
    drives = [drivers(bat.state.episodes[j], np.random.default_rng([s, 17]), ticks)
              for j, s in enumerate(seeds)]  # fmt: skip
    first = np.full((len(seeds), r), -1)
    for t in range(ticks + 1):
        st = bat.state
        newly = (st.outcome != Outcome.RUNNING) & (first < 0)
        first[newly] = t
        if np.all(st.outcome != Outcome.RUNNING) or t == ticks:
            break
        ranges = lidar(bat.model, st)
        cmds = np.stack([
            drives[j](t, Reading(st.robots[j], st.walkers[j], st.outcome[j],
                                 st.current_target[j], ranges[j], None))
            for j in range(len(seeds))])  # fmt: skip
        bat.step(cmds)
    equal = [bool(np.array_equal(o, bat.state.outcome[j]) and np.array_equal(f, first[j]))
             for j, (o, f) in enumerate(ref)]  # fmt: skip
    return {
        "scenario": name, "driver": driver, "episodes": len(seeds), "equal": int(sum(equal)),
        "outcomes": [[Outcome(int(x)).label for x in o] for o, _ in ref],
        "ticks": [f.tolist() for _, f in ref],
        "batched_ticks": first.tolist(),
    }  # fmt: skip


def _drivers(scenario: Scenario, static_map, driver: str, robots: int):
    """A factory: (episode, rng, ticks) -> drive(t, reading) -> (R, 2) commands."""
    lim = scenario_limits(scenario)
    if driver == "script":

        def make(episode, rng, ticks):
            seq = scripted_commands(rng, lim, robots, ticks + 1)
            return lambda t, reading: seq[t]

        return make
    if driver == "dwa":
        from crowdsteer.systems.dwa import dwa_params
        from crowdsteer.world.dwa import dwa_control, plan_route

        params = [dwa_params(scenario, i, static_map) for i in range(robots)]

        def make(episode, rng, ticks):
            paths = [plan_route(params[i].grid, episode.robot_poses[i][:2], episode.targets[i])
                     for i in range(robots)]  # fmt: skip
            return lambda t, rd: np.stack([
                dwa_control(rd.states[i], rd.targets[i], rd.ranges[i], paths[i], params[i])
                for i in range(robots)])  # fmt: skip

        return make
    raise ValueError(f"unknown driver '{driver}' (script or dwa)")


def summarize(state_rows: list[dict], events: list[dict]) -> dict:
    """The fractions ``bench parity`` prints."""
    lb = sum(r["lidar_beams"] for r in state_rows)
    dp = sum(r.get("depth_pixels", 0) for r in state_rows)
    dw = sum(r.get("depth_within", 0) for r in state_rows)
    ev = sum(e["episodes"] for e in events)
    return {
        "lidar_within_1cm": round(sum(r["lidar_within"] for r in state_rows) / max(lb, 1), 5),
        "depth_within_3cm": round(dw / max(dp, 1), 5),
        "depth_worst_state": round(min((r["depth_within"] / r["depth_pixels"] for r in state_rows
                                        if r.get("depth_pixels")), default=1.0), 5),
        "events_equal": round(sum(e["equal"] for e in events) / max(ev, 1), 5),
        "robot_err_max_m": max((r["robot_err_m"] for r in state_rows), default=0.0),
        "walker_err_max_m": max((r["walker_err_m"] for r in state_rows), default=0.0),
        "states": len(state_rows),
        "episodes": ev,
    }  # fmt: skip


def save_worst(worst, path: Path) -> Path:
    """Side-by-side depth images of the worst state: Drake, batched, difference."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    frac, row, a, b = worst
    fig, ax = plt.subplots(a.shape[0], 3, figsize=(12, 3.2 * a.shape[0]), squeeze=False)
    for i in range(a.shape[0]):
        for j, (img, title) in enumerate(((a[i], "Drake (VTK)"), (b[i], "batched"),
                                          (a[i] - b[i], "Drake - batched (m)"))):  # fmt: skip
            diff = j == 2
            h = ax[i, j].imshow(
                img,
                cmap="RdBu" if diff else "viridis",
                vmin=-0.5 if diff else None,
                vmax=0.5 if diff else None,
            )
            ax[i, j].set_title(f"robot {i}: {title}")
            fig.colorbar(h, ax=ax[i, j], shrink=0.8)
    fig.suptitle(f"{row['scenario']} seed {row['seed']} tick {row['tick']}: "
                 f"{frac:.4f} of pixels within {DEPTH_TOL_M * 100:.0f} cm")  # fmt: skip
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=70)
    plt.close(fig)
    return path
