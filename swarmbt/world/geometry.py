"""Pairwise geometry within each world, computed once per step and shared by senses and radio."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

_EMPTY: NDArray[np.intp] = np.zeros(0, dtype=np.intp)
_NO_PAIRS: tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]] = (_EMPTY, _EMPTY, _EMPTY)


@dataclass
class Pairwise:
    """Relative positions of every robot pair of each world, in each receiver's own frame.

    Arrays are (worlds, n, n): entry [w, i, j] is robot j as seen by robot i.
    """

    dist: NDArray[np.float64]
    dx: NDArray[np.float64]  # world frame: position of j minus position of i
    dy: NDArray[np.float64]
    rel_x: NDArray[np.float64]
    rel_y: NDArray[np.float64]
    near_range: float = 0.0
    near: tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]] = field(default_factory=lambda: _NO_PAIRS)
    """(world, i, j) of every ordered pair closer than ``near_range`` (self excluded): the few pairs
    that proximity sensing and the motion governor look at."""


def pairwise(pos: NDArray[np.float64], heading: NDArray[np.float64], near_range: float = 0.0) -> Pairwise:
    """Distances and receiver-frame offsets for positions (W, n, 2) and headings (W, n)."""
    dx = pos[:, None, :, 0] - pos[:, :, None, 0]
    dy = pos[:, None, :, 1] - pos[:, :, None, 1]
    c = np.cos(heading)[:, :, None]
    s = np.sin(heading)[:, :, None]
    rel_x = c * dx + s * dy
    rel_y = c * dy - s * dx
    dist = np.sqrt(dx * dx + dy * dy)
    near = _NO_PAIRS
    if near_range > 0:
        w, i, j = np.nonzero(dist < near_range)
        keep = i != j
        near = (w[keep], i[keep], j[keep])
    return Pairwise(dist=dist, dx=dx, dy=dy, rel_x=rel_x, rel_y=rel_y, near_range=near_range, near=near)
