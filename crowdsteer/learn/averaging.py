"""Weight averaging for model selection: an exponential moving average of a policy's weights.

PPO's policy moves by a trust region's worth every iteration, so two checkpoints a few
iterations apart can differ by many validation episodes. Evaluating an average of the recent
weights (Polyak averaging) smooths those jumps; training keeps using the current weights."""

from __future__ import annotations

import torch


def update_average(
    average: dict[str, torch.Tensor] | None, state: dict[str, torch.Tensor], decay: float
) -> dict[str, torch.Tensor]:
    """``decay * average + (1 - decay) * state`` for every floating-point tensor of a
    ``state_dict``; other tensors (counters, integer buffers) are copied from ``state``. With no
    ``average`` yet it starts as a copy of ``state``. Returns a new dict (inputs untouched)."""
    if not 0.0 <= decay < 1.0:
        raise ValueError(f"decay must be in [0, 1), got {decay}")
    out: dict[str, torch.Tensor] = {}
    for k, v in state.items():
        v = v.detach()
        if average is None or not v.is_floating_point():
            out[k] = v.clone()
        else:
            a = average[k]
            if a.shape != v.shape:
                raise ValueError(f"{k}: average {tuple(a.shape)} against weights {tuple(v.shape)}")
            out[k] = decay * a + (1.0 - decay) * v
    return out
