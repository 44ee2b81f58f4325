"""Multiple-choice turn candidates: their start from a mean head, their loss, a fit of two-sided
labels, and a run that switches them on between pieces."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from crowdsteer.learn.cloning import bc_terms, turn_mode_terms
from crowdsteer.learn.networks import example_observation, load_weights, make_network
from crowdsteer.learn.resume import grow_first_group


def _net(turn_modes: int = 0, seed: int = 0):
    torch.manual_seed(seed)
    return make_network("lidar", num_beams=64, turn_modes=turn_modes)


def test_candidates_started_from_a_mean_head_keep_its_turn_side():
    plain = _net(0)
    with torch.no_grad():  # a mean head that turns clearly, both ways across the batch
        plain.mean_head.weight.mul_(300.0)
    modes = _net(2, seed=1)
    assert load_weights(modes, plain.state_dict()) is True
    obs = example_observation(plain, 64, 64, (120, 150))
    obs = {k: torch.randn_like(v) for k, v in obs.items()}
    with torch.no_grad():
        before, after = plain.pre_squash(obs), modes.pre_squash(obs)
    assert torch.equal(before[:, 0], after[:, 0])  # v is the mean head's, untouched
    turning = before[:, 1].abs() > 0.05
    assert turning.sum() > 40
    assert torch.equal(torch.sign(before[turning, 1]), torch.sign(after[turning, 1]))
    # the chosen candidate is the mean head's w moved by the spread away from straight ahead
    shift = (after[turning, 1] - before[turning, 1]) * torch.sign(before[turning, 1])
    assert torch.allclose(shift, torch.full_like(shift, 0.25), atol=1e-5)


def test_weights_with_candidates_do_not_load_into_a_network_without_them():
    with pytest.raises(RuntimeError, match="turn modes"):
        load_weights(_net(0), _net(2).state_dict())
    assert load_weights(_net(2), _net(2, seed=3).state_dict()) is False
    with pytest.raises(ValueError, match="turn_modes"):
        _net(1)


def test_the_nearest_candidate_takes_the_label_and_the_logits_learn_it():
    errors = torch.tensor([[0.1, 2.0], [3.0, 0.5]], requires_grad=True)
    logits = torch.zeros(2, 2, requires_grad=True)
    per = turn_mode_terms(errors, logits, relax=0.05)
    ce = float(np.log(2.0))
    assert torch.allclose(per, torch.tensor([0.1 + 0.05 * 2.0 + ce, 0.5 + 0.05 * 3.0 + ce]))
    per.sum().backward()
    assert torch.allclose(errors.grad, torch.tensor([[1.0, 0.05], [0.05, 1.0]]))
    # raising the winner's logit lowers the loss: row 0's winner is candidate 0
    assert logits.grad[0, 0] < 0 < logits.grad[0, 1] and logits.grad[1, 1] < 0 < logits.grad[1, 0]


@pytest.mark.parametrize("space", ["presquash", pytest.param("action", marks=pytest.mark.slow)])
def test_two_sided_labels_in_one_state_are_kept_not_averaged(space):
    """The same observation labelled full left half the time and full right the other half: the
    plain head's fit goes straight ahead (the average), the candidates' fit turns fully."""
    results = {}
    for k in (0, 2):
        net = _net(k, seed=4)
        obs = example_observation(net, 1, 64, (120, 150))
        obs = {key: v.expand(64, *v.shape[1:]).clone() for key, v in obs.items()}
        w = torch.where(torch.arange(64) % 2 == 0, 0.38, -0.38)
        labels = torch.stack([torch.full((64,), 0.5), w], dim=1)
        opt = torch.optim.Adam(net.actor_parameters(), lr=3e-3)
        for _ in range(300):
            loss, _, extra = bc_terms(net, obs, labels, space)
            opt.zero_grad()
            loss.backward()
            opt.step()
        with torch.no_grad():
            results[k] = float(net.mean(obs)[0, 1]) / 0.4
        assert ("turn_split" in extra) == (k == 2)
    assert abs(results[0]) < 0.15, results
    assert abs(results[2]) > 0.85, results
    assert extra["turn_split"] > 1.7 and extra["turn_hit"] == pytest.approx(0.5)


def test_grown_optimizer_state_keeps_the_old_moments():
    plain, modes = _net(0), _net(2)
    opt = torch.optim.Adam(plain.parameters(), lr=1e-3)
    plain.log_std.sum().backward()
    opt.step()
    load_weights(modes, plain.state_dict())
    opt2 = torch.optim.Adam(modes.parameters(), lr=1e-3)
    opt2.add_param_group({"params": [torch.nn.Parameter(torch.zeros(3))]})  # a second group
    state = opt.state_dict()
    state["param_groups"].append({**state["param_groups"][0], "params": [10_000]})
    state["state"][10_000] = {"step": torch.tensor(1.0), "exp_avg": torch.ones(3),
                              "exp_avg_sq": torch.ones(3)}  # fmt: skip
    opt2.load_state_dict(grow_first_group(state, 2))
    assert torch.equal(opt2.state[modes.log_std]["exp_avg"], opt.state[plain.log_std]["exp_avg"])
    assert modes.turn_head.weight not in opt2.state  # fresh: Adam starts it at its first step
    assert torch.equal(opt2.state[opt2.param_groups[1]["params"][0]]["exp_avg"], torch.ones(3))


def _cfg(turn_modes: int):
    from crowdsteer.learn.ppo import PPOConfig
    from crowdsteer.learn.train_config import (
        NetworkConfig,
        StageConfig,
        TrainConfig,
        ValidationConfig,
    )

    return TrainConfig(
        method="lidar", stages=(StageConfig("a", ("narrow-ped",), 4, 64, world="drake"),),
        backend="serial", workers=0, checkpoint_every=1, seed=5,
        validation=ValidationConfig(average=0.9),
        network=NetworkConfig(critic="privileged", turn_modes=turn_modes),
        ppo=PPOConfig(epochs=1, minibatch=32, label_every=2, label_buffer=500, label_coef=1.0),
    )  # fmt: skip


@pytest.mark.slow  # turn candidates: no shipped recipe uses them
def test_a_run_switches_the_candidates_on_between_pieces(tmp_path):
    """From a checkpoint without them: the candidates start from the resumed mean head, join
    the optimizer's policy group and the weight average, train, and are resumed themselves."""
    from crowdsteer.learn.checkpoint import load_policy
    from crowdsteer.learn.train import Trainer

    Trainer(_cfg(0), tmp_path, quiet=True).run(stop_after=1)
    on = Trainer(_cfg(2), tmp_path, resume=True, quiet=True)
    assert on.model.turn_modes == 2 and "turn_head.weight" in on.state.average
    head = on.model.turn_head.weight.detach().clone()
    on.run(stop_after=1)
    assert not torch.equal(head, on.model.turn_head.weight)
    again = Trainer(_cfg(2), tmp_path, resume=True, quiet=True)
    assert torch.equal(again.model.turn_head.weight, on.model.turn_head.weight)
    policy = load_policy(tmp_path / "checkpoints" / "latest.pt")
    assert policy.turn_modes == 2
    with pytest.raises(Exception, match="turn modes"):
        Trainer(_cfg(0), tmp_path, resume=True, quiet=True)


