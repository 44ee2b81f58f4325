"""Simulation speed benchmark: control steps per second with both sensors and lidar only."""

from __future__ import annotations

import platform
import time

import numpy as np

from crowdsteer.systems.controllers import go_to_goal
from crowdsteer.systems.pedestrians import Pedestrians
from crowdsteer.world.builder import advance_one_step, build_world
from crowdsteer.world.robots import scenario_limits
from crowdsteer.world.scenario import load_scenario


def _run(scenario_name: str, steps: int, lidar: bool, depth: bool, seed: int) -> dict:
    scenario = load_scenario(scenario_name)
    world = build_world(scenario, lidar=lidar, depth=depth)
    sim = world.make_simulator()
    ctx = sim.get_mutable_context()
    d = world.diagram
    limits = scenario_limits(scenario)
    cmd_port = d.GetInputPort("robot0_command")
    state_port, target_port = d.GetOutputPort("robot0_state"), d.GetOutputPort("target")
    outcome_port = d.GetOutputPort("outcome")
    ranges_port = d.GetOutputPort("robot0_ranges") if lidar else None
    depth_port = d.GetOutputPort("robot0_depth") if depth else None
    post = world.depths[0]
    crowd = world.crowd if isinstance(world.crowd, Pedestrians) else None

    def reset(k: int) -> None:
        world.reset(ctx, world.sample(seed + k))
        sim.Initialize()

    reset(0)
    renders0 = post.render_count if post is not None else 0
    # Warm up: the first render builds VTK pipelines (50-200 ms); it is step 1's image.
    if depth_port is not None:
        depth_port.Eval(ctx)
    t_lidar = t_depth = t_step = 0.0
    ped0 = crowd.update_seconds if crowd is not None else 0.0
    episodes = 0
    t_start = time.perf_counter()
    for _ in range(steps):
        t0 = time.perf_counter()
        if ranges_port is not None:
            ranges_port.Eval(ctx)
        t1 = time.perf_counter()
        if depth_port is not None:
            depth_port.Eval(ctx)
        t2 = time.perf_counter()
        cmd_port.FixValue(ctx, go_to_goal(state_port.Eval(ctx), target_port.Eval(ctx), limits))
        advance_one_step(sim, scenario.dt_s)
        t3 = time.perf_counter()
        t_lidar += t1 - t0
        t_depth += t2 - t1
        t_step += t3 - t2
        if np.any(outcome_port.Eval(ctx) != 0):
            episodes += 1
            reset(episodes)  # the next step renders the reset state: still one render a step
    wall = time.perf_counter() - t_start
    renders = (post.render_count - renders0) if post is not None else 0
    return {
        "steps_per_s": steps / wall,
        "lidar_ms": 1e3 * t_lidar / steps,
        "render_ms": 1e3 * t_depth / steps,
        "step_ms": 1e3 * t_step / steps,
        "pedestrians_ms": 1e3 * ((crowd.update_seconds - ped0) if crowd else 0.0) / steps,
        "renders_per_step": renders / steps,
        "episodes_reset": episodes,
    }


def bench_sim(
    scenario: str = "dense-ped", steps: int = 300, repeats: int = 3, seed: int = 0
) -> dict:
    """Median figures over ``repeats`` runs, for both sensors and for the lidar alone."""
    both = [_run(scenario, steps, True, True, seed) for _ in range(repeats)]
    lidar = [_run(scenario, steps, True, False, seed) for _ in range(repeats)]

    def med(runs: list[dict], key: str) -> float:
        return round(float(np.median([r[key] for r in runs])), 3)

    out = {k: med(both, k) for k in both[0]}
    out["lidar_only_steps_per_s"] = med(lidar, "steps_per_s")
    out["lidar_only_lidar_ms"] = med(lidar, "lidar_ms")
    out.update(
        {
            "scenario": scenario,
            "steps": steps,
            "repeats": repeats,
            "targets": {"steps_per_s": 250, "lidar_only_steps_per_s": 1000, "renders_per_step": 1},
            "machine": f"{platform.machine()} {platform.processor() or ''}".strip(),
        }
    )
    return out


def _run_batched(scenario_name: str, batch: int, steps: int, seed: int) -> dict:
    """``steps`` ticks of ``batch`` batched episodes driven by go-to-goal through
    ``BatchedCore.step`` (both sensors with the scenario's noise, the reward, the observation
    stacks), each part timed by the world's own marks; finished slots restart."""
    from crowdsteer.batched.env import BatchedCore, BatchedEnvConfig
    from crowdsteer.batched.world import PartTimer
    from crowdsteer.world.kinematics import go_to_goal

    core = BatchedCore(BatchedEnvConfig((scenario_name,), batch))
    m, st = core.model, core.state
    next_seed = seed + batch
    core.reset(np.arange(batch), seed + np.arange(batch))
    core.step(np.zeros((batch, m.num_robots, 2)))  # compiles the kernels (cached after)
    timer = PartTimer()
    robot_steps = 0
    t_start = time.perf_counter()
    for _ in range(steps):
        timer.mark("commands")
        cmd = go_to_goal(st.robots, st.current_target, core.limits)
        core.step(cmd, observe=True, timer=timer)
        robot_steps += batch * m.num_robots
        done = np.flatnonzero(core.slots_done)
        if len(done):
            core.reset(done, next_seed + np.arange(len(done)))
            next_seed += len(done)
        timer.mark("reset")
    wall = time.perf_counter() - t_start
    out = {"robot_steps_per_s": robot_steps / wall, "batch": batch, "ticks": steps}
    out |= {f"{k}_ms": 1e3 * v / robot_steps for k, v in timer.parts.items()}
    return out


def bench_sim_batched(scenario: str = "dense-ped", batch: int = 64, steps: int = 100,
                      repeats: int = 3, seed: int = 0, compare: bool = False) -> dict:  # fmt: skip
    """Median batched-world figures over ``repeats`` runs (ms per robot-step by part); with
    ``compare`` also the Diagram's (``bench_sim``'s both-sensor run, interleaved in the same
    process) and ``speedup``, the ratio of robot-steps per second."""
    runs, drake = [], []
    for _ in range(repeats):
        runs.append(_run_batched(scenario, batch, steps, seed))
        if compare:
            drake.append(_run(scenario, 3 * steps, True, True, seed))

    def med(rows: list[dict], key: str) -> float:
        return round(float(np.median([r[key] for r in rows])), 4)

    out = {"world": "batched", "scenario": scenario, "repeats": repeats}
    out |= {k: med(runs, k) for k in runs[0]}
    if compare:
        out["drake"] = {
            "robot_steps_per_s": med(drake, "steps_per_s"),
            "lidar_ms": med(drake, "lidar_ms"),
            "depth_ms": med(drake, "render_ms"),
            "step_ms": med(drake, "step_ms"),
            "crowd_ms": med(drake, "pedestrians_ms"),
        }
        ratios = [
            r["robot_steps_per_s"] / d["steps_per_s"] for r, d in zip(runs, drake, strict=True)
        ]
        out["speedup"] = round(float(np.median(ratios)), 2)
        out["speedup_runs"] = [round(float(x), 2) for x in ratios]
        out["target_speedup"] = 20
    out["machine"] = f"{platform.machine()} {platform.processor() or ''}".strip()
    return out
