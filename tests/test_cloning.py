"""The imitation loss inside PPO (crowdsteer/learn/cloning.py): targets in pre-squash space,
online teacher labels and their turn agreement, and the actor on its labels
alone."""

from __future__ import annotations

import pytest
import torch

from crowdsteer.learn.cloning import bc_loss, presquash_targets
from crowdsteer.learn.objectives import objectives_for
from crowdsteer.learn.ppo import PPOConfig, ppo_update


def _labels(cfg):
    """The online-label term at weight 1, as the trainer builds it for a labelled batch."""
    return objectives_for(cfg, True, True, label_weight=1.0)


def test_presquash_targets_invert_the_output_layer_inside_the_range():
    scale = torch.tensor([1.0, 0.4])
    actions = torch.tensor([[0.5, 0.0], [1.0, 0.4], [0.0, -0.4], [0.25, 0.1]])
    raw = presquash_targets(actions, scale)
    back = torch.stack([torch.sigmoid(raw[:, 0]), torch.tanh(raw[:, 1])], 1) * scale
    # in-range labels come back exactly; labels at the limits come back clipped to 95%
    assert torch.allclose(back[[0, 3]], actions[[0, 3]], atol=1e-6)
    assert torch.allclose(back[1], torch.tensor([0.95, 0.38]), atol=1e-6)
    assert torch.allclose(back[2], torch.tensor([0.05, -0.38]), atol=1e-6)


def test_presquash_loss_keeps_a_gradient_where_the_sigmoid_saturates():
    """A head saturated at v_max (pre-squash 6) and a slow-down label: the action-space loss's
    gradient on the head bias is ~sigmoid'(6) = 0.0025 of what the pre-squash loss gives."""
    from crowdsteer.learn.networks import make_network

    model = make_network("lidar")
    obs = {"lidar": torch.rand(8, 3, 512), "goal": torch.rand(8, 2), "velocity": torch.rand(8, 2)}
    labels = torch.tensor([[0.2, 0.0]]).repeat(8, 1)
    grads = {}
    for space in ("action", "presquash"):
        with torch.no_grad():
            model.mean_head.weight.zero_()
            model.mean_head.bias.copy_(torch.tensor([6.0, 0.0]))
        model.zero_grad()
        bc_loss(model, obs, labels, space).backward()
        grads[space] = abs(float(model.mean_head.bias.grad[0]))
    assert grads["presquash"] > 50 * grads["action"] > 0


def _toy_batch(model, n=64, labelled_every=2):
    from crowdsteer.learn.ppo import Batch

    g = torch.Generator().manual_seed(1)
    obs = {"lidar": torch.rand(n, 3, 512, generator=g), "goal": torch.rand(n, 2, generator=g),
           "velocity": torch.rand(n, 2, generator=g)}  # fmt: skip
    with torch.no_grad():
        mean = model.mean(obs)
    actions = mean + 0.05 * torch.randn(n, 2, generator=g)
    from crowdsteer.learn.ppo import gaussian_log_prob

    logp = gaussian_log_prob(mean, model.std().detach(), actions)
    expert = torch.full((n, 2), float("nan"))
    expert[::labelled_every] = torch.tensor([0.8, -0.2])
    z = torch.zeros(n)
    return Batch(obs, actions, logp, mean, z.clone(), z.clone(), expert)


def test_online_labels_pull_the_mean_and_only_labelled_samples_count():
    from crowdsteer.learn.networks import make_network

    torch.manual_seed(0)
    model = make_network("lidar")
    batch = _toy_batch(model)
    lab = torch.isfinite(batch.expert).all(1)
    obs_l = {k: v[lab] for k, v in batch.obs.items()}
    before = bc_loss(model, obs_l, batch.expert[lab], "presquash").item()
    opt = torch.optim.Adam(model.parameters(), lr=3e-3)
    cfg = PPOConfig(objective="clip", epochs=10, minibatch=32, bc_space="presquash")
    stats, _ = ppo_update(model, opt, batch, cfg, 1.0, torch.Generator(), True, _labels(cfg))
    after = bc_loss(model, obs_l, batch.expert[lab], "presquash").item()
    assert stats["labelled_frac"] == pytest.approx(0.5)
    assert stats["label_loss"] > 0 and after < 0.5 * before
    # weight 0: no label term at all
    stats0, _ = ppo_update(model, opt, batch, cfg, 1.0, torch.Generator())
    assert stats0["label_loss"] == 0.0


