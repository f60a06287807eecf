"""Which radio links an occluder blocks: the exact test, and the grid index's walk per link.

:mod:`swarmbt.world.occlusion` states the rules (what an occluder is, when a line is blocked, why
the filters are safe); this module holds the arithmetic, twice.

* The exact test (:func:`hits_capsules`, :func:`hits_discs`): NumPy over flat arrays, one
  (link, occluder) pair per element. ``blocked_plain`` in the world module runs every link against
  every occluder through it; it is the reference the index is held to.
* :func:`occluded_links` -- for each link to test (``receivers[k]``, ``senders[k]``, rows of
  ``x``, ``y``): the cells its box spans (from the two robots' cell ranges, each position ± the
  margin), the occluders registered in those cells (the ``ptr``/``items`` CSR table), a box
  filter and a side filter, and the exact test, which decides. The reference is the NumPy chain
  the world ran before (candidates gathered for all links at once); the compiled twin walks one
  link at a time and stops at its first hit.

Both apply the same filters with the same operations, so twin and reference agree on every input,
bit for bit; only the exact test decides whether a link is blocked, so both also agree with the
plain all-pairs test wherever the filters are safe (the margin sees to that; tests hold all three
equal). Float64 basic operations only: products, sums, one division, comparisons.

The index's arrays (``Occlusion.index``): ``x0, y0, cell, nx, ny`` (the grid: origin, cell width,
cells per axis; cell ``(i, j)`` is key ``j * nx + i``), ``ptr``, ``items`` (the occluders of cell
``key`` are ``items[ptr[key]:ptr[key + 1]]``; capsules are ``0 .. C-1``, discs ``C ..``),
``boxes`` (4, C + D: low x, high x, low y, high y, each grown by the half-width or radius),
``length`` (C: each capsule's length, ``inf`` where the side filter is skipped), ``capsules``
(5, C: ax, ay, bx, by, half-width) and ``discs`` (3, D: cx, cy, radius).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from swarmbt.kernels._compile import choose, compiled

F64 = NDArray[np.float64]
IntArray = NDArray[np.intp]
Bools = NDArray[np.bool_]

# -- the exact test, NumPy (the reference) ----------------------------------------------------------


def _orient(ax: F64, ay: F64, bx: F64, by: F64, px: F64, py: F64) -> F64:
    """Sign of the cross product (B - A) × (P - A): 1 left of A→B, -1 right, 0 on its line."""
    return np.sign((bx - ax) * (py - ay) - (by - ay) * (px - ax))


def _dist2(px: F64, py: F64, ax: F64, ay: F64, bx: F64, by: F64) -> F64:
    """Squared distance from P to the segment AB (a point if A = B)."""
    ex, ey = bx - ax, by - ay
    wx, wy = px - ax, py - ay
    len2 = ex * ex + ey * ey
    with np.errstate(invalid="ignore", divide="ignore"):
        t = (wx * ex + wy * ey) / len2
    t = np.where(len2 > 0, np.minimum(np.maximum(t, 0.0), 1.0), 0.0)
    dx = wx - t * ex
    dy = wy - t * ey
    return dx * dx + dy * dy


def _meet(px: F64, py: F64, qx: F64, qy: F64, ax: F64, ay: F64, bx: F64, by: F64) -> Bools:
    """Whether the closed segments PQ and AB share a point (touching and collinear overlap included)."""
    o1, o2 = _orient(ax, ay, bx, by, px, py), _orient(ax, ay, bx, by, qx, qy)
    o3, o4 = _orient(px, py, qx, qy, ax, ay), _orient(px, py, qx, qy, bx, by)
    meet = (o1 * o2 <= 0) & (o3 * o4 <= 0)
    line = np.flatnonzero((o1 == 0) & (o2 == 0) & (o3 == 0) & (o4 == 0))  # all on one line: rare
    if len(line):
        px, py, qx, qy = px.take(line), py.take(line), qx.take(line), qy.take(line)
        ax, ay, bx, by = ax.take(line), ay.take(line), bx.take(line), by.take(line)
        meet[line] = ((np.maximum(px, qx) >= np.minimum(ax, bx)) & (np.maximum(ax, bx) >= np.minimum(px, qx))
                      & (np.maximum(py, qy) >= np.minimum(ay, by)) & (np.maximum(ay, by) >= np.minimum(py, qy)))
    return np.asarray(meet)


def hits_capsules(px: F64, py: F64, qx: F64, qy: F64, ax: F64, ay: F64, bx: F64, by: F64, half: F64) -> Bools:
    """Whether each link PQ is blocked by the capsule (AB, half) it is paired with: the segments
    meet, or one of the four endpoint-to-segment squared distances is below ``half * half`` (the
    distances computed only where the segments do not meet; one flat array per argument)."""
    hit = _meet(px, py, qx, qy, ax, ay, bx, by)
    rest = np.flatnonzero(~hit & (half > 0))
    if len(rest):
        px, py, qx, qy = px.take(rest), py.take(rest), qx.take(rest), qy.take(rest)
        ax, ay, bx, by, h = ax.take(rest), ay.take(rest), bx.take(rest), by.take(rest), half.take(rest)
        d2 = np.minimum(np.minimum(_dist2(px, py, ax, ay, bx, by), _dist2(qx, qy, ax, ay, bx, by)),
                        np.minimum(_dist2(ax, ay, px, py, qx, qy), _dist2(bx, by, px, py, qx, qy)))
        hit[rest] = d2 < h * h
    return hit


def hits_discs(px: F64, py: F64, qx: F64, qy: F64, cx: F64, cy: F64, r: F64) -> Bools:
    """Whether each link PQ passes closer than ``r`` to the centre C it is paired with."""
    return np.asarray(_dist2(cx, cy, px, py, qx, qy) < r * r)


# -- the index's walk, NumPy (the reference) --------------------------------------------------------


def _cell_spans(v: F64, margin: float, v0: float, cell: float, cells: int) -> tuple[IntArray, IntArray]:
    """Each robot's lowest and highest cell along one axis of its position ± ``margin``, limited
    to one cell beyond the grid on either side (robots at non-finite positions: anywhere, they
    have no links)."""
    v = np.where(np.isfinite(v), v, v0)
    lo = np.clip(np.floor((v - margin - v0) / cell), -1, cells).astype(np.intp)
    hi = np.clip(np.floor((v + margin - v0) / cell), -1, cells).astype(np.intp)
    return lo, hi


def occluded_links_reference(receivers: IntArray, senders: IntArray, x: F64, y: F64, margin: float,
                             x0: float, y0: float, cell: float, nx: int, ny: int, ptr: IntArray, items: IntArray,
                             boxes: F64, length: F64, capsules: F64, discs: F64) -> Bools:
    """Which of the links ``receivers[k]`` – ``senders[k]`` an occluder of the index blocks.

    A link's box, grown by the margin, spans the cells from the smaller to the larger of its two
    robots' cells (the cell of a coordinate is monotone in it). Its candidates are the occluders
    of those cells, narrowed by boxes and by sides (a link with both ends on one side of a
    capsule's line, farther from it than the half-width and the margin, cannot be blocked by it);
    the exact test decides. Each link is tested with the robot of the lower row first.
    """
    out = np.zeros(len(receivers), dtype=np.bool_)
    if not len(receivers):
        return out
    gx0, gx1 = _cell_spans(x, margin, x0, cell, nx)
    gy0, gy1 = _cell_spans(y, margin, y0, cell, ny)
    r, s = receivers, senders
    lx0 = np.minimum(gx0.take(r), gx0.take(s))
    lx1 = np.maximum(gx1.take(r), gx1.take(s))
    ly0 = np.minimum(gy0.take(r), gy0.take(s))
    ly1 = np.maximum(gy1.take(r), gy1.take(s))
    # only links whose box meets the grid at all
    inside = np.flatnonzero((lx1 >= 0) & (lx0 < nx) & (ly1 >= 0) & (ly0 < ny))
    if not len(inside):
        return out
    lx0, lx1 = np.maximum(lx0.take(inside), 0), np.minimum(lx1.take(inside), nx - 1)
    ly0, ly1 = np.maximum(ly0.take(inside), 0), np.minimum(ly1.take(inside), ny - 1)
    lo, hi = np.minimum(r.take(inside), s.take(inside)), np.maximum(r.take(inside), s.take(inside))
    ends = x.take(lo), y.take(lo), x.take(hi), y.take(hi)
    bx0, bx1 = np.minimum(ends[0], ends[2]) - margin, np.maximum(ends[0], ends[2]) + margin
    by0, by1 = np.minimum(ends[1], ends[3]) - margin, np.maximum(ends[1], ends[3]) + margin
    span_x, span_y = int((lx1 - lx0).max()), int((ly1 - ly0).max())
    found_link, found_key = [], []
    for i in range(span_x + 1):
        for j in range(span_y + 1):
            at = np.flatnonzero((lx0 + i <= lx1) & (ly0 + j <= ly1)) if i or j else np.arange(len(inside))
            found_link.append(at)
            found_key.append((ly0.take(at) + j) * nx + lx0.take(at) + i)
    link, key = np.concatenate(found_link), np.concatenate(found_key)
    start = ptr.take(key)
    count = ptr.take(key + 1) - start
    busy = np.flatnonzero(count)  # most cells a link touches hold no occluder
    link, start, count = link.take(busy), start.take(busy), count.take(busy)
    cand = np.repeat(link, count)
    item = items.take(np.repeat(start - (np.cumsum(count) - count), count) + np.arange(len(cand)))
    # boxes (a cheap, safe filter: the margin again), then the ends of the links left
    near = ((bx1.take(cand) >= boxes[0].take(item)) & (bx0.take(cand) <= boxes[1].take(item))
            & (by1.take(cand) >= boxes[2].take(item)) & (by0.take(cand) <= boxes[3].take(item)))
    keep = np.flatnonzero(near)
    cand, item = cand.take(keep), item.take(keep)
    px, py, qx, qy = ends[0].take(cand), ends[1].take(cand), ends[2].take(cand), ends[3].take(cand)
    ax, ay, bx, by, half = capsules
    count_capsules = capsules.shape[1]
    capsule = np.flatnonzero(item < count_capsules)
    if len(capsule):
        sg = item.take(capsule)
        cax, cay, ex, ey = ax.take(sg), ay.take(sg), bx.take(sg) - ax.take(sg), by.take(sg) - ay.take(sg)
        c1 = ex * (py.take(capsule) - cay) - ey * (px.take(capsule) - cax)
        c2 = ex * (qy.take(capsule) - cay) - ey * (qx.take(capsule) - cax)
        clear = (half.take(sg) + margin) * length.take(sg)
        apart = ((c1 > clear) & (c2 > clear)) | ((c1 < -clear) & (c2 < -clear))
        capsule = capsule.take(np.flatnonzero(~apart))
        sg = item.take(capsule)
        hit = hits_capsules(px.take(capsule), py.take(capsule), qx.take(capsule), qy.take(capsule),
                            ax.take(sg), ay.take(sg), bx.take(sg), by.take(sg), half.take(sg))
        out[inside.take(cand.take(capsule)[hit])] = True
    disc = np.flatnonzero(item >= count_capsules)
    if len(disc):
        d = item.take(disc) - count_capsules
        hit = hits_discs(px.take(disc), py.take(disc), qx.take(disc), qy.take(disc),
                         discs[0].take(d), discs[1].take(d), discs[2].take(d))
        out[inside.take(cand.take(disc)[hit])] = True
    return out


# -- the compiled twin: one link at a time ----------------------------------------------------------


@compiled
def _max(a: float, b: float) -> float:
    """NumPy's ``maximum`` of two floats: a NaN wins."""
    return a if (a >= b or a != a) else b


@compiled
def _min(a: float, b: float) -> float:
    """NumPy's ``minimum`` of two floats: a NaN wins."""
    return a if (a <= b or a != a) else b


@compiled
def _sign(v: float) -> float:
    """NumPy's ``sign``: 1, -1, 0, NaN for NaN."""
    if v > 0:
        return 1.0
    if v < 0:
        return -1.0
    return 0.0 if v == 0 else v


@compiled
def _orient_one(ax: float, ay: float, bx: float, by: float, px: float, py: float) -> float:
    return _sign((bx - ax) * (py - ay) - (by - ay) * (px - ax))


@compiled
def _dist2_one(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    ex = bx - ax
    ey = by - ay
    wx = px - ax
    wy = py - ay
    len2 = ex * ex + ey * ey
    t = 0.0
    if len2 > 0:
        t = _min(_max((wx * ex + wy * ey) / len2, 0.0), 1.0)
    dx = wx - t * ex
    dy = wy - t * ey
    return dx * dx + dy * dy


@compiled
def _meet_one(px: float, py: float, qx: float, qy: float, ax: float, ay: float, bx: float, by: float) -> bool:
    o1 = _orient_one(ax, ay, bx, by, px, py)
    o2 = _orient_one(ax, ay, bx, by, qx, qy)
    o3 = _orient_one(px, py, qx, qy, ax, ay)
    o4 = _orient_one(px, py, qx, qy, bx, by)
    if o1 == 0 and o2 == 0 and o3 == 0 and o4 == 0:
        return (_max(px, qx) >= _min(ax, bx) and _max(ax, bx) >= _min(px, qx)
                and _max(py, qy) >= _min(ay, by) and _max(ay, by) >= _min(py, qy))
    return o1 * o2 <= 0 and o3 * o4 <= 0


@compiled
def _capsule_hit(px: float, py: float, qx: float, qy: float, ax: float, ay: float, bx: float, by: float,
                 half: float) -> bool:
    if _meet_one(px, py, qx, qy, ax, ay, bx, by):
        return True
    if not half > 0:
        return False
    d2 = _min(_min(_dist2_one(px, py, ax, ay, bx, by), _dist2_one(qx, qy, ax, ay, bx, by)),
              _min(_dist2_one(ax, ay, px, py, qx, qy), _dist2_one(bx, by, px, py, qx, qy)))
    return d2 < half * half


@compiled
def _cell_of(v: float, v0: float, cell: float, cells: int) -> int:
    """``_cell_spans``' clipped floor of one already-shifted coordinate ``v`` (position ± margin)."""
    f = np.floor((v - v0) / cell)  # a float: an infinite quotient is clipped before the cast
    if f < -1:
        return -1
    if f > cells:
        return cells
    return int(f)


@compiled
def _link_blocked(px: float, py: float, qx: float, qy: float, margin: float, i0: int, i1: int, j0: int, j1: int,
                  nx: int, ptr: IntArray, items: IntArray, boxes: F64, length: F64, capsules: F64,
                  discs: F64) -> bool:
    """Whether one link PQ (lower row first) is blocked by an occluder of cells ``i0..i1`` ×
    ``j0..j1``: the first candidate the filters keep and the exact test blocks ends the walk."""
    bx0 = _min(px, qx) - margin
    bx1 = _max(px, qx) + margin
    by0 = _min(py, qy) - margin
    by1 = _max(py, qy) + margin
    count_capsules = capsules.shape[1]
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            key = j * nx + i
            for p in range(ptr[key], ptr[key + 1]):
                k = items[p]
                if not (bx1 >= boxes[0, k] and bx0 <= boxes[1, k] and by1 >= boxes[2, k] and by0 <= boxes[3, k]):
                    continue
                if k < count_capsules:
                    ax = capsules[0, k]
                    ay = capsules[1, k]
                    bx = capsules[2, k]
                    by = capsules[3, k]
                    half = capsules[4, k]
                    ex = bx - ax
                    ey = by - ay
                    c1 = ex * (py - ay) - ey * (px - ax)
                    c2 = ex * (qy - ay) - ey * (qx - ax)
                    clear = (half + margin) * length[k]
                    if (c1 > clear and c2 > clear) or (c1 < -clear and c2 < -clear):
                        continue
                    if _capsule_hit(px, py, qx, qy, ax, ay, bx, by, half):
                        return True
                else:
                    d = k - count_capsules
                    r = discs[2, d]
                    if _dist2_one(discs[0, d], discs[1, d], px, py, qx, qy) < r * r:
                        return True
    return False


@compiled
def _occluded_links_compiled(receivers: IntArray, senders: IntArray, x: F64, y: F64, margin: float,
                             x0: float, y0: float, cell: float, nx: int, ny: int, ptr: IntArray, items: IntArray,
                             boxes: F64, length: F64, capsules: F64, discs: F64) -> Bools:
    links = len(receivers)
    out = np.zeros(links, dtype=np.bool_)
    if links == 0:
        return out
    rows = len(x)
    gx0 = np.empty(rows, dtype=np.intp)
    gx1 = np.empty(rows, dtype=np.intp)
    gy0 = np.empty(rows, dtype=np.intp)
    gy1 = np.empty(rows, dtype=np.intp)
    for row in range(rows):
        vx = x[row] if math.isfinite(x[row]) else x0
        vy = y[row] if math.isfinite(y[row]) else y0
        gx0[row] = _cell_of(vx - margin, x0, cell, nx)
        gx1[row] = _cell_of(vx + margin, x0, cell, nx)
        gy0[row] = _cell_of(vy - margin, y0, cell, ny)
        gy1[row] = _cell_of(vy + margin, y0, cell, ny)
    for k in range(links):
        r = receivers[k]
        s = senders[k]
        i0 = min(gx0[r], gx0[s])
        i1 = max(gx1[r], gx1[s])
        j0 = min(gy0[r], gy0[s])
        j1 = max(gy1[r], gy1[s])
        if i1 < 0 or i0 >= nx or j1 < 0 or j0 >= ny:
            continue  # beside the grid
        lo = min(r, s)
        hi = max(r, s)
        out[k] = _link_blocked(x[lo], y[lo], x[hi], y[hi], margin, max(i0, 0), min(i1, nx - 1), max(j0, 0),
                               min(j1, ny - 1), nx, ptr, items, boxes, length, capsules, discs)
    return out


def occluded_pairs_reference(indptr: IntArray, receivers: IntArray, senders: IntArray, x: F64, y: F64, margin: float,
                             x0: float, y0: float, cell: float, nx: int, ny: int, ptr: IntArray, items: IntArray,
                             boxes: F64, length: F64, capsules: F64, discs: F64) -> Bools:
    """:func:`occluded_links_reference` for every link of a pair structure (``indptr``: receiver
    ``row``'s links are ``indptr[row]:indptr[row + 1]``, senders ascending), each pair tested once.

    A link and its reverse have the same answer (both are tested lower row first), so only the
    links from a lower row to a higher are tested, and any link whose reverse is not in the
    structure; the others copy their reverse's answer, found by a binary search of the links'
    (receiver, sender) keys, ascending as the structure keeps them.
    """
    out = np.zeros(len(receivers), dtype=np.bool_)
    if not len(receivers):
        return out
    r, s, rows = receivers, senders, len(indptr) - 1
    key = r.astype(np.int64) * rows + s
    upper = np.flatnonzero(r > s)
    rev = s.take(upper).astype(np.int64) * rows + r.take(upper)
    at = np.minimum(np.searchsorted(key, rev), len(key) - 1)
    twin = key.take(at) == rev
    own = np.flatnonzero(r < s)  # a robot is never its own neighbour: such a "link" is left unblocked
    if not twin.all():
        own = np.concatenate([own, upper[~twin]])
    out[own] = occluded_links_reference(r.take(own), s.take(own), x, y, margin, x0, y0, cell, nx, ny, ptr, items,
                                        boxes, length, capsules, discs)
    out[upper[twin]] = out.take(at[twin])
    return out


@compiled
def _occluded_pairs_compiled(indptr: IntArray, receivers: IntArray, senders: IntArray, x: F64, y: F64,
                             margin: float, x0: float, y0: float, cell: float, nx: int, ny: int, ptr: IntArray,
                             items: IntArray, boxes: F64, length: F64, capsules: F64, discs: F64) -> Bools:
    links = len(receivers)
    out = np.zeros(links, dtype=np.bool_)
    if links == 0:
        return out
    # which links are tested: those whose reverse is not an earlier link (found by a binary search
    # of the reverse's receiver's senders); the others copy it
    copy_of = np.full(links, -1, dtype=np.intp)
    tested = 0
    for k in range(links):
        r = receivers[k]
        s = senders[k]
        if r == s:
            copy_of[k] = links  # never in a structure: left unblocked, as the reference leaves it
            continue
        if r > s:
            lo = indptr[s]
            hi = indptr[s + 1]
            while lo < hi:
                mid = (lo + hi) // 2
                if senders[mid] < r:
                    lo = mid + 1
                else:
                    hi = mid
            if lo < k and lo < indptr[s + 1] and senders[lo] == r and receivers[lo] == s:
                copy_of[k] = lo
                continue
        tested += 1
    which_r = np.empty(tested, dtype=np.intp)
    which_s = np.empty(tested, dtype=np.intp)
    at = 0
    for k in range(links):
        if copy_of[k] < 0:
            which_r[at] = receivers[k]
            which_s[at] = senders[k]
            at += 1
    found = _occluded_links_compiled(which_r, which_s, x, y, margin, x0, y0, cell, nx, ny, ptr, items, boxes,
                                     length, capsules, discs)
    at = 0
    for k in range(links):
        if copy_of[k] < 0:
            out[k] = found[at]
            at += 1
        elif copy_of[k] < links:
            out[k] = out[copy_of[k]]
    return out


occluded_links = choose(occluded_links_reference, _occluded_links_compiled)
"""``occluded_links(receivers, senders, x, y, margin, x0, y0, cell, nx, ny, ptr, items, boxes, length,
capsules, discs) -> blocked`` (one flag per link; module docstring for the index's arrays)."""

occluded_pairs = choose(occluded_pairs_reference, _occluded_pairs_compiled)
"""``occluded_pairs(indptr, receivers, senders, x, y, margin, x0, y0, cell, nx, ny, ptr, items, boxes,
length, capsules, discs) -> blocked``: :func:`occluded_links` over a whole pair structure."""

__all__ = ["hits_capsules", "hits_discs", "occluded_links", "occluded_links_reference", "occluded_pairs",
           "occluded_pairs_reference"]
