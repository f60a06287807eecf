"""Checks of the world's geometry: polygons, obstacles, the nest and the start fit the arena.

The pydantic model checks each number on its own; these relate shapes to each other, once, when a
scenario loads (:func:`swarmbt.scenario.checks.check_scenario` calls :func:`world_errors`). Each
error names the key to change: a polygon that crosses itself, an obstacle outside the arena, a nest
outside the arena or inside an obstacle, a start cluster that meets an obstacle or the wall, a
scatter disc too small for the robots. Worlds of the paper (:attr:`WorldSpec.is_plain`) have
nothing to check here beyond what the model already does.

Whether a disc is free inside the arena is :func:`swarmbt.world.arena.disc_problem`, for any check
that places something in the world.
"""

from __future__ import annotations

import math

import numpy as np

from swarmbt.errors import KeyPath, ScenarioError
from swarmbt.scenario.model import Scenario, WorldSpec
from swarmbt.world.arena import WALL, blocked_by, disc_problem, inside_polygon, self_intersection
from swarmbt.world.layout import SCATTER_GAP, hex_cluster, nest_position
from swarmbt.world.physics import WALL_THICKNESS

SCATTER_DENSITY = 0.3
"""The largest share of a scatter disc that the robots' keep-apart discs (radius
``SCATTER_GAP`` × body radius) may cover: random placement one by one jams near 0.55, so 0.3 leaves
every robot ample room to be placed."""


def world_errors(model: Scenario) -> list[ScenarioError]:
    """Every geometric mistake of the world and the start, each at its own key."""
    world = model.world
    if world.is_plain and model.swarm.start is None:
        return []
    errors = _polygon_errors(world)
    if errors:
        return errors  # the other checks need simple polygons
    errors += _obstacles_outside(world)
    nest = _nest_errors(world)
    errors += nest
    start = model.swarm.start
    if not nest or (start is not None and (start.at is not None or start.scatter is not None)):
        errors += _start_errors(model)  # a cluster on a misplaced nest would repeat the nest's error
    return errors


def _polygon_errors(world: WorldSpec) -> list[ScenarioError]:
    errors: list[ScenarioError] = []
    shapes: list[tuple[KeyPath, list[tuple[float, float]]]] = []
    if world.arena is not None and world.arena.polygon is not None:
        shapes.append((("world", "arena", "polygon"), world.arena.corners()))
    for k, ob in enumerate(world.obstacles):
        if ob.polygon is not None:
            shapes.append((("world", "obstacles", k, "polygon"), [(float(x), float(y)) for x, y in ob.polygon]))
    for path, corners in shapes:
        crossing = self_intersection(corners)
        if crossing is not None:
            a, b = crossing
            m = len(corners)
            if corners[a] == corners[b]:
                what = f"corners {a} and {b} are the same point {list(corners[a])}"
            else:
                what = f"edge {a} ({list(corners[a])} to {list(corners[(a + 1) % m])}) crosses edge {b} " \
                       f"({list(corners[b])} to {list(corners[(b + 1) % m])})"
            errors.append(ScenarioError(f"the polygon crosses itself: {what}", path,
                                        hint="list the corners in order around the outline"))
    return errors


