"""The C allocator's settings for large worlds: keep freed memory for the next step instead of
giving it back to the system.

A step of a world of thousands of robots makes and drops arrays of hundreds of thousands of pairs
(a few MB each). glibc's ``malloc`` serves blocks that large with fresh ``mmap`` pages, or trims
them off the top of its heap once freed, so each new array pays a page fault per 4 KiB page on its
first write: at 10,000 robots some 7,000 faults a step, 17 to 19 ms of a sweeper step of 80 to
100 ms spent in the kernel (process CPU time, development machine, glibc 2.36), and 0.5 to 1 ms of
a 1,000-robot step. With the settings here the same step faults a few hundred times and spends
under 2 ms there; batches of small worlds, whose arrays are smaller, showed no difference.

Values never depend on where an array lives, so this changes no result. The cost is that memory a
step freed stays with the process: the peak is what it was, but the resident size no longer falls
back below it between steps.

Only glibc has these settings; elsewhere (and where the ``MALLOC_*`` environment variables already
say otherwise) nothing is changed.
"""

from __future__ import annotations

import ctypes
import os
import sys

_M_TRIM_THRESHOLD = -1  # free memory at the top of the heap kept up to this many bytes
_M_TOP_PAD = -2  # extra bytes asked of the system each time the heap grows
_M_MMAP_THRESHOLD = -3  # blocks from this size up get their own mmap (the largest glibc allows)

SETTINGS = ((_M_MMAP_THRESHOLD, 32 << 20), (_M_TRIM_THRESHOLD, 1 << 30), (_M_TOP_PAD, 64 << 20))
"""(``mallopt`` parameter, value) pairs: blocks up to 32 MiB from the heap, up to 1 GiB of freed
memory kept at its top, and the heap grown 64 MiB at a time."""

_applied: bool | None = None


def keep_freed_memory() -> bool:
    """Apply :data:`SETTINGS` to this process's allocator, once; whether they are in force.

    ``False`` off Linux, with a C library without ``mallopt`` (or one that refuses the settings),
    and when the environment sets any ``MALLOC_`` tunable itself (the user's choice stands).
    """
    global _applied
    if _applied is not None:
        return _applied
    _applied = False
    if not sys.platform.startswith("linux") or any(name.startswith("MALLOC_") for name in os.environ):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    _applied = all(mallopt(param, value) == 1 for param, value in SETTINGS)
    return _applied


__all__ = ["SETTINGS", "keep_freed_memory"]
