"""Where things start: the food sources and the robots' starting cluster around the nest.

All robots start as a tight hexagonal cluster around the nest (the paper: "all robots start ...
clustered around the nest"), rotated by a random angle per world and with random headings, drawn
from the world's seed so that a world's start never depends on the batch it runs in.
``swarm.start`` moves the cluster (``at``, ``spacing``) or scatters the robots at random over a
disc (``scatter``): rejection sampling, each robot's attempts numbered draws of the world's seed,
so a world's start is still its own.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath, rng
from swarmbt.errors import ScenarioError
from swarmbt.world.arena import FREE, blocked_by, capsules_of

if TYPE_CHECKING:
    from swarmbt.scenario.model import Scenario

_FOOD = rng.stream_id("layout/food")
_ROTATE = rng.stream_id("layout/rotate")
_HEADING = rng.stream_id("layout/heading")
_SCATTER = rng.stream_id("layout/scatter")

SCATTER_GAP = 1.1
"""A scattered robot's centre keeps this many body radii from any obstacle or wall, and twice as
many from another robot's centre: bodies start apart, never touching."""
SCATTER_ATTEMPTS = 4096
"""Draws a scattered robot may take to find free ground before the start is declared impossible."""
_BATCH = 32  # attempts tried at once per robot (the first free one, in draw order, is kept)


def nest_position(scenario: Scenario) -> tuple[float, float]:
    """The nest's centre [x, y] (``world.nest.at``): food placed by distance and bearing is measured
    from here."""
    x, y = scenario.world.nest.at
    return float(x), float(y)


def start_centre(scenario: Scenario) -> tuple[float, float]:
    """The start cluster's centre: ``swarm.start.at``, or the nest."""
    start = scenario.swarm.start
    if start is not None and start.at is not None:
        return float(start.at[0]), float(start.at[1])
    return nest_position(scenario)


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
    start = scenario.swarm.start
    if start is not None and start.scatter is not None:
        pos = scatter(scenario, seeds)
    else:
        base = hex_cluster(n, scenario.swarm.spacing)
        theta = 2.0 * np.pi * rng.uniform(seeds, 0, _ROTATE, 0)  # (W,)
        s, c = pmath.sincos(theta)
        s, c = s[:, None], c[:, None]
        x = c * base[None, :, 0] - s * base[None, :, 1]
        y = s * base[None, :, 0] + c * base[None, :, 1]
        cx, cy = start_centre(scenario)
        if (cx, cy) != (0.0, 0.0):  # the paper's cluster, around the origin, is left untouched
            x = x + cx
            y = y + cy
        pos = np.stack([x, y], axis=2)
    robots = np.arange(n, dtype=np.uint64)
    heading = 2.0 * np.pi * rng.uniform(seeds[:, None], 0, _HEADING, robots[None, :]) - np.pi
    return pos, heading


def scatter(scenario: Scenario, seeds: NDArray[np.uint64]) -> NDArray[np.float64]:
    """(worlds, n, 2): robots placed one after another at random in ``swarm.start.scatter``'s disc.

    Robot ``i``'s attempt ``k`` is the point (2u − 1, 2v − 1) × radius from the disc's centre, u and
    v the draws 2k and 2k + 1 of stream ``layout/scatter`` for robot ``i`` at step 0; the first
    attempt inside the disc, clear of the arena's wall and obstacles by :data:`SCATTER_GAP` body
    radii and of every robot already placed by twice that, is kept. A robot that finds no place in
    :data:`SCATTER_ATTEMPTS` attempts makes the start impossible: a :class:`ScenarioError` at
    ``swarm.start.scatter``.
    """
    start = scenario.swarm.start
    assert start is not None and start.scatter is not None
    disc = start.scatter
    cx, cy = float(disc.at[0]), float(disc.at[1])
    radius = float(disc.radius)
    r = scenario.swarm.body_radius
    n = scenario.swarm.robots
    worlds = len(seeds)
    caps = capsules_of(scenario.world)
    clear = SCATTER_GAP * r
    apart2 = (2.0 * SCATTER_GAP * r) ** 2
    pos = np.full((worlds, n, 2), np.nan)
    prefix = rng.prefix_u64(seeds, 0, _SCATTER)  # (worlds,)
    for i in range(n):
        todo = np.arange(worlds)
        for first in range(0, SCATTER_ATTEMPTS, _BATCH):
            draws = [d for k in range(first, first + _BATCH) for d in (2 * k, 2 * k + 1)]
            bits = rng.finish_draws_u64(prefix[todo], np.uint64(i), draws)
            u = np.stack([rng.to_unit(b) for b in bits[0::2]], axis=1)  # (todo, batch)
            v = np.stack([rng.to_unit(b) for b in bits[1::2]], axis=1)
            ox = (2.0 * u - 1.0) * radius
            oy = (2.0 * v - 1.0) * radius
            ok = ox * ox + oy * oy <= radius * radius
            x = cx + ox
            y = cy + oy
            ok &= blocked_by(scenario.world, x, y, clear, caps) == FREE
            if i:
                px = pos[todo, :i, 0][:, None, :]
                py = pos[todo, :i, 1][:, None, :]
                ddx = x[:, :, None] - px
                ddy = y[:, :, None] - py
                ok &= ((ddx * ddx + ddy * ddy) >= apart2).all(axis=2)
            found = ok.any(axis=1)
            pick = np.argmax(ok, axis=1)
            got = todo[found]
            rows = np.flatnonzero(found)
            pos[got, i, 0] = x[rows, pick[rows]]
            pos[got, i, 1] = y[rows, pick[rows]]
            todo = todo[~found]
            if len(todo) == 0:
                break
        if len(todo):
            raise ScenarioError(
                f"cannot scatter {n} robots in the disc of radius {radius} m at [{cx}, {cy}]: robot {i} found no "
                f"free place in {SCATTER_ATTEMPTS} attempts (seed {int(seeds[todo[0]])}); give a larger disc",
                ("swarm", "start", "scatter"),
            )
    return pos
