"""Robot–capsule contacts: which robots are near an obstacle or a non-circular wall, and what the
obstacle sensor and the motion governor make of them (:mod:`swarmbt.world.arena`,
:mod:`swarmbt.world.senses`, :mod:`swarmbt.world.motion` state the rules).

* :func:`capsule_contacts` -- each robot (flat rows ``x``, ``y``) looks its cell of the arena's
  table up (``cell_ptr``/``cell_caps``: the capsules that may lie within reach of the cell), and
  each candidate capsule ``k`` gives the offset to the nearest point of its core segment (``t``
  clamped to [0, 1], 0 for a segment of length 0), the offset's length and the distance to the
  capsule's surface; the pairs with the surface within ``reach`` are kept, by row then by the
  table's order.
* :func:`contacts_ahead` -- a contact whose surface lies within ``ahead_reach`` and whose
  direction lies within the forward cone (``cos·dx + sin·dy >= cone·norm``) sets its row's flag.
* :func:`contact_speed_caps` -- each contact the robot closes on (closing speed above 1e-9) caps
  its row at ``max(surface - body, 0) / closing``, the smallest cap winning (NaN winning, as
  NumPy's ``minimum`` lets it).

IEEE basic operations and one square root, in the order the NumPy reference writes them: the twin
gives the same bits for every input, degenerate capsules (zero and subnormal lengths) included.
The references are the NumPy code the world ran before.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from swarmbt.kernels._compile import choose, compiled

F64 = NDArray[np.float64]
IntArray = NDArray[np.intp]
Bools = NDArray[np.bool_]
Found = tuple[IntArray, IntArray, F64, F64, F64, F64]


def capsule_contacts_reference(x: F64, y: F64, origin_x: float, origin_y: float, size: float, nx: int, ny: int,
                               cell_ptr: IntArray, cell_caps: IntArray, ax: F64, ay: F64, bx: F64, by: F64,
                               hw: F64, reach: float) -> Found:
    """``(rows, k, dx, dy, norm, surface)`` of every robot row within ``reach`` of capsule ``k``."""
    gx = np.floor((x - origin_x) / size)
    gy = np.floor((y - origin_y) / size)
    inside = (gx >= 0) & (gx < nx) & (gy >= 0) & (gy < ny)
    cell = np.where(inside, gx * ny + gy, 0.0).astype(np.intp)
    first = cell_ptr[cell]
    counts = np.where(inside, cell_ptr[cell + 1] - first, 0)
    near = np.flatnonzero(counts)
    counts = counts[near]
    total = int(counts.sum())
    rows = np.repeat(near, counts)
    starts = np.cumsum(counts) - counts
    offset = np.arange(total, dtype=np.intp) - np.repeat(starts, counts)
    k = cell_caps[np.repeat(first[near], counts) + offset]
    dx, dy, norm, surface = nearest_offsets_reference(x[rows], y[rows], ax[k], ay[k], bx[k], by[k], hw[k])
    keep = surface <= reach
    return rows[keep], k[keep], dx[keep], dy[keep], norm[keep], surface[keep]


def nearest_offsets_reference(px: F64, py: F64, ax: F64, ay: F64, bx: F64, by: F64,
                              hw: F64) -> tuple[F64, F64, F64, F64]:
    """From each point P to its capsule (arrays of one length): the offset to the core's nearest
    point, its length, and the distance to the surface (negative inside)."""
    ex = bx - ax
    ey = by - ay
    len2 = ex * ex + ey * ey
    rx = px - ax
    ry = py - ay
    dot = rx * ex + ry * ey
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(len2 > 0, dot / np.where(len2 > 0, len2, 1.0), 0.0)
    t = np.minimum(np.maximum(t, 0.0), 1.0)
    dx = (ax + t * ex) - px
    dy = (ay + t * ey) - py
    norm = np.sqrt(dx * dx + dy * dy)
    return dx, dy, norm, norm - hw


@compiled
def _capsule_contacts_compiled(x: F64, y: F64, origin_x: float, origin_y: float, size: float, nx: int, ny: int,
                               cell_ptr: IntArray, cell_caps: IntArray, ax: F64, ay: F64, bx: F64, by: F64,
                               hw: F64, reach: float) -> Found:
    m = len(x)
    first = np.zeros(m, dtype=np.intp)
    count = np.zeros(m, dtype=np.intp)
    total = 0
    for r in range(m):
        gx = np.floor((x[r] - origin_x) / size)
        gy = np.floor((y[r] - origin_y) / size)
        if gx >= 0 and gx < nx and gy >= 0 and gy < ny:
            cell = int(gx) * ny + int(gy)
            first[r] = cell_ptr[cell]
            count[r] = cell_ptr[cell + 1] - cell_ptr[cell]
            total += count[r]
    rows = np.empty(total, dtype=np.intp)
    ks = np.empty(total, dtype=np.intp)
    out_dx = np.empty(total)
    out_dy = np.empty(total)
    out_norm = np.empty(total)
    out_surface = np.empty(total)
    kept = 0
    for r in range(m):
        for j in range(first[r], first[r] + count[r]):
            k = cell_caps[j]
            a_x = ax[k]
            a_y = ay[k]
            ex = bx[k] - a_x
            ey = by[k] - a_y
            len2 = ex * ex + ey * ey
            rx = x[r] - a_x
            ry = y[r] - a_y
            dot = rx * ex + ry * ey
            t = dot / len2 if len2 > 0 else 0.0
            if t < 0.0:
                t = 0.0
            if t > 1.0:
                t = 1.0
            dx = (a_x + t * ex) - x[r]
            dy = (a_y + t * ey) - y[r]
            norm = math.sqrt(dx * dx + dy * dy)
            surface = norm - hw[k]
            if surface <= reach:
                rows[kept] = r
                ks[kept] = k
                out_dx[kept] = dx
                out_dy[kept] = dy
                out_norm[kept] = norm
                out_surface[kept] = surface
                kept += 1
    return rows[:kept], ks[:kept], out_dx[:kept], out_dy[:kept], out_norm[:kept], out_surface[:kept]


def contacts_ahead_reference(rows: IntArray, dx: F64, dy: F64, norm: F64, surface: F64, cos_h: F64, sin_h: F64,
                             ahead_reach: float, cone: float, m: int) -> Bools:
    """(m,) flags: a contact within ``ahead_reach`` and the forward cone (module docstring)."""
    out = np.zeros(m, dtype=np.bool_)
    toward = cos_h[rows] * dx + sin_h[rows] * dy
    hit = (surface <= ahead_reach) & (toward >= cone * norm)
    out[rows[hit]] = True
    return out


@compiled
def _contacts_ahead_compiled(rows: IntArray, dx: F64, dy: F64, norm: F64, surface: F64, cos_h: F64, sin_h: F64,
                             ahead_reach: float, cone: float, m: int) -> Bools:
    out = np.zeros(m, dtype=np.bool_)
    for p in range(len(rows)):
        r = rows[p]
        toward = cos_h[r] * dx[p] + sin_h[r] * dy[p]
        if surface[p] <= ahead_reach and toward >= cone * norm[p]:
            out[r] = True
    return out


def contact_speed_caps_reference(cap: F64, rows: IntArray, dx: F64, dy: F64, norm: F64, surface: F64,
                                 cos_h: F64, sin_h: F64, body_radius: float) -> F64:
    """``cap`` (flat, one per row; a new array) lowered by every contact the robot closes on."""
    out = cap.copy()
    safe = np.where(norm > 0, norm, 1.0)
    closing = (cos_h[rows] * dx + sin_h[rows] * dy) / safe
    gap = np.maximum(surface - body_radius, 0.0)
    toward = closing > 1e-9
    np.minimum.at(out, rows[toward], gap[toward] / closing[toward])
    return out


@compiled
def _contact_speed_caps_compiled(cap: F64, rows: IntArray, dx: F64, dy: F64, norm: F64, surface: F64,
                                 cos_h: F64, sin_h: F64, body_radius: float) -> F64:
    out = cap.copy()
    for p in range(len(rows)):
        r = rows[p]
        safe = norm[p] if norm[p] > 0 else 1.0
        closing = (cos_h[r] * dx[p] + sin_h[r] * dy[p]) / safe
        if closing > 1e-9:
            gap = surface[p] - body_radius
            if not (gap >= 0.0 or gap != gap):  # NumPy's maximum: NaN stays NaN
                gap = 0.0
            value = gap / closing
            now = out[r]
            if not (now <= value or now != now):  # NumPy's minimum: NaN wins, ties keep the first
                out[r] = value
    return out


capsule_contacts = choose(capsule_contacts_reference, _capsule_contacts_compiled)
"""``capsule_contacts(x, y, origin_x, origin_y, size, nx, ny, cell_ptr, cell_caps, ax, ay, bx, by, hw,
reach) -> (rows, k, dx, dy, norm, surface)``."""

contacts_ahead = choose(contacts_ahead_reference, _contacts_ahead_compiled)
"""``contacts_ahead(rows, dx, dy, norm, surface, cos_h, sin_h, ahead_reach, cone, m) -> flags (m,)``."""

contact_speed_caps = choose(contact_speed_caps_reference, _contact_speed_caps_compiled)
"""``contact_speed_caps(cap, rows, dx, dy, norm, surface, cos_h, sin_h, body_radius) -> caps``."""

__all__ = ["capsule_contacts", "capsule_contacts_reference", "contact_speed_caps", "contact_speed_caps_reference",
           "contacts_ahead", "contacts_ahead_reference", "nearest_offsets_reference"]
