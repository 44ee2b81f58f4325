"""The imitation loss of the policy mean against expert actions, as pure functions.

Used by the PPO update's label term (``ppo.label_every``) and by the cloning phases
(``learn.imitation``). Actions are (v, w) in m/s and rad/s; ``scale`` is the action limits
(v_max, w_max), so errors in units of the limits weigh v and w alike.
"""

from __future__ import annotations

import torch

from crowdsteer.learn.networks import squash
from crowdsteer.learn.obs_tensors import obs_to_float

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


def bc_terms(
    model, obs, actions, space, features: torch.Tensor | None = None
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
    return per.mean(), pred_w, extra


def bc_loss(
    model,
    obs: dict[str, torch.Tensor],
    actions: torch.Tensor,
    space: str = "action",
) -> torch.Tensor:
    """Imitation loss of the policy mean against expert ``actions``: ``action``, MSE in units of
    the action limits (so v and w errors weigh alike); ``presquash``, Huber (delta 1) between the
    head's output and :func:`presquash_targets`."""
    return bc_terms(model, obs, actions, space)[0]
