"""Rollout fast paths against the plain computations they replace: the onnxruntime and traced
actors, the critic batched at flush time, and the minibatch gather of the PPO update."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from test_ppo import reference_gae

from crowdsteer.learn.env import EnvConfig
from crowdsteer.learn.networks import make_network, traced_mean
from crowdsteer.learn.obs_tensors import channels_last_obs, obs_to_float, take_obs
from crowdsteer.learn.onnx_actor import OnnxActor
from crowdsteer.learn.rollout import RolloutWorker, WorkerTask, _Stream, stack_obs
from crowdsteer.learn.samples import compact_obs


def _random_obs(model, batch: int, gen: torch.Generator) -> dict[str, torch.Tensor]:
    obs = {
        "goal": torch.rand(batch, 2, generator=gen),
        "velocity": torch.rand(batch, 2, generator=gen),
    }
    if model.spec.lidar:
        obs["lidar"] = torch.rand(batch, 3, model.num_beams, generator=gen)
    if model.spec.depth:
        obs["depth"] = torch.rand(batch, 3, *model.depth_shape, generator=gen)
    return obs


@pytest.mark.parametrize("method", ["crowdsteer-cpu", "lidar"])
def test_traced_actor_equals_eager_and_follows_loaded_weights(method):
    gen = torch.Generator().manual_seed(0)
    torch.manual_seed(0)
    model = make_network(method).eval()
    mean = traced_mean(model)
    obs = _random_obs(model, 3, gen)
    with torch.no_grad():
        before = mean(obs)
        assert torch.equal(before, model.mean(obs))
        one = {k: v[:1] for k, v in obs.items()}
        assert torch.equal(mean(one), model.mean(one))
        torch.manual_seed(1)
        model.load_state_dict(make_network(method).state_dict())
        after = mean(obs)
    assert torch.equal(after, model.mean(obs))
    assert not torch.allclose(before, after)


@pytest.mark.parametrize("method", ["crowdsteer-cpu", "lidar"])
def test_onnx_actor_matches_eager_and_takes_new_weights_on_sync(method):
    gen = torch.Generator().manual_seed(0)
    torch.manual_seed(0)
    model = make_network(method).eval()
    actor = OnnxActor(model)
    obs = _random_obs(model, 3, gen)
    with torch.no_grad():
        before = actor(obs)
        torch.testing.assert_close(before, model.mean(obs), rtol=1e-5, atol=1e-6)
        one = {k: v[:1] for k, v in obs.items()}
        torch.testing.assert_close(actor(one), model.mean(one), rtol=1e-5, atol=1e-6)
        torch.manual_seed(1)
        model.load_state_dict(make_network(method).state_dict())
        assert torch.equal(actor(obs), before)  # onnxruntime holds copies until sync
        actor.sync()
        after = actor(obs)
        torch.testing.assert_close(after, model.mean(obs), rtol=1e-5, atol=1e-6)
    assert not torch.allclose(before, after)


def test_collect_records_the_means_of_the_weights_it_was_given():
    """The worker's per-step actor is synced to each task's weights: the recorded means are the
    eager policy means of the recorded observations under those weights."""
    torch.manual_seed(0)
    worker = RolloutWorker([EnvConfig(scenario="empty", depth=True)], "crowdsteer-cpu")
    for seed in (1, 2):
        torch.manual_seed(seed)
        weights = make_network("crowdsteer-cpu").state_dict()
        out = worker.collect(weights, WorkerTask(0, 0, 24, seed, 0.99, 0.95))
        ref = make_network("crowdsteer-cpu").eval()
        ref.load_state_dict(weights)
        obs = obs_to_float({k: torch.from_numpy(v) for k, v in out["obs"].items()})
        with torch.no_grad():
            expected = ref.mean(obs).numpy()
        np.testing.assert_allclose(out["means"], expected, rtol=1e-4, atol=1e-5)


@pytest.mark.parametrize("terminated", [True, False])
def test_flush_uses_per_state_critic_values_and_bootstrap(terminated):
    torch.manual_seed(0)
    worker = RolloutWorker([EnvConfig(scenario="empty", depth=True)], "crowdsteer-cpu")
    rng = np.random.default_rng(3)
    core = worker.cores[0]
    obs = core.reset(5)
    s = _Stream()
    for _ in range(7):
        s.obs.append(compact_obs(obs[0]))
        s.actions.append(np.zeros(2, np.float32))
        s.logp.append(0.0)
        s.means.append(np.zeros(2, np.float32))
        s.rewards.append(float(rng.normal()))
        obs, *_ = core.step(rng.uniform([0.0, -0.4], [1.0, 0.4], (1, 2)))
    s.terminated = terminated
    task = WorkerTask(iteration=0, worker=0, steps=7, seed=0, gamma=0.97, gae_lambda=0.9)
    out = {k: [] for k in ("obs", "actions", "log_probs", "means", "advantages", "returns")}
    worker._flush(s, None if terminated else obs[0], task, out)

    def value(o):  # one state at a time, as the per-step critic call did
        with torch.no_grad():
            return float(worker.model.value(obs_to_float(stack_obs([o], worker.keys)))[0])

    values = [value(o) for o in s.obs]
    last = 0.0 if terminated else value(compact_obs(obs[0]))
    adv = reference_gae(s.rewards, values, terminated, last, 0.97, 0.9)
    np.testing.assert_allclose(out["advantages"], adv, rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(out["returns"], adv + np.array(values), rtol=1e-5, atol=1e-5)


def test_minibatch_gather_and_float_conversion_are_exact():
    gen = torch.Generator().manual_seed(0)
    obs = {
        "depth": torch.randint(0, 256, (20, 3, 12, 15), dtype=torch.uint8, generator=gen),
        "lidar": torch.rand(20, 3, 32, generator=gen),
        "goal": torch.rand(20, 2, generator=gen),
    }
    idx = torch.randperm(20, generator=gen)[:7]
    got = obs_to_float(take_obs(channels_last_obs(obs), idx))
    assert got["depth"].is_contiguous(memory_format=torch.channels_last)
    assert torch.equal(got["depth"], obs["depth"][idx].float() / 255)
    assert torch.equal(got["lidar"], obs["lidar"][idx])
    assert torch.equal(got["goal"], obs["goal"][idx])
