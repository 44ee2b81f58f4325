"""Training: the CLI end to end, exact resume, config errors, worker faults, the Ray backend."""

from __future__ import annotations

import importlib.util
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
import torch

from crowdsteer.cli import main
from crowdsteer.learn.checkpoint import load_checkpoint
from crowdsteer.learn.env import EnvConfig
from crowdsteer.learn.rollout import WorkerTask
from crowdsteer.learn.train import Trainer
from crowdsteer.learn.train_config import ConfigError, StageConfig, TrainConfig, load_train_config
from crowdsteer.learn.workers import ProcessPool, SerialPool


def tiny(iterations: int, backend: str = "serial", workers: int = 0, **kw) -> TrainConfig:
    return TrainConfig(
        method="lidar",
        stages=(StageConfig("a", ("empty",), iterations, 96, world="drake"),),
        backend=backend,
        workers=workers,
        checkpoint_every=1,
        **kw,
    )


def test_smoke_config_through_the_cli(tmp_path, capsys):
    assert main(["train", "--config", "smoke", "--out", str(tmp_path / "run")]) == 0
    run = tmp_path / "run"
    files = ("checkpoints/latest.pt", "checkpoints/stage0-empty.pt",
             "checkpoints/stage1-static.pt", "metrics.csv", "reward_curve.png")  # fmt: skip
    for f in files:
        assert (run / f).is_file(), f
    assert any((run / "tensorboard").iterdir())
    data = load_checkpoint(run / "checkpoints" / "latest.pt")
    assert data["counters"]["iteration"] == 3 and data["config"]["method"] == "lidar"
    assert {"optimizer", "beta", "torch_rng", "history"} <= set(data)
    # A second run into the same folder without --resume is refused.
    assert main(["train", "--config", "smoke", "--out", str(run)]) == 2


def _warm_started() -> dict:
    """A behaviour-cloning warm start with every PPO-phase option on (critic warm-up, log-std
    reset, BC term on the retained demonstrations)."""
    from crowdsteer.learn.ppo import PPOConfig
    from crowdsteer.learn.train_config import PretrainConfig

    pre = PretrainConfig(steps=64, epochs=2, log_std=-1.5, value_iterations=1)
    return {"pretrain": pre, "ppo": PPOConfig(bc_coef=1.0, bc_decay=0.5, epochs=2, minibatch=48)}


@pytest.mark.parametrize("warm", [False, True], ids=["ppo", "bc-warm-start"])
def test_resume_continues_exactly(tmp_path, warm):
    kw = _warm_started() if warm else {}
    straight = Trainer(tiny(3, **kw), tmp_path / "a", quiet=True)
    straight.run()
    first = Trainer(tiny(3, **kw), tmp_path / "b", quiet=True)
    first.run(stop_after=2)
    assert first.counters.iteration == 2
    # Same run, stopped after iteration 2 and resumed in a new process-like Trainer.
    resumed = Trainer(tiny(3, **kw), tmp_path / "b", resume=True, quiet=True)
    if warm:
        assert resumed.demos is not None and len(resumed.demos[1]) == 64
        rows = straight.history
        assert rows[0]["kl"] == 0.0 and rows[0]["bc_weight"] == 0.0  # critic-only iteration
        assert rows[2]["bc_weight"] == 0.25 and rows[2]["bc_loss"] > 0
    resumed.run()
    assert resumed.counters.iteration == 3
    for k, v in straight.model.state_dict().items():
        assert torch.equal(v, resumed.model.state_dict()[k]), k
    assert straight.state.beta == resumed.state.beta


def test_sigkill_then_resume_finishes(tmp_path):
    """Kill -9 the training process once its first checkpoint exists, then --resume."""
    import os
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "crowdsteer.cli", "train", "--config", "smoke", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    latest = out / "checkpoints" / "latest.pt"
    deadline = time.monotonic() + 120
    while not latest.exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    if proc.poll() is None:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    done = load_checkpoint(latest)["counters"]["iteration"]  # the file is whole, never partial
    assert 1 <= done <= 3
    assert main(["train", "--config", "smoke", "--out", str(out), "--resume"]) == 0
    assert load_checkpoint(latest)["counters"]["iteration"] == 3
    assert not list((out / "checkpoints").glob(".*.tmp"))


