"""Which radio links an obstacle or a wall blocks (``swarm.occlusion: true``).

With occlusion on, a message is heard only if the straight line between the sender's and the
receiver's centres crosses no obstacle and no wall. The world decides this at the hear stage; no
robot reads the obstacles.

**Occluders** (:func:`occluders_of`, the one conversion from the scenario): every occluder is a
*capsule* -- a segment and a half-width -- or a *disc*.

* a segment obstacle is a capsule of half its thickness;
* a polygon obstacle is its edges, capsules of half-width 0;
* a circle obstacle is a disc;
* the arena's wall is its edges (half-width 0) when the arena is a polygon that is not convex. A
  circle or rectangle arena, or a convex polygon, is left out: the line between two points inside
  a convex region stays inside it, so its wall never lies between two robots.

**The exact test** (:func:`blocked_plain` and the index both end in it, :func:`_hits_capsules`,
:func:`_hits_discs`), float64 basic arithmetic only (products, sums, a division, comparisons):

* a link is blocked by a capsule if the two segments *meet* (orientation tests, below) or if one
  of the four endpoint-to-segment distances is below the half-width (squared distances compared
  with the squared half-width). So a half-width of 0 blocks exactly the lines that meet the edge;
* a link is blocked by a disc if the segment's squared distance to the centre is below the squared
  radius.

The rule for touching and collinear cases: with ``o1 = orient(A, B, P)``, ``o2 = orient(A, B, Q)``,
``o3 = orient(P, Q, A)``, ``o4 = orient(P, Q, B)`` (the sign of the cross product), the segments
meet when ``sign(o1)·sign(o2) <= 0`` and ``sign(o3)·sign(o4) <= 0``; when all four are zero (collinear)
they meet when their x and y extents overlap. Touching counts as meeting: a line through a
polygon's corner, or ending on a wall, is blocked. Bodies with area (a capsule of some thickness,
a disc) block a line that comes strictly closer than their half-width or radius; a line that only
grazes their surface passes. Each link is tested with its two ends in a fixed order (the robot of the
lower row first), so a link and its reverse get the same answer, and the answer depends on the two
positions and the occluders only: both directions, both code paths and every batch agree bit for bit.

**The index** (:class:`Occlusion`): a uniform grid over the occluders, cells about one radio range
wide. Each occluder is cut into pieces no longer than a cell and registered in every cell its
piece's box (grown by the half-width) overlaps. A link's candidates are the occluders registered in
the cells its own box (grown by a margin, below) overlaps; the exact test decides. A link far from
every occluder costs its cell look-up only, so the cost grows with the links near occluders, not
with links × occluders. The margin, ``1e-6 × (1 + the largest coordinate)``, is far wider than
the rounding of the exact test and of the piece ends, so the index never drops a link the exact
test would block: :func:`blocked_plain` (every link against every occluder) gives the same bits,
which the tests check. Measurements and the alternatives (a k-d tree, pymunk's segment queries):
``docs/decisions.md``, "Occlusion".
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from swarmbt.world.neighbours import Neighbours

if TYPE_CHECKING:
    from swarmbt.scenario.model import ArenaSpec, WorldSpec

F64 = NDArray[np.float64]
IntArray = NDArray[np.intp]
Bools = NDArray[np.bool_]

_CHUNK = 1 << 18  # (link, occluder) pairs tested at a time by the plain version


@dataclass(frozen=True)
class Occluders:
    """What blocks a radio line: capsules (segments with a half-width) and discs, world frame."""

    ax: F64
    ay: F64
    bx: F64
    by: F64
    half: F64
    """Half-width of each capsule: half a segment obstacle's thickness, 0 for an edge."""
    cx: F64
    cy: F64
    r: F64

    @property
    def capsules(self) -> int:
        return len(self.ax)

    @property
    def discs(self) -> int:
        return len(self.cx)

    def __len__(self) -> int:
        return self.capsules + self.discs

    def extent(self) -> float:
        """The largest absolute coordinate of any occluder, half-widths and radii included."""
        parts = [np.abs(a) + h for a, h in ((self.ax, self.half), (self.ay, self.half), (self.bx, self.half),
                                            (self.by, self.half), (self.cx, self.r), (self.cy, self.r))]
        return max((float(p.max()) for p in parts if len(p)), default=0.0)


