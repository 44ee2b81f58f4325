"""An auxiliary task for the actor: predict the nearby agents' true states from its features.

The actor sees the paper's observation only (three frames of lidar and depth, goal, velocity);
what it must extract from the sensors to pass walkers is where they are and how they move. The
label buffer keeps the asymmetric critic's privileged vector with each label
(``crowdsteer/learn/privileged.py``), whose agent slots hold exactly that: per slot, nearest
first, position in the robot frame B (/5 m), velocity in B (/1.5 m/s) and a presence flag. A
linear head on the actor's fused features regresses them (``ppo.aux_walker_coef``), so the
sensor branches are trained to carry them; the head is not part of the policy and never acts.
"""

from __future__ import annotations

import torch
from torch import nn

from crowdsteer.learn.privileged import AGENTS, BEAMS

SLOT = 5  # x/5, y/5, vx/1.5, vy/1.5, present
AGENT0 = 4 + BEAMS  # first agent slot in the privileged vector (goal 2, velocity 2, sectors)
AUX_DIM = SLOT * AGENTS


def walker_state_targets(privileged: torch.Tensor) -> torch.Tensor:
    """The agent slots (N, AGENTS * 5) of privileged vectors (N, PRIVILEGED_DIM); rows that
    hold no privileged vector (NaN) stay NaN."""
    return privileged[:, AGENT0 : AGENT0 + AUX_DIM].float()


def walker_state_loss(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Presence by logistic loss on every slot, plus the squared error of position and velocity
    (normalized units, summed over the four) on the slots that hold an agent; mean over rows.
    ``pred``, ``target``: (N, AGENTS * 5); rows of ``target`` with any NaN are left out."""
    keep = torch.isfinite(target).all(dim=1)
    if not bool(keep.any()):
        return pred.sum() * 0.0
    p = pred[keep].reshape(-1, AGENTS, SLOT)
    t = target[keep].reshape(-1, AGENTS, SLOT)
    present = t[..., 4]
    presence = nn.functional.binary_cross_entropy_with_logits(p[..., 4], present)
    sq = ((p[..., :4] - t[..., :4]) ** 2).sum(dim=-1)
    state = (sq * present).sum() / present.sum().clamp(min=1.0)
    return presence + state


class WalkerStateHead(nn.Module):
    """Linear map from the actor's fused features (B, width) to the agent slots (B, AUX_DIM)."""

    def __init__(self, width: int):
        super().__init__()
        self.linear = nn.Linear(width, AUX_DIM)

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        return self.linear(features)
