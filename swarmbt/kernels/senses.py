"""The sense stage's per-robot tests: at the nest, at the one endless food source, and a robot or
the circular wall ahead (:mod:`swarmbt.world.senses` states the sensors).

Each robot (one flat row of ``x``, ``y`` and its heading's ``cos_h``, ``sin_h``):

* **at the nest** -- ``sqrt((x - nest_x)² + (y - nest_y)²) <= nest_reach`` (the nest's radius plus
  the body's);
* **at the food** (``food_reach`` not NaN) -- the same against its world's food centre;
* **ahead** -- a near pair (``receivers`` rows, distances and world-frame offsets) within
  ``reach`` whose sender lies within the forward cone, ``cos_h·dx + sin_h·dy >= cone·dist``;
  or, where ``wall`` is finite, the circular wall within ``wall_reach`` of the centre's distance
  from the wall with the outward direction in the cone.

Flags only, from IEEE basic operations in the order the NumPy reference writes them: the twin
gives the same flags for every input. The reference is the NumPy code the world ran before.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from swarmbt.kernels._compile import choose, compiled

F64 = NDArray[np.float64]
IntArray = NDArray[np.intp]
Bools = NDArray[np.bool_]


def proximity_reference(x: F64, y: F64, cos_h: F64, sin_h: F64, n: int, nest_x: float, nest_y: float,
                        nest_reach: float, food_x: F64, food_y: F64, food_reach: float, receivers: IntArray,
                        dist: F64, dx: F64, dy: F64, reach: float, cone: float, wall: float,
                        wall_reach: float) -> tuple[Bools, Bools, Bools]:
    """``(at_nest, at_food, ahead)`` per row (module docstring); ``food_x``, ``food_y`` per world
    of ``n`` rows each; ``at_food`` all False when ``food_reach`` is NaN."""
    nx = x - nest_x
    ny = y - nest_y
    at_nest = np.sqrt(nx * nx + ny * ny) <= nest_reach
    world = np.arange(len(x)) // max(n, 1)
    fx = x - food_x[world]
    fy = y - food_y[world]
    at_food = np.sqrt(fx * fx + fy * fy) <= food_reach
    ahead = np.zeros(len(x), dtype=bool)
    if len(receivers):
        rel_x = cos_h[receivers] * dx + sin_h[receivers] * dy
        hit = (dist <= reach) & (rel_x >= cone * dist)
        ahead[receivers[hit]] = True
    if math.isfinite(wall):
        d = np.sqrt(x**2 + y**2)
        outward = (cos_h * x + sin_h * y) / np.where(d > 0, d, 1.0)
        ahead |= ((wall - d) <= wall_reach) & (outward >= cone)
    return at_nest, at_food, ahead


@compiled
def _proximity_compiled(x: F64, y: F64, cos_h: F64, sin_h: F64, n: int, nest_x: float, nest_y: float,
                        nest_reach: float, food_x: F64, food_y: F64, food_reach: float, receivers: IntArray,
                        dist: F64, dx: F64, dy: F64, reach: float, cone: float, wall: float,
                        wall_reach: float) -> tuple[Bools, Bools, Bools]:
    m = len(x)
    at_nest = np.empty(m, dtype=np.bool_)
    at_food = np.empty(m, dtype=np.bool_)
    ahead = np.zeros(m, dtype=np.bool_)
    circle = math.isfinite(wall)
    per = max(n, 1)
    for r in range(m):
        nx = x[r] - nest_x
        ny = y[r] - nest_y
        at_nest[r] = math.sqrt(nx * nx + ny * ny) <= nest_reach
        w = r // per
        fx = x[r] - food_x[w]
        fy = y[r] - food_y[w]
        at_food[r] = math.sqrt(fx * fx + fy * fy) <= food_reach
        if circle:
            d = math.sqrt(x[r] * x[r] + y[r] * y[r])
            outward = (cos_h[r] * x[r] + sin_h[r] * y[r]) / (d if d > 0 else 1.0)
            if (wall - d) <= wall_reach and outward >= cone:
                ahead[r] = True
    for p in range(len(receivers)):
        r = receivers[p]
        rel_x = cos_h[r] * dx[p] + sin_h[r] * dy[p]
        if dist[p] <= reach and rel_x >= cone * dist[p]:
            ahead[r] = True
    return at_nest, at_food, ahead


proximity = choose(proximity_reference, _proximity_compiled)
"""``proximity(x, y, cos_h, sin_h, n, nest_x, nest_y, nest_reach, food_x, food_y, food_reach,
receivers, dist, dx, dy, reach, cone, wall, wall_reach) -> (at_nest, at_food, ahead)``."""

__all__ = ["proximity", "proximity_reference"]
