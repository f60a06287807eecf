"""The pair arithmetic every per-pair value of a world is computed with, and :class:`NearPairs`.

Who is near whom is a list of pairs (:mod:`swarmbt.world.neighbours`); this module holds the few
formulas those pairs are measured with -- a sender's coordinates in its receiver's frame
(:func:`ahead_of`, :func:`left_of`) and the exact range test on squared distances
(:func:`_sqrt_at_most`) -- and the near pairs the proximity sensor and the motion governor read.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


def ahead_of(
    c: NDArray[np.float64], s: NDArray[np.float64], dx: NDArray[np.float64], dy: NDArray[np.float64]
) -> NDArray[np.float64]:
    """How far the offset (dx, dy) lies ahead of a robot heading (c, s) = (cos, sin): ``c·dx + s·dy``.

    The one formula for a sender's forward coordinate in its receiver's frame, for every pair of
    :class:`~swarmbt.world.neighbours.Neighbours` (the second product is added into the first in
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


@dataclass(frozen=True)
class NearPairs:
    """The ordered pairs (world, i, j) of robots closer than ``near_range`` (self excluded), in C
    order (worlds, then receivers, then senders ascending), with the distance and the world-frame
    offset of each: what the proximity sensor and the motion governor look at.

    Built by :meth:`swarmbt.world.neighbours.Neighbours.near_pairs` (``dx = x[j] - x[i]``,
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
