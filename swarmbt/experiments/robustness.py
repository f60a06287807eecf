"""The robustness study's numbers: success, time found and switch synchrony against the failed fraction.

A run belongs to the study when its sweep varied the scenario key ``faults`` over single faults: a
robot mode striking a ``fraction`` of the robots (``[{mode: motor, fraction: 0.1, at: 200}]``), or
``message_loss`` with ``p`` read as the fraction of messages lost. ``[]`` -- no faults -- is every
mode's 0 %. Runs are grouped by algorithm (scenario), mode, fraction and swarm size (the grid's
``swarm.robots``; ``None`` for the scenario's own), pooling the food distances; each group gives
the success rate, the time food was found (mean ± sd over the runs that found it), the median
spread of the algorithm's first colony switch (gradient → sweeper for the adaptive colony; ``None``
for an algorithm that never switches) and how many robots the faults actually struck on average.

Used by ``swarmbt report`` (a table, and with ``--plots`` one figure panel per mode:
:mod:`swarmbt.experiments.figures`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from swarmbt.scenario.model import ROBOT_FAULTS

from .stats import mean_sd, median
from .store import ROBOTS_KEY, RunRow

FAULTS_KEY = "faults"
BASELINE = "none"
STUDY_MODES = (*ROBOT_FAULTS, "message_loss")
"""The modes the study varies by a fraction, in the order of the figure's panels."""


def fault_point(value: Any) -> tuple[str, float] | None:
    """(mode, fraction) of a grid value of ``faults``: ``("none", 0.0)`` for ``[]``; ``None`` for
    anything but one fault striking a fraction (it is not a point of the study)."""
    if value == []:
        return BASELINE, 0.0
    if not isinstance(value, list) or len(value) != 1 or not isinstance(value[0], dict):
        return None
    fault = value[0]
    mode = fault.get("mode")
    if mode in ROBOT_FAULTS and isinstance(fault.get("fraction"), int | float) and "role" not in fault:
        return str(mode), float(fault["fraction"])
    if mode == "message_loss" and isinstance(fault.get("p"), int | float):
        return "message_loss", float(fault["p"])
    return None


@dataclass(frozen=True)
class Point:
    """One algorithm under one mode at one failed fraction (and swarm size), distances pooled."""

    scenario: str
    mode: str
    fraction: float
    robots: int | None
    runs: int
    found: int
    time_found_mean: float | None
    time_found_sd: float | None
    switched: int
    spread_median: float | None
    struck_mean: float | None

    @property
    def success_rate(self) -> float | None:
        return self.found / self.runs if self.runs else None

    def to_json(self) -> dict[str, Any]:
        return {
            "scenario": self.scenario,
            "mode": self.mode,
            "fraction": self.fraction,
            "robots": self.robots,
            "runs": self.runs,
            "found": self.found,
            "success_rate": self.success_rate,
            "time_found_mean": self.time_found_mean,
            "time_found_sd": self.time_found_sd,
            "switched": self.switched,
            "spread_median": self.spread_median,
            "struck_mean": self.struck_mean,
        }


def first_switch_spread(row: RunRow) -> int | None:
    """The spread of the run's first colony switch (gradient → sweeper for the adaptive colony);
    ``None`` when it never switched or its switches were not recorded."""
    switches = row.switches or []
    return int(switches[0]["spread"]) if switches else None


def _point(scenario: str, mode: str, fraction: float, robots: int | None, rows: Sequence[RunRow]) -> Point:
    found = [r for r in rows if r.found]
    t_mean, t_sd = mean_sd([float(r.time_found) for r in found if r.time_found is not None])
    spreads = [s for s in (first_switch_spread(r) for r in rows) if s is not None]
    struck = [len(r.faults) for r in rows if r.faults is not None]
    return Point(
        scenario,
        mode,
        fraction,
        robots,
        len(rows),
        len(found),
        t_mean,
        t_sd,
        len(spreads),
        median([float(s) for s in spreads]),
        (sum(struck) / len(struck)) if struck else None,
    )


def robustness(rows: Iterable[RunRow]) -> tuple[Point, ...]:
    """The study's points, by scenario (first seen), swarm size, mode (:data:`STUDY_MODES`) and fraction.

    The fault-free runs of a scenario and swarm size are every mode's 0 % point; a mode appears for
    a scenario and size only if some run of them had that mode. Empty when no run is of the study.
    """
    groups: dict[tuple[str, int | None, str, float], list[RunRow]] = {}
    scenarios: list[str] = []
    for r in rows:
        if FAULTS_KEY not in r.grid:
            continue
        point = fault_point(r.grid[FAULTS_KEY])
        if point is None:
            continue
        robots = r.grid.get(ROBOTS_KEY)
        size = int(robots) if isinstance(robots, int) else None
        groups.setdefault((r.scenario, size, *point), []).append(r)
        if r.scenario not in scenarios:
            scenarios.append(r.scenario)
    out: list[Point] = []
    sizes = sorted({k[1] for k in groups}, key=lambda s: -1 if s is None else s)
    for scenario in scenarios:
        for size in sizes:
            baseline = groups.get((scenario, size, BASELINE, 0.0), [])
            for mode in STUDY_MODES:
                fractions = sorted(f for (s, z, m, f) in groups if (s, z, m) == (scenario, size, mode))
                if not fractions:
                    continue
                if baseline:
                    out.append(_point(scenario, mode, 0.0, size, baseline))
                for f in fractions:
                    out.append(_point(scenario, mode, f, size, groups[(scenario, size, mode, f)]))
    return tuple(out)
