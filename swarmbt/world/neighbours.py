"""Who is within range of whom, as a list of pairs: memory and time that grow with the pairs in range.

The dense geometry (:mod:`swarmbt.world.geometry`) holds every robot pair of each world, (worlds, n, n)
arrays: right for the paper's 20 robots, and the wall at 1,000 to 10,000, where a robot hears a few
dozen others of thousands. :class:`Neighbours` holds only the ordered pairs (receiver, sender) within
a radius, for every world of a batch, laid out as compressed sparse rows:

* receivers are global rows (``row = world * n + i``), as everywhere in the batch;
* ``indptr[row] : indptr[row + 1]`` are the pairs of receiver ``row``, its senders ascending;
* each pair carries the offset ``dx``, ``dy`` (sender minus receiver, world frame) and the distance.

**The same pairs and the same bits as the dense arrays.** A pair's offset is the same subtraction as
``Pairwise.dx``/``dy`` (``x[j] - x[i]``), its distance the square root of ``dx * dx + dy * dy``
computed in that order, and a pair is kept exactly when ``geometry.within`` would keep it (squared
distance at most :func:`geometry._sqrt_at_most` of the radius, which is the comparison
``distance <= radius`` without square roots). So a node computes the same value for a robot from
either structure, and trajectories do not depend on which one the world used. The tests check this
pair for pair and bit for bit.

**How the pairs are found** (measured, ``benchmarks/neighbours_bench.py``; the figures and the
choice are in ``docs/decisions.md``, "Big worlds"):

* ``"grid"`` -- a NumPy cell grid: cells a little larger than the radius, robots sorted by (world,
  cell), each robot compared with the robots of its own cell after it and of the four cells ahead of
  it (right; and up-left, up, up-right), so each unordered pair is looked at once. From 500 robots
  up it measured 1.2 to 2 times quicker than ``scipy.spatial.cKDTree.query_pairs`` fed through the
  same exact test (level with it in a 10,000-robot crowd), and it needs no per-world tree: the world
  is part of the cell key. The tree is quicker only for small worlds, where the dense path beats
  both.
* ``"dense"`` -- :func:`geometry.pairwise`, and the pairs read out of its arrays: quicker for small
  worlds (up to a few hundred robots, more in a crowd where everyone hears everyone), where one
  pass over n × n pairs costs less than sorting and searching.
* ``"auto"`` picks between them by the size of a world (``DENSE_UP_TO``).

Whatever finds the candidates, the exact test above decides which of them are pairs: an index's own
distance test (the cell bounds here, a tree's there) may differ from it in the last bit, so it only
proposes, and it proposes with a margin.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from swarmbt.world.geometry import NearPairs, _sqrt_at_most, ahead_of, left_of, pairwise, within

IntArray = NDArray[np.intp]
F64 = NDArray[np.float64]
Method = Literal["auto", "dense", "grid"]

DENSE_UP_TO = 250
"""``"auto"`` uses the dense path for worlds of up to this many robots, the grid above. Measured
(``docs/decisions.md``, "Big worlds"): the dense path is the quicker up to 200 to 300 robots
spread out as a swarm is once it has left the nest, and up to about 1,000 in the start cluster,
where everyone hears hundreds; the size of a world, not the step's layout, decides, so that a run
does not switch back and forth (either way gives the same pairs and bits)."""

_CELL_MARGIN = 1.0 + 2.0**-20  # cells this much wider than the radius: rounding cannot lose a pair
_MAX_CELLS = 2**20  # cells per axis at most (bounds the keys; wider cells only add candidates)
_CHUNK = 1 << 16  # candidate pairs examined at a time: bounds the temporary memory of a crowd


@dataclass(frozen=True, eq=False)
class Neighbours:
    """The ordered pairs (receiver, sender) of robots of the same world within ``radius``.

    All pair arrays have one entry per pair, receivers ascending and, within a receiver, senders
    ascending (the order of the dense arrays' ``nonzero``). A robot is never its own neighbour.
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
    """(pairs,) sender's x minus receiver's x, world frame: ``Pairwise.dx[w, i, j]``, bit for bit."""
    dy: F64
    """(pairs,) sender's y minus receiver's y: ``Pairwise.dy[w, i, j]``."""
    dist: F64
    """(pairs,) distance, ``sqrt(dx * dx + dy * dy)``: ``Pairwise.dist[w, i, j]``."""

    @property
    def rows(self) -> int:
        """Number of robot rows (worlds × n)."""
        return self.worlds * self.n

    def __len__(self) -> int:
        """Number of ordered pairs."""
        return len(self.senders)

    @property
    def sender_ids(self) -> IntArray:
        """(pairs,) each sender's index within its world (the dense arrays' column ``j``)."""
        return self._within_world(self.senders)

    @property
    def receiver_ids(self) -> IntArray:
        """(pairs,) each receiver's index within its world (the dense arrays' row ``i``)."""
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

        ``strict=False`` is the radio's comparison (``geometry.within``), ``strict=True`` the near
        pairs' (``Pairwise.near``: closer than ``near_range``), both on the same distances, so the
        result is the dense arrays' answer for that radius.
        """
        if not radius <= self.radius:
            raise ValueError(f"radius {radius} is beyond this structure's {self.radius}")
        return replace(self.where(self.dist < radius if strict else self.dist <= radius), radius=float(radius))

    def near(self) -> tuple[IntArray, IntArray, IntArray]:
        """``(world, i, j)`` of every pair, in the order of ``Pairwise.near`` (worlds, then
        receivers, then senders ascending), for code written against the dense near pairs."""
        if self.n == 0:
            return self.receivers.copy(), self.receivers.copy(), self.senders.copy()
        world, i = np.divmod(self.receivers, self.n)
        return world, i, self.senders - world * self.n

    def near_pairs(self, near_range: float) -> NearPairs:
        """The pairs closer than ``near_range`` (no more than this structure's radius) with their
        distances and offsets: :func:`geometry.near_pairs` of the dense arrays, pair for pair and
        bit for bit, for the proximity sensor and the motion governor."""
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
        of ``rows`` values). The same products and sums as ``Pairwise.rel_x``/``rel_y``:
        ``c * dx + s * dy`` and ``c * dy - s * dx``, ``c``, ``s`` the receiver's.
        """
        c = np.ravel(cos).take(self.receivers)
        s = np.ravel(sin).take(self.receivers)
        return ahead_of(c, s, self.dx, self.dy), left_of(c, s, self.dx, self.dy)

    def dense(self) -> NDArray[np.bool_]:
        """(rows, n): ``True`` where receiver ``row`` and sender ``j`` are a pair -- the layout of
        ``Radio.heard``, for code (and tests) still written against it."""
        out = np.zeros((self.rows, self.n), dtype=np.bool_)
        out.reshape(-1)[self.receivers * self.n + self.sender_ids] = True
        return out


def find_neighbours(pos: F64, radius: float, *, method: Method = "auto") -> Neighbours:
    """Every pair of robots of the same world within ``radius`` of each other.

    ``pos`` is (worlds, n, 2). ``method`` chooses how candidates are found (module docstring); every
    method returns the same pairs with the same bits. Robots at a non-finite position have no
    neighbours (as in the dense arrays, whose comparisons with NaN are false), unless ``radius`` is
    infinite, which only the dense path serves.
    """
    pos = np.asarray(pos, dtype=np.float64)
    if pos.ndim != 3 or pos.shape[2] != 2:
        raise ValueError(f"positions must be (worlds, n, 2), got shape {pos.shape}")
    radius = float(radius)
    if not radius >= 0:
        raise ValueError(f"radius must be at least 0, got {radius}")
    n = pos.shape[1]
    if method == "auto":
        method = "dense" if n <= DENSE_UP_TO or not np.isfinite(radius) else "grid"
    if method == "dense":
        return _dense(pos, radius)
    if method == "grid":
        if not np.isfinite(radius):
            raise ValueError("the grid needs a finite radius (use method='dense')")
        return _grid(pos, radius)
    raise ValueError(f"unknown method {method!r} (auto, dense, grid)")


# -- dense: read the pairs out of geometry's (worlds, n, n) arrays ---------------------------------------


def _dense(pos: F64, radius: float) -> Neighbours:
    """The pairs from :func:`geometry.pairwise`, through the radio's own ``within`` test."""
    worlds, n, _ = pos.shape
    zeros = np.zeros((worlds, n))
    with np.errstate(invalid="ignore"):  # inf - inf at non-finite positions: NaN, never within
        pairs = pairwise(pos, zeros, cos_sin=(zeros + 1.0, zeros))  # headings unused: no sines
        close = within(pairs, radius)
    close.reshape(worlds, n * n)[:, :: n + 1] = False  # nobody is its own neighbour
    flat = np.flatnonzero(close)  # C order: receivers ascending, then senders
    if n == 0:
        return _assemble(worlds, n, radius, flat, flat, flat.astype(np.float64), flat.astype(np.float64))
    receivers, j = np.divmod(flat, n)
    senders = receivers - receivers % n + j
    x = np.ascontiguousarray(pos[:, :, 0]).reshape(-1)
    y = np.ascontiguousarray(pos[:, :, 1]).reshape(-1)
    return _assemble(worlds, n, radius, receivers, senders, x, y)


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
    """Indices of the candidates ``(a[k], b[k])`` within range by the dense test: ``dx * dx + dy *
    dy <= limit``, ``dx = x[b] - x[a]``, ``limit = _sqrt_at_most(radius)``."""
    d2 = x.take(b)
    d2 -= x.take(a)
    d2 *= d2
    dy = y.take(b)
    dy -= y.take(a)
    dy *= dy
    d2 += dy
    return np.flatnonzero(d2 <= limit)


def from_mask(heard: NDArray[np.bool_], x: F64, y: F64, worlds: int, n: int) -> Neighbours:
    """The structure of the links in ``heard`` (rows, n) -- a dense radio's matrix -- with the
    offsets and distances of the positions ``x``, ``y`` (one per row), computed as the dense arrays
    compute them. A row's own column is never a link. The radius is unknown: ``inf``."""
    flat = np.flatnonzero(heard)
    receivers, j = np.divmod(flat, n) if n else (flat, flat)
    if n:
        own = j == receivers % n
        if own.any():
            keep = ~own
            receivers, j = receivers[keep], j[keep]
    senders = receivers - receivers % n + j if n else receivers
    return _assemble(worlds, n, np.inf, receivers, senders, np.ravel(x), np.ravel(y))


def from_candidates(worlds: int, n: int, radius: float, x: F64, y: F64, a: IntArray, b: IntArray) -> Neighbours:
    """The structure from candidate unordered pairs ``(a, b)`` of global rows of the same world
    (each pair at most once, ``a != b``), keeping those the exact test accepts.

    ``x``, ``y`` are every row's position. For any spatial index that proposes pairs (the benchmark
    feeds a k-d tree's through here): the index only proposes, and the dense test decides.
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
    """The structure for pairs already in order, their values computed as the dense arrays'."""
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


__all__ = ["DENSE_UP_TO", "Neighbours", "find_neighbours", "from_candidates", "from_mask"]
