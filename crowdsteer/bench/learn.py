"""Learning benchmarks: training throughput (``bench train``), policy latency (``bench policy``)."""

from __future__ import annotations

import platform
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from crowdsteer.errors import InputError
from crowdsteer.learn.networks import (
    count_macs,
    count_parameters,
    example_observation,
    make_network,
)

# Where each method's throughput is measured: the scene of its first real training stage.
BENCH_SCENARIO = {
    "crowdsteer": "train-obstacles",
    "crowdsteer-cpu": "train-obstacles",
    "depth": "train-obstacles",
    "depth-cpu": "train-obstacles",
    "lidar": "train-fan",
}
# Whose PPO settings (epochs, minibatch: the update's cost) a method is timed with: the recipe of
# its shipped checkpoint, else the config of its own name.
BENCH_CONFIG = {"crowdsteer-cpu": "crowdsteer-cpu-gaps", "depth-cpu": "depth-cpu-gaps"}
TARGETS = {
    "crowdsteer-cpu": {"env_steps_per_s": 150},
    "lidar": {"env_steps_per_s": 800},
    "crowdsteer": {"p99_ms": 10.0},
}


def bench_train(
    method: str,
    iterations: int = 3,
    steps_per_iteration: int = 2048,
    workers: int = 2,
    scenario: str | None = None,
    backend: str = "local",
    critic: str | None = None,
    world: str = "drake",
    config: str | None = None,
    batch: int = 64,
) -> dict:
    """Median throughput over ``iterations`` PPO iterations after one warm-up iteration, with the
    PPO settings of the method's shipped recipe (``BENCH_CONFIG``, else
    ``crowdsteer/configs/<method>.yaml``, or ``config``); ``critic`` overrides its critic
    (``sensors`` or ``privileged``). ``world``: where the rollouts run (``drake``: ``workers``
    processes; ``batched``: ``batch`` episodes in this process)."""
    from dataclasses import replace

    from crowdsteer.learn.train import Trainer
    from crowdsteer.learn.train_config import (
        ConfigError,
        NetworkConfig,
        PPOConfig,
        StageConfig,
        TrainConfig,
        load_train_config,
    )

    scen = scenario or BENCH_SCENARIO.get(method, "train-obstacles")
    try:  # the method's own recipe sets the update's cost (epochs, minibatch)
        recipe = load_train_config(config or BENCH_CONFIG.get(method, method))
        ppo, net = recipe.ppo, recipe.network
    except ConfigError:
        if config is not None:
            raise
        ppo, net = PPOConfig(), NetworkConfig()
    if critic is not None:
        net = replace(net, critic=critic)
    cfg = TrainConfig(
        method=method,
        stages=(
            StageConfig("bench", (scen,), iterations + 1, steps_per_iteration, None, world, batch),
        ),  # fmt: skip
        workers=workers,
        backend=backend,
        checkpoint_every=10**6,
        network=net,
        ppo=ppo,
    )
    with tempfile.TemporaryDirectory() as tmp:
        trainer = Trainer(cfg, Path(tmp), quiet=True)
        trainer.run()
        rows = trainer.history[1:]  # the first iteration includes process start and VTK warm-up

    def med(k: str) -> float:
        return round(float(np.median([r[k] for r in rows])), 3)

    update_s = med("update_s")
    target = TARGETS.get(method, {}).get("env_steps_per_s")
    # What the update alone allows: the end-to-end rate with instantaneous rollouts, and the
    # rollout rate a target would need given this update time (None: unreachable).
    ceiling = steps_per_iteration / max(update_s, 1e-9)
    needed = None
    if target is not None and target < ceiling:
        needed = round(1.0 / (1.0 / target - 1.0 / ceiling), 1)
    return {
        "method": method,
        "world": world,
        "config": config or BENCH_CONFIG.get(method, method),
        "scenario": scen,
        "workers": workers if world == "drake" else 1,
        "batch": batch if world == "batched" else None,
        "backend": backend,
        "steps_per_iteration": steps_per_iteration,
        "ppo": {
            "objective": ppo.objective,
            "epochs": ppo.epochs,
            "minibatch": ppo.minibatch,
            "critic": net.critic,
        },
        "iterations_measured": len(rows),
        "rollout_steps_per_s": med("rollout_steps_per_s"),
        "env_steps_per_s": med("env_steps_per_s"),
        "update_s": update_s,
        "rollout_s": med("rollout_s"),
        "targets": TARGETS.get(method, {}),
        "update_only_ceiling_steps_per_s": round(ceiling, 1),
        "rollout_steps_per_s_needed_for_target": needed,
        "torch_threads": torch.get_num_threads(),
        "machine": platform.machine(),
    }


