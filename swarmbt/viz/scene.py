"""The fixed things a picture of a world draws: the arena's wall, the obstacles, the nest, the food.

Snapshots, animations and the viewer page all draw from one :class:`Scene`, built by
:func:`scene_of` from the scenario's ``world`` and the food positions the simulation reports, so
the three pictures agree on where everything is. A scene is plain data (NumPy and floats, no
plotting library): tests can check it without drawing, and the viewer page takes it as JSON
(:meth:`Scene.to_json`).

Where the food is (:func:`source_positions`) is the one place that decides which food positions
come from the simulation and which from the scenario; it is kept small so it can follow the
simulation as it learns to place more sources.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt.scenario.model import WorldSpec

Point = tuple[float, float]

WALL_MARGIN = 0.04
"""The shown square reaches this fraction beyond the arena's bounding box, so the wall is seen."""
CAP_POINTS = 9
"""Points on each round end of a drawn segment obstacle."""


@dataclass(frozen=True)
class Obstacle:
    """One obstacle as drawn: ``kind`` is ``segment``, ``polygon`` or ``circle``.

    ``points`` are a segment's two ends or a polygon's corners; ``thickness`` a segment's width;
    ``at`` and ``radius`` a circle's centre and radius.
    """

    kind: str
    points: tuple[Point, ...] = ()
    thickness: float = 0.0
    at: Point = (0.0, 0.0)
    radius: float = 0.0

    def outline(self) -> NDArray[np.float64]:
        """The obstacle's outline as a closed polygon ``(k, 2)``: a segment with round ends of half
        its thickness (as a wall body of that thickness occupies), a polygon's corners, a circle's
        rim at 64 points."""
        if self.kind == "polygon":
            return np.asarray(self.points, dtype=np.float64)
        if self.kind == "circle":
            angle = np.linspace(0.0, 2.0 * np.pi, 64, endpoint=False)
            return np.stack([self.at[0] + self.radius * np.cos(angle),
                             self.at[1] + self.radius * np.sin(angle)], axis=1)
        return segment_outline(self.points[0], self.points[1], self.thickness)

    def centre(self) -> Point:
        """A point inside the obstacle: a circle's centre, a segment's middle, a polygon's centroid."""
        if self.kind == "circle":
            return self.at
        if self.kind == "segment":
            (ax, ay), (bx, by) = self.points
            return (ax + bx) / 2.0, (ay + by) / 2.0
        return polygon_centroid(np.asarray(self.points, dtype=np.float64))


@dataclass(frozen=True)
class Source:
    """One food source as drawn: its centre, radius, the step it appears at and its units (None: endless)."""

    x: float
    y: float
    radius: float
    appears: int = 0
    units: int | None = None

    def present(self, step: int) -> bool:
        """Whether the source is there at ``step`` (``appears`` is the first step it is)."""
        return step >= self.appears


@dataclass(frozen=True)
class Scene:
    """The arena, obstacles, nest and food sources of one world."""

    arena_kind: str
    """``circle``, ``rectangle`` or ``polygon``."""
    arena_radius: float
    """A circle arena's radius (0 for the others)."""
    corners: tuple[Point, ...]
    """A rectangle's or polygon's corners in order (empty for a circle)."""
    obstacles: tuple[Obstacle, ...]
    nest: tuple[float, float, float]
    """(x, y, radius)."""
    sources: tuple[Source, ...]

    def box(self) -> tuple[float, float, float, float]:
        """The arena's bounding box ``(xmin, ymin, xmax, ymax)``, metres."""
        if self.arena_kind == "circle":
            r = self.arena_radius
            return -r, -r, r, r
        pts = np.asarray(self.corners, dtype=np.float64)
        return float(pts[:, 0].min()), float(pts[:, 1].min()), float(pts[:, 0].max()), float(pts[:, 1].max())

    def reach(self) -> float:
        """How far the arena extends from the origin along x or y: the largest ``|x|`` or ``|y|``
        of its bounding box (a circle's radius). Every position in the arena has both coordinates
        within it, which is what the viewer's position encoding needs."""
        return float(max(abs(v) for v in self.box()))

    def shown_square(self) -> tuple[float, float, float]:
        """The square a whole-arena picture shows: ``(cx, cy, half)``, the bounding box's centre and
        half its longer side, widened by :data:`WALL_MARGIN` (a circle: ``(0, 0, 1.04 r)``)."""
        x0, y0, x1, y1 = self.box()
        half = max(x1 - x0, y1 - y0) / 2.0 * (1.0 + WALL_MARGIN)
        return (x0 + x1) / 2.0, (y0 + y1) / 2.0, half

    def to_json(self) -> dict[str, Any]:
        """The scene as the viewer page reads it (``world`` of its data document)."""
        return {
            "arena": {"kind": self.arena_kind, "radius": self.arena_radius,
                      "corners": [list(p) for p in self.corners]},
            "obstacles": [{"kind": o.kind, "points": [list(p) for p in o.points], "thickness": o.thickness,
                           "at": list(o.at), "radius": o.radius} for o in self.obstacles],
            "nest": {"x": self.nest[0], "y": self.nest[1], "radius": self.nest[2]},
            "food": [{"x": s.x, "y": s.y, "radius": s.radius, "appears": s.appears, "units": s.units}
                     for s in self.sources],
        }


