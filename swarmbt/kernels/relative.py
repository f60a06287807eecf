"""The relative-neighbourhood test: which links to heard neighbours no nearer neighbour blocks.

``line_spring`` (``relative: true``) keeps a robot's link to a heard neighbour j unless some
*blocker* k the same robot heard is nearer than j both to the robot and to j::

    range[k] < range[j]  and  hypot(rel_x[j] - rel_x[k], rel_y[j] - rel_y[k]) < range[j]

with ``hypot`` the correctly rounded square root of the sum of the squares, scaled by a power of two
where a square would overflow or underflow -- :func:`swarmbt.pmath.hypot`, basic IEEE operations
only -- and every comparison in float64. (The paper's relative neighbourhood graph, restricted to
what one robot hears.) Inputs are per pair, grouped by receiver (``indptr``); ``links`` marks the
pairs that may be kept, ``blockers`` the pairs that may block. A pair with NaN range is never
kept blocked by, nor blocks, anything; a pair never blocks itself (its range is not below its own).

The reference is the definition over every (j, k) pair of a receiver at once. The compiled twin
sorts a receiver's blockers once (by insertion while they are few, in one scratch array for the
whole call: at 20 robots the allocations of a sort per receiver cost more than the test), tries a
link's blockers from the nearest out, and stops at the first that blocks it or the first
that is not nearer than it: the answer is an "any", so the order of the tries changes no result.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath
from swarmbt.kernels._compile import choose, compiled

IntArray = NDArray[np.intp]
F64 = NDArray[np.float64]
Flags = NDArray[np.bool_]


def relative_neighbourhood_reference(
    indptr: IntArray, ranges: F64, rel_x: F64, rel_y: F64, links: Flags, blockers: Flags
) -> Flags:
    """Per pair, whether it is one of ``links`` that no ``blockers`` pair of its receiver blocks."""
    keep = np.array(links, dtype=np.bool_)
    for lo, hi in zip(indptr[:-1].tolist(), indptr[1:].tolist(), strict=True):
        r, x, y = ranges[lo:hi], rel_x[lo:hi], rel_y[lo:hi]
        with np.errstate(invalid="ignore", over="ignore"):
            apart = pmath.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])  # [j, k]
        blocked = blockers[None, lo:hi] & (r[None, :] < r[:, None]) & (apart < r[:, None])
        keep[lo:hi] &= ~blocked.any(axis=1)
    return keep


_SAFE_LO, _SAFE_HI = 2.0**-450, 2.0**450  # pmath.hypot's range without overflow or underflow
_SCALE = 2.0**600


@compiled
def _hypot(x: float, y: float) -> float:
    """:func:`swarmbt.pmath.hypot` of two floats, the same operations in the same order."""
    out = np.sqrt(x * x + y * y)
    if not (out >= _SAFE_LO and out <= _SAFE_HI) and np.isfinite(x) and np.isfinite(y):
        scale = 1.0 / _SCALE if out > _SAFE_HI else _SCALE
        xs = x * scale
        ys = y * scale
        out = np.sqrt(xs * xs + ys * ys) / scale
    return out


_INSERTION_SORT = 32  # blockers a receiver sorts by insertion (no allocation); more go to argsort


@compiled
def _before(a: float, b: float) -> bool:
    """Whether range ``a`` sorts before ``b``: ascending, NaN last."""
    return a < b or (np.isnan(b) and not np.isnan(a))


@compiled
def _relative_neighbourhood_compiled(
    indptr: IntArray, ranges: F64, rel_x: F64, rel_y: F64, links: Flags, blockers: Flags
) -> Flags:
    keep = links.copy()
    widest = 0
    for row in range(len(indptr) - 1):
        widest = max(widest, indptr[row + 1] - indptr[row])
    near = np.empty(widest, dtype=np.intp)  # one receiver's blockers, nearest first; reused
    for row in range(len(indptr) - 1):
        lo, hi = indptr[row], indptr[row + 1]
        count = 0
        for p in range(lo, hi):
            if blockers[p]:
                near[count] = p
                count += 1
        if count == 0:
            continue
        if count <= _INSERTION_SORT:
            for b in range(1, count):
                p = near[b]
                i = b
                while i > 0 and _before(ranges[p], ranges[near[i - 1]]):
                    near[i] = near[i - 1]
                    i -= 1
                near[i] = p
        else:
            mine = near[:count].copy()
            near[:count] = mine[np.argsort(ranges[mine])]  # NaN ranges last
        for j in range(lo, hi):
            if not links[j]:
                continue
            rj = ranges[j]
            for b in range(count):
                k = near[b]
                if not ranges[k] < rj:  # neither this blocker nor any after it is nearer
                    break
                if _hypot(rel_x[j] - rel_x[k], rel_y[j] - rel_y[k]) < rj:
                    keep[j] = False
                    break
    return keep


def relative_neighbourhood(
    indptr: IntArray, ranges: F64, rel_x: F64, rel_y: F64, links: Flags, blockers: Flags
) -> Flags:
    """Per pair, whether it is one of ``links`` that no ``blockers`` pair of the same receiver
    blocks (module docstring). Every array is per pair, grouped by receiver: ``indptr`` (m + 1,)."""
    return _relative_neighbourhood(
        np.asarray(indptr, dtype=np.intp),
        np.ascontiguousarray(ranges, dtype=np.float64),
        np.ascontiguousarray(rel_x, dtype=np.float64),
        np.ascontiguousarray(rel_y, dtype=np.float64),
        np.ascontiguousarray(links, dtype=np.bool_),
        np.ascontiguousarray(blockers, dtype=np.bool_),
    )


_relative_neighbourhood = choose(relative_neighbourhood_reference, _relative_neighbourhood_compiled)

__all__ = ["relative_neighbourhood", "relative_neighbourhood_reference"]
