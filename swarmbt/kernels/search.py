"""The neighbour search: every ordered pair of robots of the same world within a radius.

The output is :func:`swarmbt.world.neighbours.find_neighbours`' to the bit: ``(indptr, receivers,
senders, dx, dy, dist)``, receivers (global rows, ``row = world * n + i``) ascending and each
receiver's senders ascending; ``dx = x[sender] − x[receiver]`` (``dy`` alike), ``dist =
sqrt(dx·dx + dy·dy)``; a pair is kept when ``dx·dx + dy·dy <= _sqrt_at_most(radius)``, which is
``dist <= radius`` exactly. A robot is never its own neighbour, and robots at a non-finite position
have none. The radius must be finite.

The reference is the plain all-pairs test, world by world. The compiled twin sorts each world's
robots into a uniform grid of square cells (a counting sort: robots ascending within a cell), at
least a little wider than the radius and no more than about sqrt(robots) to a side, so there are
about as many cells as robots whatever the radius. Each unordered pair of robots in the same or
adjacent cells is tested once (a robot against the rest of its own cell, the cell to its right
and the three cells above: two runs of the cell order), the squared distance being the same
either way round; the pairs kept are then handed out to their receivers by ascending sender (a
counting sort through each robot's neighbours), so every receiver's senders come out ascending
without a sort. The exact test above decides, so the grid only proposes candidates (with a margin for the rounding of
cell coordinates) and the result does not depend on it.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt.kernels._compile import choose, compiled


def _sqrt_at_most(r: float) -> float:
    """The largest float ``t`` with ``sqrt(t) <= r``: then ``sqrt(d2) <= r`` exactly when ``d2 <= t``.

    IEEE square roots are correctly rounded and so monotone, which makes the comparison on squares
    give the same answer, bit for bit, as the comparison on distances, without the square roots.
    """
    t = np.float64(r) * np.float64(r)
    if not np.isfinite(t):
        return float(t)
    while (up := np.nextafter(t, np.inf)) != t and np.sqrt(up) <= r:
        t = up
    while t > 0 and np.sqrt(t) > r:
        t = np.nextafter(t, -np.inf)
    return float(t)


F64 = NDArray[np.float64]
IntArray = NDArray[np.intp]
Pairs = tuple[IntArray, IntArray, IntArray, F64, F64, F64]

CELL_MARGIN = 1.0 + 2.0**-20
"""Cells are this much wider than the radius, so rounding cannot put a pair two cells apart."""


MIN_CELL = 2.0**-500
"""Cells are never narrower than this. Coordinate differences below about 2**-537 square to a
subnormal or to zero, whose rounding (up to 2**-1075) can let a pair pass the exact test though it
is farther apart than the radius, or at any radius, 0 included, when the squares underflow to 0
(a hypothesis case: radius 0, robots 2.4e-257 apart): cells at least this wide still put every
such pair in the same or adjacent cells."""


def _positions(pos: ArrayLike, radius: float) -> tuple[F64, float]:
    p = np.asarray(pos, dtype=np.float64)
    if p.ndim != 3 or p.shape[2] != 2:
        raise ValueError(f"positions must be (worlds, n, 2), got shape {p.shape}")
    r = float(radius)
    if not (r >= 0 and np.isfinite(r)):
        raise ValueError(f"radius must be finite and at least 0, got {radius}")
    return p, r


def neighbour_pairs_reference(pos: ArrayLike, radius: float) -> Pairs:
    """The pairs within ``radius`` by testing every pair of every world, (n, n) at a time."""
    p, r = _positions(pos, radius)
    worlds, n, _ = p.shape
    limit = _sqrt_at_most(r)
    receivers, senders = [np.zeros(0, dtype=np.intp)], [np.zeros(0, dtype=np.intp)]
    for w in range(worlds):
        x, y = p[w, :, 0], p[w, :, 1]
        with np.errstate(invalid="ignore", over="ignore"):
            dx = x[None, :] - x[:, None]  # [i, j]: sender j less receiver i
            dy = y[None, :] - y[:, None]
            d2 = dx * dx + dy * dy
        ok = np.isfinite(x) & np.isfinite(y)
        keep = (d2 <= limit) & ok[:, None] & ok[None, :]
        np.fill_diagonal(keep, False)
        i, j = np.nonzero(keep)  # receivers ascending, then senders
        receivers.append(w * n + i)
        senders.append(w * n + j)
    rec = np.concatenate(receivers).astype(np.intp)
    sen = np.concatenate(senders).astype(np.intp)
    x, y = p[:, :, 0].reshape(-1), p[:, :, 1].reshape(-1)
    dx = x.take(sen) - x.take(rec)
    dy = y.take(sen) - y.take(rec)
    dist = np.sqrt(dx * dx + dy * dy)
    indptr = np.zeros(worlds * n + 1, dtype=np.intp)
    np.cumsum(np.bincount(rec, minlength=worlds * n), out=indptr[1:])
    return indptr, rec, sen, dx, dy, dist


@compiled
def _grow(a: IntArray, size: int) -> IntArray:
    out = np.empty(max(2 * len(a), size), dtype=np.intp)
    for k in range(len(a)):
        out[k] = a[k]
    return out


@compiled
def _search(x: F64, y: F64, worlds: int, n: int, radius: float, limit: float) -> Pairs:
    rows = worlds * n
    indptr = np.zeros(rows + 1, dtype=np.intp)
    senders = np.empty(max(16, 8 * rows), dtype=np.intp)
    found = 0
    cell_of = np.empty(n, dtype=np.intp)
    by_cell = np.empty(n, dtype=np.intp)  # world ids sorted by cell, ascending within a cell
    cell_x = np.empty(n)  # their positions, in that order (the candidates are read in runs)
    cell_y = np.empty(n)
    pair_a = np.empty(max(16, 4 * n), dtype=np.intp)  # a world's unordered pairs (world ids), grown
    pair_b = np.empty(max(16, 4 * n), dtype=np.intp)
    adjacent = np.empty(max(16, 8 * n), dtype=np.intp)  # each robot's neighbours, any order
    start = np.empty(n + 1, dtype=np.intp)
    slot = np.empty(n, dtype=np.intp)
    for w in range(worlds):
        base = w * n
        m = 0
        x0 = math.inf
        y0 = math.inf
        x1 = -math.inf
        y1 = -math.inf
        for i in range(n):
            xi = x[base + i]
            yi = y[base + i]
            if math.isfinite(xi) and math.isfinite(yi):
                m += 1
                x0 = min(x0, xi)
                x1 = max(x1, xi)
                y0 = min(y0, yi)
                y1 = max(y1, yi)
        if m < 2:
            for i in range(n):
                indptr[base + i + 1] = found
            continue
        # about one robot a cell where the radius allows it: cells per axis at most ~sqrt(m)
        side = math.ceil(math.sqrt(float(m)))
        extent = max(x1 - x0, y1 - y0)
        cell = max(radius * CELL_MARGIN, max(extent / side, MIN_CELL))
        nx = 1
        ny = 1
        if math.isfinite(cell):
            nx = math.floor((x1 - x0) / cell) + 1
            ny = math.floor((y1 - y0) / cell) + 1
        wide = nx + 2  # an empty column each side and an empty row below and above
        counts = np.zeros(wide * (ny + 2) + 1, dtype=np.intp)
        for i in range(n):
            xi = x[base + i]
            yi = y[base + i]
            if math.isfinite(xi) and math.isfinite(yi):
                cx = 1
                cy = 1
                if math.isfinite(cell):
                    cx = min(math.floor((xi - x0) / cell), nx - 1) + 1
                    cy = min(math.floor((yi - y0) / cell), ny - 1) + 1
                key = cy * wide + cx
                cell_of[i] = key
                counts[key + 1] += 1
            else:
                cell_of[i] = -1
        for k in range(1, len(counts)):
            counts[k] += counts[k - 1]  # counts[key]: where cell key starts in by_cell
        fill = np.empty(len(counts) - 1, dtype=np.intp)
        for k in range(len(fill)):
            fill[k] = counts[k]
        for i in range(n):
            if cell_of[i] >= 0:
                at = fill[cell_of[i]]
                by_cell[at] = i
                cell_x[at] = x[base + i]
                cell_y[at] = y[base + i]
                fill[cell_of[i]] += 1
        # each unordered pair tested once: a robot against the rest of its own cell and the cell
        # to its right (one run of by_cell), then the three cells of the row above (another)
        half = 0
        for at in range(m):
            i = by_cell[at]
            own = cell_of[i]
            xi = cell_x[at]
            yi = cell_y[at]
            for run in range(2):
                lo = at + 1 if run == 0 else counts[own + wide - 1]
                hi = counts[own + 2] if run == 0 else counts[own + wide + 2]
                for bt in range(lo, hi):
                    dx = cell_x[bt] - xi  # the same square either way round: the test is symmetric
                    dy = cell_y[bt] - yi
                    if dx * dx + dy * dy <= limit:
                        if half == len(pair_a):
                            pair_a = _grow(pair_a, half + 1)
                            pair_b = _grow(pair_b, half + 1)
                        pair_a[half] = i
                        pair_b[half] = by_cell[bt]
                        half += 1
        # every robot's neighbours in any order (adjacency), then handed out by ascending
        # neighbour: each receiver's senders come out ascending, with no sort
        for i in range(n + 1):
            start[i] = 0
        for q in range(half):
            start[pair_a[q] + 1] += 1
            start[pair_b[q] + 1] += 1
        for i in range(n):
            start[i + 1] += start[i]
            indptr[base + i + 1] = found + start[i + 1]
        if 2 * half > len(adjacent):
            adjacent = _grow(adjacent, 2 * half)
        for i in range(n):
            slot[i] = start[i]
        for q in range(half):
            a = pair_a[q]
            b = pair_b[q]
            adjacent[slot[a]] = b
            slot[a] += 1
            adjacent[slot[b]] = a
            slot[b] += 1
        if found + 2 * half > len(senders):
            senders = _grow(senders, found + 2 * half)
        for i in range(n):
            slot[i] = found + start[i]
        for j in range(n):
            for q in range(start[j], start[j + 1]):
                i = adjacent[q]
                senders[slot[i]] = base + j
                slot[i] += 1
        found += 2 * half
    senders = _grow(senders, found)[:found]
    receivers = np.empty(found, dtype=np.intp)
    dx_out = np.empty(found)
    dy_out = np.empty(found)
    dist = np.empty(found)
    for row in range(rows):
        for p in range(indptr[row], indptr[row + 1]):
            receivers[p] = row
            dx = x[senders[p]] - x[row]
            dy = y[senders[p]] - y[row]
            dx_out[p] = dx
            dy_out[p] = dy
            dist[p] = math.sqrt(dx * dx + dy * dy)
    return indptr, receivers, senders, dx_out, dy_out, dist


def _neighbour_pairs_compiled(pos: ArrayLike, radius: float) -> Pairs:
    p, r = _positions(pos, radius)
    worlds, n, _ = p.shape
    x = np.ascontiguousarray(p[:, :, 0]).reshape(-1)
    y = np.ascontiguousarray(p[:, :, 1]).reshape(-1)
    pairs: Pairs = _search(x, y, worlds, n, r, _sqrt_at_most(r))
    return pairs


neighbour_pairs = choose(neighbour_pairs_reference, _neighbour_pairs_compiled)
"""``neighbour_pairs(pos, radius) -> (indptr, receivers, senders, dx, dy, dist)`` for ``pos``
(worlds, n, 2): :func:`swarmbt.world.neighbours.find_neighbours`' pairs and values, bit for bit."""

__all__ = ["CELL_MARGIN", "MIN_CELL", "neighbour_pairs", "neighbour_pairs_reference"]
