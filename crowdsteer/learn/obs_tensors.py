"""Observation batches as torch tensors: uint8 depth levels to floats, channels-last image
storage and row gathering, tuned for the PPO update on a 2-core CPU (see docs/speed.md)."""

from __future__ import annotations

import torch

from crowdsteer.learn.image_kernels import levels_to_float
from crowdsteer.world.observation import DEPTH_LEVELS


def obs_to_float(obs: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """Depth is stored as uint8 levels (see crowdsteer.world.observation); the networks take floats.

    Batches of images come out channels-last (NHWC in memory; same shape and values): oneDNN's
    convolutions run about 12% faster that way in the PPO update on the 2-core CPU.
    """
    out = dict(obs)
    if "depth" in out and out["depth"].dtype == torch.uint8:
        d = out["depth"]
        if d.dim() == 4 and d.device.type == "cpu":
            # One compiled cast-and-divide pass (numpy's is ~3x slower, torch's .float().div_()
            # ~8x); IEEE division makes the values identical.
            nhwc = d.contiguous(memory_format=torch.channels_last).permute(0, 2, 3, 1)
            levels = levels_to_float(nhwc.numpy(), DEPTH_LEVELS)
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