def test_the_per_step_actor_chooses_the_same_candidate_as_the_network():
    """Rollouts act through the onnxruntime export (or the trace): its argmax and gather must
    pick the candidate ``mean`` picks, on both sides."""
    from crowdsteer.learn.rollout import per_step_actor

    torch.manual_seed(7)
    obs = [{k: torch.randn_like(v) for k, v in example_observation(_net(), 1, 64).items()}
           for _ in range(4)]  # fmt: skip
    signs = set()
    for side in (1.0, -1.0):  # the mean head turning one way, then the other
        net = _net(2, seed=6).eval()
        with torch.no_grad():
            net.mean_head.weight[1].mul_(300.0 * side)
            net.mean_head.bias[1].fill_(0.5 * side)
            net.init_turn_modes()
        act = per_step_actor(net)
        for o in obs:
            with torch.no_grad():
                want, got = net.mean(o), torch.as_tensor(act(o))
            assert torch.allclose(got, want, atol=1e-5)
            signs.add(float(torch.sign(want[0, 1])))
    assert signs == {-1.0, 1.0}


def test_the_trust_region_follows_the_candidate_that_acted():
    """A switch of candidate between rollout and update is the logits' choice, not a jump of
    the action: ``mean_near`` holds the candidate nearest the action's old mean."""
    net = _net(2, seed=8)
    obs = {k: torch.randn_like(v) for k, v in example_observation(net, 8, 64).items()}
    with torch.no_grad():
        raw, modes, _ = net.raw_heads(net.actor(obs))
        w = torch.tanh(modes) * 0.4
        chosen = net.mean(obs)
        for c in range(2):  # old means on candidate c: mean_near returns candidate c
            old = chosen.clone()
            old[:, 1] = w[:, c] + 0.001
            near = net.mean_near(obs, old)
            assert torch.allclose(near[:, 1], w[:, c]) and torch.equal(near[:, 0], chosen[:, 0])
        assert torch.allclose(net.mean_near(obs, chosen), chosen)
        plain = _net(0)
        assert torch.equal(plain.mean_near(obs, torch.zeros(8, 2)), plain.mean(obs))
