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

**The exact test** (:func:`blocked_plain` and the index both end in it; its arithmetic, NumPy and
compiled, is :mod:`swarmbt.kernels.occlusion`'s), float64 basic arithmetic only (products, sums, a
division, comparisons):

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
with links × occluders; the walk is a compiled kernel, one link at a time, stopping at the first
occluder that blocks it. The margin, ``1e-6 × (1 + the largest coordinate)``, is far wider than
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

from swarmbt.kernels._compile import flat_f64
from swarmbt.kernels.occlusion import hits_capsules, hits_discs, occluded_links, occluded_pairs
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


# -- the exact test (swarmbt.kernels.occlusion) -----------------------------------------------------

_hits_capsules = hits_capsules
_hits_discs = hits_discs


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
        ex, ey = occ.bx - occ.ax, occ.by - occ.ay
        len2 = ex * ex + ey * ey
        # for the side filter only, which needs each length to within a rounding: where the squares
        # fall below the normal floats (a segment shorter than about 1.5e-154 m) they have lost
        # most of their bits, or all (a subnormal ``ey`` squares to 0), and the filter is skipped
        # (an infinite length: never "apart"); the exact test treats such a segment as its point A
        length = np.where(len2 >= np.finfo(np.float64).tiny, np.sqrt(len2), np.inf)
        many = max(1, len(occ))
        cells, items = np.divmod(np.unique(key.astype(np.int64) * many + item.take(box)), many)
        ptr = np.searchsorted(cells, np.arange(self.nx * self.ny + 1)).astype(np.intp)
        self.index = (self.x0, self.y0, self.cell, self.nx, self.ny, ptr, items.astype(np.intp),
                      np.ascontiguousarray(np.stack(self._whole_boxes()).reshape(4, -1)),
                      np.ascontiguousarray(length, dtype=np.float64),
                      np.ascontiguousarray(np.stack([occ.ax, occ.ay, occ.bx, occ.by, occ.half]).reshape(5, -1)),
                      np.ascontiguousarray(np.stack([occ.cx, occ.cy, occ.r]).reshape(3, -1)))
        """What :func:`swarmbt.kernels.occlusion.occluded_links` takes after the margin: the grid
        (origin, cell, cells per axis), its CSR table of occluders per cell, and the occluders'
        boxes, lengths (for the side filter), capsules and discs as rows of 2-D arrays."""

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
        reverse have the same answer, so the kernel
        (:func:`swarmbt.kernels.occlusion.occluded_pairs`) tests each pair once and the reverse
        copies it.
        """
        if not len(links) or not len(self.occ):
            return np.zeros(len(links), dtype=np.bool_)
        return np.asarray(occluded_pairs(links.indptr, links.receivers, links.senders, flat_f64(x), flat_f64(y),
                                         self._margin(x, y), *self.index))

    def _blocked_at(self, links: Neighbours, x: F64, y: F64, which: IntArray) -> Bools:
        """:meth:`blocked` for the links ``which`` (indices into ``links``), one answer each: the
        kernel :func:`swarmbt.kernels.occlusion.occluded_links` walks each link's cells, filters
        their occluders by boxes and sides, and the exact test decides."""
        if not len(which):
            return np.zeros(0, dtype=np.bool_)
        return np.asarray(occluded_links(links.receivers.take(which), links.senders.take(which), flat_f64(x),
                                         flat_f64(y), self._margin(x, y), *self.index))

    def _margin(self, x: F64, y: F64) -> float:
        """How far the grid's look-ups reach beyond a link's box: ``1e-6 × (1 + the largest
        coordinate)``, of the occluders and of the robots (module docstring)."""
        return 1e-6 * (1.0 + max(self._scale, _largest(x), _largest(y)))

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
