"""Checks of the food sources and the stop rules that depend on them, once the format is valid.

* every source must lie inside the arena and clear of every obstacle -- for a random bearing,
  wherever the draw puts it (the whole ring of places ``distance`` from the nest);
* a source that appears after the step cap never appears (a warning: ``run --steps`` may raise the
  cap);
* ``stop.food_gone`` needs a source that can run out, and ``stop.returned`` cannot ask for more
  units than the sources hold when every one of them is finite (errors);
* ``stop.quiet_for`` as long as the run or longer can never stop it (a warning).

The geometry is :func:`placement_problem`, one function, so that it can give way to the arena's own
"is this disc free and inside" test when there is one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from swarmbt.errors import KeyPath, ScenarioError
from swarmbt.scenario.model import FoodSpec, Scenario, WorldSpec
from swarmbt.world.arena import point_in_polygon

Pt = tuple[float, float]


def food_problems(model: Scenario) -> tuple[list[ScenarioError], list[str]]:
    """The errors and the warnings (``key.path: text``) about the food and the stop rules."""
    errors: list[ScenarioError] = []
    notes: list[str] = []
    world = model.world
    listed = isinstance(world.food, list)
    sources = world.sources
    for k, food in enumerate(sources):
        base: KeyPath = ("world", "food", k) if listed else ("world", "food")
        where = f"food source {k}" if listed else "the food"
        problem = placement_problem(world, food)
        if problem is not None:
            key = "at" if food.at is not None else "distance"
            errors.append(ScenarioError(f"{where} {problem}", (*base, key)))
        if food.appears > model.steps:
            notes.append(f"{_shown((*base, 'appears'))}: {where} appears at step {food.appears}, "
                         f"after the step cap ({model.steps}): it never appears")
    stop = model.stop
    finite = [f for f in sources if f.finite]
    if stop.food_gone and not finite:
        errors.append(ScenarioError(
            "stop.food_gone can never hold: no food source is finite (give a source units)", ("stop", "food_gone")))
    if stop.returned is not None and len(finite) == len(sources):
        total = sum(f.units or 0 for f in finite)
        if stop.returned > total:
            errors.append(ScenarioError(
                f"stop.returned asks for {stop.returned} units home, but the sources hold {total} in all",
                ("stop", "returned")))
    if stop.quiet_for is not None and stop.quiet_for >= model.steps:
        notes.append(f"stop.quiet_for: {stop.quiet_for} quiet steps can never pass within the step cap "
                     f"({model.steps})")
    return errors, notes


def _shown(path: KeyPath) -> str:
    """``world.food[1].appears``: a key path as errors show it."""
    return "".join(f"[{p}]" if isinstance(p, int) else (f".{p}" if i else p) for i, p in enumerate(path))


def placement_problem(world: WorldSpec, food: FoodSpec) -> str | None:
    """Why ``food`` does not fit in ``world`` (outside the arena, or overlapping an obstacle), or ``None``.

    A source ``at`` a point, or at a fixed bearing, is one disc; at a random bearing it may be any
    disc centred ``distance`` from the nest, so the whole ring of them must fit.
    """
    r = food.radius
    if food.at is not None:
        centre, ring = (float(food.at[0]), float(food.at[1])), 0.0
        what = f"at {list(food.at)} (radius {r})"
    elif food.bearing == "random":
        centre, ring = (float(world.nest.at[0]), float(world.nest.at[1])), food.distance
        what = f"at {food.distance} m from the nest at a random bearing (radius {r})"
    else:
        b = float(food.bearing)
        nest = world.nest.at
        centre, ring = (nest[0] + food.distance * math.cos(b), nest[1] + food.distance * math.sin(b)), 0.0
        what = f"at {food.distance} m from the nest at bearing {b} (radius {r})"
    if world.arena_kind == "circle":
        if math.hypot(*centre) + ring + r > world.circle_radius + 1e-12:
            return f"{what} lies outside the arena (a circle of radius {world.circle_radius} m)"
    else:
        corners = world.arena.corners() if world.arena is not None else []
        if _ring_to_edges(centre, ring, corners, closed=True) < r or not _inside_polygon(
            (centre[0] + ring, centre[1]), corners
        ):
            return f"{what} lies outside the arena, or crosses its wall"
    for j, obstacle in enumerate(world.obstacles):
        if obstacle.circle is not None:
            o = obstacle.circle
            gap = abs(math.hypot(centre[0] - o.at[0], centre[1] - o.at[1]) - ring) - o.radius
            hit = gap < r
        elif obstacle.segment is not None:
            reach = r + obstacle.segment_thickness / 2
            hit = _ring_to_edges(centre, ring, list(obstacle.segment), closed=False) < reach
        else:
            corners = [(float(x), float(y)) for x, y in obstacle.polygon or []]
            hit = _ring_to_edges(centre, ring, corners, closed=True) < r or _inside_polygon(
                (centre[0] + ring, centre[1]), corners
            )
        if hit:
            return f"{what} overlaps obstacle {j} (world.obstacles[{j}])"
    return None


def _ring_to_edges(c: Pt, ring: float, points: Sequence[Pt], *, closed: bool) -> float:
    """The least distance between the circle of radius ``ring`` round ``c`` (a point for 0) and the
    edges joining ``points`` (back to the first when ``closed``)."""
    pts = [(float(x), float(y)) for x, y in points]
    pairs = list(zip(pts, pts[1:] + pts[:1] if closed else pts[1:], strict=False))
    best = math.inf
    for a, b in pairs:
        near = _point_to_segment(c, a, b)
        far = max(math.hypot(a[0] - c[0], a[1] - c[1]), math.hypot(b[0] - c[0], b[1] - c[1]))
        gap = near - ring if ring <= near else (0.0 if ring <= far else ring - far)
        best = min(best, gap)
    return best


def _point_to_segment(p: Pt, a: Pt, b: Pt) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


def _inside_polygon(p: Pt, corners: Sequence[Pt]) -> bool:
    """Whether ``p`` lies inside the polygon ``corners`` (the arena's own even-odd test)."""
    return point_in_polygon(p[0], p[1], [(float(x), float(y)) for x, y in corners])
