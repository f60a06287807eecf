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

**Opt-in.** They are the process's, not one simulation's, so no library call applies them
(``Simulation`` and ``swarmbt.run`` leave a notebook's allocator as it was). The command line
does, through :func:`for_large_worlds`: ``swarmbt run``, ``sweep``, ``reproduce`` and ``bench`` when
their largest world has more than :data:`LARGE_WORLD` robots, unless ``SWARMBT_KEEP_FREED_MEMORY=0``.
A program of one's own may call :func:`keep_freed_memory` itself.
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

LARGE_WORLD = 250
"""Worlds of more robots than this are where the settings measured a gain (above)."""
SWITCH = "SWARMBT_KEEP_FREED_MEMORY"
"""Environment variable: ``0`` keeps the command line from applying the settings."""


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


def for_large_worlds(robots: int) -> bool:
    """:func:`keep_freed_memory` when a world of ``robots`` robots is large (more than
    :data:`LARGE_WORLD`) and :data:`SWITCH` is not ``0``; whether the settings are in force.

    For the command line, once it knows the size of the worlds it will run.
    """
    if robots <= LARGE_WORLD or os.environ.get(SWITCH, "").strip() == "0":
        return bool(_applied)
    return keep_freed_memory()


__all__ = ["LARGE_WORLD", "SETTINGS", "SWITCH", "for_large_worlds", "keep_freed_memory"]
