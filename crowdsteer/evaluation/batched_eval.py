"""Evaluation episodes in the batched world (``crowdsteer evaluate --world batched``).

The same methods, seeds and metrics as the Diagram's ``run_job``, with a (method, scene) pair's
episodes stepped together in one batch. It exists to measure the sim-to-sim gap of a policy
trained in the batched world; Table 1, validation for model selection and every shipped figure
stay in the Diagram. Methods: ``goal``, ``dwa`` and learned policies (the teacher plans in a
Diagram and is refused).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import torch

from crowdsteer.batched.env import BatchedCore, BatchedEnvConfig
from crowdsteer.batched.model import put_model
from crowdsteer.errors import InputError
from crowdsteer.evaluation.jobs import Job, load_job_scenario, scene_shortest_path_m
from crowdsteer.evaluation.methods import parse_method
from crowdsteer.evaluation.metrics import episode_metrics
from crowdsteer.learn.obs_tensors import obs_to_float
from crowdsteer.world.events import Outcome
from crowdsteer.world.kinematics import go_to_goal
from crowdsteer.world.observation import FRAMES


def merge_jobs(jobs: list[Job]) -> list[Job]:
    """One job per (method, scenario): its episodes run as one batch."""
    out: dict = {}
    for j in jobs:
        k = (j.method, j.scenario)
        if k in out:
            o = out[k]
            out[k] = replace(o, seeds=o.seeds + j.seeds, indices=o.indices + j.indices)
        else:
            out[k] = replace(j, replay_dir=None, mcap_dir=None)
    return list(out.values())


def method_driver(method: str, checkpoint: str | None, core: BatchedCore, scenario):
    """(observation, state) -> (B, R, 2) commands of ``method`` (with its ``checkpoint``, if
    any) for the episodes of ``core``; ``scenario``: the scene DWA plans its routes in."""
    choice = parse_method(method, checkpoint)
    lim = core.limits
    if choice.kind == "goal":
        return lambda obs, st: go_to_goal(st.robots, st.current_target, lim)
    if choice.kind == "dwa":
        from crowdsteer.systems.dwa import dwa_params
        from crowdsteer.world.dwa import dwa_control, plan_route

        static_map = core.model.static_maps[0]
        r = core.num_robots
        params = [dwa_params(scenario, i, static_map) for i in range(r)]
        paths = [[plan_route(params[i].grid, ep.robot_poses[i][:2], ep.targets[i])
                  for i in range(r)] for ep in core.state.episodes]  # fmt: skip

        def dwa(obs, st):
            return np.array([[dwa_control(st.robots[b, i], st.current_target[b, i],
                                          core.ranges[b, i], paths[b][i], params[i])
                              for i in range(r)] for b in range(core.batch)])  # fmt: skip

        return dwa
    if choice.kind != "policy":
        raise InputError(f"--world batched cannot run '{method}' (it plans in a Diagram)")
    from crowdsteer.learn.checkpoint import load_policy

    model = load_policy(choice.checkpoint, choice.architecture).eval()

    def policy(obs, st):
        flat = {k: torch.from_numpy(obs[k].reshape(-1, *obs[k].shape[2:]))
                for k in model.input_keys}  # fmt: skip
        with torch.no_grad():
            a = model(obs_to_float(flat)).numpy().astype(float)
        return a.reshape(core.batch, core.num_robots, 2)

    return policy


def driver_frames(method: str, checkpoint: str | None) -> int:
    """How many frames per sensor stack ``method``'s network reads (the paper's 3 for methods
    without one)."""
    choice = parse_method(method, checkpoint)
    if choice.kind != "policy":
        return FRAMES
    from crowdsteer.learn.checkpoint import load_checkpoint, net_kwargs

    return net_kwargs(load_checkpoint(choice.checkpoint))["frames"]


def run_job_batched(job: Job) -> list[dict]:
    """Episodes of one (method, scenario) pair in the batched world; rows as ``run_job``'s."""
    scenario = load_job_scenario(job.scenario, job.trajectories)
    model = put_model(scenario)
    # No r_c stop: an evaluation episode ends on the monitor's outcomes only, as in the Diagram.
    frames = driver_frames(job.method, job.checkpoint)
    ecfg = BatchedEnvConfig(batch=len(job.seeds), terminate_on_r_c=False, frames=frames)
    core = BatchedCore(ecfg, model)
    obs = core.reset(np.arange(len(job.seeds)), np.array(job.seeds))
    drive = method_driver(job.method, job.checkpoint, core, scenario)
    st = core.state
    states, agents = [st.robots.copy()], [st.agents()]
    times = np.where(st.outcome != Outcome.RUNNING, 0.0, np.nan)
    min_clear = st.clearance.copy()
    limit = int(np.ceil(scenario.time_limit_s / scenario.dt_s))
    for _ in range(limit):
        if np.all(st.outcome != Outcome.RUNNING):
            break
        obs, *_ = core.step(drive(obs, st))
        states.append(st.robots.copy())
        agents.append(st.agents())
        newly = (st.outcome != Outcome.RUNNING) & np.isnan(times)
        times[newly] = st.t[:, None].repeat(st.outcome.shape[1], 1)[newly]
        min_clear = np.minimum(min_clear, st.clearance)
    times = np.where(np.isnan(times), st.t[:, None], times)
    traj, crowd = np.stack(states, axis=1), np.stack(agents, axis=1)  # (B, T+1, ...)
    rows = []
    for b, (seed, idx) in enumerate(zip(job.seeds, job.indices, strict=True)):
        ep = st.episodes[b]
        n = int(st.present[b].sum())
        for i in range(core.num_robots):
            shortest = scene_shortest_path_m(scenario, model.static_maps[0], i,
                                             ep.robot_poses[i][:2], ep.targets[i])  # fmt: skip
            outcome = Outcome(int(st.outcome[b, i])).label
            m = episode_metrics(traj[b, :, i], crowd[b, :, :n], outcome, float(times[b, i]),
                                scenario.dt_s, ep.goals[i], shortest)  # fmt: skip
            rows.append(
                {"method": job.method, "scenario": scenario.name, "episode": idx, "seed": seed,
                 "robot": i, "outcome": outcome, "shortest_path_m": shortest, **m,
                 "trajectory": traj[b, :, i, :3].round(4).tolist(),
                 "agents": crowd[b, :, :n][:, :, [0, 1, 4]].round(3).tolist()
                 if idx == 0 and i == 0 else None, "world": "batched"}
            )  # fmt: skip
    return rows