def occluders_of(world: WorldSpec) -> Occluders:
    """The occluders of a scenario's world: its obstacles and (non-convex polygon arenas) its wall."""
    seg: list[tuple[float, float, float, float, float]] = []
    discs: list[tuple[float, float, float]] = []
    for obstacle in world.obstacles:
        if obstacle.segment is not None:
            (ax, ay), (bx, by) = obstacle.segment
            seg.append((ax, ay, bx, by, obstacle.segment_thickness / 2.0))
        elif obstacle.polygon is not None:
            seg.extend((*a, *b, 0.0) for a, b in _edges([(float(x), float(y)) for x, y in obstacle.polygon]))
        elif obstacle.circle is not None:
            discs.append((*obstacle.circle.at, obstacle.circle.radius))
    if world.arena is not None and not _convex(world.arena):
        seg.extend((*a, *b, 0.0) for a, b in _edges(world.arena.corners()))
    s = np.array(seg, dtype=np.float64).reshape(-1, 5)
    d = np.array(discs, dtype=np.float64).reshape(-1, 3)
    return Occluders(*(np.ascontiguousarray(s[:, k]) for k in range(5)),
                     *(np.ascontiguousarray(d[:, k]) for k in range(3)))


def wall_edges(arena: ArenaSpec) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """The wall's edges of a rectangle or polygon arena, corner to corner (none for a circle)."""
    return _edges(arena.corners())


def _edges(corners: list[tuple[float, float]]) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    return [(corners[k], corners[(k + 1) % len(corners)]) for k in range(len(corners))] if corners else []


def _convex(arena: ArenaSpec) -> bool:
    """Whether the arena is convex (a circle, a rectangle, or a polygon turning one way only)."""
    if arena.polygon is None:
        return True
    c = arena.corners()
    m = len(c)
    turns = [
        (c[(k + 1) % m][0] - c[k][0]) * (c[(k + 2) % m][1] - c[k][1])
        - (c[(k + 1) % m][1] - c[k][1]) * (c[(k + 2) % m][0] - c[k][0])
        for k in range(m)
    ]
    if not (all(t >= 0 for t in turns) or all(t <= 0 for t in turns)):
        return False
    # turning one way, and round once: the edges' x-directions change sign twice at most (a star's
    # edges, turning one way round twice, change it four times)
    signs = [dx > 0 for dx in (c[(k + 1) % m][0] - c[k][0] for k in range(m)) if dx != 0]
    return sum(signs[k] != signs[k - 1] for k in range(len(signs))) <= 2


# -- the exact test -----------------------------------------------------------------------------------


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


def _hits_capsules(px: F64, py: F64, qx: F64, qy: F64, ax: F64, ay: F64, bx: F64, by: F64, half: F64) -> Bools:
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


def _hits_discs(px: F64, py: F64, qx: F64, qy: F64, cx: F64, cy: F64, r: F64) -> Bools:
    """Whether each link PQ passes closer than ``r`` to the centre C it is paired with."""
    return np.asarray(_dist2(cx, cy, px, py, qx, qy) < r * r)


def _ends(links: Neighbours, x: F64, y: F64, at: IntArray | None = None) -> tuple[F64, F64, F64, F64]:
    """Each link's two ends (of the links ``at``, or all), the robot of the lower row first, so that
    a link and its reverse are the same segment, tested with the same operations."""
    r = links.receivers if at is None else links.receivers.take(at)
    s = links.senders if at is None else links.senders.take(at)
    lo, hi = np.minimum(r, s), np.maximum(r, s)
    return x.take(lo), y.take(lo), x.take(hi), y.take(hi)


