"""The world's static geometry: the arena wall and the obstacles, as capsules robots meet.

Every static thing a robot can bump into, except the circular arena's ring (which keeps its own
formula, :mod:`swarmbt.world.senses` and :mod:`swarmbt.world.motion`), is one *capsule*: a core
segment ``a → b`` and a half-width ``hw``, the set of points within ``hw`` of the segment.

* a segment obstacle of ``thickness`` is one capsule of half-width ``thickness / 2``;
* a circle obstacle is a capsule whose two ends coincide, of half-width its radius (a disc);
* a polygon obstacle is one thin capsule per edge, its core moved half the wall thickness into the
  polygon so that the polygon's outline is the obstacle's surface;
* a rectangle or polygon arena is one thin capsule per edge, moved half the wall thickness out of
  the arena so that the polygon's outline is the wall's inner surface (as the circle's ring puts
  its inner edge on the radius).

Capsules are convex, which is what makes the motion governor's cap safe (gap to the nearest point
over the closing speed toward it never lets a body reach a convex shape in one step).

:meth:`Arena.contacts` measures, for the robots near any capsule, the distance from the robot's
centre to the capsule's surface and the offset to its nearest point, with IEEE basic operations
only. Which robots are near which capsules is looked up in a table of square cells, filled once
through a k-d tree (:class:`scipy.spatial.cKDTree`) over points sampled along the capsules, with a
safe margin; the table only proposes candidates, and every kept value comes from the arithmetic
here, so results never depend on the library's floating point (docs/decisions.md, "Obstacles are
capsules").
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from swarmbt import pmath
from swarmbt.kernels.contacts import capsule_contacts
from swarmbt.world.physics import WALL_THICKNESS  # a polygon's edges are as thick as the ring

if TYPE_CHECKING:
    from swarmbt.scenario.model import WorldSpec

F64 = NDArray[np.float64]
_EMPTY_F: F64 = np.zeros(0)
_EMPTY_I: NDArray[np.intp] = np.zeros(0, dtype=np.intp)


@dataclass(frozen=True)
class Capsules:
    """``m`` capsules: core segments (ax, ay) → (bx, by), half-widths ``hw``, and each one's
    ``owner``: the index of its obstacle in ``world.obstacles``, or -1 for the arena wall."""

    ax: F64
    ay: F64
    bx: F64
    by: F64
    hw: F64
    owner: NDArray[np.intp]

    def __len__(self) -> int:
        return len(self.ax)

    @property
    def ex(self) -> F64:
        return self.bx - self.ax

    @property
    def ey(self) -> F64:
        return self.by - self.ay


def signed_area(corners: list[tuple[float, float]]) -> float:
    """Twice the polygon's signed area (positive when its corners run anticlockwise)."""
    total = 0.0
    for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1], strict=True):
        total += x0 * y1 - x1 * y0
    return total


def _edges(corners: list[tuple[float, float]], outward: bool, owner: int) -> list[tuple[float, ...]]:
    """The polygon's edges as thin capsules, each core moved half the wall thickness out of the
    polygon (``outward``) or into it."""
    hw = WALL_THICKNESS / 2.0
    ccw = signed_area(corners) > 0
    side = 1.0 if ccw == outward else -1.0  # +1: the right-hand normal of a → b
    out: list[tuple[float, ...]] = []
    for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1], strict=True):
        ex, ey = x1 - x0, y1 - y0
        length = math.sqrt(ex * ex + ey * ey)
        if length == 0.0:
            continue
        nx, ny = side * ey / length * hw, -side * ex / length * hw
        out.append((x0 + nx, y0 + ny, x1 + nx, y1 + ny, hw, owner))
    return out


def capsules_of(world: WorldSpec) -> Capsules:
    """The capsules of the world's obstacles (in order) and of its wall, if that is not a circle."""
    rows: list[tuple[float, ...]] = []
    for k, ob in enumerate(world.obstacles):
        if ob.segment is not None:
            (x0, y0), (x1, y1) = ob.segment
            rows.append((x0, y0, x1, y1, ob.segment_thickness / 2.0, k))
        elif ob.circle is not None:
            cx, cy = ob.circle.at
            rows.append((cx, cy, cx, cy, ob.circle.radius, k))
        elif ob.polygon is not None:
            rows.extend(_edges([(float(x), float(y)) for x, y in ob.polygon], outward=False, owner=k))
    if world.arena is not None and world.arena.kind != "circle":
        rows.extend(_edges(world.arena.corners(), outward=True, owner=-1))
    if not rows:
        return Capsules(_EMPTY_F, _EMPTY_F, _EMPTY_F, _EMPTY_F, _EMPTY_F, _EMPTY_I)
    arr = np.asarray(rows, dtype=np.float64)
    return Capsules(arr[:, 0].copy(), arr[:, 1].copy(), arr[:, 2].copy(), arr[:, 3].copy(), arr[:, 4].copy(),
                    arr[:, 5].astype(np.intp))


