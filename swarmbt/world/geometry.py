"""The pair arithmetic every per-pair value of a world is computed with, and :class:`NearPairs`.

Who is near whom is a list of pairs (:mod:`swarmbt.world.neighbours`); this module holds the few
formulas those pairs are measured with -- a sender's coordinates in its receiver's frame
(:func:`ahead_of`, :func:`left_of`) and the exact range test on squared distances
(:func:`_sqrt_at_most`, kept with the search kernel, :mod:`swarmbt.kernels.search`) -- and the
near pairs the proximity sensor and the motion governor read.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from swarmbt.kernels.search import _sqrt_at_most

__all__ = ["NearPairs", "_sqrt_at_most", "ahead_of", "left_of"]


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
