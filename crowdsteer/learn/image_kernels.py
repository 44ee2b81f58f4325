"""Compiled copies of depth-image batches for the training loop on a 2-core CPU.

numpy's strided uint8 copies and casts run at a few hundred MB/s here; an iteration of 16,384
samples moves ~0.9 GB of depth levels into channels-last storage and ~3.5 GB of floats into the
networks, so these two loops were ~5 s of a ~21 s iteration (docs/speed.md, 2026-12-20). The
results are bit-identical to the numpy expressions named in each docstring.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def _levels_to_float(src: np.ndarray, dst: np.ndarray, levels: np.float32) -> None:
    s, d = src.reshape(-1), dst.reshape(-1)
    for i in prange(s.size):
        d[i] = np.float32(s[i]) / levels


def levels_to_float(levels: np.ndarray, scale: float) -> np.ndarray:
    """``np.divide(levels, np.float32(scale), dtype=np.float32)`` for a C-contiguous uint8 array
    (same shape), in parallel."""
    if not levels.flags.c_contiguous:
        return np.divide(levels, np.float32(scale), dtype=np.float32)
    out = np.empty(levels.shape, np.float32)
    _levels_to_float(levels, out, np.float32(scale))
    return out


@njit(cache=True, parallel=True)
def _gather_channels_last(stack, b_idx, r_idx, out) -> None:
    frames, height, width = stack.shape[2], stack.shape[3], stack.shape[4]
    for j in prange(len(b_idx)):
        src = stack[b_idx[j], r_idx[j]]
        dst = out[j]
        for h in range(height):
            for w in range(width):
                for f in range(frames):
                    dst[h, w, f] = src[f, h, w]


def gather_channels_last(stack: np.ndarray, mask: np.ndarray, out: np.ndarray) -> None:
    """``out[:] = stack[mask].transpose(0, 2, 3, 1)``: the frame stacks (B, R, F, H, W) of the
    robots in ``mask`` (B, R), written as (n, H, W, F) rows of ``out``."""
    b_idx, r_idx = np.nonzero(mask)
    if len(b_idx) != len(out):
        raise ValueError(f"mask selects {len(b_idx)} robots for {len(out)} rows")
    _gather_channels_last(stack, b_idx, r_idx, out)
