"""Per-source food results of a results database, for ``swarmbt report``.

Runs of scenarios with several food sources, or with sources that run out, store one
``{source, found, returned, units_left}`` per source (:attr:`swarmbt.results.RunResult.food`). Per
algorithm (the report's series label) and source this gives: how many runs found the source and
when (mean step over those that did), the units returned from it (mean over every run), and for
a finite source how many runs emptied it. Scenarios with one endless source have nothing to add
to the report's own numbers and are left out.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from .stats import mean_sd
from .store import RunRow


@dataclass(frozen=True)
class SourceResults:
    """One food source of one algorithm, over its runs."""

    label: str
    source: int
    runs: int
    found: int
    found_mean: float | None
    returned_mean: float
    emptied: int | None
    """Runs that left the source with no units (``None``: an endless source)."""

    def to_json(self) -> dict[str, Any]:
        return {"algorithm": self.label, "source": self.source, "runs": self.runs, "found": self.found,
                "found_mean": self.found_mean, "returned_mean": self.returned_mean, "emptied": self.emptied}


def source_results(rows: Iterable[RunRow], label_of: Callable[[RunRow], str]) -> tuple[SourceResults, ...]:
    """Per algorithm (``label_of`` a row) and source, in first-seen order then source order."""
    groups: dict[str, dict[int, list[dict[str, Any]]]] = {}
    for r in rows:
        food = r.food or []
        if len(food) < 2 and not any(f.get("units_left") is not None for f in food):
            continue
        per_source = groups.setdefault(label_of(r), {})
        for entry in food:
            per_source.setdefault(int(entry["source"]), []).append(entry)
    out = []
    for label, per_source in groups.items():
        for source in sorted(per_source):
            entries = per_source[source]
            found = [float(e["found"]) for e in entries if e["found"] is not None]
            finite = [e for e in entries if e["units_left"] is not None]
            out.append(SourceResults(
                label=label, source=source, runs=len(entries), found=len(found), found_mean=mean_sd(found)[0],
                returned_mean=sum(int(e["returned"]) for e in entries) / len(entries),
                emptied=sum(1 for e in finite if e["units_left"] == 0) if finite else None,
            ))
    return tuple(out)
