"""The scaling study's numbers: each algorithm's region boundary against the swarm size.

A run belongs to the study when its sweep's grid set ``swarm.robots``. Runs are grouped by
algorithm (scenario) and swarm size; the other keys a scaling sweep sets for each size (the arena
radius, the step cap, the gradients' hop limits) go with the size. For each group the success
curve over the food distances gives the *boundary*: the distance at which success first falls
below one half, with its 95 % bootstrap interval (:func:`swarmbt.experiments.regions.boundary`).

A size whose runs differ in any other grid key (a fault, a radio range: a second study in the
same database, such as the robustness study's sizes) is not one curve and gives no point; an
algorithm with points at fewer than two sizes gives none either. So a database whose runs do not
vary the swarm size has no scaling points.

Used by ``swarmbt report`` (a table, the JSON key ``scaling``, and with ``--plots`` the figure
``region_boundaries.png``: :mod:`swarmbt.experiments.scaling_figures`).
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .calibrated import labelled
from .regions import LEVEL, Boundary, boundary
from .store import DISTANCE_KEY, ROBOTS_KEY, RunRow

__all__ = ["ScalingPoint", "scaling", "study_settings"]


@dataclass(frozen=True)
class ScalingPoint:
    """One algorithm at one swarm size: its success curve over the food distances and its boundary."""

    scenario: str
    robots: int
    distances: tuple[float, ...]
    runs: tuple[int, ...]
    found: tuple[int, ...]
    boundary: Boundary

    def to_json(self) -> dict[str, Any]:
        """``{scenario, robots, boundary, low, high, distances}``; an open end is ``"before"`` or
        ``"beyond"`` (the grid), as in :meth:`Boundary.to_json`."""
        b = self.boundary.to_json()
        return {
            "scenario": self.scenario,
            "robots": self.robots,
            "boundary": b["estimate"],
            "low": b["low"],
            "high": b["high"],
            "basis": b["basis"],
            "distances": list(self.distances),
        }


def _robots(row: RunRow) -> int | None:
    value = row.grid.get(ROBOTS_KEY)
    if isinstance(value, bool) or not isinstance(value, int):
        return None
    return value


def scaling(rows: Iterable[RunRow], *, level: float = LEVEL) -> tuple[ScalingPoint, ...]:
    """The study's points: by scenario (first-seen order), then swarm size (increasing).

    ``level`` is the success rate whose crossing is the boundary (one half). Empty when no
    algorithm has points at two or more swarm sizes.
    """
    groups: dict[tuple[str, int], list[RunRow]] = {}
    settings: dict[tuple[str, int], set[str]] = {}
    scenarios: list[str] = []
    for r in rows:
        robots = _robots(r)
        if robots is None:
            continue
        key = (r.scenario, robots)
        groups.setdefault(key, []).append(r)
        rest = {k: v for k, v in r.grid.items() if k != DISTANCE_KEY}
        settings.setdefault(key, set()).add(json.dumps(rest, sort_keys=True))
        if r.scenario not in scenarios:
            scenarios.append(r.scenario)
    out: list[ScalingPoint] = []
    for scenario in scenarios:
        sizes = sorted(n for (s, n) in groups if s == scenario and len(settings[(s, n)]) == 1)
        if len(sizes) < 2:
            continue
        for n in sizes:
            by_d: dict[float, list[RunRow]] = {}
            for r in groups[(scenario, n)]:
                by_d.setdefault(round(r.food_distance, 9), []).append(r)
            ds = sorted(by_d)
            runs = tuple(len(by_d[d]) for d in ds)
            found = tuple(sum(1 for r in by_d[d] if r.found) for d in ds)
            bound = labelled(boundary(ds, found, runs, level=level), groups[(scenario, n)])
            out.append(ScalingPoint(scenario, n, tuple(ds), runs, found, bound))
    return tuple(out)


def study_settings(sweep_file: str | Path, robots: int, scenario_file: str) -> dict[str, Any]:
    """The keys a scaling sweep sets for ``scenario_file`` at ``robots`` robots, food distance aside:
    its grid's values and ``per_scenario`` settings, read from the sweep file itself.

    When: a probe that runs the study's worlds under other conditions (the food out of reach, a
    single turn) and must stay on the study's size rules (scripts/gradient_field.py,
    scripts/sweeper_line.py). Raises ``KeyError`` when the sweep has no such cell.
    """
    from .sweepfile import load_sweep

    for cell in load_sweep(sweep_file, only={ROBOTS_KEY: [robots]}).cells:
        if cell.scenario_file == scenario_file:
            return {k: v for k, v in {**cell.grid, **cell.settings}.items() if k != DISTANCE_KEY}
    raise KeyError(f"{sweep_file}: no cell of {scenario_file} at {robots} robots")
