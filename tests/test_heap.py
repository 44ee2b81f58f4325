"""crowdsteer.heap: freed large blocks stay in the process for the next allocation to reuse."""

import ctypes.util
import platform
import resource

import numpy as np
import pytest

from crowdsteer.heap import keep_freed_memory

glibc = platform.system() == "Linux" and platform.libc_ver()[0] == "glibc"


def _resident_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize()


@pytest.mark.skipif(not glibc, reason="mallopt thresholds are glibc's")
def test_a_freed_large_block_stays_in_the_process():
    assert keep_freed_memory() is True
    # Over glibc's largest adaptive mmap threshold (32 MB): by default unmapped on free, so the
    # next iteration's buffer would fault it in again.
    size = 64 * 2**20
    a = np.ones(size, np.uint8)
    held = _resident_bytes()
    del a
    assert held - _resident_bytes() < size // 8  # without keep_freed_memory: all 64 MB returned


def test_bad_threshold_is_refused():
    with pytest.raises(ValueError, match="threshold_bytes"):
        keep_freed_memory(0)
    with pytest.raises(ValueError, match="threshold_bytes"):
        keep_freed_memory(2**31)


def test_without_glibc_nothing_changes(monkeypatch):
    monkeypatch.setattr(ctypes.util, "find_library", lambda name: "/nonexistent/libc.so")
    assert keep_freed_memory() is False