def test_turn_agreement_splits_full_turn_labels_by_the_current_turn():
    from crowdsteer.learn.cloning import turn_agreement

    label = torch.tensor([1.0, -1.0, 0.8, -0.9, 1.0, 0.5])
    now = torch.tensor([0.5, 0.5, 0.6, -0.05, -0.3, -0.9])
    pred = torch.tensor([0.2, 0.3, 0.9, -0.1, -0.2, 0.5])
    got = turn_agreement(pred, label, now)
    # reversals: samples 1 and 4 (pred keeps the current turn: 0 of 2); continuations: 0 and
    # 2 (both agree); from straight: 3 (agrees); the half-turn label 5 counts nowhere
    assert got == {"reversal": (0, 2), "continuation": (2, 2), "from_straight": (1, 1),
                   "all": (3, 5)}  # fmt: skip


def test_ppo_update_reports_the_label_terms_turn_agreement():
    """With a frozen model (learning rate 0) the reported shares are those of the labelled
    samples under that model: every epoch visits each labelled sample once."""
    from crowdsteer.learn.cloning import turn_agreement
    from crowdsteer.learn.networks import make_network

    torch.manual_seed(0)
    model = make_network("lidar")
    batch = _toy_batch(model)
    n = len(batch.actions)
    batch.expert[::2] = torch.tensor([0.8, -0.4])  # full right turns
    batch.obs["velocity"][:, 1] = torch.where(torch.arange(n) % 4 == 0, 0.5, -0.5)
    lab = torch.isfinite(batch.expert).all(1)
    obs_l = {k: v[lab] for k, v in batch.obs.items()}
    with torch.no_grad():
        pred_w = model.mean(obs_l)[:, 1] / 0.4
    want = turn_agreement(pred_w, batch.expert[lab, 1] / 0.4, obs_l["velocity"][:, 1])
    opt = torch.optim.SGD(model.parameters(), lr=0.0)
    cfg = PPOConfig(objective="clip", epochs=2, minibatch=16, bc_space="presquash")
    stats, _ = ppo_update(model, opt, batch, cfg, 1.0, torch.Generator(), True, _labels(cfg))
    assert want["reversal"][1] == 16 and want["continuation"][1] == 16
    for k in ("reversal", "continuation"):
        a, t = want[k]
        assert stats[f"label_{k}_agree"] == pytest.approx(a / t)
    # no label term: no agreement statistics
    assert "label_reversal_agree" not in ppo_update(model, opt, batch, cfg, 1.0,
                                                    torch.Generator())[0]  # fmt: skip


def test_advantage_coef_zero_leaves_the_actor_to_its_labels():
    """advantage_coef 0: the actor's update does not depend on the advantages (two batches that
    differ only in them give identical weights), yet the label term still moves it; with the
    default 1.0 the advantages change the update."""
    from crowdsteer.learn.networks import make_network

    def run(coef, adv_seed):
        torch.manual_seed(0)
        model = make_network("lidar")
        batch = _toy_batch(model)
        batch.expert[::2] = torch.tensor([0.8, -0.4])
        g = torch.Generator().manual_seed(adv_seed)
        batch.advantages = torch.randn(len(batch.actions), generator=g)
        actor0 = [p.detach().clone() for p in model.actor_parameters()]
        opt = torch.optim.Adam(model.parameters(), lr=1e-3)
        cfg = PPOConfig(epochs=2, minibatch=16, bc_space="presquash", advantage_coef=coef)
        ppo_update(model, opt, batch, cfg, 1.0, torch.Generator(), True, _labels(cfg))
        moved = any(not torch.equal(a, p) for a, p in zip(actor0, model.actor_parameters(),
                                                          strict=True))  # fmt: skip
        return [p.detach().clone() for p in model.actor_parameters()], moved

    a, moved = run(0.0, 1)
    b, _ = run(0.0, 2)
    assert moved and all(torch.equal(x, y) for x, y in zip(a, b, strict=True))
    c, _ = run(1.0, 1)
    d, _ = run(1.0, 2)
    assert not all(torch.equal(x, y) for x, y in zip(c, d, strict=True))