def _outside(world: WorldSpec, points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The points that lie outside the arena by more than the wall's thickness."""
    xs = np.asarray([p[0] for p in points], dtype=np.float64)
    ys = np.asarray([p[1] for p in points], dtype=np.float64)
    if world.arena_kind == "circle":
        out = np.sqrt(xs * xs + ys * ys) > world.circle_radius + WALL_THICKNESS
    else:
        assert world.arena is not None
        corners = world.arena.corners()
        # a point on the wall's line, or within its thickness, is not outside
        out = ~inside_polygon(xs, ys, corners) & ~_near_wall(xs, ys, corners)
    return [p for p, o in zip(points, out.tolist(), strict=True) if o]


def _near_wall(xs: np.ndarray, ys: np.ndarray, corners: list[tuple[float, float]]) -> np.ndarray:
    """Points within the wall's thickness of the arena polygon's outline."""
    best = np.full(xs.shape, np.inf)
    for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1], strict=True):
        ex, ey = x1 - x0, y1 - y0
        len2 = ex * ex + ey * ey
        t = np.clip(((xs - x0) * ex + (ys - y0) * ey) / (len2 if len2 > 0 else 1.0), 0.0, 1.0)
        dx, dy = x0 + t * ex - xs, y0 + t * ey - ys
        best = np.minimum(best, np.sqrt(dx * dx + dy * dy))
    return np.asarray(best <= WALL_THICKNESS)


def _obstacles_outside(world: WorldSpec) -> list[ScenarioError]:
    errors: list[ScenarioError] = []
    for k, ob in enumerate(world.obstacles):
        if ob.segment is not None:
            points = [(float(x), float(y)) for x, y in ob.segment]
        elif ob.polygon is not None:
            points = [(float(x), float(y)) for x, y in ob.polygon]
        else:
            assert ob.circle is not None
            points = [(float(ob.circle.at[0]), float(ob.circle.at[1]))]
        out = _outside(world, points)
        if out:
            errors.append(ScenarioError(
                f"obstacle {k} (a {ob.kind}) lies outside the arena: {list(out[0])} is beyond the wall",
                ("world", "obstacles", k),
            ))
    return errors


def _nest_errors(world: WorldSpec) -> list[ScenarioError]:
    x, y = (float(v) for v in world.nest.at)
    got = int(blocked_by(world, np.asarray([x]), np.asarray([y]), 0.0)[0])
    if got == WALL:
        return [ScenarioError(f"the nest's centre {[x, y]} lies outside the arena", ("world", "nest", "at"))]
    if got >= 0:
        return [ScenarioError(
            f"the nest's centre {[x, y]} lies inside obstacle {got} (world.obstacles[{got}], a "
            f"{world.obstacles[got].kind})",
            ("world", "nest", "at"),
        )]
    return []


def _start_errors(model: Scenario) -> list[ScenarioError]:
    sw = model.swarm
    start = sw.start
    r = sw.body_radius
    if start is not None and start.scatter is not None:
        disc = start.scatter
        at = (float(disc.at[0]), float(disc.at[1]))
        path: KeyPath = ("swarm", "start", "scatter")
        got = int(blocked_by(model.world, np.asarray([at[0]]), np.asarray([at[1]]), 0.0)[0])
        if got == WALL:
            return [ScenarioError(f"the scatter disc's centre {list(at)} lies outside the arena", (*path, "at"))]
        need = math.sqrt(sw.robots / SCATTER_DENSITY) * SCATTER_GAP * r
        if disc.radius < need:
            return [ScenarioError(
                f"the scatter disc (radius {disc.radius} m) is too small for {sw.robots} robots of radius {r} m: "
                f"give a radius of at least {need:.3g} m",
                (*path, "radius"),
            )]
        return []
    centre = (float(start.at[0]), float(start.at[1])) if start is not None and start.at is not None \
        else nest_position(model)
    cluster = hex_cluster(sw.robots, sw.spacing)
    reach = float(np.sqrt((cluster * cluster).sum(axis=1)).max()) + r
    problem = disc_problem(model.world, centre, reach)
    if problem is None:
        return []
    where: KeyPath = ("swarm", "start", "at") if start is not None and start.at is not None else ("world", "nest", "at")
    return [ScenarioError(
        f"the start cluster of {sw.robots} robots (spacing {sw.spacing} m) around {list(centre)} does not fit: "
        f"turned any way, it needs a free disc of radius {reach:.3g} m, and {problem}",
        where,
        hint="move the cluster (swarm.start.at), space it closer, or scatter the robots (swarm.start.scatter)",
    )]
