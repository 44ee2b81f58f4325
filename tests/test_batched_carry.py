"""Episodes carried across iterations in the batched world (``carry_episodes``): a core's
snapshot continues its episodes bit for bit, a carrying pool's episodes outlive an iteration's
``steps / batch`` control steps, and a run stopped and resumed in the middle of a block of scenes
continues the same episodes (the same weights as an uninterrupted run)."""

from __future__ import annotations

import numpy as np
import pytest

from crowdsteer.batched.env import BatchedCore, BatchedEnvConfig
from crowdsteer.learn.batched_rollout import BatchedPool
from crowdsteer.learn.env import EnvConfig
from crowdsteer.learn.samples import WorkerTask
from crowdsteer.learn.train import Trainer
from crowdsteer.learn.train_config import ConfigError, load_train_config


def _drive(core: BatchedCore, steps: int, seed: int) -> list:
    rng, out = np.random.default_rng(seed), []
    for _ in range(steps):
        a = rng.uniform([0.0, -1.0], [1.0, 1.0], size=(core.batch, core.num_robots, 2))
        obs, rew, term, trunc, _ = core.step(a)
        out.append((obs["lidar"], obs["depth"], obs["goal"], rew, term, trunc))
    return out


def test_a_restored_snapshot_continues_the_episodes_bit_for_bit():
    cfg = BatchedEnvConfig(scenarios=("dense-ped",), batch=3)
    a = BatchedCore(cfg)
    a.reset(np.arange(3), [5, 6, 7])
    _drive(a, 12, seed=1)
    snap = a.snapshot()
    b = BatchedCore(cfg)  # a fresh core (another process, after a resume)
    b.restore(snap)
    for x, y in zip(_drive(a, 15, seed=2), _drive(b, 15, seed=2), strict=True):
        for u, v in zip(x, y, strict=True):
            assert np.array_equal(u, v)
    with pytest.raises(ValueError, match="shape"):
        BatchedCore(BatchedEnvConfig(scenarios=("dense-ped",), batch=2)).restore(snap)


def _pool(carry: bool) -> BatchedPool:
    cfgs = [EnvConfig("dense-ped", depth=False), EnvConfig("train-static", depth=False)]
    return BatchedPool(cfgs, "lidar", batch=4, carry=carry)


def test_carried_episodes_outlive_an_iteration():
    """Episodes of 3 s (30 steps) against a budget of 16 steps per slot: restarted each
    iteration none can time out; carried, they do, with their whole length and return."""
    short = {"time_limit_s": 3.0}
    cfgs = [EnvConfig("empty", depth=False, overrides=short)]
    ended = {}
    for carry in (False, True):
        pool = BatchedPool(cfgs, "lidar", batch=4, carry=carry)
        weights = pool.model.state_dict()
        results = [pool.run(weights, [WorkerTask(it, 0, 64, 5, 0.99, 0.95)])[0] for it in range(6)]
        ended[carry] = [e for res in results for e in res["episodes"]]
    assert all(e["length"] <= 64 // 4 for e in ended[False])
    timeouts = [e for e in ended[True] if e["outcome"] == "timeout"]
    assert timeouts and all(e["length"] == 30 for e in timeouts)
    assert all(np.isfinite(e["return"]) and e["return"] != 0.0 for e in timeouts)


def test_a_carrying_pool_resumes_from_its_saved_episodes():
    weights = _pool(True).model.state_dict()
    tasks = [WorkerTask(it, 0, 48, 9, 0.99, 0.95) for it in range(3)]
    straight = _pool(True)
    expected = [straight.run(weights, [t])[0] for t in tasks]
    first = _pool(True)
    first.run(weights, [tasks[0]])
    saved = first.episodes_state()
    second = _pool(True)  # the resumed process
    second.load_episodes_state(saved)
    got = [second.run(weights, [t])[0] for t in tasks[1:]]
    for e, g in zip(expected[1:], got, strict=True):
        for k in ("actions", "log_probs", "advantages", "returns"):
            assert np.array_equal(e[k], g[k]), k
        assert e["episodes"] == g["episodes"]
    fresh = _pool(True).run(weights, [tasks[1]])[0]  # not continued: another batch
    assert not np.array_equal(fresh["actions"], expected[1]["actions"])


def _config(tmp_path, world: str = "batched"):
    f = tmp_path / f"carry-{world}.yaml"
    f.write_text(
        "method: lidar\nseed: 4\ncheckpoint_every: 1\n"
        "ppo: {objective: clip, epochs: 1, minibatch: 64}\n"
        "stages:\n  - {name: s, scenarios: [dense-ped, train-static], iterations: 4,"
        f" steps_per_iteration: 64, world: {world}, batch: 4, carry_episodes: true}}\n"
    )
    return load_train_config(f)


def test_a_carrying_run_resumed_mid_block_equals_the_uninterrupted_run(tmp_path):
    cfg = _config(tmp_path)
    full = Trainer(cfg, tmp_path / "full", quiet=True)
    full.run()
    part = Trainer(cfg, tmp_path / "part", quiet=True)
    part.run(stop_after=2)
    assert (tmp_path / "part" / "checkpoints" / "episodes.pt").is_file()
    resumed = Trainer(cfg, tmp_path / "part", resume=True, quiet=True)
    resumed.run()
    assert resumed.counters.iteration == full.counters.iteration == 4
    for k, v in full.model.state_dict().items():
        assert np.array_equal(v.numpy(), resumed.model.state_dict()[k].numpy()), k
    # without the saved episodes the resumed run starts fresh ones: another run
    part2 = Trainer(cfg, tmp_path / "part2", quiet=True)
    part2.run(stop_after=2)
    (tmp_path / "part2" / "checkpoints" / "episodes.pt").unlink()
    fresh = Trainer(cfg, tmp_path / "part2", resume=True, quiet=True)
    fresh.run()
    assert any(not np.array_equal(v.numpy(), fresh.model.state_dict()[k].numpy())
               for k, v in full.model.state_dict().items())  # fmt: skip


def test_carrying_episodes_needs_the_batched_world(tmp_path):
    with pytest.raises(ConfigError, match=r"stages\[0\]\.carry_episodes"):
        _config(tmp_path, world="drake")


def test_a_carrying_run_stopped_at_a_block_boundary_resumes_with_fresh_episodes(tmp_path):
    """Stopped at the end of a block of generated scenes, the saved episodes belong to the old
    block: the resumed run starts the new block's episodes fresh, as the uninterrupted run does."""
    f = tmp_path / "blocks.yaml"
    f.write_text(
        "method: lidar\nseed: 5\ncheckpoint_every: 1\n"
        "ppo: {objective: clip, epochs: 1, minibatch: 64}\n"
        "stages:\n  - {name: s, scenarios: [], iterations: 3, steps_per_iteration: 64,"
        " world: batched, batch: 4, carry_episodes: true,"
        " generated: {preset: tight, count: 2, seed: 1, refresh_every: 2}}\n"
    )
    cfg = load_train_config(f)
    full = Trainer(cfg, tmp_path / "full", quiet=True)
    full.run()
    part = Trainer(cfg, tmp_path / "part", quiet=True)
    part.run(stop_after=2)
    resumed = Trainer(cfg, tmp_path / "part", resume=True, quiet=True)
    resumed.run()
    assert resumed.counters.iteration == 3
    for k, v in full.model.state_dict().items():
        assert np.array_equal(v.numpy(), resumed.model.state_dict()[k].numpy()), k