def test_config_errors_name_file_field_reason(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("method: lidar\nstages: [{name: a, scenarios: [nowhere], iterations: 1}]\n")
    with pytest.raises(
        ConfigError, match=r"bad.yaml: stages\[0\].scenarios\[0\]: unknown scenario"
    ):
        load_train_config(bad)
    bad.write_text(
        "method: lidar\nppo: {lr: fast}\nstages: [{name: a, scenarios: empty, iterations: 1}]\n"
    )
    with pytest.raises(ConfigError, match=r"ppo.lr: expected a number"):
        load_train_config(bad)
    bad.write_text("method: resnet\nstages: []\n")
    with pytest.raises(ConfigError, match="method: must be one of"):
        load_train_config(bad)
    stage = "stages: [{name: a, scenarios: empty, iterations: 1}]\n"
    cases = [  # (the YAML's faulty section, what the error must say)
        ("pretrain: {steps: 64, dagger_rounds: 1, dagger_beta: 1.5}",
         r"bad.yaml: pretrain.dagger_beta: must be in \[0, 1\]"),
        ("pretrain: {steps: 64, expert: oracle}", r"bad.yaml: pretrain.expert: must be one of"),
        ("pretrain: {steps: 64, teacher_sensed_only: maybe}",
         r"bad.yaml: pretrain.teacher_sensed_only: expected"),
        ("ppo: {label_decay: 1.5}", r"bad.yaml: ppo.label_decay: must be in \(0, 1\]"),
        ("ppo: {label_decay_from: -5}", r"bad.yaml: ppo.label_decay_from: must be between 0 and"),
        ("network: {turn_modes: 1}", r"bad.yaml: network.turn_modes: must be 0 \(off\) or 2-8"),
        ("ppo: {critic: privileged}", r"bad.yaml: ppo.critic: unknown field"),  # in network
        ("pretrain: {dagger_rounds: 2}", "pretrain.dagger_rounds: needs pretrain.steps > 0"),
    ]  # fmt: skip
    for section, match in cases:
        bad.write_text(f"method: lidar\n{section}\n" + stage)
        with pytest.raises(ConfigError, match=match):
            load_train_config(bad)
    bad.write_text("method: lidar\nnetwork: {turn_modes: 0}\n" + stage)  # 0: off, as documented
    assert load_train_config(bad).network.turn_modes == 0
    assert main(["train", "--config", str(tmp_path / "missing.yaml"), "--out", str(tmp_path)]) == 2


EXPERIMENTS = Path(__file__).resolve().parents[1] / "experiments" / "configs"


def test_every_shipped_and_experiment_config_loads():
    import crowdsteer

    names = sorted((Path(crowdsteer.__file__).parent / "configs").glob("*.yaml"))
    assert 8 <= len(names) <= 10  # what a user runs; experiments live in experiments/configs
    for path in names:
        assert load_train_config(path.stem).method  # a shipped config that fails raises here
    old = sorted(EXPERIMENTS.glob("*.yaml"))
    assert old
    for path in old:
        assert load_train_config(path).method
    seen = load_train_config(EXPERIMENTS / "crowdsteer-cpu-seen.yaml").pretrain
    assert seen.teacher_sensed_only and seen.expert == "mixed"


def _task(it=0):
    return WorkerTask(it, 0, 48, 0, 0.99, 0.95)


@pytest.mark.parametrize(
    "fault",
    ["died", pytest.param("hung", marks=pytest.mark.slow)],  # hung: waits its 15 s timeout
)
def test_faulty_worker_is_replaced_and_gives_the_same_samples(fault):
    """A killed worker (pipe closes) or a frozen one (SIGSTOP: alive, silent until the per-task
    timeout) is replaced, counted and warned about; its task is rerun with the same samples."""
    from crowdsteer.learn.networks import make_network

    cfgs = [EnvConfig("empty", depth=False)]
    state = make_network("lidar").state_dict()
    ref = SerialPool(cfgs, "lidar").run(state, [_task()])[0]
    pool = ProcessPool(cfgs, "lidar", num_workers=1, timeout_s=15)
    try:
        (pool.kill_worker if fault == "died" else pool.hang_worker)(0)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            got = pool.run(state, [_task()])[0]
        assert pool.restarts == 1
        assert any(f"{fault}; replacing" in str(w.message) for w in caught)
    finally:
        pool.close()
    np.testing.assert_array_equal(got["actions"], ref["actions"])
    np.testing.assert_array_equal(got["obs"]["lidar"], ref["obs"]["lidar"])


@pytest.mark.slow  # ~90 s: a Ray cluster start and a hung actor's timeout
@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="Ray not installed")
def test_ray_backend_runs_and_replaces_a_dead_and_a_hung_actor():
    import ray

    from crowdsteer.learn.networks import make_network
    from crowdsteer.learn.workers import RayPool

    cfgs = [EnvConfig("empty", depth=False)]
    state = make_network("lidar").state_dict()
    ref = SerialPool(cfgs, "lidar").run(state, [_task()])[0]
    pool = RayPool(cfgs, "lidar", num_workers=1, timeout_s=300)
    try:
        got = pool.run(state, [_task()])[0]
        np.testing.assert_array_equal(got["actions"], ref["actions"])
        pool.kill_worker(0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            again = pool.run(state, [_task()])[0]
        assert pool.restarts == 1
        np.testing.assert_array_equal(again["actions"], ref["actions"])
        pool.timeout_s = 30.0  # the actor is warm: a healthy task takes about a second
        pool.hang_worker(0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            after_hang = pool.run(state, [_task()])[0]
        assert pool.restarts == 2
        np.testing.assert_array_equal(after_hang["actions"], ref["actions"])
    finally:
        pool.close()
        ray.shutdown()


def _outcomes_before_after(tmp_path, config: str) -> dict[str, list[str]]:
    """Train ``config`` through the CLI; the mean policy's outcomes on held-out seeds of
    ``empty`` (training draws its episode seeds from another stream) for the untrained weights,
    the weights after behaviour cloning (when the config clones) and the trained weights."""
    from crowdsteer.evaluation.episode import simulate
    from crowdsteer.learn.checkpoint import save_checkpoint
    from crowdsteer.world.scenario import load_scenario

    assert main(["train", "--config", config, "--out", str(tmp_path / "run")]) == 0
    untrained = tmp_path / "untrained.pt"
    save_checkpoint(untrained, Trainer(load_train_config(config), tmp_path / "u").payload())
    sc = load_scenario("empty")

    def outcomes(ckpt) -> list[str]:
        return [simulate(sc, s, f"policy:{ckpt}")[1].outcome for s in range(5000, 5020)]

    ckpts = tmp_path / "run" / "checkpoints"
    out = {"before": outcomes(untrained), "after": outcomes(ckpts / "latest.pt")}
    if (ckpts / "pretrained.pt").exists():
        out["cloned"] = outcomes(ckpts / "pretrained.pt")
    return out


def _rate(outcomes: list[str], which: str) -> float:
    return float(np.mean([o == which for o in outcomes]))


@pytest.mark.slow
def test_learning_on_empty_reaches_goals(tmp_path):
    """The warm-start path (~3 minutes): DWA demonstrations, behaviour cloning, critic-only and
    then six PPO actor iterations through `crowdsteer train`. The trained mean policy reaches
    >= 80% of goals on held-out episodes from below 50% untrained, and cloning alone already
    reached 80% (so PPO kept it). Measured (2026-12-14): untrained 0.2, cloned 1.0, after PPO 1.0
    with this config's seed 0; after PPO 1.0/1.0/0.9 with seeds 1/2/3 (see
    configs/empty-lidar-bc.yaml: with gamma 0.995 instead of 0.999, 0.65/0.60/0.95/1.00)."""
    out = _outcomes_before_after(tmp_path, "empty-lidar-bc")
    rate = {k: _rate(v, "goal") for k, v in out.items()}
    print(json.dumps(rate))
    assert rate["before"] < 0.5
    assert rate["cloned"] >= 0.8
    assert rate["after"] >= 0.8
    assert _rate(out["after"], "collision") <= 0.1


@pytest.mark.slow
def test_pure_ppo_on_empty_learns_to_stop_colliding(tmp_path):
    """The paper's path, pure PPO from random weights (~4 minutes): the untrained mean policy
    drives into a wall in most held-out episodes; the trained one does not."""
    out = _outcomes_before_after(tmp_path, str(EXPERIMENTS / "empty-lidar.yaml"))
    rate = {"before": _rate(out["before"], "collision"), "after": _rate(out["after"], "collision")}
    print(json.dumps(rate))
    assert rate["before"] >= 0.5
    assert rate["after"] <= 0.2


def test_two_process_workers_collect_what_serial_collection_does():
    """The same tasks give the same samples in two worker processes as in this process."""
    from crowdsteer.learn.networks import make_network

    cfgs = [EnvConfig("static-obstacle", depth=False)]
    state = make_network("lidar").state_dict()
    tasks = [WorkerTask(3, w, 40, 7, 0.99, 0.95) for w in range(2)]
    ref = SerialPool(cfgs, "lidar").run(state, tasks)
    pool = ProcessPool(cfgs, "lidar", num_workers=2)
    try:
        got = pool.run(state, tasks)
    finally:
        pool.close()
    for a, b in zip(got, ref, strict=True):
        for key in ("actions", "log_probs", "advantages", "returns"):
            np.testing.assert_array_equal(a[key], b[key], err_msg=key)
        np.testing.assert_array_equal(a["obs"]["lidar"], b["obs"]["lidar"])
    assert not np.array_equal(got[0]["actions"], got[1]["actions"])  # two different streams


@pytest.mark.slow  # test_resume_continues_exactly and the two-worker sample test stay
def test_two_worker_run_resumes_bit_exactly(tmp_path):
    straight = Trainer(tiny(3, backend="local", workers=2), tmp_path / "a", quiet=True)
    straight.run()
    first = Trainer(tiny(3, backend="local", workers=2), tmp_path / "b", quiet=True)
    first.run(stop_after=2)
    resumed = Trainer(tiny(3, backend="local", workers=2), tmp_path / "b", resume=True, quiet=True)
    resumed.run()
    assert resumed.counters == straight.counters
    for k, v in straight.model.state_dict().items():
        assert torch.equal(v, resumed.model.state_dict()[k]), k


TOY_AHEAD = """name: toy-ahead
description: Open floor, goal 6-8 m straight ahead, 8 s (the fast learning test).
world: worlds/open.sdf
time_limit_s: 8
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: 0.0, yaw: 0.0}
    goal: {x: [6.0, 8.0], y: 0.0}
"""


@pytest.mark.slow  # a learning check, like the other learning checks
def test_ppo_learns_to_drive_at_the_goal_faster_in_seconds(tmp_path):
    """The fast learning check (default suite): PPO from random weights through the real env,
    reward, rollouts and update on a toy scene where the goal lies straight ahead, so the paper's
    progress reward pays for speed. The reward per step rises by at least 20% within 10
    iterations of 256 samples (measured: 0.110 -> 0.160 and 0.116 -> 0.155 mean of the first two
    and last three iterations, seeds 0 and 1). A sign error in the reward or the policy gradient
    makes it fall instead."""
    from crowdsteer.learn.ppo import PPOConfig

    scene = tmp_path / "toy-ahead.yaml"
    scene.write_text(TOY_AHEAD)
    cfg = TrainConfig(
        method="lidar", stages=(StageConfig("a", (str(scene),), 10, 256, world="drake"),),
        backend="serial", workers=0, checkpoint_every=100, seed=0,
        ppo=PPOConfig(objective="clip", epochs=4, minibatch=64, lr=3e-3, entropy_coef=0.0),
    )  # fmt: skip
    trainer = Trainer(cfg, tmp_path / "run", quiet=True)
    trainer.run()
    per_step = [h["ep_return"] / h["ep_length"] for h in trainer.history]
    early, late = np.mean(per_step[:2]), np.mean(per_step[-3:])
    assert late >= 1.2 * early > 0, per_step


def test_a_one_iteration_reward_curve_shows_its_point(tmp_path):
    from matplotlib.image import imread

    from crowdsteer.learn.run_records import write_reward_curve

    row = {"stage": 0, "stage_name": "s", "iteration": 0, "ep_return": -3.2, "rollout_s": 1.0,
           "update_s": 1.0, "env_steps": 100}  # fmt: skip
    write_reward_curve([row], tmp_path / "one.png", "one point")
    img = imread(tmp_path / "one.png")[..., :3]
    blue = np.abs(img - np.array([0x1F, 0x77, 0xB4]) / 255).max(axis=-1) < 0.08  # matplotlib C0
    assert blue.sum() > 20, "the single point is not drawn"


def test_pretrain_steps_zero_means_no_warm_start(tmp_path):
    """``pretrain: {steps: 0}`` is the documented way to turn the warm start off: it loads (as the
    default does) and a negative count is refused with the field named."""
    from crowdsteer.learn.train_config import ConfigError, load_train_config

    body = ("method: lidar\npretrain: {{steps: {}}}\n"
            "stages:\n  - {{name: s, scenarios: [empty], iterations: 1}}\n")  # fmt: skip
    (tmp_path / "zero.yaml").write_text(body.format(0))
    assert load_train_config(tmp_path / "zero.yaml").pretrain.steps == 0
    (tmp_path / "neg.yaml").write_text(body.format(-5))
    with pytest.raises(ConfigError, match=r"pretrain\.steps: must be between 0"):
        load_train_config(tmp_path / "neg.yaml")
