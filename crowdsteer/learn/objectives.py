"""The terms PPO's update adds to its surrogate, one object each (the reward-terms style).

An objective (a subclass of ``Objective``) has a ``name``, typed inputs (a dataclass given at
construction), a ``weight``, and ``loss(step)``: its unweighted loss on one minibatch step (or
None where it has nothing to fit there), adding its statistics to ``step.stats`` under its own
keys. ``ppo.ppo_update`` sums
``weight x loss`` over the objectives in the order given (``objectives_for`` fixes it) and logs
each term by name. Adding an objective: a subclass here, a line in ``objectives_for`` and its
section of the config (``PPOConfig``).

The terms: ``Cloning`` (behaviour cloning on demonstrations, DAPG), ``OnlineLabels`` (expert
labels of the batch's samples or of a label buffer, DAgger inside PPO) and ``WalkerHead`` (an
auxiliary head predicting the nearby agents' true states from the actor's features).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch

from crowdsteer.learn.auxiliary import walker_state_loss
from crowdsteer.learn.cloning import bc_loss, bc_terms, turn_agreement
from crowdsteer.learn.obs_tensors import channels_last_obs, obs_to_float, take_obs


@dataclass
class Demonstrations:
    """Expert demonstrations: observations (N, ...) and actions (N, 2)."""

    obs: dict[str, torch.Tensor]
    actions: torch.Tensor


@dataclass
class LabelledSamples:
    """A label buffer: observations (N, ...) and their expert labels (N, 2)."""

    obs: dict[str, torch.Tensor]
    labels: torch.Tensor


@dataclass
class WalkerTargets:
    """The walker head and its targets, one row (AUX_DIM,) per label-buffer row (NaN: unknown)."""

    head: torch.nn.Module
    targets: torch.Tensor


@dataclass
class Step:
    """One minibatch step as the objectives see it: the model, the minibatch's rows ``idx`` of
    the PPO batch, the batch's channels-last observations, the generator for their draws, the
    running statistics, and what one term computed that another reuses (``shared``)."""

    model: torch.nn.Module
    idx: torch.Tensor
    batch_obs: dict[str, torch.Tensor]
    expert: torch.Tensor | None
    generator: torch.Generator
    stats: dict[str, float]
    shared: dict = field(default_factory=dict)


class Objective:
    """What every term has: a ``name``, a ``weight`` and ``loss(step)``; ``begin`` and ``finish``
    (before and after an update's minibatches) set and finalize its statistics; ``parameters``
    are modules of its own the optimizer also steps (none by default)."""

    name = "objective"
    weight = 0.0

    def begin(self, stats: dict[str, float], expert: torch.Tensor | None) -> None:
        """Start the term's statistics for one update (``expert``: the batch's labels)."""

    def loss(self, step: Step) -> torch.Tensor | None:
        raise NotImplementedError

    def finish(self, stats: dict[str, float]) -> None:
        """Turn the term's accumulated counts into the update's statistics."""

    def parameters(self) -> list[torch.nn.Parameter]:
        return []


class Cloning(Objective):
    """``bc_loss`` on a random minibatch of demonstrations, as large as the PPO minibatch."""

    name = "bc"

    def __init__(self, demos: Demonstrations, weight: float, space: str = "action"):
        self.demos = Demonstrations(channels_last_obs(demos.obs), demos.actions)
        self.weight, self.space = weight, space

    def loss(self, step: Step) -> torch.Tensor:
        d = self.demos
        j = torch.randint(len(d.actions), (len(step.idx),), generator=step.generator)
        loss = bc_loss(step.model, take_obs(d.obs, j), d.actions[j], self.space)
        step.stats["bc_loss"] += loss.item()
        return loss


def _buffer_draw(step: Step, buffer: LabelledSamples, features: bool) -> dict:
    """One draw of label-buffer rows per minibatch, shared by the terms that fit them (the
    walker head needs the actor's features on them, which the label term then reuses)."""
    if "buffer" not in step.shared:
        j = torch.randint(len(buffer.labels), (len(step.idx),), generator=step.generator)
        step.shared["buffer"] = {"j": j, "obs": take_obs(buffer.obs, j), "features": None}
    draw = step.shared["buffer"]
    if features and draw["features"] is None:
        draw["features"] = step.model.actor(obs_to_float(draw["obs"]))
    return draw


class WalkerHead(Objective):
    """``walker_state_loss`` of the walker head on the actor's features of the label-buffer
    minibatch (the head's parameters must be in the optimizer)."""

    name = "aux"

    def __init__(self, walker: WalkerTargets, buffer: LabelledSamples, weight: float,
                 active: bool = True):  # fmt: skip
        self.walker, self.buffer, self.weight = walker, buffer, weight
        self.active = active  # False: logged as 0 (no labels this update, or an empty buffer)

    def parameters(self) -> list[torch.nn.Parameter]:
        return list(self.walker.head.parameters())

    def begin(self, stats: dict[str, float], expert: torch.Tensor | None) -> None:
        stats["aux_loss"] = 0.0

    def loss(self, step: Step) -> torch.Tensor | None:
        if not self.active:
            return None
        draw = _buffer_draw(step, self.buffer, features=True)
        loss = walker_state_loss(self.walker.head(draw["features"]), self.walker.targets[draw["j"]])
        step.stats["aux_loss"] += loss.item()
        return loss


class OnlineLabels(Objective):
    """``bc_terms`` on expert labels: a random minibatch of ``buffer`` when it holds any, else the
    minibatch's own labelled samples. Logs ``label_loss``, the turn-candidate statistics and
    how often a full-turn label's sign is matched (``label_reversal_agree``, ...)."""

    name = "label"

    def __init__(self, weight: float, space: str = "action",
                 buffer: LabelledSamples | None = None):  # fmt: skip
        self.weight, self.space = weight, space
        self.buffer = buffer if buffer is not None and len(buffer.labels) else None
        self.turns = {"reversal": [0, 0], "continuation": [0, 0]}

    def begin(self, stats: dict[str, float], expert: torch.Tensor | None) -> None:
        self.turns = {"reversal": [0, 0], "continuation": [0, 0]}
        stats["labelled_frac"] = float(torch.isfinite(expert).all(dim=1).float().mean())

    def loss(self, step: Step) -> torch.Tensor | None:
        if self.buffer is not None:
            draw = _buffer_draw(step, self.buffer, features=False)
            obs, labels, feats = draw["obs"], self.buffer.labels[draw["j"]], draw["features"]
        else:
            labelled = torch.isfinite(step.expert[step.idx]).all(dim=1)
            rows = step.idx[labelled]
            if not len(rows):
                return None
            obs, labels, feats = take_obs(step.batch_obs, rows), step.expert[rows], None
        loss, pred_w, extra = bc_terms(step.model, obs, labels, self.space, feats)
        step.stats["label_loss"] += loss.item()
        for k, v in extra.items():
            step.stats[k] = step.stats.get(k, 0.0) + v
        got = turn_agreement(pred_w, labels[:, 1] / step.model.action_scale[1],
                             obs["velocity"][:, 1])  # fmt: skip
        for k in self.turns:
            self.turns[k][0] += got[k][0]
            self.turns[k][1] += got[k][1]
        return loss

    def finish(self, stats: dict[str, float]) -> None:
        for k, (agree, total) in self.turns.items():
            stats[f"label_{k}_agree"] = agree / total if total else float("nan")


def objectives_for(
    cfg,
    train_actor: bool,
    has_expert: bool,
    demos: Demonstrations | None = None,
    bc_weight: float = 0.0,
    label_weight: float = 0.0,
    buffer: LabelledSamples | None = None,
    walker: WalkerTargets | None = None,
) -> list[Objective]:
    """The terms one update adds, in the order their losses are summed: cloning (with
    demonstrations and ``bc_weight`` > 0), the walker head (with a label buffer, targets and
    ``cfg.aux_walker_coef`` > 0), then the online labels (``label_weight`` > 0 and a batch that
    carries expert labels). A critic-only update (``train_actor`` False) adds none."""
    if not train_actor:
        return []
    terms: list[Objective] = []
    if demos is not None and bc_weight > 0.0:
        terms.append(Cloning(demos, bc_weight, cfg.bc_space))
    online = None
    if has_expert and label_weight > 0.0:
        online = OnlineLabels(label_weight, cfg.bc_space, buffer)
    if walker is not None and cfg.aux_walker_coef > 0.0 and buffer is not None:
        active = online is not None and online.buffer is not None
        terms.append(WalkerHead(walker, buffer, cfg.aux_walker_coef, active))
    if online is not None:
        terms.append(online)
    return terms
