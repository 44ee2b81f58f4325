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

from crowdsteer.learn.auxiliary import walker_state_loss
from crowdsteer.learn.networks import squash
from crowdsteer.learn.observation import DEPTH_LEVELS


@dataclass(frozen=True)
class PPOConfig:
    objective: str = "kl"  # "kl" (the paper's adaptive-KL penalty) or "clip"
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
    advantage_coef: float = 1.0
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
    label_every: int = 0
    label_coef: float = 0.0
    label_decay: float = 1.0
    # The iteration the decay counts from: before it the label term keeps label_coef, from it
    # the weight is label_coef * label_decay**(iteration - label_decay_from), so a resumed run
    # can hand its actor over from the labels to the reward gradually. 0 (default): from the
    # run's first iteration, as above.
    label_decay_from: int = 0
    # > 0: the labelled samples of the last label_buffer rollout samples are kept (a bounded
    # DAgger aggregate, crowdsteer.learn.imitation.LabelBuffer) and the label term draws its
    # minibatches from them instead of from the current batch alone.
    label_buffer: int = 0
    # > 0: steps on which a walker's centre is within label_near_walker_m of a robot's centre are
    # labelled too (that robot's, every step), not only every label_every-th: the states where
    # the student lags its labeller most are the few seconds near walkers, a small share of an
    # episode's steps and so of a uniform label sample. 0 (default): off.
    label_near_walker_m: float = 0.0
    # Where imitation losses compare: "action" (MSE in units of the limits) or "presquash" (Huber
    # on the head's output against logit / atanh of the label clipped inside the range: labels at
    # v_max, which the sigmoid never reaches, otherwise saturate the head and starve the rare
    # slow-down labels of gradient).
    bc_space: str = "action"
    # > 0: the online-label term weighs each label by 1 + label_keyframe_weight x |w_label -
    # w_now| / 2 (w in units of w_max, w_now the observation's current turn rate), normalised
    # over the minibatch, so labels that change the turn count more than labels that continue
    # it (keyframes, Wen et al. 2021). A student fitted uniformly learns to copy its velocity
    # input: most turn labels continue the current turn, and the rare reversals are outvoted.
    label_keyframe_weight: float = 0.0
    # > 0: with a label buffer that keeps the privileged vector, the actor's features also feed
    # a linear head that predicts the nearby agents' true states there (positions, velocities,
    # presence; walker_state_loss), weighted by this. The actor's own observation is unchanged:
    # the head only shapes what its sensor branches extract, and is not part of the policy.
    aux_walker_coef: float = 0.0
    # >= 2: the actor's w comes from this many candidate turn rates with a logit each, fitted
    # by multiple-choice imitation (turn_mode_terms: the candidate nearest a label takes it and
    # the logits learn which one wins), so labels that turn left and right in like states are
    # not averaged. Weights without the candidates start them from their mean head's w. 0: off.
    turn_modes: int = 0
    # "sensors" (the paper: the critic has the actor's architecture on the same observation) or
    # "privileged" (asymmetric actor-critic: an MLP critic on the simulator's state of the goal,
    # the nearby walkers and robots and a pooled scan, crowdsteer/learn/privileged.py).
    critic: str = "sensors"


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


