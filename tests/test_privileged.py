"""The asymmetric critic: privileged features as pure maths, a critic that reads only them, and
a training run (with resume) whose checkpoint deploys like any other."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from crowdsteer.learn.privileged import AGENTS, BEAMS, PRIVILEGED_DIM, RANGE_M, privileged_features


def test_privileged_features_put_the_nearest_agents_in_the_robot_frame():
    state = np.array([1.0, 2.0, np.pi / 2, 0.5, 0.2])  # facing +y
    ranges = np.full(512, 4.0)
    ranges[:8] = 1.0  # the rightmost beams
    others = np.array([[1.0, 4.0, 0.0, -1.5],  # 2 m ahead, coming at the robot
                       [0.0, 2.0, 0.0, 0.0],  # 1 m to the left, standing
                       [1.0, 2.0 + RANGE_M + 1, 0.0, 0.0]])  # out of range  # fmt: skip
    f = privileged_features(state, [1.0, 7.0], ranges, others, 1.0, 0.4, 4.0)
    assert f.shape == (PRIVILEGED_DIM,) and f.dtype == np.float32
    np.testing.assert_allclose(f[:2], [1.0, 0.0], atol=1e-6)  # goal 5 m ahead, /5
    np.testing.assert_allclose(f[2:4], [0.5, 0.5], atol=1e-6)
    lidar = f[4 : 4 + BEAMS]
    assert lidar[0] == pytest.approx(0.25) and np.all(lidar[1:] == 1.0)
    agents = f[4 + BEAMS :].reshape(AGENTS, 5)
    np.testing.assert_allclose(agents[0], [0.0, 0.2, 0.0, 0.0, 1.0], atol=1e-6)  # 1 m left
    np.testing.assert_allclose(agents[1], [0.4, 0.0, -1.0, 0.0, 1.0], atol=1e-6)  # 2 m ahead
    assert np.all(agents[2:] == 0.0)  # the far one is left out, the rest are empty


@pytest.mark.parametrize("beams", [512, 500, 130, 64])
def test_scan_sectors_pool_as_array_split_does(beams):
    ranges = np.random.default_rng(beams).uniform(0.1, 4.0, beams)
    f = privileged_features(np.zeros(5), [1.0, 0.0], ranges, np.zeros((0, 4)), 1.0, 0.4, 4.0)
    want = [sec.min() for sec in np.array_split(ranges / 4.0, BEAMS)]
    np.testing.assert_allclose(f[4 : 4 + BEAMS], want, rtol=1e-6)


def test_the_privileged_critic_reads_only_the_privileged_key():
    from crowdsteer.learn.networks import example_observation, make_network

    torch.manual_seed(0)
    model = make_network("crowdsteer-cpu", privileged_dim=PRIVILEGED_DIM)
    obs = example_observation(model, 4)
    obs["privileged"] = torch.rand(4, PRIVILEGED_DIM)
    v = model.value(obs)
    noisy = {**obs, "lidar": torch.rand_like(obs["lidar"]), "depth": torch.rand_like(obs["depth"])}
    assert torch.equal(model.value(noisy), v)
    assert not torch.equal(model.value({**obs, "privileged": torch.rand(4, PRIVILEGED_DIM)}), v)
    assert model.stored_keys == (*model.input_keys, "privileged")
    assert "privileged" not in model.input_keys  # the actor, and what is deployed, never see it


def test_training_with_a_privileged_critic_resumes_and_deploys(tmp_path):
    from tests_helpers import straight_and_resumed

    from crowdsteer.cli import main
    from crowdsteer.learn.checkpoint import load_policy
    from crowdsteer.learn.ppo import PPOConfig
    from crowdsteer.learn.train_config import NetworkConfig, StageConfig, TrainConfig

    def cfg():
        return TrainConfig(
            method="lidar", stages=(StageConfig("a", ("narrow-ped",), 3, 64, world="drake"),),
            backend="serial", workers=0, checkpoint_every=1, seed=2,
            network=NetworkConfig(critic="privileged"), ppo=PPOConfig(epochs=1, minibatch=32),
        )  # fmt: skip

    straight = straight_and_resumed(cfg, tmp_path, stop_after=2)
    assert all(np.isfinite(h["value_loss"]) for h in straight.history)
    ckpt = tmp_path / "a" / "checkpoints" / "latest.pt"
    model = load_policy(ckpt, "lidar")
    assert model.privileged_dim == PRIVILEGED_DIM
    assert main(["export", "--method", "lidar", "--checkpoint", str(ckpt),
                 "--onnx", str(tmp_path / "p.onnx")]) == 0  # fmt: skip
    assert main(["simulate", "narrow-ped", "--controller", f"policy:{ckpt}", "--seed", "1"]) == 0


def test_resuming_with_another_critic_keeps_the_actor_and_fits_the_new_critic_first(tmp_path):
    """A run's config switched from the paper's critic to the privileged one between pieces: the
    resume keeps every actor weight, starts a fresh critic and gives it critic-only iterations."""
    from crowdsteer.learn.ppo import PPOConfig
    from crowdsteer.learn.train import Trainer
    from crowdsteer.learn.train_config import (
        NetworkConfig,
        PretrainConfig,
        StageConfig,
        TrainConfig,
    )

    def cfg(critic: str):
        return TrainConfig(
            method="lidar", stages=(StageConfig("a", ("narrow-ped",), 4, 64, world="drake"),),
            backend="serial", workers=0, checkpoint_every=1, seed=3,
            pretrain=PretrainConfig(value_iterations=1),
            network=NetworkConfig(critic=critic),
            ppo=PPOConfig(epochs=1, minibatch=32, label_every=2, label_buffer=500),
        )  # fmt: skip

    Trainer(cfg("sensors"), tmp_path, quiet=True).run(stop_after=2)  # the buffer holds labels
    stored = Trainer(cfg("sensors"), tmp_path, resume=True, quiet=True).model.state_dict()
    before = {k: v.clone() for k, v in stored.items()}
    resumed = Trainer(cfg("privileged"), tmp_path, resume=True, quiet=True)
    assert resumed.model.privileged_dim == PRIVILEGED_DIM and len(resumed.labels) > 0
    assert resumed.counters.critic_only_until == 3
    assert resumed.config_changes == [
        {"iteration": 2, "changes": {"network.critic": ["sensors", "privileged"]}}
    ]
    actor_keys = [k for k in before if not k.startswith(("critic.", "value_head."))]
    for k in actor_keys:
        assert torch.equal(before[k], resumed.model.state_dict()[k]), k
    resumed.run(stop_after=1)  # iteration 2: critic only, the actor stays where it was
    assert resumed.history[-1]["kl"] == 0.0
    # the label buffer keeps the critic's privileged vector from now on (for diagnosis); the
    # labels of the first piece, saved without it, read NaN there
    priv = resumed.labels.view()[0]["privileged"]
    known = torch.isfinite(priv).all(dim=1)
    assert priv.shape[1] == PRIVILEGED_DIM and 0 < int(known.sum()) < len(priv)
    assert torch.isnan(priv[~known]).all()
    for k in actor_keys:
        assert torch.equal(before[k], resumed.model.state_dict()[k]), k
    resumed.run()  # iteration 3 trains both
    assert resumed.counters.iteration == 4 and resumed.history[-1]["kl"] > 0.0
    assert any(not torch.equal(before[k], resumed.model.state_dict()[k]) for k in actor_keys)


def test_resuming_with_another_learning_rate_applies_it(tmp_path):
    """Adam's stored state holds the lr it was saved with: a resumed run whose config changed
    ppo.lr must train with the new rate, not silently with the old one."""
    from crowdsteer.learn.ppo import PPOConfig
    from crowdsteer.learn.train import Trainer
    from crowdsteer.learn.train_config import StageConfig, TrainConfig

    def cfg(lr: float):
        return TrainConfig(
            method="lidar", stages=(StageConfig("a", ("narrow-ped",), 3, 64, world="drake"),),
            backend="serial", workers=0, checkpoint_every=1, seed=3,
            ppo=PPOConfig(epochs=1, minibatch=32, lr=lr),
        )  # fmt: skip

    Trainer(cfg(3e-4), tmp_path, quiet=True).run(stop_after=1)
    resumed = Trainer(cfg(1e-4), tmp_path, resume=True, quiet=True)
    assert [g["lr"] for g in resumed.optimizer.param_groups] == [1e-4]
    assert resumed.config_changes == [{"iteration": 1, "changes": {"ppo.lr": [3e-4, 1e-4]}}]
    resumed.run()
    saved = torch.load(tmp_path / "checkpoints" / "latest.pt", weights_only=False)
    assert [g["lr"] for g in saved["optimizer"]["param_groups"]] == [1e-4]
