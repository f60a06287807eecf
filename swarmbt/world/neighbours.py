"""Who is within range of whom, as a list of pairs: the one representation of a world's neighbours.

:class:`Neighbours` holds the ordered pairs (receiver, sender) within a radius, for every world of a
batch, laid out as compressed sparse rows; memory and time grow with the pairs in range, never with
robots squared:

* receivers are global rows (``row = world * n + i``), as everywhere in the batch;
* ``indptr[row] : indptr[row + 1]`` are the pairs of receiver ``row``, its senders ascending;
* each pair carries the offset ``dx``, ``dy`` (sender minus receiver, world frame) and the distance.

**One arithmetic for every pair.** A pair's offset is the subtraction ``x[j] - x[i]``, its distance
the square root of ``dx * dx + dy * dy`` computed in that order, and a pair is kept exactly when its
squared distance is at most :func:`geometry._sqrt_at_most` of the radius, which is the comparison
``distance <= radius`` without square roots. Whatever finds the candidates, that exact test decides
which of them are pairs: an index's own distance test (the cell bounds, a tree's) may differ from it
in the last bit, so it only proposes, and it proposes with a margin. So every method gives the same
pairs with the same bits, and trajectories do not depend on which one a world used; the tests hold
them to a plain all-pairs reference.

**How the pairs are found** (``benchmarks/neighbours_bench.py``; ``docs/decisions.md``, "Big worlds"):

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
* ``"auto"`` picks the k-d tree for batches of up to :data:`KDTREE_UP_TO` robots, the grid above.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from swarmbt.world.geometry import NearPairs, _sqrt_at_most, ahead_of, left_of

IntArray = NDArray[np.intp]
F64 = NDArray[np.float64]
Method = Literal["auto", "grid", "kdtree"]

KDTREE_UP_TO = 250
"""``"auto"`` finds the pairs of a batch of up to this many robots (worlds × robots) with the k-d
tree, of a larger batch with the grid (module docstring). Either gives the same pairs and bits."""

_CELL_MARGIN = 1.0 + 2.0**-20  # cells this much wider than the radius: rounding cannot lose a pair
_MAX_CELLS = 2**20  # cells per axis at most (bounds the keys; wider cells only add candidates)
_CHUNK = 1 << 16  # candidate pairs examined at a time: bounds the temporary memory of a crowd


@dataclass(frozen=True, eq=False)
class Neighbours:
    """The ordered pairs (receiver, sender) of robots of the same world within ``radius``.

    All pair arrays have one entry per pair, receivers ascending and, within a receiver, senders
    ascending (the C order of an (rows, n) mask's ``nonzero``). A robot is never its own neighbour.
    Build one with :func:`find_neighbours`; narrow it with :meth:`within` or :meth:`where`.
    """

    worlds: int
    n: int
    radius: float
    """The pairs are those at most this far apart (``within(..., strict=True)``: closer than it)."""
    indptr: IntArray
    """(worlds * n + 1,): receiver ``row``'s pairs are ``indptr[row]:indptr[row + 1]``."""
    receivers: IntArray
    """(pairs,) global row of each pair's receiver."""
    senders: IntArray
    """(pairs,) global row of each pair's sender (same world as its receiver)."""
    dx: F64
    """(pairs,) sender's x minus receiver's x, world frame: ``x[j] - x[i]``."""
    dy: F64
    """(pairs,) sender's y minus receiver's y."""
    dist: F64
    """(pairs,) distance, ``sqrt(dx * dx + dy * dy)``."""

    @property
    def rows(self) -> int:
        """Number of robot rows (worlds × n)."""
        return self.worlds * self.n

    def __len__(self) -> int:
        """Number of ordered pairs."""
        return len(self.senders)

    @property
    def sender_ids(self) -> IntArray:
        """(pairs,) each sender's index within its world (``j`` of robot ``j`` of world ``w``)."""
        return self._within_world(self.senders)

    @property
    def receiver_ids(self) -> IntArray:
        """(pairs,) each receiver's index within its world."""
        return self._within_world(self.receivers)

    def _within_world(self, rows: IntArray) -> IntArray:
        """``rows % n`` for rows of the pairs' own worlds (a sender shares its receiver's world): the
        rows less each receiver's world's first row, which costs a subtraction a pair instead of
        an integer division (the rows themselves in a batch of one world)."""
        if self.worlds <= 1 or not self.n:
            return rows.copy()
        first = np.arange(self.rows, dtype=np.intp)
        first -= first % self.n  # each receiver's world's first row
        return rows - first.repeat(np.diff(self.indptr))

    def counts(self) -> IntArray:
        """(rows,) how many pairs each receiver has."""
        return np.diff(self.indptr)

    def where(self, keep: NDArray[np.bool_]) -> Neighbours:
        """The pairs where ``keep`` (one flag per pair) holds, in the same order.

        For links that fail for another reason than distance, such as a lost message: the radio's
        loss draws are per (world, receiver id, sender id), which :attr:`receiver_ids` and
        :attr:`sender_ids` give for every pair.
        """
        keep = np.asarray(keep, dtype=np.bool_)
        if keep.shape != self.senders.shape:
            raise ValueError(f"keep has shape {keep.shape}, expected one flag per pair {self.senders.shape}")
        at = np.flatnonzero(keep)  # once, then a take per array: quicker than five boolean masks
        return Neighbours(
            self.worlds,
            self.n,
            self.radius,
            np.searchsorted(at, self.indptr),  # the pairs kept before each receiver's first
            self.receivers.take(at),
            self.senders.take(at),
            self.dx.take(at),
            self.dy.take(at),
            self.dist.take(at),
        )

    def within(self, radius: float, *, strict: bool = False) -> Neighbours:
        """The pairs at most ``radius`` apart (closer than it with ``strict``), ``radius`` no more
        than this structure's own.

        ``strict=False`` is the radio's comparison (``distance <= comm_range``), ``strict=True`` the
        near pairs' (closer than ``near_range``), both on the same distances.
        """
        if not radius <= self.radius:
            raise ValueError(f"radius {radius} is beyond this structure's {self.radius}")
        return replace(self.where(self.dist < radius if strict else self.dist <= radius), radius=float(radius))

    def near(self) -> tuple[IntArray, IntArray, IntArray]:
        """``(world, i, j)`` of every pair, in pair order (worlds, then receivers, then senders
        ascending)."""
        if self.n == 0:
            return self.receivers.copy(), self.receivers.copy(), self.senders.copy()
        world, i = np.divmod(self.receivers, self.n)
        return world, i, self.senders - world * self.n

    def near_pairs(self, near_range: float) -> NearPairs:
        """The pairs closer than ``near_range`` (no more than this structure's radius) with their
        distances and offsets, for the proximity sensor and the motion governor."""
        close = self.within(near_range, strict=True)
        w, i, j = close.near()
        return NearPairs(float(near_range), w, i, j, close.dist, close.dx, close.dy)

    def placed(self, worlds: NDArray[np.intp], batch: int) -> Neighbours:
        """This structure, built for some worlds of a batch, re-indexed as worlds ``worlds``
        (ascending, one per world here) of a batch of ``batch`` worlds; the other worlds' robots
        have no pairs.

        The simulation finds the pairs of the worlds still running only, and hands the nodes rows
        of the whole batch: a stopped world costs nothing, and the rows keep their meaning.
        """
        worlds = np.asarray(worlds, dtype=np.intp)
        if len(worlds) != self.worlds:
            raise ValueError(f"{len(worlds)} worlds given for a structure of {self.worlds}")
        if len(worlds) == batch:
            return self
        n = self.n
        rows = (worlds[:, None] * n + np.arange(n, dtype=np.intp)[None, :]).reshape(-1)
        receivers, senders = rows.take(self.receivers), rows.take(self.senders)
        counts = np.bincount(receivers, minlength=batch * n)
        indptr = np.zeros(batch * n + 1, dtype=np.intp)
        np.cumsum(counts, out=indptr[1:])
        return Neighbours(batch, n, self.radius, indptr, receivers, senders, self.dx, self.dy, self.dist)

    def relative(self, cos: F64, sin: F64) -> tuple[F64, F64]:
        """Each sender's position in its receiver's frame, ``(rel_x, rel_y)`` per pair.

        ``cos``/``sin`` are the cosines and sines of every robot's heading, one per row (any shape
        of ``rows`` values): ``c * dx + s * dy`` and ``c * dy - s * dx`` (:func:`geometry.ahead_of`,
        :func:`geometry.left_of`), ``c``, ``s`` the receiver's.
        """
        c = np.ravel(cos).take(self.receivers)
        s = np.ravel(sin).take(self.receivers)
        return ahead_of(c, s, self.dx, self.dy), left_of(c, s, self.dx, self.dy)

    def to_dense(self) -> NDArray[np.bool_]:
        """(rows, n): ``True`` where receiver ``row`` and sender ``j`` are a pair, one column per
        robot of the receiver's world. Robots squared: for debugging and tests, never a step."""
        out = np.zeros((self.rows, self.n), dtype=np.bool_)
        out.reshape(-1)[self.receivers * self.n + self.sender_ids] = True
        return out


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
    worlds, n, _ = pos.shape
    if method == "auto":
        method = "kdtree" if worlds * n <= KDTREE_UP_TO else "grid"
    if method == "grid":
        return _grid(pos, radius)
    if method == "kdtree":
        return _kdtree(pos, radius)
    raise ValueError(f"unknown method {method!r} (auto, grid, kdtree)")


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
    is tiny against the spread of the positions, ``_MAX_CELLS``), so a pair within range lies in the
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
    cell = max(radius * _CELL_MARGIN, extent / _MAX_CELLS, float(np.finfo(np.float64).tiny))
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


__all__ = ["KDTREE_UP_TO", "Neighbours", "find_neighbours", "from_candidates"]