def obs_to_float(obs: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """Depth is stored as uint8 levels (see crowdsteer.learn.observation); the networks take floats.

    Batches of images come out channels-last (NHWC in memory; same shape and values): oneDNN's
    convolutions run about 12% faster that way in the PPO update on the 2-core CPU.
    """
    out = dict(obs)
    if "depth" in out and out["depth"].dtype == torch.uint8:
        d = out["depth"]
        if d.dim() == 4 and d.device.type == "cpu":
            # numpy's cast-and-divide is one vectorized pass, ~2.4x faster here than torch's
            # .float().div_() (two passes); IEEE division makes the values identical.
            nhwc = d.contiguous(memory_format=torch.channels_last).permute(0, 2, 3, 1)
            levels = np.divide(nhwc.numpy(), np.float32(DEPTH_LEVELS), dtype=np.float32)
            out["depth"] = torch.from_numpy(levels).permute(0, 3, 1, 2)
        else:
            out["depth"] = d.float().div_(DEPTH_LEVELS)
    return out


def channels_last_obs(obs: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """The same observations with image batches stored channels-last, once per update, so that
    :func:`take_obs` gathers whole contiguous samples."""
    return {
        k: v.contiguous(memory_format=torch.channels_last) if v.dim() == 4 else v
        for k, v in obs.items()
    }


def take_obs(obs: dict[str, torch.Tensor], idx: torch.Tensor) -> dict[str, torch.Tensor]:
    """Rows ``idx`` of every observation. ``index_select`` (not ``v[idx]``: ~15x slower on a
    uint8 image batch here), along contiguous NHWC rows for channels-last images."""
    out = {}
    for k, v in obs.items():
        if (
            v.dim() == 4
            and not v.is_contiguous()
            and v.is_contiguous(memory_format=torch.channels_last)
        ):
            out[k] = v.permute(0, 2, 3, 1).index_select(0, idx).permute(0, 3, 1, 2)
        else:
            out[k] = v.index_select(0, idx)
    return out


BC_SPACES = ("action", "presquash")
PRESQUASH_CLIP = 0.95  # labels are moved inside (1 - c, c) of v's and (-c, c) of w's range


def presquash_targets(actions: torch.Tensor, scale: torch.Tensor) -> torch.Tensor:
    """Expert actions (N, 2) in m/s, rad/s -> the mean head's outputs that produce them, after
    clipping into the open range (logit for v's sigmoid, atanh for w's tanh)."""
    c = PRESQUASH_CLIP
    u = actions / scale
    v = u[:, 0].clamp(1.0 - c, c)
    w = u[:, 1].clamp(-c, c)
    return torch.stack([torch.logit(v), torch.atanh(w)], dim=-1)


def keyframe_weights(
    actions: torch.Tensor, velocity: torch.Tensor, scale: torch.Tensor, weight: float
) -> torch.Tensor:
    """Per-sample weights (N,) ``1 + weight |w_label - w_now| / 2``: expert ``actions`` (N, 2) in
    m/s, rad/s against the observation's ``velocity`` (N, 2) in units of the limits, so a full
    reversal weighs ``1 + weight`` and a label that keeps the current turn 1."""
    dw = (actions[:, 1] / scale[1] - velocity[:, 1]).abs().clamp(max=2.0)
    return 1.0 + weight * dw / 2.0


FULL_TURN = 0.75  # |w| / w_max of a full-turn label
TURNING = 0.1  # |w| / w_max above which the robot counts as turning


def turn_agreement(
    pred_w: torch.Tensor, label_w: torch.Tensor, now_w: torch.Tensor
) -> dict[str, tuple[int, int]]:
    """(agreeing, total) counts of full-turn labels (|label_w| >= FULL_TURN) whose sign the
    prediction shares, by kind: ``reversal`` (the robot turns, |now_w| > TURNING, the other
    way), ``continuation`` (the same way), ``from_straight`` and ``all``. All w in units of
    w_max; ``now_w`` is the observation's current turn rate."""
    strong = label_w.abs() >= FULL_TURN
    turning = now_w.abs() > TURNING
    same = torch.sign(now_w) == torch.sign(label_w)
    agree = torch.sign(pred_w) == torch.sign(label_w)
    kinds = {"reversal": strong & turning & ~same, "continuation": strong & turning & same,
             "from_straight": strong & ~turning, "all": strong}  # fmt: skip
    return {k: (int((agree & m).sum()), int(m.sum())) for k, m in kinds.items()}


TURN_RELAX = 0.05  # weight of the candidates that did not win a label (none stays unfitted)


def turn_mode_terms(
    errors: torch.Tensor, logits: torch.Tensor, relax: float = TURN_RELAX
) -> torch.Tensor:
    """Multiple-choice imitation of w: ``errors`` (N, K) of each turn candidate against the
    label, ``logits`` (N, K). Per sample (N,): the smallest error (the winner takes the label),
    ``relax`` x the mean error of the others, and the cross-entropy that teaches the logits to
    pick the winner."""
    k = errors.shape[1]
    best, winner = errors.min(dim=1)
    rest = (errors.sum(dim=1) - best) / max(k - 1, 1)
    ce = torch.nn.functional.cross_entropy(logits, winner.detach(), reduction="none")
    return best + relax * rest + ce


def _bc_terms(
    model, obs, actions, space, keyframe_weight, features: torch.Tensor | None = None
) -> tuple[torch.Tensor, torch.Tensor, dict[str, float]]:
    """:func:`bc_loss`, the policy mean's w (N,) in units of w_max (detached), which it
    computes anyway, and with turn candidates their statistics (``turn_split``: the mean gap
    between the widest candidates in units of w_max; ``turn_hit``: the share of labels whose
    nearest candidate is the chosen one). ``features``: the actor body's output on ``obs``, if
    already computed."""
    if features is None:
        features = model.actor(obs_to_float(obs))
    raw, modes, logits = model.raw_heads(features)
    if space == "presquash":
        target = presquash_targets(actions, model.action_scale)
        per = torch.nn.functional.smooth_l1_loss(raw, target, reduction="none")
        if modes is not None:
            err = torch.nn.functional.smooth_l1_loss(
                modes, target[:, 1:].expand_as(modes), reduction="none"
            )
        pred_w = torch.tanh(raw[:, 1].detach())
    else:
        mean = squash(raw, model.action_scale)
        per = ((mean - actions) / model.action_scale) ** 2
        if modes is not None:
            err = (torch.tanh(modes) - actions[:, 1:] / model.action_scale[1]) ** 2
        pred_w = mean[:, 1].detach() / model.action_scale[1]
    extra: dict[str, float] = {}
    if modes is not None:
        per = torch.stack([per[:, 0], turn_mode_terms(err, logits)], dim=-1)
        with torch.no_grad():
            w = torch.tanh(modes)
            extra["turn_split"] = float((w.max(dim=1).values - w.min(dim=1).values).mean())
            hit = err.argmin(dim=1) == logits.argmax(dim=1)
            extra["turn_hit"] = float(hit.float().mean())
    if keyframe_weight <= 0.0:
        return per.mean(), pred_w, extra
    velocity = obs["velocity"].float()
    wgt = keyframe_weights(actions, velocity, model.action_scale, keyframe_weight)
    return (wgt * per.mean(dim=-1)).sum() / wgt.sum(), pred_w, extra


def bc_loss(
    model,
    obs: dict[str, torch.Tensor],
    actions: torch.Tensor,
    space: str = "action",
    keyframe_weight: float = 0.0,
) -> torch.Tensor:
    """Imitation loss of the policy mean against expert ``actions``: ``action``, MSE in units of
    the action limits (so v and w errors weigh alike); ``presquash``, Huber (delta 1) between the
    head's output and :func:`presquash_targets`. ``keyframe_weight`` > 0: the weighted mean
    over samples with :func:`keyframe_weights` (0: the plain mean)."""
    return _bc_terms(model, obs, actions, space, keyframe_weight)[0]


def _add_extra(stats: dict, extra: dict[str, float]) -> None:
    for k, v in extra.items():
        stats[k] = stats.get(k, 0.0) + v


def _add_counts(turns: dict, pred_w, actions, obs, scale) -> None:
    """Accumulate :func:`turn_agreement`'s reversal and continuation counts into ``turns``."""
    got = turn_agreement(pred_w, actions[:, 1] / scale[1], obs["velocity"][:, 1])
    for k in turns:
        turns[k][0] += got[k][0]
        turns[k][1] += got[k][1]


def ppo_update(
    model,
    optimizer,
    batch: Batch,
    cfg: PPOConfig,
    beta: float,
    generator: torch.Generator,
    train_actor: bool = True,
    demos: tuple[dict[str, torch.Tensor], torch.Tensor] | None = None,
    bc_weight: float = 0.0,
    label_weight: float = 0.0,
    label_buffer: tuple[dict[str, torch.Tensor], torch.Tensor] | None = None,
    aux: tuple[torch.nn.Module, torch.Tensor] | None = None,
) -> tuple[dict[str, float], float]:
    """``cfg.epochs`` passes of minibatch SGD; returns (statistics, new beta).

    ``train_actor=False`` fits only the value function (the policy terms are still reported but
    carry no gradient and beta is left as it is): a critic warm-up after behaviour cloning, so
    that the first policy steps follow advantages of a fitted baseline rather than of random
    value weights. ``demos`` (observations, expert actions) with ``bc_weight`` > 0 add
    ``bc_weight`` x :func:`bc_loss` on a random demonstration minibatch to every actor step;
    ``label_weight`` > 0 adds ``label_weight`` x :func:`bc_loss` on the minibatch's samples that
    carry an online expert label (``batch.expert``), or, with ``label_buffer`` (observations,
    labels), on a random minibatch of the buffer. ``aux`` (head, targets (N, AUX_DIM) per
    buffer row, NaN where unknown) with ``cfg.aux_walker_coef`` > 0 adds that weight x
    :func:`~crowdsteer.learn.auxiliary.walker_state_loss` of the head on the actor's features of
    the same buffer minibatch (the head's parameters must be in ``optimizer``).
    """
    n = len(batch)
    adv = batch.advantages
    if cfg.normalize_advantages and n > 1:
        adv = (adv - adv.mean()) / (adv.std() + 1e-8)
    adv = cfg.advantage_coef * adv
    with torch.no_grad():
        std_old = model.std().detach()
    stats = {"policy_loss": 0.0, "value_loss": 0.0, "entropy": 0.0, "kl": 0.0, "clip_frac": 0.0,
             "bc_loss": 0.0, "label_loss": 0.0, "labelled_frac": 0.0}  # fmt: skip
    use_aux = aux is not None and cfg.aux_walker_coef > 0.0 and label_buffer is not None
    if use_aux:
        stats["aux_loss"] = 0.0
    use_bc = train_actor and demos is not None and bc_weight > 0.0
    labelled = None
    if train_actor and label_weight > 0.0 and batch.expert is not None:
        labelled = torch.isfinite(batch.expert).all(dim=1)
        stats["labelled_frac"] = float(labelled.float().mean()) if n else 0.0
    all_obs = channels_last_obs(batch.obs)
    if use_bc:
        demos = (channels_last_obs(demos[0]), demos[1])
    count = 0
    turns = {"reversal": [0, 0], "continuation": [0, 0]}  # label-term agreement counts
    for _ in range(cfg.epochs):
        perm = torch.randperm(n, generator=generator)
        for start in range(0, n, cfg.minibatch):
            idx = perm[start : start + cfg.minibatch]
            obs = obs_to_float(take_obs(all_obs, idx))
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
            if use_bc:
                d_obs, d_act = demos
                j = torch.randint(len(d_act), (len(idx),), generator=generator)
                bc = bc_loss(model, take_obs(d_obs, j), d_act[j], cfg.bc_space)
                loss = loss + bc_weight * bc
                stats["bc_loss"] += bc.item()
            if labelled is not None and label_buffer is not None and len(label_buffer[1]):
                b_obs, b_act = label_buffer
                j = torch.randint(len(b_act), (len(idx),), generator=generator)
                l_obs = take_obs(b_obs, j)
                feats = None
                if use_aux:  # one pass of the actor body serves both terms
                    feats = model.actor(obs_to_float(l_obs))
                    al = walker_state_loss(aux[0](feats), aux[1][j])
                    loss = loss + cfg.aux_walker_coef * al
                    stats["aux_loss"] += al.item()
                lb, pred_w, extra = _bc_terms(
                    model, l_obs, b_act[j], cfg.bc_space, cfg.label_keyframe_weight, feats
                )
                loss = loss + label_weight * lb
                stats["label_loss"] += lb.item()
                _add_extra(stats, extra)
                _add_counts(turns, pred_w, b_act[j], l_obs, model.action_scale)
            elif labelled is not None:
                lab = idx[labelled[idx]]
                if len(lab):
                    l_obs = take_obs(all_obs, lab)
                    lb, pred_w, extra = _bc_terms(
                        model, l_obs, batch.expert[lab], cfg.bc_space, cfg.label_keyframe_weight
                    )
                    loss = loss + label_weight * lb
                    stats["label_loss"] += lb.item()
                    _add_extra(stats, extra)
                    _add_counts(turns, pred_w, batch.expert[lab], l_obs, model.action_scale)
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            # Clipped separately: the value gradients must not shrink the policy's.
            torch.nn.utils.clip_grad_norm_(model.actor_parameters(), cfg.max_grad_norm)
            torch.nn.utils.clip_grad_norm_(model.critic_parameters(), cfg.max_grad_norm)
            if use_aux:
                torch.nn.utils.clip_grad_norm_(aux[0].parameters(), cfg.max_grad_norm)
            optimizer.step()
            stats["policy_loss"] += pol.item()
            stats["value_loss"] += vloss.item()
            stats["entropy"] += ent.item()
            stats["kl"] += kl.mean().item()
            stats["clip_frac"] += float(((ratio - 1).abs() > cfg.clip).float().mean())
            count += 1
    stats = {k: v if k == "labelled_frac" else v / max(count, 1) for k, v in stats.items()}
    if labelled is not None:
        for k, (a, t) in turns.items():
            stats[f"label_{k}_agree"] = a / t if t else float("nan")
    if cfg.objective == "kl" and train_actor:
        beta = adapt_beta(beta, stats["kl"], cfg.kl_target)
    stats["beta"] = beta
    return stats, beta
