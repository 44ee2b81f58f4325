"""PPO maths against plain reference computations."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from crowdsteer.learn.objectives import Demonstrations, objectives_for
from crowdsteer.learn.ppo import (
    adapt_beta,
    clipped_loss,
    gae,
    gaussian_entropy,
    gaussian_kl,
    gaussian_log_prob,
    kl_penalty_loss,
    label_weight,
)


def reference_gae(rewards, values, terminated_last, last_value, gamma, lam):
    """Direct sums: A_t = sum_k (gamma lam)^k delta_{t+k}, written without recursion."""
    t_len = len(rewards)
    v_next = [*values[1:], 0.0 if terminated_last else last_value]
    deltas = [rewards[t] + gamma * v_next[t] - values[t] for t in range(t_len)]
    adv = []
    for t in range(t_len):
        adv.append(sum((gamma * lam) ** k * deltas[t + k] for k in range(t_len - t)))
    return np.array(adv)


@pytest.mark.parametrize("terminated", [True, False])
def test_gae_matches_reference_loop(terminated):
    rng = np.random.default_rng(0)
    r, v = rng.normal(size=17), rng.normal(size=17)
    term = np.zeros(17, bool)
    term[-1] = terminated
    adv, ret = gae(r, v, term, 0.7, 0.99, 0.95)
    np.testing.assert_allclose(adv, reference_gae(r, v, terminated, 0.7, 0.99, 0.95), atol=1e-12)
    np.testing.assert_allclose(ret, adv + v)


def test_gae_hand_computed_two_steps():
    # gamma = 0.5, lambda = 1: delta_1 = 1 - 0 (terminal) - 1 = 0; delta_0 = 0 + 0.5*1 - 0 = 0.5
    adv, _ = gae(np.array([0.0, 1.0]), np.array([0.0, 1.0]), np.array([False, True]), 9.0, 0.5, 1.0)
    np.testing.assert_allclose(adv, [0.5, 0.0])


def test_log_prob_and_entropy_match_torch_distributions():
    mean, std = torch.tensor([[0.3, -0.1]]), torch.tensor([0.5, 0.2])
    a = torch.tensor([[0.1, 0.05]])
    ref = torch.distributions.Normal(mean, std)
    assert torch.allclose(gaussian_log_prob(mean, std, a), ref.log_prob(a).sum(-1))
    assert torch.allclose(gaussian_entropy(std), ref.entropy().sum(-1)[0])


def test_kl_matches_torch_and_is_zero_for_equal():
    m0, s0 = torch.tensor([[0.2, 0.0]]), torch.tensor([0.3, 0.1])
    m1, s1 = torch.tensor([[0.5, 0.1]]), torch.tensor([0.4, 0.2])
    ref = torch.distributions.kl_divergence(
        torch.distributions.Normal(m0, s0), torch.distributions.Normal(m1, s1)
    ).sum(-1)
    assert torch.allclose(gaussian_kl(m0, s0, m1, s1), ref)
    assert float(gaussian_kl(m0, s0, m0, s0)) == pytest.approx(0.0, abs=1e-7)


def test_kl_penalty_loss_hand_computed():
    ratio, adv = torch.tensor([1.0, 2.0]), torch.tensor([1.0, -1.0])
    kl = torch.tensor([0.01, 0.05])  # mean 0.03; target 0.01 -> hinge (0.03 - 0.02)^2 = 1e-4
    loss = kl_penalty_loss(ratio, adv, kl, beta=2.0, xi=100.0, kl_target=0.01)
    # -(1 - 2)/2 + 2 * 0.03 + 100 * 1e-4 = 0.5 + 0.06 + 0.01
    assert float(loss) == pytest.approx(0.57)


def test_clipped_loss_hand_computed():
    ratio, adv = torch.tensor([1.5, 0.5, 1.1]), torch.tensor([1.0, -1.0, 2.0])
    # min(1.5, 1.2) = 1.2; min(-0.5, -0.8) = -0.8; min(2.2, 2.2) = 2.2 -> mean 0.8667
    assert float(clipped_loss(ratio, adv, 0.2)) == pytest.approx(-(1.2 - 0.8 + 2.2) / 3)


def test_adaptive_beta_rule():
    assert adapt_beta(1.0, 0.03, 0.01) == 2.0
    assert adapt_beta(1.0, 0.005, 0.01) == 0.5
    assert adapt_beta(1.0, 0.01, 0.01) == 1.0
    assert adapt_beta(1e-4, 0.0, 0.01) == 1e-4  # bounded
    assert math.isfinite(adapt_beta(1e3, 1.0, 0.01))


def _toy_batch(model, n=64, seed=0):
    from crowdsteer.learn.networks import example_observation
    from crowdsteer.learn.ppo import Batch

    g = torch.Generator().manual_seed(seed)
    obs = example_observation(model, n)
    obs["goal"] = torch.rand((n, 2), generator=g) * 2 - 1
    with torch.no_grad():
        means = model.mean(obs)
    actions = means + 0.1 * torch.randn(means.shape, generator=g)
    logp = gaussian_log_prob(means, model.std().detach(), actions)
    adv = torch.randn(n, generator=g)
    return Batch(obs, actions, logp, means, adv, torch.randn(n, generator=g))


def test_critic_only_update_leaves_the_actor_and_beta_untouched():
    from crowdsteer.learn.networks import make_network
    from crowdsteer.learn.ppo import PPOConfig, ppo_update

    torch.manual_seed(0)
    model = make_network("lidar")
    batch = _toy_batch(model)
    actor0 = [p.detach().clone() for p in model.actor_parameters()]
    critic0 = [p.detach().clone() for p in model.critic_parameters()]
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    cfg = PPOConfig(epochs=2, minibatch=32)
    _, beta = ppo_update(model, opt, batch, cfg, 0.7, torch.Generator(), train_actor=False)
    assert beta == 0.7
    assert all(torch.equal(a, b) for a, b in zip(actor0, model.actor_parameters(), strict=True))
    assert any(
        not torch.equal(a, b) for a, b in zip(critic0, model.critic_parameters(), strict=True)
    )


def test_bc_term_pulls_the_mean_toward_the_demonstrations():
    """With only the BC term acting (zero advantages, clipped objective: no KL pull back), the
    policy mean approaches the expert."""
    from crowdsteer.learn.cloning import bc_loss
    from crowdsteer.learn.networks import make_network
    from crowdsteer.learn.ppo import PPOConfig, ppo_update

    torch.manual_seed(0)
    model = make_network("lidar")
    batch = _toy_batch(model)
    batch.advantages.zero_()
    expert = torch.stack(
        [0.2 + 0.3 * batch.obs["goal"][:, 0].abs(), 0.3 * batch.obs["goal"][:, 1]], 1
    )
    demos = ({k: v.clone() for k, v in batch.obs.items()}, expert)
    before = bc_loss(model, *demos).item()
    opt = torch.optim.Adam(model.parameters(), lr=3e-3)
    cfg = PPOConfig(objective="clip", epochs=20, minibatch=32, bc_coef=1.0)
    terms = objectives_for(cfg, True, False, Demonstrations(*demos), bc_weight=1.0)
    stats, _ = ppo_update(model, opt, batch, cfg, 1.0, torch.Generator(), True, terms)
    after = bc_loss(model, *demos).item()
    assert stats["bc_loss"] > 0
    assert after < 0.5 * before
    # bc_weight 0 (and no demos): the statistic stays zero, the objective is the paper's alone
    stats0, _ = ppo_update(model, opt, batch, cfg, 1.0, torch.Generator())
    assert stats0["bc_loss"] == 0.0


def test_label_weight_holds_until_its_decay_start_then_decays_per_iteration():
    from crowdsteer.learn.ppo import PPOConfig

    cfg = PPOConfig(label_every=3, label_coef=2.0, label_decay=0.99, label_decay_from=1900)
    assert label_weight(cfg, 0) == 2.0
    assert label_weight(cfg, 1900) == 2.0
    assert label_weight(cfg, 1901) == pytest.approx(2.0 * 0.99)
    assert label_weight(cfg, 2000) == pytest.approx(2.0 * 0.99**100)  # ~0.73
    # default start 0: the weight decays from the run's first iteration, as before the knob
    assert label_weight(PPOConfig(label_every=3, label_coef=2.0, label_decay=0.99), 10) == (
        pytest.approx(2.0 * 0.99**10)
    )
    assert label_weight(PPOConfig(label_every=0, label_coef=2.0), 5) == 0.0  # no online labels


def test_a_new_objective_is_a_subclass_with_a_name_a_weight_and_a_loss():
    """The update's extension point: a new term adds weight x its loss and logs its statistic,
    without a change to ppo_update (here: pulling the log-std toward -2)."""
    from crowdsteer.learn.networks import make_network
    from crowdsteer.learn.objectives import Objective
    from crowdsteer.learn.ppo import PPOConfig, ppo_update

    class LogStdPull(Objective):
        name, weight = "log_std_pull", 5.0

        def begin(self, stats, expert):
            stats["log_std_pull"] = 0.0

        def loss(self, step):
            loss = ((step.model.log_std + 2.0) ** 2).sum()
            step.stats["log_std_pull"] += loss.item()
            return loss

    torch.manual_seed(0)
    model = make_network("lidar")
    batch = _toy_batch(model)
    batch.advantages.zero_()
    opt = torch.optim.Adam(model.parameters(), lr=3e-2)
    before = float(model.log_std.mean())
    cfg = PPOConfig(objective="clip", epochs=10, minibatch=32, entropy_coef=0.0)
    stats, _ = ppo_update(model, opt, batch, cfg, 1.0, torch.Generator(), True, [LogStdPull()])
    assert stats["log_std_pull"] > 0 and float(model.log_std.mean()) < before - 0.2


def test_a_log_std_floor_raises_a_narrower_policy_and_leaves_a_wider_one_to_learn():
    from crowdsteer.learn.networks import make_network
    from crowdsteer.learn.ppo import PPOConfig, ppo_update

    torch.manual_seed(0)
    model = make_network("lidar")
    batch = _toy_batch(model)
    with torch.no_grad():
        model.log_std.copy_(torch.tensor([-2.5, -1.0]))
    opt = torch.optim.Adam(model.parameters(), lr=1e-2)
    cfg = PPOConfig(objective="clip", epochs=2, minibatch=32, entropy_coef=0.0, log_std_min=-1.6)
    ppo_update(model, opt, batch, cfg, 1.0, torch.Generator())
    v, w = model.log_std.tolist()
    assert -1.6 <= v < -1.5  # raised to the floor (the update alone keeps it near -2.5, below)
    assert w >= -1.6 and w != -1.0  # above the floor: moved by the update, not pinned
    no_floor = make_network("lidar")
    with torch.no_grad():
        no_floor.log_std.copy_(torch.tensor([-2.5, -1.0]))
    opt = torch.optim.Adam(no_floor.parameters(), lr=1e-2)
    plain = PPOConfig(objective="clip", epochs=2, minibatch=32, entropy_coef=0.0)
    ppo_update(no_floor, opt, batch, plain, 1.0, torch.Generator())
    assert no_floor.log_std[0].item() < -2.0