def nearest_offsets(px: F64, py: F64, caps: Capsules, k: NDArray[np.intp]) -> tuple[F64, F64, F64, F64]:
    """From each point (px, py) to capsule ``k`` (arrays of one length): the offset (dx, dy) to the
    nearest point of the core segment, its length, and the distance to the capsule's surface.

    Products, sums, one division, comparisons and one square root per pair: the same bits on every
    machine. The surface distance is negative inside the capsule.
    """
    ax, ay = caps.ax[k], caps.ay[k]
    ex = caps.bx[k] - ax
    ey = caps.by[k] - ay
    len2 = ex * ex + ey * ey
    rx = px - ax
    ry = py - ay
    dot = rx * ex + ry * ey
    t = np.where(len2 > 0, dot / np.where(len2 > 0, len2, 1.0), 0.0)
    t = np.minimum(np.maximum(t, 0.0), 1.0)
    dx = (ax + t * ex) - px
    dy = (ay + t * ey) - py
    norm = np.sqrt(dx * dx + dy * dy)
    return dx, dy, norm, norm - caps.hw[k]


@dataclass(frozen=True)
class Contacts:
    """Robot–capsule pairs closer than a reach, found once a step and shared by the obstacle sensor
    and the motion governor: world ``w``, robot ``i``, capsule ``k``; the offset (dx, dy) from the
    robot's centre to the capsule core's nearest point, its length ``norm``, and the distance
    ``surface`` from the centre to the capsule's surface. Sorted by (w, i, k)."""

    reach: float
    w: NDArray[np.intp]
    i: NDArray[np.intp]
    k: NDArray[np.intp]
    dx: F64
    dy: F64
    norm: F64
    surface: F64

    def __len__(self) -> int:
        return len(self.w)


