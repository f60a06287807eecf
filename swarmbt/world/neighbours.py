"""Who is within range of whom: the search that finds the pairs of :class:`~swarmbt.pairs.Neighbours`
(the structure itself lives in :mod:`swarmbt.pairs`, below the world and the neighbourhood API, and
is re-exported here).

**One arithmetic for every pair.** A pair's offset is the subtraction ``x[j] - x[i]``, its distance
the square root of ``dx * dx + dy * dy`` computed in that order, and a pair is kept exactly when its
squared distance is at most :func:`swarmbt.kernels.search._sqrt_at_most` of the radius, which is the comparison
``distance <= radius`` without square roots. Whatever finds the candidates, that exact test decides
which of them are pairs: an index's own distance test (the cell bounds, a tree's) may differ from it
in the last bit, so it only proposes, and it proposes with a margin. So every method gives the same
pairs with the same bits, and trajectories do not depend on which one a world used; the tests hold
them to a plain all-pairs reference.

**How the pairs are found** (``benchmarks/neighbours_bench.py``; ``docs/decisions.md``, "Big worlds"):

* ``"kernel"`` -- the compiled neighbour search, :func:`swarmbt.kernels.search.neighbour_pairs`: a
  cell grid per world, each robot's candidates merged in ascending order, so the pairs come out
  in their final order without a sort. One call whatever the batch: it replaced the two below as
  ``"auto"``'s choice at every size (measured side by side in one process, on a shared machine:
  0.02 against the k-d tree's 0.12 ms for one world of 20 robots, 0.07 against 0.18 ms for 100;
  about even with the better of the two for 100 worlds of 20 and for one world of 1,000 or 10,000).
* ``"grid"`` -- a NumPy cell grid: cells a little larger than the radius, robots sorted by (world,
  cell), each robot compared with the robots of its own cell after it and of the four cells ahead of
  it (right; and up-left, up, up-right), so each unordered pair is looked at once. The world is part
  of the cell key, so a batch of many worlds is one sort. From 500 robots up it measured 1.2 to 2
  times quicker than the k-d tree, and quicker for batches of many small worlds.
* ``"kdtree"`` -- ``scipy.spatial.cKDTree.query_pairs`` over every robot of the batch (each world
  lifted to its own height in a third coordinate, so worlds never meet): quicker than the grid for
  a batch of a few hundred robots or fewer, whose cost is the fixed cost of the grid's NumPy calls
  (measured side by side: 0.11 against 0.17 ms for one world of 20 robots, 0.20 against 0.25 ms
  for one of 100; but 1.2 against 0.83 ms for 100 worlds of 20).
* ``"auto"`` is the kernel. The NumPy grid and the k-d tree stay as independent methods the
  tests hold the kernel to.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from swarmbt.kernels.search import MIN_CELL, _sqrt_at_most, neighbour_pairs
from swarmbt.pairs import Neighbours

IntArray = NDArray[np.intp]
F64 = NDArray[np.float64]
Method = Literal["auto", "kernel", "grid", "kdtree"]

_CELL_MARGIN = 1.0 + 2.0**-20  # cells this much wider than the radius: rounding cannot lose a pair
_MAX_CELLS = 2**20  # cells per axis at most (bounds the keys; wider cells only add candidates)
_CHUNK = 1 << 16  # candidate pairs examined at a time: bounds the temporary memory of a crowd


def find_neighbours(pos: F64, radius: float, *, method: Method = "auto") -> Neighbours:
    """Every pair of robots of the same world within ``radius`` of each other.

    ``pos`` is (worlds, n, 2). ``method`` chooses how candidates are found (module docstring); every
    method returns the same pairs with the same bits. Robots at a non-finite position have no
    neighbours (every comparison with NaN is false). ``radius`` must be finite.
    """
    pos = np.asarray(pos, dtype=np.float64)
    if pos.ndim != 3 or pos.shape[2] != 2:
        raise ValueError(f"positions must be (worlds, n, 2), got shape {pos.shape}")
    radius = float(radius)
    if not radius >= 0:
        raise ValueError(f"radius must be at least 0, got {radius}")
    if not np.isfinite(radius):
        raise ValueError(f"radius must be finite, got {radius}")
    if method in ("auto", "kernel"):
        return _kernel(pos, radius)
    if method == "grid":
        return _grid(pos, radius)
    if method == "kdtree":
        return _kdtree(pos, radius)
    raise ValueError(f"unknown method {method!r} (auto, kernel, grid, kdtree)")


def _kernel(pos: F64, radius: float) -> Neighbours:
    """The pairs from the compiled search (:func:`swarmbt.kernels.search.neighbour_pairs`), which
    applies the same exact test and returns the pairs already in order."""
    worlds, n, _ = pos.shape
    indptr, receivers, senders, dx, dy, dist = neighbour_pairs(pos, radius)
    return Neighbours(worlds, n, radius, indptr, receivers, senders, dx, dy, dist)


# -- kdtree: scipy's k-d tree over every robot of the batch ---------------------------------------------


def _kdtree(pos: F64, radius: float) -> Neighbours:
    """Candidates from one ``cKDTree`` of the batch's robots at finite positions, decided by the exact
    test (:func:`from_candidates`). Worlds are lifted apart in a third coordinate by more than the
    probe radius, so a tree's candidate never pairs two worlds."""
    from scipy.spatial import cKDTree

    worlds, n, _ = pos.shape
    x = np.ascontiguousarray(pos[:, :, 0]).reshape(-1)
    y = np.ascontiguousarray(pos[:, :, 1]).reshape(-1)
    ok = np.isfinite(x) & np.isfinite(y)
    live = np.arange(worlds * n) if ok.all() else np.flatnonzero(ok)
    if len(live) < 2:
        return _ordered(worlds, n, radius, x, y, _NONE, _NONE)
    probe = radius * _CELL_MARGIN  # the tree's own test may differ from the exact one in the last bit
    columns = [x.take(live), y.take(live)]
    if worlds > 1:
        columns.append((live // n).astype(np.float64) * (4.0 * probe + 1.0))
    found = cKDTree(np.stack(columns, axis=1)).query_pairs(probe, output_type="ndarray")
    return from_candidates(worlds, n, radius, x, y, live.take(found[:, 0]), live.take(found[:, 1]))


# -- grid: a cell grid over every world of the batch at once ----------------------------------------------


def _grid(pos: F64, radius: float) -> Neighbours:
    """Candidates from a cell grid, decided by the exact test, a chunk of robots at a time.

    Cells are squares a little wider than the radius (``_CELL_MARGIN``; wider still when the radius
    is tiny against the spread of the positions, ``_MAX_CELLS``; never narrower than
:data:`~swarmbt.kernels.search.MIN_CELL`, under which squared offsets underflow), so a pair within range lies in the
    same or adjacent cells even after the rounding of the cell coordinates. Keys number the cells
    world by world, row by row, with an empty column on each side and an empty row on top, so that
    "the cell to the right" or "the row above" of a key never lands in another row or world. With
    robots sorted by key, a robot's candidates are two runs of the sorted order: the rest of its own
    cell and the cell to its right, then the three cells of the row above; so each unordered pair
    is proposed once. Robots at non-finite positions are left out (they have no pairs).

    The candidates of a chunk of robots at a time are generated and tested, about ``_CHUNK`` of
    them: fresh arrays of a crowd's millions of candidates would cost more in page faults than the
    arithmetic on them (measured several times slower on the development machine).
    """
    worlds, n, _ = pos.shape
    x = np.ascontiguousarray(pos[:, :, 0]).reshape(-1)
    y = np.ascontiguousarray(pos[:, :, 1]).reshape(-1)
    ok = np.isfinite(x) & np.isfinite(y)
    live = np.arange(worlds * n) if ok.all() else np.flatnonzero(ok)
    if len(live) < 2:
        return _ordered(worlds, n, radius, x, y, _NONE, _NONE)
    lx, ly = x.take(live), y.take(live)
    x0, y0 = lx.min(), ly.min()
    extent = max(float(lx.max() - x0), float(ly.max() - y0))
    cell = max(radius * _CELL_MARGIN, extent / _MAX_CELLS, MIN_CELL)
    cx = np.floor((lx - x0) / cell).astype(np.int64) + 1  # columns 1 .. : column 0 stays empty
    cy = np.floor((ly - y0) / cell).astype(np.int64)
    nx = int(cx.max()) + 2
    ny = int(cy.max()) + 2  # the top row stays empty
    key = ((live // n) * ny + cy) * nx + cx
    order = np.argsort(key, kind="stable")
    sorted_key = key.take(order)
    ids = live.take(order)  # global row of each sorted position
    sx, sy = lx.take(order), ly.take(order)
    m = len(order)
    # run 1: the robots after this one in its cell, and the cell to the right
    start1 = np.arange(1, m + 1)
    end1 = np.searchsorted(sorted_key, sorted_key + 1, side="right")
    # run 2: the cells up-left, up and up-right
    start2 = np.searchsorted(sorted_key, sorted_key + (nx - 1), side="left")
    end2 = np.searchsorted(sorted_key, sorted_key + (nx + 1), side="right")
    count1, count2 = end1 - start1, end2 - start2
    # chunks of consecutive robots with about _CHUNK candidates between them
    total = np.cumsum(count1 + count2)
    bounds = np.unique(np.searchsorted(total, np.arange(_CHUNK, int(total[-1]), _CHUNK), side="right"))
    limit = _sqrt_at_most(radius)
    found_a, found_b = [], []
    for lo, hi in zip([0, *bounds.tolist()], [*bounds.tolist(), m], strict=True):
        owners, members = _runs(start1[lo:hi], count1[lo:hi], start2[lo:hi], count2[lo:hi], lo)
        keep = _exact(sx, sy, owners, members, limit)
        found_a.append(ids.take(owners.take(keep)))
        found_b.append(ids.take(members.take(keep)))
    return _ordered(worlds, n, radius, x, y, np.concatenate(found_a), np.concatenate(found_b))


_NONE: IntArray = np.zeros(0, dtype=np.intp)


def _runs(
    start1: IntArray, count1: IntArray, start2: IntArray, count2: IntArray, first: int
) -> tuple[IntArray, IntArray]:
    """Every (owner, member) pair of sorted positions for the owners ``first, first + 1, ...``,
    whose members are the runs ``start1[k] : start1[k] + count1[k]`` and ``start2[k] : ...``."""
    counts = np.concatenate([count1, count2])
    starts = np.concatenate([start1, start2])
    k = len(count1)
    owners = np.repeat(np.tile(np.arange(first, first + k), 2), counts)
    shift = starts - (np.cumsum(counts) - counts)
    members = np.arange(len(owners)) + np.repeat(shift, counts)
    return owners, members


def _exact(x: F64, y: F64, a: IntArray, b: IntArray, limit: float) -> IntArray:
    """Indices of the candidates ``(a[k], b[k])`` within range by the exact test: ``dx * dx + dy *
    dy <= limit``, ``dx = x[b] - x[a]``, ``limit = _sqrt_at_most(radius)``."""
    d2 = x.take(b)
    d2 -= x.take(a)
    d2 *= d2
    dy = y.take(b)
    dy -= y.take(a)
    dy *= dy
    d2 += dy
    return np.flatnonzero(d2 <= limit)


def from_candidates(worlds: int, n: int, radius: float, x: F64, y: F64, a: IntArray, b: IntArray) -> Neighbours:
    """The structure from candidate unordered pairs ``(a, b)`` of global rows of the same world
    (each pair at most once, ``a != b``), keeping those the exact test accepts.

    ``x``, ``y`` are every row's position. For any spatial index that proposes pairs (the benchmark
    feeds a k-d tree's through here): the index only proposes, and the exact test decides.
    """
    limit = _sqrt_at_most(radius)
    found_a, found_b = [_NONE], [_NONE]
    for lo in range(0, len(a), _CHUNK):
        ca, cb = a[lo : lo + _CHUNK], b[lo : lo + _CHUNK]
        keep = _exact(x, y, ca, cb, limit)
        found_a.append(ca.take(keep))
        found_b.append(cb.take(keep))
    return _ordered(worlds, n, radius, x, y, np.concatenate(found_a), np.concatenate(found_b))


def _ordered(worlds: int, n: int, radius: float, x: F64, y: F64, a: IntArray, b: IntArray) -> Neighbours:
    """The structure from the unordered pairs ``(a, b)`` within range: both directions, receivers
    then senders ascending.

    One integer key per ordered pair, receiver in the high bits, sender in the low, sorted: sorting
    keys is several times quicker than an argsort, and shifts and masks than divisions; the values
    are then computed in the final order.
    """
    shift = max(1, (worlds * n - 1).bit_length())
    key_type = np.int32 if 2 * shift < 31 else np.int64
    ka: NDArray[np.signedinteger[Any]] = a.astype(key_type)
    kb: NDArray[np.signedinteger[Any]] = b.astype(key_type)
    key = np.concatenate([(ka << shift) | kb, (kb << shift) | ka])
    key.sort()
    receivers = (key >> shift).astype(np.intp)
    senders = (key & ((1 << shift) - 1)).astype(np.intp)
    return _assemble(worlds, n, radius, receivers, senders, x, y)


def _assemble(worlds: int, n: int, radius: float, receivers: IntArray, senders: IntArray, x: F64, y: F64) -> Neighbours:
    """The structure for pairs already in order, their offsets and distances computed from ``x``, ``y``."""
    dx = x.take(senders)
    dx -= x.take(receivers)  # x[j] - x[i]
    dy = y.take(senders)
    dy -= y.take(receivers)
    dist = dx * dx
    dist += dy * dy
    np.sqrt(dist, out=dist)
    counts = np.bincount(receivers, minlength=worlds * n)
    indptr = np.zeros(worlds * n + 1, dtype=np.intp)
    np.cumsum(counts, out=indptr[1:])
    return Neighbours(worlds, n, radius, indptr, receivers, senders, dx, dy, dist)


__all__ = ["Neighbours", "find_neighbours", "from_candidates"]
