"""An anchor for PPO fine-tuning of a good start: the reference policy's mean actions as labels.

Fine-tuned by PPO alone, the campaign's cloned policy lost validation successes
(docs/experiments.md, 2026-12-21, "Branch rule: an anchor to the cloned start"). With
``ppo.anchor_coef`` > 0 every sample of an iteration's batch is labelled with the mean action of
a frozen reference policy (``ppo.anchor_checkpoint``, default the run's ``init_checkpoint``) on
the sample's own observation, and the actor step adds ``anchor_coef`` x the online-label term
(``objectives.OnlineLabels``: MSE in units of the action limits) on them. On the states the
current policy visits, the term pulls toward what the start would do there, so that PPO moves
the policy where its advantages insist and leaves it where they do not (a behaviour-regularized
policy gradient, as the KL-to-prior penalty of RL fine-tuning).

The reference may be another architecture than the trained one (``anchor_checkpoint`` of a
``crowdsteer-cpu`` run for a ``lidar`` or ``depth-cpu`` student): the rollouts then also record
the reference's inputs (the batched world renders both sensors), the labels are computed on
them, and the batch keeps only the student's keys for the update. This is on-policy
distillation (DAgger with a policy as its expert): the student drives, the reference labels
the states the student reaches, and PPO's terms act on the same samples.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import torch

from crowdsteer.learn.obs_tensors import obs_to_float

CHUNK = 1024  # samples per reference forward


class PolicyAnchor:
    """The reference policy of ``path`` (any method's checkpoint), frozen, in eval mode."""

    def __init__(self, path: str | Path):
        from crowdsteer.learn.checkpoint import load_policy

        self.path = str(path)
        self.model = load_policy(path)
        self.method: str = self.model.spec.method
        for p in self.model.parameters():
            p.requires_grad_(False)

    def means(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """(N, 2) float32 mean actions (v m/s, w rad/s) of the reference on stored observations
        (uint8 depth levels as the batch keeps them)."""
        n = len(next(iter(obs.values())))
        keys = self.model.input_keys
        out = []
        with torch.no_grad():
            for a in range(0, n, CHUNK):
                x = obs_to_float({k: obs[k][a : a + CHUNK] for k in keys})
                out.append(self.model.mean(x).float())
        return torch.cat(out) if out else torch.zeros(0, 2)

    @property
    def keys(self) -> tuple[str, ...]:
        """The observations the reference reads (what rollouts must record for it)."""
        return self.model.input_keys

    def label(self, batch, keep: tuple[str, ...] | None = None):
        """``batch`` (a ``ppo.Batch``) with every sample labelled by the reference; with
        ``keep``, its observations reduced to those keys (the student's) after labelling."""
        obs = batch.obs if keep is None else {k: batch.obs[k] for k in keep}
        return replace(batch, expert=self.means(batch.obs), obs=obs)