class Arena:
    """A world's static geometry (the same in every world of a scenario) and its spatial index.

    ``circle`` is the circular wall's radius, or ``None`` for a rectangle or polygon arena (whose
    wall is among the capsules).
    """

    def __init__(self, world: WorldSpec, reach: float) -> None:
        self.circle: float | None = world.circle_radius if world.arena_kind == "circle" else None
        self.caps = capsules_of(world)
        self.reach = float(reach)
        m = len(self.caps)
        # sample points along every capsule, no further apart than ``spacing``: a centre within
        # ``reach`` of a capsule's surface lies within reach + spacing / 2 + hw of a sample of a
        # segment's core, or reach + spacing / 2 of a sample on a disc's rim
        self.spacing = max(self.reach, 1e-3)
        xs: list[F64] = []
        ys: list[F64] = []
        owners: list[NDArray[np.intp]] = []
        core_hw = 0.0
        for c in range(m):
            ax, ay, bx, by = (float(v[c]) for v in (self.caps.ax, self.caps.ay, self.caps.bx, self.caps.by))
            hw = float(self.caps.hw[c])
            length = math.sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay))
            if length == 0.0:  # a disc: points on its rim
                count = max(8, math.ceil(2.0 * math.pi * hw / self.spacing) + 1)
                sin, cos = pmath.sincos(2.0 * math.pi * np.arange(count) / count)
                xs.append(ax + hw * cos)
                ys.append(ay + hw * sin)
            else:
                count = math.ceil(length / self.spacing) + 1
                t = np.linspace(0.0, 1.0, count)
                xs.append(ax + t * (bx - ax))
                ys.append(ay + t * (by - ay))
                core_hw = max(core_hw, hw)
            owners.append(np.full(count, c, dtype=np.intp))
        self.sample_owner = np.concatenate(owners) if owners else _EMPTY_I
        samples = np.stack([np.concatenate(xs), np.concatenate(ys)], axis=1) if xs else np.zeros((0, 2))
        self.tree = cKDTree(samples) if len(samples) else None
        # the chord between two rim samples is a little shorter than their arc: 1 % and 1 µm spare
        self.query_radius = (self.reach + self.spacing / 2.0 + core_hw) * 1.01 + 1e-6
        self._build_cells(samples)

    def _build_cells(self, samples: F64) -> None:
        """A table of square cells over the samples' box (grown by the query radius): each cell
        lists, ascending, every capsule with a sample within the query radius of any point of the
        cell. Built once, through the k-d tree (one query per cell centre, the radius grown by half
        the cell's diagonal); a step then looks each robot's cell up instead of querying the tree."""
        self.cell_origin = (0.0, 0.0)
        self.cell_shape = (0, 0)
        self.cell_size = 1.0
        self.cell_ptr = np.zeros(1, dtype=np.intp)
        self.cell_caps = _EMPTY_I
        if self.tree is None:
            return
        q = self.query_radius
        lo = samples.min(axis=0) - q
        hi = samples.max(axis=0) + q
        extent = float(max(hi[0] - lo[0], hi[1] - lo[1]))
        size = max(q, extent / 1024.0)  # at most about a million cells, however large the arena
        nx = math.ceil(float(hi[0] - lo[0]) / size) + 1
        ny = math.ceil(float(hi[1] - lo[1]) / size) + 1
        cx = float(lo[0]) + size * (np.arange(nx) + 0.5)
        cy = float(lo[1]) + size * (np.arange(ny) + 0.5)
        centres = np.stack(np.meshgrid(cx, cy, indexing="ij"), axis=-1).reshape(-1, 2)
        lists = self.tree.query_ball_point(centres, q + size * 0.7072)  # half a diagonal, and spare
        per_cell = [np.unique(self.sample_owner[np.asarray(x, dtype=np.intp)]) for x in lists]
        counts = np.fromiter((len(x) for x in per_cell), dtype=np.intp, count=len(per_cell))
        self.cell_ptr = np.zeros(len(per_cell) + 1, dtype=np.intp)
        np.cumsum(counts, out=self.cell_ptr[1:])
        self.cell_caps = np.concatenate(per_cell).astype(np.intp) if counts.sum() else _EMPTY_I
        self.cell_origin = (float(lo[0]), float(lo[1]))
        self.cell_shape = (nx, ny)
        self.cell_size = size

    @property
    def has_capsules(self) -> bool:
        return len(self.caps) > 0

    def contacts(self, pos: F64) -> Contacts:
        """Every (world, robot, capsule) with the robot's centre within ``reach`` of the capsule's
        surface, for positions (worlds, n, 2); the cell table proposes, :func:`nearest_offsets` decides."""
        n = pos.shape[1]
        flat = pos.reshape(-1, 2)
        if self.tree is None or len(flat) == 0:
            return Contacts(self.reach, _EMPTY_I, _EMPTY_I, _EMPTY_I, _EMPTY_F, _EMPTY_F, _EMPTY_F, _EMPTY_F)
        # each robot's cell of the table: its candidates, no library call in the step (a robot off
        # the table is further than the query radius from every sample: it has none)
        c = self.caps
        rows, k, dx, dy, norm, surface = capsule_contacts(
            np.ascontiguousarray(flat[:, 0]), np.ascontiguousarray(flat[:, 1]), float(self.cell_origin[0]),
            float(self.cell_origin[1]), float(self.cell_size), int(self.cell_shape[0]), int(self.cell_shape[1]),
            self.cell_ptr, self.cell_caps, c.ax, c.ay, c.bx, c.by, c.hw, self.reach)
        w, i = np.divmod(rows, n)
        return Contacts(self.reach, w, i, k, dx, dy, norm, surface)

    def contacts_brute(self, pos: F64) -> Contacts:
        """:meth:`contacts` by trying every robot against every capsule (for tests and checks)."""
        n = pos.shape[1]
        flat = pos.reshape(-1, 2)
        m = len(self.caps)
        rows = np.repeat(np.arange(len(flat), dtype=np.intp), m)
        k = np.tile(np.arange(m, dtype=np.intp), len(flat))
        dx, dy, norm, surface = nearest_offsets(flat[rows, 0], flat[rows, 1], self.caps, k)
        keep = surface <= self.reach
        w, i = np.divmod(rows[keep], n)
        return Contacts(self.reach, w, i, k[keep], dx[keep], dy[keep], norm[keep], surface[keep])


def point_in_polygon(x: float, y: float, corners: list[tuple[float, float]]) -> bool:
    """Whether (x, y) lies inside the polygon (even-odd rule; a point on an edge may go either way)."""
    inside = False
    for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1], strict=True):
        if (y0 > y) != (y1 > y):
            cross = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
            if x < cross:
                inside = not inside
    return inside


