"""The relative-neighbourhood test of ``line_spring``: the links that no nearer robot blocks.

A robot keeps its link to a heard neighbour j unless some *blocker* k it hears is nearer than j
both to the robot and to j::

    ranges[k] < ranges[j]  and  hypot(rel_x[j] - rel_x[k], rel_y[j] - rel_y[k]) < ranges[j]

That test, in float64 with ``hypot`` the square root of the sum of squares
(:func:`swarmbt.pmath.hypot`: libm's own ``hypot`` is not the same to the bit on every machine),
for every (j, k) pair of a row, defines the result. Every path below returns
exactly that result, bit for bit: the two executors tick a row alone or all rows at once, and they
must agree on every link of the sweeper's line.

The node reads what a robot heard as a list of pairs (:class:`swarmbt.neighbourhood.Heard`), and
:func:`relative_heard` is its entry point. It lays the pairs out as (rows, columns) matrices, one
row per robot, and runs the matrix paths below: for worlds of up to ``DENSE_UP_TO`` robots one
column per sender of the world (the dense radio's own matrices), for larger worlds a robot's pairs
side by side (*padded rows*, as wide as the most pairs a robot heard). Where padded rows would be
mostly padding it runs :func:`relative_pairs`, the same search over the pairs, in time
proportional to them.

Which matrix path runs depends on the size:

* **A few rows** (a world of a handful of robots, or one robot ticked alone by the py_trees
  executor): every (j, k) pair at once, :func:`_all_pairs`.
* **Many rows** (the batched executor): a search over each row's blockers from the nearest out,
  :func:`_search_float32`. A link leaves the search once blocked, or once the next blocker is no
  nearer than it; a row leaves once none of its links is still in question. The nearest one or
  two blockers settle almost every link, so the search costs a few passes over the (n, rows)
  arrays instead of the n passes of every pair. Those passes are limited by memory traffic, so
  they run in float32, which halves it; float32 decides a link only where its rounding error,
  bounded below, cannot change the answer, and float64 decides the rest (a few links a call).
* **Inputs float32 cannot vouch for**: a link or blocker whose range is zero or outside
  [1e-15, 1e15], or whose offset is longer than its range, and negative ranges: every pair, a
  block of rows at a time, :func:`_every_pair_by_blocks`. The radio's inputs never are.

Why the float32 test is exact where it decides. Every link and blocker has x² + y² <= r²·(1 + 2e-6)
(checked), so for a blocker k nearer than a link j all four coordinates are at most
M = r_j·(1 + 1e-6). With u = 2**-24, float32's unit roundoff, rounding the inputs, the
differences, the squares and the sum moves the squared distance by at most 48·u·M² (< 3e-6·r_j²),
and dividing by the float32 squared range adds a few u more. A link is declared blocked only where
that ratio is below 1 - 2e-5, and not blocked by k only where it is above 1 + 2e-5, so the float64
hypot test agrees; in between, float64 decides. Range comparisons need no band: rounding to float32
keeps order, so ``float32(a) < float32(b)`` implies ``a < b``; float32 ties go to float64 too.
(If k is not nearer than j it cannot block j, and float32 never says it does.)
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath
from swarmbt.neighbourhood import Heard
from swarmbt.world.neighbours import DENSE_UP_TO

from ._util import scratch

_ALL_PAIRS = 16384  # up to this many (row, j, k) triples, one pass over every pair costs less
_ALL_PAIRS_BLOCK = 1 << 20  # (row, j, k) triples per block when float32 declines

# every-pair path: squared distances decide outside a relative 1e-9 band
_SQUARED_LOW, _SQUARED_HIGH = 1.0 - 1e-9, 1.0 + 1e-9
_SQUARED_SAFE = (1e-290, 1e290)  # squared ranges far from underflow and overflow

# float32 search
_BELOW, _ABOVE = np.float32(1 - 2e-5), np.float32(1 + 2e-5)  # undecided band around the squared range
_INV_SQUARES = (np.float32(1e-30), np.float32(1e30))  # 1 / range² for ranges in [1e-15, 1e15]
_CONSISTENT = np.float32(1 + 2e-6)  # (x² + y²) / range² may exceed 1 by this much (rounding)
_SETTLE_CELLS = 4096  # when (links in question) × n is down to this, settle them all at once
_KEY_BITS_MAX = 16  # sender indices packed into the low bits of a float32 range (n <= 65536)
_UNBLOCKER = np.int32(0x7F800000)  # ORed into the key of a cell that cannot block: all exponent
# bits set, so the key reads as inf or NaN, above every finite range, and never makes a link live
_TRIED = np.int32(0x7FFFFFFF)  # key of a blocker already tried: NaN read as a float32, above all


def relative_links(
    mask: NDArray[np.bool_],
    blockers: NDArray[np.bool_],
    ranges: NDArray[np.float64],
    rel_x: NDArray[np.float64],
    rel_y: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """``mask`` without the links to neighbours j that some ``blockers`` neighbour k blocks.

    All arrays are (rows, n): for each row, which of the n senders are links (``mask``) and which
    may block (``blockers``), and each sender's range and offset in the row's frame. The result is
    the module's definition, row by row; which path computes it changes only the time taken (and,
    for the float32 search, the memory layout: a (rows, n) view of a sender-by-sender array, which
    is how :func:`relative_heard` reads it back quickest).
    """
    m, n = mask.shape
    if m == 0 or n == 0:
        return mask.copy()
    b = np.asarray(blockers, dtype=np.bool_)
    if m * n * n <= _ALL_PAIRS:
        return _all_pairs(mask, b, ranges, rel_x, rel_y)
    out = _search_float32(mask, b, ranges, rel_x, rel_y)
    if out is None:
        out = _every_pair_by_blocks(mask, b, ranges, rel_x, rel_y)
    return out


# -- many rows, float32 ------------------------------------------------------------------------------


def _search_float32(
    mask: NDArray[np.bool_],
    blockers: NDArray[np.bool_],
    ranges: NDArray[np.float64],
    rel_x: NDArray[np.float64],
    rel_y: NDArray[np.float64],
) -> NDArray[np.bool_] | None:
    """The search over blockers in float32 (module docstring); ``None`` where float32 cannot hold
    the inputs.

    Work arrays are (n, rows), so that per-row values broadcast and reduce along contiguous memory,
    and they are reused from call to call (fresh arrays this size cost their page faults). The
    next blocker of each row is the minimum of a key: the blocker's float32 range with its low bits
    replaced by its index, so one integer minimum finds both. The key orders blockers only roughly
    (ranges within a few float32 steps tie), which is safe: a link stays in question while its
    range is not below the key's range, and the key's range is never above the blocker's. The last
    few links in question are settled by :func:`_settle`, all their blockers at once.
    """
    m, n = mask.shape
    bits = max(1, (n - 1).bit_length())
    if bits > _KEY_BITS_MAX:
        return None
    low = np.int32((1 << bits) - 1)
    todo = first = np.array(mask.T, dtype=np.bool_, order="C")  # a copy: ``first`` becomes the result
    can_block = np.ascontiguousarray(blockers.T)
    x, y, r, inv, d, e = scratch((n, m), 6, "relative32", np.float32)
    key = scratch((n, m), 1, "relative32_key", np.int32)[0]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # caught by the check
        np.copyto(x, rel_x.T, casting="same_kind")
        np.copyto(y, rel_y.T, casting="same_kind")
        np.copyto(r, ranges.T, casting="same_kind")
        np.multiply(r, r, out=inv)
        np.reciprocal(inv, out=inv)  # 1 / range², by which squared distances are compared
        if not _fits_float32(todo | can_block, inv, x, y, d, e):
            return None
    np.bitwise_and(r.view(np.int32), ~low, out=key)
    key |= np.arange(n, dtype=np.int32)[:, None]
    key |= np.logical_not(can_block).view(np.uint8) * _UNBLOCKER

    blocked = np.zeros((n, m), dtype=bool)
    cols: NDArray[np.intp] | None = None  # rows still searched (None: all)
    pick = np.arange(m)
    high = ~low
    for step in range(n):
        nearest = np.minimum.reduce(key, axis=0)
        if step == 0 and (nearest < 0).any():
            return None  # a negative range: float32 keys would not order it
        floor = (nearest & high).view(np.float32)
        live = todo & (r >= floor)  # links the blockers not yet tried may still be nearer than
        count = np.count_nonzero(live)
        if count * n <= _SETTLE_CELLS:
            if count:
                where = np.flatnonzero(live)
                senders, at = np.divmod(where, live.shape[1])
                rows = pick[at] if cols is None else cols[at]
                hits = _settle(rows, senders, blockers, ranges, rel_x, rel_y)
                blocked[senders[hits], rows[hits]] = True
            break
        alive = live.any(axis=0)
        left = np.count_nonzero(alive)
        if 4 * left < len(alive):  # drop the settled rows, once three in four are (sooner costs more)
            keep = np.flatnonzero(alive)
            cols = keep if cols is None else cols[keep]
            live, nearest = live.take(keep, axis=1), nearest[keep]
            # take, not [:, keep]: that would give Fortran-ordered arrays, slow against the rest
            key, r, inv, x, y = (a.take(keep, axis=1) for a in (key, r, inv, x, y))
            pick = np.arange(left)
        w = len(pick)
        k = nearest & low
        at = k * w + pick  # the blocker's cell, in the flat (n, w) arrays
        key.put(at, _TRIED)
        xk, yk, rk = x.take(at), y.take(at), r.take(at)
        dist2, dy2 = d.reshape(-1)[: n * w].reshape(n, w), e.reshape(-1)[: n * w].reshape(n, w)
        np.subtract(x, xk, out=dist2)
        dist2 *= dist2
        np.subtract(y, yk, out=dy2)
        dy2 *= dy2
        dist2 += dy2
        with np.errstate(invalid="ignore"):  # 0 / 0 at a zero range: NaN, never below the band
            dist2 *= inv  # the squared distance over the squared range
        hit = live & (dist2 < _BELOW)
        hit &= r > rk  # surely nearer (a blocker's own link never is); float32 ties go to float64
        unsure = live & (dist2 <= _ABOVE)
        unsure ^= hit
        unsure.put(at, False)  # a blocker does not block its own link
        if unsure.any():
            hit |= _decide(unsure, k, pick if cols is None else cols, ranges, rel_x, rel_y)
        if cols is None:
            blocked |= hit
        else:  # few hits by now: mark them one by one
            senders, at = np.divmod(np.flatnonzero(hit), w)
            blocked[senders, cols[at]] = True
        todo = live ^ hit
    first &= ~blocked
    return first.T  # (m, n), laid out sender by sender: relative_heard reads it so


def _fits_float32(
    cells: NDArray[np.bool_],
    inv: NDArray[np.float32],
    x: NDArray[np.float32],
    y: NDArray[np.float32],
    buf: NDArray[np.float32],
    buf2: NDArray[np.float32],
) -> bool:
    """Whether float32 may decide for these ``cells``, from ``inv`` = 1 / range²: ranges in
    [1e-15, 1e15] and offsets no longer than their ranges (``x² + y² <= range²``, to within
    ``_CONSISTENT``), which bounds every rounding error by the range. A zero range, NaN or inf
    fails. ``buf`` and ``buf2`` are scratch space."""
    np.multiply(x, x, out=buf)
    np.multiply(y, y, out=buf2)
    buf += buf2
    buf *= inv  # the offset's squared length over the squared range: 1, up to rounding
    ok = buf <= _CONSISTENT
    ok &= inv <= _INV_SQUARES[1]
    ok &= inv >= _INV_SQUARES[0]
    return not (cells & ~ok).any()


def _decide(
    unsure: NDArray[np.bool_],
    k: NDArray[np.int32],
    rows: NDArray[np.intp],
    ranges: NDArray[np.float64],
    rel_x: NDArray[np.float64],
    rel_y: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """The float64 test for the (sender, column) cells float32 left ``unsure``: does blocker
    ``k[column]`` block them? ``rows[column]`` is the column's row of the original arrays."""
    cells = np.flatnonzero(unsure)
    jj, cc = np.divmod(cells, unsure.shape[1])
    row, kk = rows[cc], k[cc]
    rj = ranges[row, jj]
    near = pmath.hypot(rel_x[row, jj] - rel_x[row, kk], rel_y[row, jj] - rel_y[row, kk])
    out = np.zeros_like(unsure)
    out.put(cells[(ranges[row, kk] < rj) & (near < rj)], True)
    return out


