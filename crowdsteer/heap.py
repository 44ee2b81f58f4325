"""Keep freed heap memory in the process instead of handing it back to the kernel (glibc).

A PPO iteration in the batched world allocates its samples afresh (~1 GB of depth levels and
lidar for 16,384 steps) and, in its update, ~55 MB of float images per 256-sample minibatch.
glibc serves blocks over its mmap threshold (128 kB, adapting up to 32 MB) from new mappings
and unmaps them when they are freed, so every iteration page-faults much of that memory again:
0.3-0.45 M minor faults and ~4-5 s of kernel time per iteration of 16,384 steps on the 2-core
machine (``crowdsteer bench train``, docs/speed.md, 2026-12-25). Raising the thresholds lets
freed blocks be reused; the computed numbers do not change.
"""

from __future__ import annotations

import ctypes
import ctypes.util

# mallopt(3) parameters (malloc.h)
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
_INT_MAX = 2**31 - 1


def keep_freed_memory(threshold_bytes: int = _INT_MAX) -> bool:
    """Serve allocations up to ``threshold_bytes`` from the heap and keep up to as much freed
    memory at its top (glibc ``mallopt``); returns False, changing nothing, where the C library
    is not glibc. The process's resident size stays near its peak instead of falling between
    iterations."""
    if not 0 < threshold_bytes <= _INT_MAX:
        raise ValueError(f"threshold_bytes: {threshold_bytes} not in (0, {_INT_MAX}]")
    name = ctypes.util.find_library("c")
    try:
        libc = ctypes.CDLL(name)
        mallopt = libc.mallopt
    except (OSError, AttributeError, TypeError):  # not glibc (musl, macOS): nothing to tune
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    ok = mallopt(_M_MMAP_THRESHOLD, threshold_bytes) == 1
    return ok and mallopt(_M_TRIM_THRESHOLD, threshold_bytes) == 1