def bench_train_compare(method: str, iterations: int = 3, steps_per_iteration: int = 2048,
                        workers: int = 2, critic: str | None = None, config: str | None = None,
                        batch: int = 64, repeats: int = 1) -> dict:  # fmt: skip
    """``bench_train`` in the batched world and in the Diagram with the same recipe, interleaved
    ``repeats`` times in this process; ``speedup`` is the median ratio of end-to-end env
    steps/s."""
    runs = []
    for _ in range(repeats):
        b = bench_train(method, iterations, steps_per_iteration, workers, critic=critic,
                        world="batched", config=config, batch=batch)  # fmt: skip
        d = bench_train(method, iterations, steps_per_iteration, workers, critic=critic,
                        world="drake", config=config)  # fmt: skip
        runs.append((b, d))
    ratio = [b["env_steps_per_s"] / d["env_steps_per_s"] for b, d in runs]
    rollout = [b["rollout_steps_per_s"] / d["rollout_steps_per_s"] for b, d in runs]
    out = dict(runs[-1][0])
    keys = ("workers", "rollout_steps_per_s", "env_steps_per_s", "update_s", "rollout_s")
    out["drake"] = {k: runs[-1][1][k] for k in keys}
    out["speedup"] = round(float(np.median(ratio)), 2)
    out["rollout_speedup"] = round(float(np.median(rollout)), 2)
    out["speedup_runs"] = [round(x, 2) for x in ratio]
    out["target_speedup"] = 5
    return out


def _latencies(fn, calls: int) -> np.ndarray:
    for _ in range(10):
        fn()
    out = np.empty(calls)
    for i in range(calls):
        t0 = time.perf_counter()
        fn()
        out[i] = time.perf_counter() - t0
    return out * 1e3


def sgemm_gflops(threads: int, n: int = 2048, repeats: int = 5) -> float:
    """Best float32 matrix-multiply rate (GFLOP/s) of this machine with ``threads`` threads:
    a practical compute ceiling for the network's arithmetic."""
    torch.set_num_threads(threads)
    gen = torch.Generator().manual_seed(0)
    a, b = torch.randn(n, n, generator=gen), torch.randn(n, n, generator=gen)
    times = []
    for i in range(repeats + 2):  # two warm-up products
        t0 = time.perf_counter()
        a @ b
        if i >= 2:
            times.append(time.perf_counter() - t0)
    return 2.0 * n**3 / min(times) / 1e9


def bench_policy(
    method: str,
    calls: int = 300,
    threads: int = 2,
    onnx: str | Path | None = None,
    frames: int = 3,
) -> dict:
    """Single-observation mean-action latency (ms) in PyTorch, or onnxruntime with ``onnx``, of
    ``method``'s network reading ``frames`` frames per sensor stack.

    Also reports ``compute_bound_ms``: the forward pass's float32 arithmetic (2 x MACs) at the
    machine's measured best matrix-multiply rate, a lower bound no float32 runtime beats on it.
    """
    peak = sgemm_gflops(threads)
    torch.set_num_threads(threads)
    try:
        model = make_network(method, frames=frames).eval()
    except ValueError as exc:
        raise InputError(f"--frames: {exc}") from None
    obs = example_observation(model, 1)
    result = {
        "method": method,
        "frames": frames,
        "parameters": count_parameters(model),
        "policy_parameters": sum(p.numel() for p in model.actor_parameters()),
        "macs": count_macs(model),
        "threads": threads,
        "calls": calls,
        "targets": TARGETS.get(method, {}),
        "sgemm_gflops": round(peak, 1),
    }
    result["compute_bound_ms"] = round(2.0 * result["macs"] / (peak * 1e9) * 1e3, 3)
    if onnx is not None:
        import onnxruntime as ort

        opts = ort.SessionOptions()
        opts.intra_op_num_threads = threads
        try:
            sess = ort.InferenceSession(str(onnx), opts, providers=["CPUExecutionProvider"])
        except Exception as exc:  # onnxruntime raises its own types for unreadable models
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise InputError(f"{onnx}: not a readable ONNX model ({first[:160]})") from None
        feeds = {i.name: obs[i.name].numpy() for i in sess.get_inputs()}
        ms = _latencies(lambda: sess.run(None, feeds), calls)
        result["runtime"] = f"onnxruntime {ort.__version__}"
        result["onnx"] = str(onnx)
    else:
        with torch.inference_mode():
            ms = _latencies(lambda: model(obs), calls)
        result["runtime"] = f"torch {torch.__version__}"
    result["p50_ms"] = round(float(np.percentile(ms, 50)), 3)
    result["p99_ms"] = round(float(np.percentile(ms, 99)), 3)
    return result
