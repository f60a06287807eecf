"""How many of a study's failures its step caps made: per algorithm and swarm size, the runs that
did not find the food, and of those the ones the cap stopped (``stopped_by = 'steps'``).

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

__all__ = ["CAP", "ROBOTS_KEY", "CapShare", "cap_shares"]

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