def source_positions(world: WorldSpec, food: ArrayLike) -> list[Point | None]:
    """Where each of ``world.sources`` is: from ``food``, the simulation's food positions (one
    ``[x, y]`` or one row per source it places), for as many sources as it gives; from the
    scenario for the rest -- ``at``, or ``distance`` from the nest at a fixed ``bearing``. A source
    the simulation does not place and whose bearing is ``random`` has no position (None): it is
    not drawn rather than drawn where it is not.
    """
    given = np.asarray(food, dtype=np.float64).reshape(-1, 2)
    nest_x, nest_y = world.nest.at
    out: list[Point | None] = []
    for k, spec in enumerate(world.sources):
        if k < len(given):
            out.append((float(given[k, 0]), float(given[k, 1])))
        elif spec.at is not None:
            out.append((float(spec.at[0]), float(spec.at[1])))
        elif spec.bearing != "random":
            b = float(spec.bearing)
            out.append((nest_x + spec.distance * math.cos(b), nest_y + spec.distance * math.sin(b)))
        else:
            out.append(None)
    return out


def _obstacle(spec: Any) -> Obstacle:
    if spec.kind == "segment":
        a, b = spec.segment
        return Obstacle("segment", points=(_pt(a), _pt(b)), thickness=spec.segment_thickness)
    if spec.kind == "polygon":
        return Obstacle("polygon", points=tuple(_pt(p) for p in spec.polygon))
    return Obstacle("circle", at=_pt(spec.circle.at), radius=float(spec.circle.radius))


def _pt(p: Any) -> Point:
    return float(p[0]), float(p[1])


def scene_of(world: WorldSpec, food: ArrayLike) -> Scene:
    """The scene of ``world``, with the food where the simulation put it (``food``: see
    :func:`source_positions`)."""
    corners: tuple[Point, ...] = ()
    if world.arena_kind == "circle":
        radius = world.circle_radius
    else:
        assert world.arena is not None
        radius, corners = 0.0, tuple(world.arena.corners())
    sources = tuple(
        Source(at[0], at[1], spec.radius, spec.appears, spec.units)
        for spec, at in zip(world.sources, source_positions(world, food), strict=True)
        if at is not None
    )
    nest = (float(world.nest.at[0]), float(world.nest.at[1]), float(world.nest.radius))
    return Scene(world.arena_kind, float(radius), corners, tuple(_obstacle(o) for o in world.obstacles), nest,
                 sources)


def segment_outline(a: Point, b: Point, thickness: float) -> NDArray[np.float64]:
    """The closed outline ``(2 * CAP_POINTS, 2)`` of a wall from ``a`` to ``b``, ``thickness`` wide,
    with round ends."""
    ax, ay = a
    bx, by = b
    along = math.atan2(by - ay, bx - ax)
    half = thickness / 2.0
    cap = np.linspace(-np.pi / 2.0, np.pi / 2.0, CAP_POINTS)
    at_b = np.stack([bx + half * np.cos(along + cap), by + half * np.sin(along + cap)], axis=1)
    at_a = np.stack([ax + half * np.cos(along + np.pi + cap), ay + half * np.sin(along + np.pi + cap)], axis=1)
    return np.concatenate([at_b, at_a])


def polygon_centroid(points: NDArray[np.float64]) -> Point:
    """The area centroid of a simple polygon (its corners' mean when it has no area)."""
    x, y = points[:, 0], points[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2.0
    if abs(area) < 1e-12:
        return float(x.mean()), float(y.mean())
    return float(((x + xn) * cross).sum() / (6.0 * area)), float(((y + yn) * cross).sum() / (6.0 * area))


__all__ = ["Obstacle", "Scene", "Source", "polygon_centroid", "scene_of", "segment_outline", "source_positions"]