def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def segments_cross(p: tuple[float, float], q: tuple[float, float], r: tuple[float, float],
                   s: tuple[float, float]) -> bool:
    """Whether segments p–q and r–s share a point (touching counts)."""
    d1 = _orient(*r, *s, *p)
    d2 = _orient(*r, *s, *q)
    d3 = _orient(*p, *q, *r)
    d4 = _orient(*p, *q, *s)
    if ((d1 > 0 and d2 < 0) or (d1 < 0 and d2 > 0)) and ((d3 > 0 and d4 < 0) or (d3 < 0 and d4 > 0)):
        return True

    def on(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> bool:
        return min(a[0], b[0]) <= c[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])

    return ((d1 == 0 and on(r, s, p)) or (d2 == 0 and on(r, s, q)) or (d3 == 0 and on(p, q, r))
            or (d4 == 0 and on(p, q, s)))


def self_intersection(corners: list[tuple[float, float]]) -> tuple[int, int] | None:
    """Two edges (indices: edge e runs from corner e to corner e + 1) of the polygon that cross or
    touch although they are not neighbours, or two corners that coincide; ``None`` for a simple
    polygon."""
    m = len(corners)
    for a in range(m):
        for b in range(a + 1, m):
            if corners[a] == corners[b]:
                return a, b
    for a in range(m):
        p, q = corners[a], corners[(a + 1) % m]
        for b in range(a + 2, m):
            if a == 0 and b == m - 1:
                continue  # neighbours through the last corner
            if segments_cross(p, q, corners[b], corners[(b + 1) % m]):
                return a, b
    return None


def inside_polygon(x: F64, y: F64, corners: list[tuple[float, float]]) -> NDArray[np.bool_]:
    """:func:`point_in_polygon` for arrays of points."""
    inside = np.zeros(np.shape(x), dtype=bool)
    for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1], strict=True):
        if y0 == y1:
            continue
        spans = (y0 > y) != (y1 > y)
        cross = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
        inside ^= spans & (x < cross)
    return inside


FREE = -2
""":func:`blocked_by`'s answer for a disc that is inside the arena and clear of every obstacle."""
WALL = -1
""":func:`blocked_by`'s answer for a disc that crosses the wall or lies outside the arena."""


def blocked_by(world: WorldSpec, x: F64, y: F64, radius: float, caps: Capsules | None = None) -> NDArray[np.intp]:
    """For discs of ``radius`` centred on the points (x, y): :data:`FREE` when the disc lies inside
    the arena and overlaps no obstacle, :data:`WALL` when it crosses the wall or lies outside, else
    the index of the first obstacle (in ``world.obstacles``) it overlaps. ``caps``: the world's
    :func:`capsules_of`, when the caller holds them."""
    caps = capsules_of(world) if caps is None else caps
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    out = np.full(x.shape, FREE, dtype=np.intp)
    if world.arena_kind == "circle":
        out[np.sqrt(x * x + y * y) + radius > world.circle_radius] = WALL
    else:
        assert world.arena is not None
        out[~inside_polygon(x, y, world.arena.corners())] = WALL
    for k in range(len(caps) - 1, -1, -1):  # backwards, so that the first obstacle hit is the one kept
        idx = np.full(x.shape, k, dtype=np.intp)
        _, _, _, surface = nearest_offsets(x, y, caps, idx)
        owner = int(caps.owner[k])
        hit = (surface < radius) & (out != WALL)
        out[hit] = owner
    for k in range(len(world.obstacles) - 1, -1, -1):
        ob = world.obstacles[k]
        if ob.polygon is not None:
            corners = [(float(a), float(b)) for a, b in ob.polygon]
            out[inside_polygon(x, y, corners) & (out != WALL)] = k
    return out


def disc_problem(world: WorldSpec, at: tuple[float, float], radius: float) -> str | None:
    """Why a disc of ``radius`` centred ``at`` is not free inside the arena (the wall or the obstacle
    it meets, as a phrase), or ``None`` when it is: for checks that place things in the world (the
    nest, the start, food sources)."""
    got = int(blocked_by(world, np.asarray([float(at[0])]), np.asarray([float(at[1])]), radius)[0])
    if got == FREE:
        return None
    if got == WALL:
        return "it crosses the arena's wall or lies outside the arena"
    return f"it overlaps obstacle {got} (world.obstacles[{got}], a {world.obstacles[got].kind})"
