"""Where things start: the food sources and the robots' starting cluster around the nest.

All robots start as a tight hexagonal cluster around the nest (the paper: "all robots start ...
clustered around the nest"), rotated by a random angle per world and with random headings, drawn
from the world's seed so that a world's start never depends on the batch it runs in.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath, rng
from swarmbt.scenario.model import Scenario

_FOOD = rng.stream_id("layout/food")
_ROTATE = rng.stream_id("layout/rotate")
_HEADING = rng.stream_id("layout/heading")


def pullers_of(local: NDArray[np.intp], n: int, pullers: int) -> NDArray[np.bool_]:
    """Which robots hold a compass and pull the sweeper's line: the last ``pullers`` of each world.

    ``local`` is each row's robot index within its world (of ``n``). The start cluster is filled
    from the nest outward (robot 0 on the nest), so the last robots stand on its rim, where a puller
    can leave it. The simulation and the test harness both ask here, so a node tested in the
    harness meets its pullers where a run puts them.
    """
    return np.asarray(local >= n - pullers)


def food_positions(scenario: Scenario, seeds: NDArray[np.uint64]) -> NDArray[np.float64]:
    """(worlds, 2): the centre of each world's first food source (see :func:`source_positions`)."""
    return source_positions(scenario, seeds)[:, 0, :]


def source_positions(scenario: Scenario, seeds: NDArray[np.uint64]) -> NDArray[np.float64]:
    """(worlds, sources, 2): the centre of every food source of each world.

    A source is ``at`` a point, or ``distance`` metres from the nest's centre (``world.nest.at``)
    at ``bearing``. A random bearing is drawn from the world's seed, each source its own draw (the
    source's index in the list): source 0's draw is the one a single source has always had.
    """
    nest = scenario.world.nest.at
    out = np.empty((len(seeds), len(scenario.world.sources), 2), dtype=np.float64)
    for k, food in enumerate(scenario.world.sources):
        if food.at is not None:
            out[:, k, 0], out[:, k, 1] = food.at
            continue
        if food.bearing == "random":
            bearing = 2.0 * np.pi * rng.uniform(seeds, 0, _FOOD, k)
        else:
            bearing = np.full(len(seeds), float(food.bearing))
        sin, cos = pmath.sincos(bearing)
        out[:, k, 0], out[:, k, 1] = food.distance * cos, food.distance * sin
        if nest != (0.0, 0.0):  # the paper's nest at the origin adds nothing (not even to a -0.0)
            out[:, k, 0] += nest[0]
            out[:, k, 1] += nest[1]
    return out


def hex_cluster(n: int, spacing: float) -> NDArray[np.float64]:
    """The ``n`` points of a hexagonal lattice nearest the origin (ties broken by angle)."""
    rings = int(np.ceil(np.sqrt(n))) + 2
    pts = []
    for i in range(-rings, rings + 1):
        for j in range(-rings, rings + 1):
            pts.append((spacing * (i + 0.5 * j), spacing * (np.sqrt(3.0) / 2.0) * j))
    arr = np.asarray(pts, dtype=np.float64)
    r = np.round(pmath.hypot(arr[:, 0], arr[:, 1]), 9)
    ang = np.round(pmath.atan2(arr[:, 1], arr[:, 0]), 9)
    order = np.lexsort((ang, r))
    return arr[order[:n]]


def start_poses(scenario: Scenario, seeds: NDArray[np.uint64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Positions (worlds, n, 2) and headings (worlds, n) at step 0."""
    n = scenario.swarm.robots
    base = hex_cluster(n, scenario.swarm.start_spacing)
    theta = 2.0 * np.pi * rng.uniform(seeds, 0, _ROTATE, 0)  # (W,)
    s, c = pmath.sincos(theta)
    s, c = s[:, None], c[:, None]
    x = c * base[None, :, 0] - s * base[None, :, 1]
    y = s * base[None, :, 0] + c * base[None, :, 1]
    pos = np.stack([x, y], axis=2)
    robots = np.arange(n, dtype=np.uint64)
    heading = 2.0 * np.pi * rng.uniform(seeds[:, None], 0, _HEADING, robots[None, :]) - np.pi
    return pos, heading
