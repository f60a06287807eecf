"""The plain reference the pair lists are tested against: every pair of every world, in a few lines.

Worlds are (worlds, n, 2) positions; the arrays are (worlds, n, n), entry [w, i, j] being robot j
as seen by robot i, written as the obvious NumPy expressions (no index, no pruning, no reuse). The
pair lists (:mod:`swarmbt.world.neighbours`, :func:`swarmbt.world.radio.hear`) must give these
values bit for bit at every pair they keep, and keep exactly the pairs these masks hold.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarmbt import pmath, rng


@dataclass(frozen=True)
class AllPairs:
    dx: np.ndarray  # x[j] - x[i], world frame
    dy: np.ndarray
    dist: np.ndarray  # sqrt(dx * dx + dy * dy)
    rel_x: np.ndarray  # robot j ahead of robot i, in i's frame
    rel_y: np.ndarray  # robot j to the left of robot i
    bearing: np.ndarray

    def rows(self, name: str) -> np.ndarray:
        """(rows, n): the array ``name``, one row per receiver."""
        a = getattr(self, name)
        return a.reshape(-1, a.shape[-1])


def all_pairs(pos: np.ndarray, heading: np.ndarray | None = None) -> AllPairs:
    """Every pair's offset, distance and, given the headings (worlds, n), relative position and bearing."""
    x, y = pos[:, :, 0], pos[:, :, 1]
    dx = x[:, None, :] - x[:, :, None]
    dy = y[:, None, :] - y[:, :, None]
    dist = np.sqrt(dx * dx + dy * dy)
    sin, cos = pmath.sincos(np.zeros(x.shape) if heading is None else heading)
    c, s = cos[:, :, None], sin[:, :, None]
    rel_x = c * dx + s * dy
    rel_y = c * dy - s * dx
    with np.errstate(all="ignore"):  # a robot's own and coincident pairs: atan2(0, 0)
        bearing = pmath.atan2(rel_y, rel_x)
    return AllPairs(dx, dy, dist, rel_x, rel_y, bearing)


def not_self(worlds: int, n: int) -> np.ndarray:
    """(rows, n): False at each robot's own column."""
    return ~np.tile(np.eye(n, dtype=bool), (worlds, 1))


def within(pos: np.ndarray, radius: float, *, strict: bool = False) -> np.ndarray:
    """(rows, n): the pairs at most ``radius`` apart (closer than it with ``strict``), self excluded."""
    worlds, n, _ = pos.shape
    d = all_pairs(pos).rows("dist")
    return ((d < radius) if strict else (d <= radius)) & not_self(worlds, n)


def heard(pos: np.ndarray, comm_range: float, loss: float, seeds: np.ndarray, step: int) -> np.ndarray:
    """(rows, n): who hears whom, each link in range kept when its own draw (world seed, step,
    ``radio/loss``, i × n + j) is at least ``loss``."""
    worlds, n, _ = pos.shape
    out = within(pos, comm_range)
    if loss > 0:
        link = np.arange(n, dtype=np.uint64)[:, None] * np.uint64(n) + np.arange(n, dtype=np.uint64)[None, :]
        u = rng.uniform(np.asarray(seeds, dtype=np.uint64)[:, None, None], step, rng.stream_id("radio/loss"),
                        link[None, :, :])
        out &= (u >= loss).reshape(worlds * n, n)
    return out


def bits(a: np.ndarray) -> np.ndarray:
    """The float64 values of ``a`` as integers, to compare bit for bit (NaNs, signed zeros)."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.int64)
