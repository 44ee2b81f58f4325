"""The compiled depth-batch copies equal the numpy expressions they replace, bit for bit."""

import numpy as np
import pytest

from crowdsteer.learn.image_kernels import gather_channels_last, levels_to_float
from crowdsteer.world.observation import DEPTH_LEVELS


def test_levels_to_float_equals_numpy_divide():
    rng = np.random.default_rng(0)
    levels = rng.integers(0, 256, (5, 7, 9, 3), dtype=np.uint8)
    got = levels_to_float(levels, DEPTH_LEVELS)
    want = np.divide(levels, np.float32(DEPTH_LEVELS), dtype=np.float32)
    assert got.dtype == np.float32 and got.shape == levels.shape
    assert np.array_equal(got, want)
    # a strided view takes numpy's path and gives the same values
    view = levels.transpose(0, 3, 1, 2)
    assert np.array_equal(levels_to_float(view, DEPTH_LEVELS), want.transpose(0, 3, 1, 2))


def test_gather_channels_last_equals_masked_transpose():
    rng = np.random.default_rng(1)
    stack = rng.integers(0, 256, (4, 2, 3, 6, 5), dtype=np.uint8)
    mask = np.array([[True, False], [True, True], [False, False], [False, True]])
    out = np.zeros((int(mask.sum()), 6, 5, 3), np.uint8)
    gather_channels_last(stack, mask, out)
    assert np.array_equal(out, stack[mask].transpose(0, 2, 3, 1))
    with pytest.raises(ValueError, match="rows"):
        gather_channels_last(stack, mask, out[:2])
