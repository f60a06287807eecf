"""The sensitivity study's numbers (docs/sensitivity.md): what the unstated parameters do.

The paper gives no step cap, arena, radio range or sweeper constants; rather than fit them, the
study varies each and reports how far the results move:

* **success against the step cap**, per algorithm, food distance and arena radius
  (:func:`success_by_cap`). Every world runs once, to the largest cap: nothing a robot does depends
  on the cap (no node reads it), so a world run to cap C finds the food exactly when the same world
  run longer finds it at a step ≤ C. Success at each smaller cap is read off the same runs;
* **a boundary against a setting** (:func:`boundaries_along`): for each algorithm and value of one
  grid key (the radio range), where success falls below one half, with the 95 % interval and the
  measured/calibrated label of the report (:mod:`.regions`, :mod:`.calibrated`);
* **the sweeper's boundary against its constants** (:func:`constant_factors`): each variant sets one
  constant (or the clock period's two parts together) to a multiple of its shipped value; the
  variant's factor is that multiple, the shipped sweeper's is 1.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from .calibrated import labelled
from .regions import Boundary, boundary
from .store import DISTANCE_KEY, RunRow

__all__ = [
    "ARENA_KEY",
    "CAPS",
    "CONSTANTS",
    "RANGE_KEY",
    "CapCurve",
    "SettingBoundary",
    "boundaries_along",
    "constant_factors",
    "success_by_cap",
]

ARENA_KEY = "world.arena_radius"
RANGE_KEY = "swarm.comm_range"
CAPS: tuple[int, ...] = (2000, 3000, 4000, 5000, 6000, 7000, 8000, 9000, 10000, 11000, 12000, 13000, 15000, 17000,
                         20000, 25000, 30000)
"""The caps success is read at (those no larger than the runs' own cap)."""
CONSTANTS: dict[str, tuple[tuple[str, ...], float]] = {
    "a": (("phases.sweeper.tree.with.spring_a",), 3.75),
    "c": (("phases.sweeper.tree.with.clock_c",), 0.125),
    "T": (("phases.sweeper.tree.with.clock_period_base", "phases.sweeper.tree.with.clock_period_per_hop"), 1000.0),
}
"""The sweeper's constants the study scales: name -> (the grid keys set together, the shipped value)."""


@dataclass(frozen=True)
class CapCurve:
    """One algorithm at one food distance and arena: how many of ``runs`` found the food by each cap."""

    scenario: str
    distance: float
    arena: float | None
    runs: int
    caps: tuple[int, ...]
    found: tuple[int, ...]

    def rate(self, cap: int) -> float:
        return self.found[self.caps.index(cap)] / self.runs


def _arena(row: RunRow) -> float | None:
    value = row.grid.get(ARENA_KEY)
    return float(value) if isinstance(value, int | float) and not isinstance(value, bool) else None


def success_by_cap(rows: Iterable[RunRow], caps: Sequence[int] = CAPS) -> tuple[CapCurve, ...]:
    """Per scenario, food distance and arena (first-seen scenario order, then increasing), the runs that
    found the food by each of ``caps`` no larger than every one of those runs' own cap."""
    groups: dict[tuple[str, float, float | None], list[RunRow]] = {}
    order: list[str] = []
    for r in rows:
        groups.setdefault((r.scenario, round(r.food_distance, 9), _arena(r)), []).append(r)
        if r.scenario not in order:
            order.append(r.scenario)
    out: list[CapCurve] = []
    for key in sorted(groups, key=lambda k: (order.index(k[0]), k[1], -1.0 if k[2] is None else k[2])):
        members = groups[key]
        shortest = min(r.steps for r in members)
        usable = tuple(c for c in caps if c <= shortest)
        found = tuple(
            sum(1 for r in members if r.found and r.time_found is not None and r.time_found <= c) for c in usable
        )
        out.append(CapCurve(key[0], key[1], key[2], len(members), usable, found))
    return tuple(out)


@dataclass(frozen=True)
class SettingBoundary:
    """One algorithm's boundary at one setting (``value`` of the study's key or constant factor)."""

    scenario: str
    value: float
    distances: tuple[float, ...]
    runs: tuple[int, ...]
    found: tuple[int, ...]
    boundary: Boundary

    def to_json(self) -> dict[str, Any]:
        return {"scenario": self.scenario, "value": self.value, "distances": list(self.distances),
                "runs": list(self.runs), "found": list(self.found), "boundary": self.boundary.to_json()}


def _boundary_of(scenario: str, value: float, members: Sequence[RunRow]) -> SettingBoundary:
    by_d: dict[float, list[RunRow]] = {}
    for r in members:
        by_d.setdefault(round(r.food_distance, 9), []).append(r)
    ds = sorted(by_d)
    runs = tuple(len(by_d[d]) for d in ds)
    found = tuple(sum(1 for r in by_d[d] if r.found) for d in ds)
    return SettingBoundary(scenario, value, tuple(ds), runs, found, labelled(boundary(ds, found, runs), members))


def boundaries_along(rows: Iterable[RunRow], key: str) -> tuple[SettingBoundary, ...]:
    """Per scenario and value of grid ``key`` (runs without it left out), the boundary over the food
    distances; runs that differ in another grid key (besides the distance) are not pooled."""
    groups: dict[tuple[str, float, str], list[RunRow]] = {}
    for r in rows:
        value = r.grid.get(key)
        if isinstance(value, bool) or not isinstance(value, int | float):
            continue
        rest = json.dumps({k: v for k, v in r.grid.items() if k not in (key, DISTANCE_KEY)}, sort_keys=True)
        groups.setdefault((r.scenario, float(value), rest), []).append(r)
    return tuple(_boundary_of(s, v, groups[(s, v, rest)]) for s, v, rest in sorted(groups))


def constant_factors(rows: Iterable[RunRow]) -> dict[str, tuple[SettingBoundary, ...]]:
    """Per sweeper constant of :data:`CONSTANTS`, the boundary at each factor of its shipped value.

    A run belongs to a constant when its grid sets that constant's keys (all to the same factor) and
    no other constant's; a sweeper run setting none is the shipped sweeper, factor 1 on every line.
    """
    shipped: list[RunRow] = []
    by_factor: dict[tuple[str, float], list[RunRow]] = {}
    names: dict[tuple[str, float], str] = {}
    for r in rows:
        set_here = [name for name, (keys, _) in CONSTANTS.items() if any(k in r.grid for k in keys)]
        if not set_here:
            if "sweeper" in r.scenario:
                shipped.append(r)
            continue
        if len(set_here) > 1:
            continue
        name = set_here[0]
        keys, base = CONSTANTS[name]
        factors = {round(float(r.grid[k]) / base, 9) for k in keys if k in r.grid}
        if len(factors) != 1 or any(k not in r.grid for k in keys):
            continue
        factor = factors.pop()
        by_factor.setdefault((name, factor), []).append(r)
        names.setdefault((name, factor), r.scenario)
    out: dict[str, tuple[SettingBoundary, ...]] = {}
    base_point = _boundary_of("sweeper", 1.0, shipped) if shipped else None
    for name in CONSTANTS:
        points = [_boundary_of(names[(n, f)], f, by_factor[(n, f)]) for n, f in sorted(by_factor) if n == name]
        if not points:
            continue
        if base_point is not None:
            points.append(base_point)
        out[name] = tuple(sorted(points, key=lambda p: p.value))
    return out
