"""PPO maths as pure functions, and one update over a batch of samples.

The paper's objective (Section 4.3, after Heess et al. 2017) is maximized per minibatch::

    L = mean(ratio * A) - beta * KL[pi_old | pi] - xi * max(0, KL - 2 KL_target)^2

with beta adapted after each update (doubled when KL > 1.5 KL_target, halved when
KL < KL_target / 1.5). ``objective: clip`` uses the clipped surrogate instead. Both add a value
loss and an entropy bonus; the losses below are to be *minimized*.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch

from crowdsteer.learn.cloning import BC_SPACES
from crowdsteer.learn.objectives import Step
from crowdsteer.learn.obs_tensors import channels_last_obs, obs_to_float, take_obs
from crowdsteer.world.config_fields import spec


@dataclass(frozen=True)
class PPOConfig:
    objective: str = spec("kl", choices=("kl", "clip"))  # "kl": the paper's adaptive-KL penalty
    gamma: float = 0.99
    gae_lambda: float = 0.95
    lr: float = 3e-4
    epochs: int = 4
    minibatch: int = 256
    clip: float = 0.2
    kl_target: float = 0.015
    beta_init: float = 1.0
    xi: float = 50.0
    value_coef: float = 0.5
    entropy_coef: float = 1e-3
    max_grad_norm: float = 0.5
    normalize_advantages: bool = True
    # Weight of the policy-gradient term (the advantages, after normalization). 0 takes PPO's
    # reward signal out of the actor: it then moves only by its imitation terms, inside the same
    # KL trust region (DAgger with a trust region); the critic still fits the returns.
    advantage_coef: float = spec(1.0, 0.0, 10.0)
    # With a behaviour-cloning warm start: weight of an auxiliary loss that keeps the policy mean
    # near the demonstrations (DAPG, Rajeswaran et al. 2018), multiplied by bc_decay each
    # iteration. 0 (default) is the paper's objective alone.
    bc_coef: float = 0.0
    bc_decay: float = 1.0
    # Online expert labels (DAgger inside PPO): every label_every-th step of each robot's stream
    # is labelled by the expert of ``pretrain`` (its settings there) at collection time, and each
    # actor step adds label_coef * label_decay**iteration x bc_loss on the minibatch's labelled
    # samples (or on ``label_buffer``'s). 0 (default): off. The labels come from the states the
    # current policy visits.
    label_every: int = spec(0, 0)
    label_coef: float = 0.0
    label_decay: float = spec(1.0, 0.0, 1.0, lo_open=True)
    # The iteration the decay counts from: before it the label term keeps label_coef, from it
    # the weight is label_coef * label_decay**(iteration - label_decay_from), so a resumed run
    # can hand its actor over from the labels to the reward gradually. 0 (default): from the
    # run's first iteration, as above.
    label_decay_from: int = spec(0, 0)
    # > 0: the labelled samples of the last label_buffer rollout samples are kept (a bounded
    # DAgger aggregate, crowdsteer.learn.imitation.LabelBuffer) and the label term draws its
    # minibatches from them instead of from the current batch alone.
    label_buffer: int = spec(0, 0)
    # > 0: steps on which a walker's centre is within label_near_walker_m of a robot's centre are
    # labelled too (that robot's, every step), not only every label_every-th: the states where
    # the student lags its labeller most are the few seconds near walkers, a small share of an
    # episode's steps and so of a uniform label sample. 0 (default): off.
    label_near_walker_m: float = spec(0.0, 0.0, 20.0, unit="m")
    # Where imitation losses compare: "action" (MSE in units of the limits) or "presquash" (Huber
    # on the head's output against logit / atanh of the label clipped inside the range: labels at
    # v_max, which the sigmoid never reaches, otherwise saturate the head and starve the rare
    # slow-down labels of gradient).
    bc_space: str = spec("action", choices=BC_SPACES)
    # > 0: with a label buffer that keeps the privileged vector, the actor's features also feed
    # a linear head that predicts the nearby agents' true states there (positions, velocities,
    # presence; walker_state_loss), weighted by this. The actor's own observation is unchanged:
    # the head only shapes what its sensor branches extract, and is not part of the policy.
    aux_walker_coef: float = spec(0.0, 0.0, 100.0)
    # > 0: every sample is labelled with a frozen reference policy's mean action (learn/anchor.py;
    # ``anchor_checkpoint``, default the run's init_checkpoint) and the actor step adds
    # anchor_coef x the online-label term on them: PPO fine-tuning kept near a good start.
    anchor_coef: float = spec(0.0, 0.0, 100.0)
    anchor_checkpoint: str | None = None
    # A floor under the policy's log-std (units of the action limits), held after every step
    # and before every rollout: a cloned start's narrow noise (log-std ~-2.3) kept from
    # collapsing further, or widened to the floor when it is resumed. None (default): no floor.
    log_std_min: float | None = spec(None, -5.0, 1.0)


def label_weight(cfg: PPOConfig, iteration: int) -> float:
    """Weight of the online-label term at ``iteration``: ``label_coef``, decayed by
    ``label_decay`` per iteration from ``label_decay_from`` on; 0 without online labels."""
    if not cfg.label_every:
        return 0.0
    return cfg.label_coef * cfg.label_decay ** max(0, iteration - cfg.label_decay_from)


def gae(
    rewards: np.ndarray,
    values: np.ndarray,
    terminated: np.ndarray,
    last_value: float,
    gamma: float,
    lam: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Generalized advantage estimates and returns of one trajectory of length T.

    ``values`` (T,) are V(s_t); ``last_value`` is V(s_T) of the state after the last step, used
    unless the last step ``terminated`` (a timeout or a cut-off rollout bootstraps). Only the
    last entry of ``terminated`` may be true: one trajectory is one stream up to its end.
    """
    t_len = len(rewards)
    adv = np.zeros(t_len)
    next_value = 0.0 if terminated[-1] else last_value
    running = 0.0
    for t in reversed(range(t_len)):
        nonterminal = 0.0 if (t == t_len - 1 and terminated[-1]) else 1.0
        delta = rewards[t] + gamma * next_value * nonterminal - values[t]
        running = delta + gamma * lam * nonterminal * running
        adv[t] = running
        next_value = values[t]
    return adv, adv + values


