"""Who heard whom, as pairs: :class:`Neighbours`, the one representation of a world's neighbours,
the near pairs the proximity sensor and the motion governor read (:class:`NearPairs`), and the
few formulas every per-pair value is measured with (:func:`ahead_of`, :func:`left_of`).

:class:`Neighbours` holds the ordered pairs (receiver, sender) within a radius, for every world of a
batch, laid out as compressed sparse rows; memory and time grow with the pairs in range, never with
robots squared:

* receivers are global rows (``row = world * n + i``), as everywhere in the batch;
* ``indptr[row] : indptr[row + 1]`` are the pairs of receiver ``row``, its senders ascending;
* each pair carries the offset ``dx``, ``dy`` (sender minus receiver, world frame) and the distance.

This module sits below the neighbourhood API (:mod:`swarmbt.neighbourhood`) and the world
(:mod:`swarmbt.world`), which both use the structure: the world finds the pairs
(:func:`swarmbt.world.neighbours.find_neighbours`) and the radio narrows them to the links heard;
the nodes read them through the neighbourhood API. It imports nothing of either.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

IntArray = NDArray[np.intp]
F64 = NDArray[np.float64]

def ahead_of(
    c: NDArray[np.float64], s: NDArray[np.float64], dx: NDArray[np.float64], dy: NDArray[np.float64]
) -> NDArray[np.float64]:
    """How far the offset (dx, dy) lies ahead of a robot heading (c, s) = (cos, sin): ``c·dx + s·dy``.

    The one formula for a sender's forward coordinate in its receiver's frame, for every pair of
    :class:`Neighbours` (the second product is added into the first in
    place).
    """
    out = np.multiply(c, dx)
    out += np.multiply(s, dy)
    return out


def left_of(
    c: NDArray[np.float64], s: NDArray[np.float64], dx: NDArray[np.float64], dy: NDArray[np.float64]
) -> NDArray[np.float64]:
    """How far the offset (dx, dy) lies to the left of a robot heading (c, s): ``c·dy − s·dx``."""
    out = np.multiply(c, dy)
    out -= np.multiply(s, dx)
    return out


@dataclass(frozen=True)
class NearPairs:
    """The ordered pairs (world, i, j) of robots closer than ``near_range`` (self excluded), in C
    order (worlds, then receivers, then senders ascending), with the distance and the world-frame
    offset of each: what the proximity sensor and the motion governor look at.

    Built by :meth:`Neighbours.near_pairs` (``dx = x[j] - x[i]``,
    ``dist = sqrt(dx * dx + dy * dy)``).
    """

    near_range: float
    w: NDArray[np.intp]
    i: NDArray[np.intp]
    j: NDArray[np.intp]
    dist: NDArray[np.float64]
    dx: NDArray[np.float64]
    dy: NDArray[np.float64]

    def __len__(self) -> int:
        return len(self.w)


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
        of ``rows`` values): ``c * dx + s * dy`` and ``c * dy - s * dx`` (:func:`ahead_of`,
        :func:`left_of`), ``c``, ``s`` the receiver's.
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


__all__ = ["F64", "IntArray", "NearPairs", "Neighbours", "ahead_of", "left_of"]