def _settle(
    rows: NDArray[np.intp],
    senders: NDArray[np.intp],
    blockers: NDArray[np.bool_],
    ranges: NDArray[np.float64],
    rel_x: NDArray[np.float64],
    rel_y: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """Whether any blocker of its row blocks each link (``rows[i]``, ``senders[i]``): the
    definition in float64, every blocker at once -- for the few links a search leaves last, where
    one pass over (links, n) costs less than the rounds that would try their blockers one by one."""
    rj = ranges[rows, senders][:, None]
    rk = _rows(ranges, rows)
    dx = _rows(rel_x, rows) - rel_x[rows, senders][:, None]
    dy = _rows(rel_y, rows) - rel_y[rows, senders][:, None]
    with np.errstate(over="ignore", invalid="ignore"):
        nearer = _rows(blockers, rows) & (rk < rj)
        hit = _within(dx, dy, rj, rj * rj, nearer)
    return np.asarray(hit.any(axis=1), dtype=np.bool_)


def _rows(a: NDArray[Any], rows: NDArray[np.intp]) -> NDArray[Any]:
    """``a[rows]``, copied whole rows at a time (quicker than fancy indexing), or for an array
    stored column by column (a transposed view) each column's entries at ``rows``."""
    if a.flags.f_contiguous and not a.flags.c_contiguous:
        return a.T.take(rows, axis=1).T
    return a.take(rows, axis=0)


def _within(
    dx: NDArray[np.float64],
    dy: NDArray[np.float64],
    r: NDArray[np.float64],
    r2: NDArray[np.float64],
    nearer: NDArray[np.bool_],
) -> NDArray[np.bool_]:
    """Where ``nearer`` holds and ``hypot(dx, dy) < r`` (``r2`` = r², broadcast alike): squared
    distances decide outside a relative 1e-9 band around r², ``hypot`` itself inside it, so the
    answer is the ``hypot`` test's, bit for bit. The float64 core of the every-pair paths."""
    d2 = dx * dx
    d2 += dy * dy
    hit = nearer & (d2 < r2 * _SQUARED_LOW)
    unsure = nearer & (d2 <= r2 * _SQUARED_HIGH)
    unsure ^= hit
    if unsure.any():
        hit |= unsure & (pmath.hypot(dx, dy) < r)
    return hit


# -- inputs float32 cannot vouch for: every pair, a block of rows at a time ---------------------------


def _every_pair_by_blocks(
    mask: NDArray[np.bool_],
    blockers: NDArray[np.bool_],
    ranges: NDArray[np.float64],
    rel_x: NDArray[np.float64],
    rel_y: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """:func:`_all_pairs` over blocks of rows small enough that a block's (rows, n, n) arrays stay
    near ``_ALL_PAIRS_BLOCK`` cells: for the inputs float32 declines, which the radio never
    produces, so plain and exact matters more than quick."""
    m, n = mask.shape
    step = max(1, _ALL_PAIRS_BLOCK // (n * n))
    out = np.empty_like(mask, dtype=np.bool_)
    for a in range(0, m, step):
        rows = slice(a, a + step)
        out[rows] = _all_pairs(mask[rows], blockers[rows], ranges[rows], rel_x[rows], rel_y[rows])
    return out


# -- a few rows: every pair ----------------------------------------------------------------------------


def _all_pairs(
    mask: NDArray[np.bool_],
    blockers: NDArray[np.bool_],
    ranges: NDArray[np.float64],
    rel_x: NDArray[np.float64],
    rel_y: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """Every (j, k) pair at once, squared distances deciding where sure, ``hypot`` the rest."""
    with np.errstate(over="ignore", invalid="ignore"):  # squares beyond float64: caught here
        r2 = ranges * ranges
        if (mask & ~((r2 > _SQUARED_SAFE[0]) & (r2 < _SQUARED_SAFE[1]))).any():
            return _every_pair_hypot(mask, blockers, ranges, rel_x, rel_y)
        dx = rel_x[:, :, None] - rel_x[:, None, :]
        dy = rel_y[:, :, None] - rel_y[:, None, :]
        nearer = blockers[:, None, :] & (ranges[:, None, :] < ranges[:, :, None])
        hit = _within(dx, dy, ranges[:, :, None], r2[:, :, None], nearer)
    return mask & ~hit.any(axis=2)


def _every_pair_hypot(
    mask: NDArray[np.bool_],
    blockers: NDArray[np.bool_],
    ranges: NDArray[np.float64],
    rel_x: NDArray[np.float64],
    rel_y: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """The definition itself, every (j, k) pair in float64 ``hypot``: the reference the other
    paths are tested against, and the path for ranges whose squares float64 cannot hold."""
    djk = pmath.hypot(rel_x[:, :, None] - rel_x[:, None, :], rel_y[:, :, None] - rel_y[:, None, :])
    dij = ranges[:, :, None]
    blocker = blockers[:, None, :] & (ranges[:, None, :] < dij) & (djk < dij)
    return mask & ~blocker.any(axis=2)


# -- over the pairs heard --------------------------------------------------------------------------------

_SETTLE_PAIRS = 1 << 16  # (link, blocker) candidates left: from this few, test them all at once
_MATRIX_CELLS = 1 << 22  # robots × columns up to which the matrices may be laid out
_CROWD = 8  # ... and are, in a world above the crossover, when a robot hears an eighth of it or more
_PADDED = 2  # pairs laid out a robot a row while the rows' padding at most doubles the cells
_WIDTH_STEP = 8  # ... the rows this many columns wider at a time (fewer fresh scratch arrays)
_KEPT_CELLS = 1 << 18  # from this many cells the matrices' buffers are kept from call to call

Layout = Literal["auto", "radio", "padded", "senders", "pairs"]


def relative_heard(
    heard: Heard, links: NDArray[np.bool_], blockers: NDArray[np.bool_], *, layout: Layout = "auto"
) -> NDArray[np.bool_]:
    """Per pair of ``heard``, whether it is one of ``links`` that no ``blockers`` pair of the same
    robot blocks (the module's definition).

    The pairs are laid out as the (robots, columns) matrices of :func:`relative_links`, whose
    float32 search runs on them; the test never asks which sender a column is, only for its range
    and offset, so any layout that keeps a robot's pairs in its own row gives the same answer.
    ``layout`` chooses one (the tests compare them); ``"auto"`` takes

    * ``"radio"``, the radio's own matrices, one column per sender of the world, where it holds
      them (worlds of up to ``DENSE_UP_TO`` robots) and the world is that small or crowded (a robot
      hears an eighth of its world or more): no laying out;
    * else ``"padded"``, a robot's pairs side by side, column ``c`` its ``c``-th pair, the rows as
      wide as the most pairs a robot heard: about as many cells as pairs while robots hear alike
      many, as in a large world. Measured 4 times quicker than ``"pairs"`` in the 10,000-robot
      start cluster (16 against 68 ms) and 2.3 times at 1,000 robots;
    * where the rows would be more than half padding (a few robots hear many more than the rest),
      ``"senders"``, one column per sender of the world, as the radio's, if the world is small or
      crowded as above;
    * else ``"pairs"``, :func:`relative_pairs`: the same search over the pairs, in time
      proportional to them.

    The matrices are never laid out beyond ``_MATRIX_CELLS`` cells.
    """
    n = heard.hood.links.n
    m = len(heard.rows)
    pairs = len(heard)
    if not pairs:
        return np.zeros(0, dtype=np.bool_)
    if layout == "auto":
        small = m * n <= _MATRIX_CELLS and (n <= DENSE_UP_TO or m * n <= _CROWD * pairs)
        if heard.hood.matrices is not None and small:
            layout = "radio"
        elif m * _width(heard) <= min(_MATRIX_CELLS, _PADDED * pairs):
            layout = "padded"
        else:
            layout = "senders" if small else "pairs"
    if layout == "pairs":
        return relative_pairs(heard.receiver, heard.range, heard.rel_x, heard.rel_y, links, blockers)
    if layout == "padded":
        width = _width(heard)
        slot = np.arange(pairs) - np.repeat(heard.indptr[:-1], np.diff(heard.indptr))
        slot *= m
        slot += heard.receiver
        return _laid_out(slot, (m, width), links, blockers, None, heard, by_column=True)
    floats = None
    if layout == "radio":
        if heard.hood.matrices is None:
            raise ValueError("this radio holds no matrices")
        whole = heard.hood.matrices()
        every = heard.rows is heard.hood.of().rows  # the view of every row
        floats = list(whole) if every else [values.take(heard.rows, axis=0) for values in whole]
    elif layout != "senders":
        raise ValueError(f"unknown layout {layout!r} (auto, radio, padded, senders, pairs)")
    return _laid_out(heard.receiver * n + heard.sender_id, (m, n), links, blockers, floats, heard)


def _width(heard: Heard) -> int:
    """Columns of the padded rows: the most pairs a robot heard, rounded up to ``_WIDTH_STEP``."""
    width = int(np.diff(heard.indptr).max(initial=0))
    return width + -width % _WIDTH_STEP


def _laid_out(
    cell: NDArray[np.intp],
    shape: tuple[int, int],
    links: NDArray[np.bool_],
    blockers: NDArray[np.bool_],
    floats: list[NDArray[np.float64]] | None,
    heard: Heard,
    *,
    by_column: bool = False,
) -> NDArray[np.bool_]:
    """:func:`relative_links` on ``shape`` (rows, columns) matrices holding pair ``p`` at flat
    cell ``cell[p]`` (each receiver's pairs in its own row), read back per pair. ``floats`` are the
    range, rel_x and rel_y matrices when the radio already holds them; else they are laid out from
    the pairs, and with ``by_column`` stored column by column (``cell`` counts down the columns),
    the layout the float32 search works in, so that it need not transpose them."""
    m, width = shape
    store = (width, m) if by_column else shape
    # the cells no pair fills are never links nor blockers, so whatever values they hold are never
    # read; large matrices are kept from call to call (fresh ones that size cost their page faults),
    # small ones made afresh (the batched executor's row sets change size from tick to tick)
    reuse = m * width >= _KEPT_CELLS
    if reuse:
        grids: list[NDArray[np.bool_]] = scratch(store, 2, "relative_heard_links", np.bool_)
        for grid in grids:
            grid.fill(False)
    else:
        grids = [np.zeros(store, dtype=np.bool_) for _ in range(2)]
    for grid, mask in zip(grids, (links, blockers), strict=True):
        grid.reshape(-1)[cell.compress(mask)] = True
    if floats is None:
        floats = scratch(store, 3, "relative_heard_values") if reuse else [np.empty(store) for _ in range(3)]
        for values, per_pair in zip(floats, (heard.range, heard.rel_x, heard.rel_y), strict=True):
            values.fill(0.0)
            values.reshape(-1).put(cell, per_pair)
    if by_column:
        grids, floats = [a.T for a in grids], [a.T for a in floats]
    kept = relative_links(grids[0], grids[1], floats[0], floats[1], floats[2])
    if kept.T.flags.c_contiguous:  # stored column by column (the float32 search's result)
        if by_column:
            return kept.T.reshape(-1).take(cell)
        row, column = np.divmod(cell, width)
        return kept.T.reshape(-1).take(column * m + row)
    if by_column:
        row, column = np.divmod(cell, m)
        cell = column * width + row
    return np.ascontiguousarray(kept).reshape(-1).take(cell)


def relative_pairs(
    receiver: NDArray[np.intp],
    ranges: NDArray[np.float64],
    rel_x: NDArray[np.float64],
    rel_y: NDArray[np.float64],
    links: NDArray[np.bool_],
    blockers: NDArray[np.bool_],
) -> NDArray[np.bool_]:
    """``links`` without the links that some ``blockers`` pair of the same receiver blocks: the
    module's definition, over a list of pairs instead of (rows, n) matrices.

    Every argument has one entry per pair, pairs grouped by ``receiver`` (ascending). A row's
    blockers are sorted by range, and a link's candidates are its row's blockers up to the last
    that may be nearer than it; then round ``t`` tries each link still in question against its
    ``t``-th candidate, the nearest first: the link is blocked if that candidate blocks it, and
    stands once its candidates are spent. The nearest one or two blockers settle almost every long
    link and short links have few candidates, so a few rounds over ever fewer links do it; once
    few (link, candidate) pairs are left they are tested all at once. Each test is the definition
    in float64 (:func:`_blocks`), so the answer does not depend on the order of tests.

    The sort is of one integer key a pair, packing (receiver, range, place), which NumPy sorts
    several times quicker than an ``argsort`` finds the same order; links and blockers are read
    off the sorted pairs. The range part is a coarse one (the float32 range's top 23 bits:
    rounding keeps order but makes ties), so a link's candidates run to the end of the pairs of its
    own receiver and coarse range, and include blockers no nearer than it, which the test itself
    tells apart.
    """
    out = np.asarray(links, dtype=np.bool_).copy()
    blockers = np.asarray(blockers, dtype=np.bool_)
    if not out.any() or not blockers.any():
        return out
    pairs = len(receiver)
    rows = int(receiver[-1]) + 1
    count = np.bincount(receiver, minlength=rows)
    used = out | blockers
    if count.max() >= 1 << _COLUMN_BITS or rows >= 1 << _ROW_BITS or not (ranges.compress(used) >= 0).all():
        link, b = np.flatnonzero(out), np.flatnonzero(blockers)  # beyond the packing: every pair
        return _every_blocker(out, link, b, receiver, ranges, rel_x, rel_y)
    # every pair sorted once by (receiver, coarse range); links and blockers are read off in that
    # order. A key packs receiver, coarse range and the pair's place among its receiver's pairs
    start = np.cumsum(count) - count
    key = (receiver.astype(np.int64) << (_RANGE_BITS + _COLUMN_BITS)) | (_coarse(ranges) << _COLUMN_BITS)
    key |= np.arange(pairs) - start.take(receiver)
    key.sort()
    order = start.take(key >> (_RANGE_BITS + _COLUMN_BITS)) + (key & ((1 << _COLUMN_BITS) - 1))
    xyr = np.stack([rel_x.take(order), rel_y.take(order), ranges.take(order)], axis=1)
    is_blocker = blockers.take(order)
    bxyr = xyr.compress(is_blocker, axis=0)
    bcount = np.bincount(key.compress(is_blocker) >> (_RANGE_BITS + _COLUMN_BITS), minlength=rows)
    bstart = np.cumsum(bcount) - bcount
    # the links in question: a link can be blocked only by the blockers of its row up to the last
    # whose coarse range is not above its own (its candidates): the blockers up to the end of its
    # run of equal (receiver, coarse range) keys
    group = key >> _COLUMN_BITS
    new_run = np.empty(pairs, dtype=np.bool_)
    new_run[0] = True
    np.not_equal(group[1:], group[:-1], out=new_run[1:])
    run_end = np.append(np.flatnonzero(new_run[1:]), pairs - 1)  # each run's last sorted position
    run = np.cumsum(new_run) - 1
    upto = np.cumsum(is_blocker).take(run_end.take(run))  # blockers sorted at or before it
    is_link = out.take(order)
    sel = np.flatnonzero(is_link)
    first = bstart.take(group.take(sel) >> _RANGE_BITS)
    left = upto.take(sel) - first
    some = np.flatnonzero(left > 0)  # links with no candidate stand
    sel, first, left = sel.take(some), first.take(some), left.take(some)
    where = order.take(sel)  # each link's place among the pairs
    lxyr = xyr.take(sel, axis=0)
    blocked = np.zeros(pairs, dtype=np.bool_)
    t = 0
    while len(where):
        rest = left - t  # blockers not yet tried
        total = int(rest.sum())
        if total <= _SETTLE_PAIRS:
            owner = np.repeat(np.arange(len(where)), rest)
            k = np.arange(total) + np.repeat(first + t - (np.cumsum(rest) - rest), rest)
            hit = _blocks(lxyr.take(owner, axis=0), bxyr.take(k, axis=0))
            blocked[where.take(owner.compress(hit))] = True
            break
        k = first + t
        hit = _blocks(lxyr, bxyr.take(k, axis=0))
        blocked[where.compress(hit)] = True
        more = rest > 1  # candidates left
        more &= ~hit
        t += 1
        sel = np.flatnonzero(more)
        where, first, left, lxyr = where.take(sel), first.take(sel), left.take(sel), lxyr.take(sel, axis=0)
    out &= ~blocked
    return out


_COLUMN_BITS = 16  # a blocker's place among its row's: rows hear fewer than 65,536 senders
_RANGE_BITS = 23  # the coarse range: the float32 bits of a range >= 0, less the lowest 8
_ROW_BITS = 63 - _RANGE_BITS - _COLUMN_BITS


def _coarse(r: NDArray[np.float64]) -> NDArray[np.int64]:
    """Ranges (>= 0) as integers in the same order, ties allowed: float32 bits without the lowest 8.
    (Negative ranges, which only pairs that are neither links nor blockers may have, come last.)"""
    with np.errstate(over="ignore", invalid="ignore"):  # beyond float32: inf, still in order
        bits = (r.astype(np.float32).view(np.uint32) >> 8).astype(np.int64)
    return np.minimum(bits, (1 << _RANGE_BITS) - 1, out=bits)


def _every_blocker(
    out: NDArray[np.bool_],
    link: NDArray[np.intp],
    b: NDArray[np.intp],
    receiver: NDArray[np.intp],
    ranges: NDArray[np.float64],
    rel_x: NDArray[np.float64],
    rel_y: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """:func:`relative_pairs` for inputs the sort cannot order (NaN or negative ranges, which no
    radio produces): every (link, blocker) pair of a receiver tested, the definition itself."""
    rows = int(receiver[-1]) + 1
    count = np.bincount(receiver.take(b), minlength=rows)
    start = np.cumsum(count) - count
    lrow = receiver.take(link)
    rest = count.take(lrow)
    owner = np.repeat(np.arange(len(link)), rest)
    k = b.take(np.arange(int(rest.sum())) + np.repeat(start.take(lrow) - (np.cumsum(rest) - rest), rest))
    j = link.take(owner)
    r = ranges.take(j)
    with np.errstate(invalid="ignore"):
        near = pmath.hypot(rel_x.take(j) - rel_x.take(k), rel_y.take(j) - rel_y.take(k))
        hit = (ranges.take(k) < r) & (near < r)
    out[link[np.unique(owner[hit])]] = False
    return out


def _blocks(link: NDArray[np.float64], blocker: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Whether each blocker blocks the link beside it, both given as rows (x, y, range): the
    definition itself, the blocker nearer to the robot and ``hypot`` of their offset below the
    link's range. (Here one ``hypot`` a test is no dearer than the squared-distance band of the
    matrix paths: the rounds test a link against one blocker at a time.)"""
    lr = link[:, 2]
    hit = blocker[:, 2] < lr
    with np.errstate(invalid="ignore"):
        hit &= pmath.hypot(link[:, 0] - blocker[:, 0], link[:, 1] - blocker[:, 1]) < lr
    return hit
