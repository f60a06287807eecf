"""How many of a study's failures its step caps made: per algorithm and swarm size, the runs that
did not find the food, and of those the ones the cap stopped (``stopped_by = 'steps'``); and, where
the same worlds also ran with a longer cap, how many of them the longer cap turned into finds.

Read it as the study's check on its own step caps (docs/scaling.md, "Size rules"). A gradient world
of the scaling study also stops once no robot has changed role for ``stop.quiet_for`` steps (its
field frozen), so a gradient failure stopped by the cap is one whose field was still growing when
the cap came: a share well above zero means the cap, not the algorithm, decided those runs. For
the sweeper and adaptive, which have no such rule, a failure on the cap is any run that never found
the food in time.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass

from .store import RunRow

__all__ = ["CAP", "ROBOTS_KEY", "CapPoint", "CapShare", "cap_points", "cap_shares"]

CAP = "steps"
"""``stopped_by`` of a run the step cap stopped."""
ROBOTS_KEY = "swarm.robots"
"""The grid key that holds the swarm size (a run without it counts under ``None``: the scenario's own)."""


@dataclass(frozen=True)
class CapShare:
    """One algorithm at one swarm size: runs, failures, and failures the cap stopped."""

    scenario: str
    robots: int | None
    runs: int
    failures: int
    failures_on_cap: int

    @property
    def share(self) -> float | None:
        """Failures on the cap over failures (``None`` without failures)."""
        return self.failures_on_cap / self.failures if self.failures else None


def cap_shares(rows: Iterable[RunRow]) -> list[CapShare]:
    """:class:`CapShare` per (scenario, swarm size), in the order the scenarios first appear, sizes
    ascending. A run recorded before ``stopped_by`` was (``None``) counts as not stopped by the cap
    only if it ran fewer steps than its cap."""
    counts: dict[tuple[str, int | None], list[int]] = defaultdict(lambda: [0, 0, 0])
    order: list[str] = []
    for r in rows:
        if r.scenario not in order:
            order.append(r.scenario)
        robots = r.grid.get(ROBOTS_KEY)
        c = counts[(r.scenario, int(robots) if robots is not None else None)]
        c[0] += 1
        if not r.found:
            c[1] += 1
            on_cap = r.stopped_by == CAP if r.stopped_by is not None else r.steps_run >= r.steps
            c[2] += int(on_cap)
    def key(item: tuple[tuple[str, int | None], list[int]]) -> tuple[int, int]:
        (scenario, robots), _ = item
        return order.index(scenario), -1 if robots is None else robots

    return [CapShare(s, n, *c) for (s, n), c in sorted(counts.items(), key=key)]


@dataclass(frozen=True)
class CapPoint:
    """One algorithm, swarm size and food distance run twice, the same seeds with two step caps.

    ``found`` and ``found_longer`` count the seeds that found the food under ``cap`` and under
    ``longer``; a world's steps are the same whatever its cap until the shorter one ends, so the
    difference is exactly the worlds that found the food only after ``cap`` (``late``).
    """

    scenario: str
    robots: int | None
    distance: float
    seeds: int
    cap: int
    found: int
    longer: int
    found_longer: int

    @property
    def late(self) -> int:
        """Worlds that found the food only with the longer cap."""
        return self.found_longer - self.found


def cap_points(study: Iterable[RunRow], longer: Iterable[RunRow]) -> list[CapPoint]:
    """:class:`CapPoint` for each (scenario, swarm size, food distance) of ``longer`` that ``study``
    also ran, over the seeds both have, in the order of ``longer``.

    Sorted as :func:`cap_shares` is: scenarios in the order ``study`` first has them, then size
    and distance ascending. ``longer``'s runs are those of a cap-sensitivity sweep: the study's
    cells with another step cap. A point whose cells differ in anything but the cap is not told
    apart here; the sweep files keep them alike (tests/experiments/test_scaling_sweep.py).
    """
    def key(r: RunRow) -> tuple[str, int | None, float]:
        robots = r.grid.get(ROBOTS_KEY)
        return r.scenario, int(robots) if robots is not None else None, r.food_distance

    short: dict[tuple[str, int | None, float], dict[int, RunRow]] = defaultdict(dict)
    order: list[str] = []
    for r in study:
        short[key(r)][r.seed] = r
        if r.scenario not in order:
            order.append(r.scenario)
    long: dict[tuple[str, int | None, float], dict[int, RunRow]] = defaultdict(dict)
    for r in longer:
        long[key(r)][r.seed] = r
    out = []
    for k, runs in sorted(long.items(), key=lambda item: (
            order.index(item[0][0]) if item[0][0] in order else len(order), item[0][1] or 0, item[0][2])):
        seeds = sorted(set(runs) & set(short.get(k, {})))
        if not seeds:
            continue
        a, b = [short[k][s] for s in seeds], [runs[s] for s in seeds]
        out.append(CapPoint(scenario=k[0], robots=k[1], distance=k[2], seeds=len(seeds),
                            cap=max(r.steps for r in a), found=sum(r.found for r in a),
                            longer=max(r.steps for r in b), found_longer=sum(r.found for r in b)))
    return out