def blocked_plain(links: Neighbours, x: F64, y: F64, occ: Occluders) -> Bools:
    """Which links an occluder blocks: every link against every occluder (the reference version).

    ``x``, ``y`` are the positions of every row of ``links``. Same answer as
    :meth:`Occlusion.blocked`, bit for bit, at a cost of links × occluders.
    """
    px, py, qx, qy = _ends(links, x, y)
    out = np.zeros(len(links), dtype=np.bool_)
    per = max(1, _CHUNK // max(1, len(occ)))
    for lo in range(0, len(links), per):
        s = slice(lo, lo + per)
        m = len(px[s])
        for count, test, shape in ((occ.capsules, _hits_capsules, (occ.ax, occ.ay, occ.bx, occ.by, occ.half)),
                                   (occ.discs, _hits_discs, (occ.cx, occ.cy, occ.r))):
            if count:
                ends = (np.repeat(v[s], count) for v in (px, py, qx, qy))
                out[s] |= test(*ends, *(np.tile(v, m) for v in shape)).reshape(m, count).any(axis=1)
    return out


def _largest(v: F64) -> float:
    """The largest finite absolute value of ``v`` (0 if none)."""
    a = np.abs(v)
    a = a[a < np.inf]
    return float(a.max()) if len(a) else 0.0


# -- the index ------------------------------------------------------------------------------------------


_MAX_CELLS = 1 << 10  # cells per axis at most: wider cells only add candidates


class Occlusion:
    """The occluders of a world and a grid index over them, built once; :meth:`blocked` per step.

    ``cell`` is the grid's cell width, best about the longest link (the radio range): a link's
    box then overlaps at most 2 × 2 cells.
    """

    def __init__(self, occ: Occluders, cell: float) -> None:
        self.occ = occ
        self._scale = occ.extent()
        self.cell = max(float(cell), 2.0 * self._scale / _MAX_CELLS, 1e-9)
        lo_x, hi_x, lo_y, hi_y, item = self._boxes()
        self.x0 = float(lo_x.min()) if len(item) else 0.0
        self.y0 = float(lo_y.min()) if len(item) else 0.0
        self.nx = int(np.floor((float(hi_x.max()) - self.x0) / self.cell)) + 1 if len(item) else 1
        self.ny = int(np.floor((float(hi_y.max()) - self.y0) / self.cell)) + 1 if len(item) else 1
        box, key = self._cells(lo_x, hi_x, lo_y, hi_y)
        self._lo_x, self._hi_x, self._lo_y, self._hi_y = self._whole_boxes()
        ex, ey = occ.bx - occ.ax, occ.by - occ.ay
        self._length = np.sqrt(ex * ex + ey * ey)  # for the side filter only
        many = max(1, len(occ))
        cells, items = np.divmod(np.unique(key.astype(np.int64) * many + item.take(box)), many)
        self._items = items.astype(np.intp)
        self._ptr = np.searchsorted(cells, np.arange(self.nx * self.ny + 1)).astype(np.intp)

    @classmethod
    def of_world(cls, world: WorldSpec, comm_range: float) -> Occlusion:
        """The occlusion of a scenario's world, its grid sized by the radio range."""
        return cls(occluders_of(world), comm_range)

    def _boxes(self) -> tuple[F64, F64, F64, F64, IntArray]:
        """Every occluder piece's box, grown by its half-width or radius, and its occluder's id."""
        o = self.occ
        ex, ey = o.bx - o.ax, o.by - o.ay
        length = np.sqrt(ex * ex + ey * ey)  # for the pieces only, not the exact test
        pieces = np.maximum(1, np.ceil(length / self.cell)).astype(np.intp)
        seg = np.repeat(np.arange(o.capsules, dtype=np.intp), pieces)
        first = np.cumsum(pieces) - pieces
        k = np.arange(len(seg)) - np.repeat(first, pieces)
        m = pieces.take(seg).astype(np.float64)
        t0, t1 = k / m, (k + 1) / m
        ex, ey = (o.bx - o.ax).take(seg), (o.by - o.ay).take(seg)
        x0, y0 = o.ax.take(seg) + ex * t0, o.ay.take(seg) + ey * t0
        x1, y1 = o.ax.take(seg) + ex * t1, o.ay.take(seg) + ey * t1
        h = o.half.take(seg)
        lo_x = np.concatenate([np.minimum(x0, x1) - h, o.cx - o.r])
        hi_x = np.concatenate([np.maximum(x0, x1) + h, o.cx + o.r])
        lo_y = np.concatenate([np.minimum(y0, y1) - h, o.cy - o.r])
        hi_y = np.concatenate([np.maximum(y0, y1) + h, o.cy + o.r])
        item = np.concatenate([seg, o.capsules + np.arange(o.discs, dtype=np.intp)])
        return lo_x, hi_x, lo_y, hi_y, item

    def _whole_boxes(self) -> tuple[F64, F64, F64, F64]:
        """Each occluder's box, grown by its half-width or radius (capsules, then discs)."""
        o = self.occ
        return (np.concatenate([np.minimum(o.ax, o.bx) - o.half, o.cx - o.r]),
                np.concatenate([np.maximum(o.ax, o.bx) + o.half, o.cx + o.r]),
                np.concatenate([np.minimum(o.ay, o.by) - o.half, o.cy - o.r]),
                np.concatenate([np.maximum(o.ay, o.by) + o.half, o.cy + o.r]))

    def _cells(self, lo_x: F64, hi_x: F64, lo_y: F64, hi_y: F64) -> tuple[IntArray, IntArray]:
        """Every (box, cell key) with the box overlapping the cell, boxes outside the grid clipped."""
        g = self.cell
        cx0 = np.clip(np.floor((lo_x - self.x0) / g), 0, self.nx).astype(np.intp)
        cx1 = np.clip(np.floor((hi_x - self.x0) / g), -1, self.nx - 1).astype(np.intp)
        cy0 = np.clip(np.floor((lo_y - self.y0) / g), 0, self.ny).astype(np.intp)
        cy1 = np.clip(np.floor((hi_y - self.y0) / g), -1, self.ny - 1).astype(np.intp)
        wx = np.maximum(cx1 - cx0 + 1, 0)
        wy = np.maximum(cy1 - cy0 + 1, 0)
        count = wx * wy
        box = np.repeat(np.arange(len(count), dtype=np.intp), count)
        k = np.arange(len(box), dtype=np.intp) - np.repeat(np.cumsum(count) - count, count)
        w = wx.take(box)
        key = (cy0.take(box) + k // np.maximum(w, 1)) * self.nx + cx0.take(box) + k % np.maximum(w, 1)
        return box, key

    def blocked(self, links: Neighbours, x: F64, y: F64) -> Bools:
        """Which of ``links`` an occluder blocks (``x``, ``y``: every row's position).

        The same bits as :func:`blocked_plain`; the grid only proposes candidates. A link and its
        reverse have the same answer, so each pair is tested once: the links from a lower row to
        a higher, and any link whose reverse is not in ``links``; the others copy their reverse's
        answer (found by a binary search of the links' (receiver, sender) keys, ascending as the
        structure keeps them).
        """
        out = np.zeros(len(links), dtype=np.bool_)
        if not len(links) or not len(self.occ):
            return out
        r, s = links.receivers, links.senders
        key = r.astype(np.int64) * links.rows + s
        upper = np.flatnonzero(r > s)
        rev = s.take(upper).astype(np.int64) * links.rows + r.take(upper)
        at = np.minimum(np.searchsorted(key, rev), len(key) - 1)
        twin = key.take(at) == rev
        own = np.flatnonzero(r < s)
        if not twin.all():
            own = np.concatenate([own, upper[~twin]])
        out[own] = self._blocked_at(links, x, y, own)
        out[upper[twin]] = out.take(at[twin])
        return out

    def _blocked_at(self, links: Neighbours, x: F64, y: F64, which: IntArray) -> Bools:
        """:meth:`blocked` for the links ``which`` (indices into ``links``), one answer each.

        A link's box, grown by the margin, spans the cells from the smaller to the larger of its
        two robots' cells (the cell of a coordinate is monotone in it), so the cells are found per
        robot and a link costs a few integer operations until it meets an occluder's cell. Its
        candidates are then narrowed by boxes and by sides (a link with both ends on one side of
        a capsule's line, farther from it than the half-width and the margin, cannot be blocked by
        it), and the exact test decides.
        """
        out = np.zeros(len(which), dtype=np.bool_)
        if not len(which):
            return out
        margin = 1e-6 * (1.0 + max(self._scale, _largest(x), _largest(y)))
        gx0, gx1 = self._axis(x, margin, self.x0, self.nx)
        gy0, gy1 = self._axis(y, margin, self.y0, self.ny)
        r, s = links.receivers.take(which), links.senders.take(which)
        lx0 = np.minimum(gx0.take(r), gx0.take(s))
        lx1 = np.maximum(gx1.take(r), gx1.take(s))
        ly0 = np.minimum(gy0.take(r), gy0.take(s))
        ly1 = np.maximum(gy1.take(r), gy1.take(s))
        # only links whose box meets the grid at all
        inside = np.flatnonzero((lx1 >= 0) & (lx0 < self.nx) & (ly1 >= 0) & (ly0 < self.ny))
        if not len(inside):
            return out
        if len(inside) < len(which):  # some links lie beside the grid: leave them out
            lx0, lx1, ly0, ly1 = lx0.take(inside), lx1.take(inside), ly0.take(inside), ly1.take(inside)
            which = which.take(inside)
        lx0, lx1 = np.maximum(lx0, 0), np.minimum(lx1, self.nx - 1)
        ly0, ly1 = np.maximum(ly0, 0), np.minimum(ly1, self.ny - 1)
        ends = _ends(links, x, y, which)
        bx0, bx1 = np.minimum(ends[0], ends[2]) - margin, np.maximum(ends[0], ends[2]) + margin
        by0, by1 = np.minimum(ends[1], ends[3]) - margin, np.maximum(ends[1], ends[3]) + margin
        span_x, span_y = int((lx1 - lx0).max()), int((ly1 - ly0).max())
        found_link, found_key = [], []
        for i in range(span_x + 1):
            for j in range(span_y + 1):
                at = np.flatnonzero((lx0 + i <= lx1) & (ly0 + j <= ly1)) if i or j else np.arange(len(inside))
                found_link.append(at)
                found_key.append((ly0.take(at) + j) * self.nx + lx0.take(at) + i)
        link, key = np.concatenate(found_link), np.concatenate(found_key)
        start = self._ptr.take(key)
        count = self._ptr.take(key + 1) - start
        busy = np.flatnonzero(count)  # most cells a link touches hold no occluder
        link, start, count = link.take(busy), start.take(busy), count.take(busy)
        cand = np.repeat(link, count)
        item = self._items.take(np.repeat(start - (np.cumsum(count) - count), count) + np.arange(len(cand)))
        # boxes (a cheap, safe filter: the margin again), then the ends of the links left
        near = ((bx1.take(cand) >= self._lo_x.take(item)) & (bx0.take(cand) <= self._hi_x.take(item))
                & (by1.take(cand) >= self._lo_y.take(item)) & (by0.take(cand) <= self._hi_y.take(item)))
        keep = np.flatnonzero(near)
        cand, item = cand.take(keep), item.take(keep)
        px, py, qx, qy = ends[0].take(cand), ends[1].take(cand), ends[2].take(cand), ends[3].take(cand)
        o = self.occ
        capsule = np.flatnonzero(item < o.capsules)
        if len(capsule):
            sg = item.take(capsule)
            ax, ay, ex, ey = o.ax.take(sg), o.ay.take(sg), o.bx.take(sg) - o.ax.take(sg), o.by.take(sg) - o.ay.take(sg)
            c1 = ex * (py.take(capsule) - ay) - ey * (px.take(capsule) - ax)
            c2 = ex * (qy.take(capsule) - ay) - ey * (qx.take(capsule) - ax)
            clear = (o.half.take(sg) + margin) * self._length.take(sg)
            apart = ((c1 > clear) & (c2 > clear)) | ((c1 < -clear) & (c2 < -clear))
            capsule = capsule.take(np.flatnonzero(~apart))
            sg = item.take(capsule)
            hit = _hits_capsules(px.take(capsule), py.take(capsule), qx.take(capsule), qy.take(capsule),
                                 o.ax.take(sg), o.ay.take(sg), o.bx.take(sg), o.by.take(sg), o.half.take(sg))
            out[inside.take(cand.take(capsule)[hit])] = True
        disc = np.flatnonzero(item >= o.capsules)
        if len(disc):
            d = item.take(disc) - o.capsules
            hit = _hits_discs(px.take(disc), py.take(disc), qx.take(disc), qy.take(disc),
                              o.cx.take(d), o.cy.take(d), o.r.take(d))
            out[inside.take(cand.take(disc)[hit])] = True
        return out

    def _axis(self, v: F64, margin: float, v0: float, cells: int) -> tuple[IntArray, IntArray]:
        """Each robot's lowest and highest cell along one axis of its position ± ``margin``, limited
        to one cell beyond the grid on either side (robots at non-finite positions: anywhere, they
        have no links)."""
        v = np.where(np.isfinite(v), v, v0)
        g = self.cell
        lo = np.clip(np.floor((v - margin - v0) / g), -1, cells).astype(np.intp)
        hi = np.clip(np.floor((v + margin - v0) / g), -1, cells).astype(np.intp)
        return lo, hi

    def at(self, pos: F64) -> Occluded | None:
        """This step's test for robots at ``pos`` (worlds, n, 2); ``None`` with no occluder at all."""
        if not len(self.occ):
            return None
        p = np.asarray(pos, dtype=np.float64)
        x = np.ascontiguousarray(p[:, :, 0]).reshape(-1)
        y = np.ascontiguousarray(p[:, :, 1]).reshape(-1)
        return Occluded(self, x, y, p.shape[0], p.shape[1])


@dataclass(frozen=True)
class Occluded:
    """One step's occlusion test, the positions bound: what the radio calls at the hear stage."""

    occlusion: Occlusion
    x: F64
    y: F64
    worlds: int
    n: int

    def blocked(self, links: Neighbours) -> Bools:
        """Which of ``links`` (over these positions' rows) are blocked: the radio's test."""
        return self.occlusion.blocked(links, self.x, self.y)


__all__ = ["Occluded", "Occluders", "Occlusion", "blocked_plain", "occluders_of", "wall_edges"]