def gaussian_log_prob(mean: torch.Tensor, std: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
    """log N(action; mean, diag(std^2)) summed over action dimensions, (B,)."""
    var = std**2
    return (-((action - mean) ** 2) / (2 * var) - torch.log(std) - 0.5 * math.log(2 * math.pi)).sum(
        -1
    )


def gaussian_entropy(std: torch.Tensor) -> torch.Tensor:
    return (0.5 + 0.5 * math.log(2 * math.pi) + torch.log(std)).sum(-1)


def gaussian_kl(
    mean_old: torch.Tensor, std_old: torch.Tensor, mean: torch.Tensor, std: torch.Tensor
) -> torch.Tensor:
    """KL[N_old | N] per sample (B,), diagonal Gaussians."""
    return (
        torch.log(std / std_old) + (std_old**2 + (mean_old - mean) ** 2) / (2 * std**2) - 0.5
    ).sum(-1)


def kl_penalty_loss(
    ratio: torch.Tensor,
    adv: torch.Tensor,
    kl: torch.Tensor,
    beta: float,
    xi: float,
    kl_target: float,
) -> torch.Tensor:
    """Negative of the paper's objective (to minimize)."""
    kl_mean = kl.mean()
    hinge = torch.clamp(kl_mean - 2.0 * kl_target, min=0.0) ** 2
    return -(ratio * adv).mean() + beta * kl_mean + xi * hinge


def clipped_loss(ratio: torch.Tensor, adv: torch.Tensor, clip: float) -> torch.Tensor:
    """Negative clipped surrogate (Schulman et al. 2017)."""
    return -torch.min(ratio * adv, torch.clamp(ratio, 1 - clip, 1 + clip) * adv).mean()


def adapt_beta(beta: float, kl: float, kl_target: float) -> float:
    """The paper's adaptive KL coefficient, bounded to [1e-4, 1e3]."""
    if kl > 1.5 * kl_target:
        beta *= 2.0
    elif kl < kl_target / 1.5:
        beta /= 2.0
    return float(min(max(beta, 1e-4), 1e3))


@dataclass
class Batch:
    """Flat samples from all robots' trajectories (tensors, first dimension N)."""

    obs: dict[str, torch.Tensor]
    actions: torch.Tensor
    log_probs: torch.Tensor
    means: torch.Tensor
    advantages: torch.Tensor
    returns: torch.Tensor
    expert: torch.Tensor | None = None  # (N, 2) online expert labels, NaN where unlabelled

    def __len__(self) -> int:
        return int(self.actions.shape[0])


def hold_log_std_floor(model, floor: float | None) -> None:
    """Raise the policy's log-std parameters that are below ``floor`` to it (None: nothing)."""
    if floor is not None:
        with torch.no_grad():
            model.log_std.clamp_(min=floor)


def ppo_update(
    model,
    optimizer,
    batch: Batch,
    cfg: PPOConfig,
    beta: float,
    generator: torch.Generator,
    train_actor: bool = True,
    objectives: list | tuple = (),
) -> tuple[dict[str, float], float]:
    """``cfg.epochs`` passes of minibatch SGD on the PPO loss plus ``objectives``
    (``learn/objectives.py``: each adds weight x its loss and logs its statistics); returns
    (statistics, new beta).

    ``train_actor=False`` fits only the value function (the policy terms are still reported but
    carry no gradient and beta is left as it is): a critic warm-up after behaviour cloning, so
    that the first policy steps follow advantages of a fitted baseline rather than of random
    value weights. Parameters an objective trains (the walker head's) must be in
    ``optimizer``; actor, critic and each such module are clipped to ``cfg.max_grad_norm`` apart.
    """
    n = len(batch)
    adv = batch.advantages
    if cfg.normalize_advantages and n > 1:
        adv = (adv - adv.mean()) / (adv.std() + 1e-8)
    adv = cfg.advantage_coef * adv
    with torch.no_grad():
        std_old = model.std().detach()
    # bc_loss, label_loss and labelled_frac are always logged, so that a run's tables keep
    # their columns while terms come and go
    stats = {"policy_loss": 0.0, "value_loss": 0.0, "entropy": 0.0, "kl": 0.0, "clip_frac": 0.0,
             "bc_loss": 0.0, "label_loss": 0.0, "labelled_frac": 0.0}  # fmt: skip
    for term in objectives:
        term.begin(stats, batch.expert)
    all_obs = channels_last_obs(batch.obs)
    count = 0
    for _ in range(cfg.epochs):
        # drawn on the CPU generator either way, so that a device does not change the order
        perm = torch.randperm(n, generator=generator).to(adv.device)
        for start in range(0, n, cfg.minibatch):
            idx = perm[start : start + cfg.minibatch]
            obs = obs_to_float(take_obs(all_obs, idx))
            loss, parts = ppo_loss(model, obs, batch, idx, adv, std_old, cfg, beta, train_actor)
            step = Step(model, idx, all_obs, batch.expert, generator, stats)
            for term in objectives:
                extra = term.loss(step)
                if extra is not None:
                    loss = loss + term.weight * extra
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            # Clipped separately: the value gradients must not shrink the policy's.
            torch.nn.utils.clip_grad_norm_(model.actor_parameters(), cfg.max_grad_norm)
            torch.nn.utils.clip_grad_norm_(model.critic_parameters(), cfg.max_grad_norm)
            for term in objectives:  # modules of an objective's own (the walker head)
                if params := term.parameters():
                    torch.nn.utils.clip_grad_norm_(params, cfg.max_grad_norm)
            optimizer.step()
            hold_log_std_floor(model, cfg.log_std_min)
            for k, v in parts.items():
                stats[k] += v
            count += 1
    stats = {k: v if k == "labelled_frac" else v / max(count, 1) for k, v in stats.items()}
    for term in objectives:
        term.finish(stats)
    if cfg.objective == "kl" and train_actor:
        beta = adapt_beta(beta, stats["kl"], cfg.kl_target)
    stats["beta"] = beta
    return stats, beta


def ppo_loss(model, obs, batch: Batch, idx, adv, std_old, cfg: PPOConfig, beta: float,
             train_actor: bool) -> tuple[torch.Tensor, dict[str, float]]:  # fmt: skip
    """The PPO loss of one minibatch (rows ``idx``; ``obs`` their float observations): value
    loss, and with ``train_actor`` the surrogate (clipped or adaptive-KL) and the entropy bonus;
    with the minibatch's statistics."""
    # the mean on the turn candidate each sample acted with (the plain mean without them)
    mean, value = model.mean_near(obs, batch.means[idx]), model.value(obs)
    std = model.std()
    logp = gaussian_log_prob(mean, std, batch.actions[idx])
    ratio = torch.exp(logp - batch.log_probs[idx])
    kl = gaussian_kl(batch.means[idx], std_old, mean, std)
    if cfg.objective == "kl":
        pol = kl_penalty_loss(ratio, adv[idx], kl, beta, cfg.xi, cfg.kl_target)
    else:
        pol = clipped_loss(ratio, adv[idx], cfg.clip)
    vloss = 0.5 * ((value - batch.returns[idx]) ** 2).mean()
    ent = gaussian_entropy(std)
    loss = cfg.value_coef * vloss
    if train_actor:
        loss = loss + pol - cfg.entropy_coef * ent
    parts = {"policy_loss": pol.item(), "value_loss": vloss.item(), "entropy": ent.item(),
             "kl": kl.mean().item(),
             "clip_frac": float(((ratio - 1).abs() > cfg.clip).float().mean())}  # fmt: skip
    return loss, parts
