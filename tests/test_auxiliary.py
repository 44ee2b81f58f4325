"""The walker-state auxiliary task: its targets, its loss, and a run that turns it on and off."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from crowdsteer.learn.auxiliary import (
    AUX_DIM,
    WalkerStateHead,
    walker_state_loss,
    walker_state_targets,
)
from crowdsteer.learn.privileged import AGENTS, privileged_features


def _confident(target: torch.Tensor) -> torch.Tensor:
    """A prediction equal to ``target`` with presence logits of +-30 (probabilities 1 - 1e-13)."""
    p = target.clone().reshape(-1, AGENTS, 5)
    p[..., 4] = torch.where(p[..., 4] > 0.5, 30.0, -30.0)
    return p.reshape(-1, AUX_DIM)


def test_targets_are_the_agent_slots_of_the_privileged_vector():
    """A walker 1 m ahead of a robot facing +y, walking at 1.5 m/s towards it."""
    state = np.array([0.0, 0.0, np.pi / 2, 0.5, 0.0])
    others = np.array([[0.0, 1.0, 0.0, -1.5]])
    vec = privileged_features(state, np.array([0.0, 5.0]), np.full(512, 4.0), others, 1.0, 0.4, 4.0)
    t = walker_state_targets(torch.from_numpy(vec)[None])
    assert t.shape == (1, AUX_DIM)
    np.testing.assert_allclose(t[0, :5].numpy(), [0.2, 0.0, -1.0, 0.0, 1.0], atol=1e-6)
    assert torch.all(t[0, 5:] == 0.0)  # the other slots are empty


def test_the_loss_counts_position_errors_of_present_agents_only():
    target = torch.zeros(1, AUX_DIM)
    target[0, :5] = torch.tensor([0.2, 0.1, 0.3, -0.2, 1.0])
    target[0, 5:10] = torch.tensor([-0.4, 0.5, 0.0, 0.0, 1.0])
    pred = _confident(target)
    assert float(walker_state_loss(pred, target)) < 1e-9
    off = pred.clone()
    off[0, 0] += 0.5  # the first agent's x: 0.25 squared error over two present agents
    assert float(walker_state_loss(off, target)) == pytest.approx(0.125, abs=1e-6)
    absent = pred.clone()
    absent[0, 10:14] += 3.0  # an empty slot's position is not a target
    assert float(walker_state_loss(absent, target)) < 1e-9
    wrong = pred.clone()
    wrong[0, 14] = 30.0  # but claiming an agent there is an error
    assert float(walker_state_loss(wrong, target)) > 1.0


def test_rows_without_a_privileged_vector_are_left_out():
    target = torch.zeros(3, AUX_DIM)
    target[1] = float("nan")
    pred = _confident(target)
    pred[1] = 100.0  # a row with no target: whatever it predicts costs nothing
    assert float(walker_state_loss(pred, target)) < 1e-9
    head = WalkerStateHead(8)
    feats = torch.randn(2, 8)
    loss = walker_state_loss(head(feats), torch.full((2, AUX_DIM), float("nan")))
    loss.backward()  # all rows unknown: zero, and still differentiable
    assert loss.item() == 0.0 and head.linear.weight.grad is not None


def _cfg(aux: float, critic: str = "privileged"):
    from crowdsteer.learn.ppo import PPOConfig
    from crowdsteer.learn.train_config import NetworkConfig, StageConfig, TrainConfig

    return TrainConfig(
        method="lidar", stages=(StageConfig("a", ("narrow-ped",), 4, 64, world="drake"),),
        backend="serial", workers=0, checkpoint_every=1, seed=5,
        network=NetworkConfig(critic=critic),
        ppo=PPOConfig(epochs=1, minibatch=32, label_every=2, label_buffer=500, label_coef=1.0,
                      aux_walker_coef=aux),
    )  # fmt: skip


@pytest.mark.slow  # the walker head: no shipped recipe uses it
def test_a_run_turns_the_head_on_and_off_between_pieces(tmp_path):
    """On from a checkpoint saved without it: a fresh head in the optimizer's second group, and
    its loss shapes the actor. Off again: the stored second group is dropped and training goes
    on."""
    from crowdsteer.learn.train import Trainer

    Trainer(_cfg(0.0), tmp_path, quiet=True).run(stop_after=1)
    on = Trainer(_cfg(1.0), tmp_path, resume=True, quiet=True)
    assert len(on.optimizer.param_groups) == 2 and on.aux_head is not None
    head_before = on.aux_head.linear.weight.detach().clone()
    on.run(stop_after=1)
    assert np.isfinite(on.history[-1]["aux_loss"]) and on.history[-1]["aux_loss"] > 0.0
    assert not torch.equal(head_before, on.aux_head.linear.weight)
    saved = torch.load(tmp_path / "checkpoints" / "latest.pt", weights_only=False)
    assert len(saved["optimizer"]["param_groups"]) == 2
    assert torch.equal(saved["aux_head"]["linear.weight"], on.aux_head.linear.weight)
    again = Trainer(_cfg(1.0), tmp_path, resume=True, quiet=True)  # resumes the head itself
    assert torch.equal(again.aux_head.linear.weight, on.aux_head.linear.weight)
    off = Trainer(_cfg(0.0), tmp_path, resume=True, quiet=True)
    assert off.aux_head is None and len(off.optimizer.param_groups) == 1
    off.run(stop_after=1)
    assert "aux_loss" not in off.history[-1] and off.counters.iteration == 3


def test_the_head_needs_the_privileged_vectors_of_a_label_buffer(tmp_path):
    from crowdsteer.learn.train_config import ConfigError, load_train_config

    cfg = tmp_path / "c.yaml"
    stages = "stages:\n  - {name: a, iterations: 1, scenarios: [empty]}\n"
    for ppo, match in [
        ("{aux_walker_coef: -1}", r"ppo\.aux_walker_coef.*\[0, 100\]"),
        ("{aux_walker_coef: 1, label_buffer: 100}", r"ppo\.aux_walker_coef.*critic"),
        ("{aux_walker_coef: 1}\nnetwork: {critic: privileged}", r"ppo\.aux_walker_coef.*buffer"),
    ]:
        cfg.write_text(f"method: lidar\nppo: {ppo}\n" + stages)
        with pytest.raises(ConfigError, match=match):
            load_train_config(cfg)


def test_a_resumed_run_that_started_from_an_init_checkpoint_keeps_its_own_weights(tmp_path):
    """The head's optimizer group is added after either start, the resume or the init
    checkpoint: a resume must not load the init checkpoint over the weights it resumed."""
    import dataclasses

    from crowdsteer.learn.train import Trainer

    Trainer(_cfg(0.0), tmp_path / "init", quiet=True).run(stop_after=1)
    init = str(tmp_path / "init" / "checkpoints" / "latest.pt")
    for aux in (0.0, 1.0):
        cfg = dataclasses.replace(_cfg(aux), init_checkpoint=init)
        out = tmp_path / f"run{aux:g}"
        Trainer(cfg, out, quiet=True).run(stop_after=1)
        saved = torch.load(out / "checkpoints" / "latest.pt", weights_only=False)["model"]
        resumed = Trainer(cfg, out, resume=True, quiet=True)
        for k, v in saved.items():
            assert torch.equal(v, resumed.model.state_dict()[k]), (aux, k)
        assert len(resumed.optimizer.param_groups) == (2 if aux else 1)
