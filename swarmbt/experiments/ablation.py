"""The ablation table: every variant of the ablation study in one row, and what each addition does.

The ablation sweep (``scenarios/ablation-sweep.yaml``, docs/ablation.md) names its variants by a
fixed scheme, which is all this module reads:

* ``gradient``, ``sweeper``, ``adaptive`` -- the shipped algorithms;
* ``literal-A`` -- algorithm ``A`` as the paper writes it (``scenarios/literal/``);
* ``A-switches-off`` -- the shipped scenario with every switch off; compared with ``A``;
* ``A-minus-X`` -- shipped without addition ``X``; compared with ``A``;
* ``literal-A-plus-X`` -- the literal set with addition ``X``; compared with ``literal-A``.

Every switch draws the same random numbers as its base (docs/ablation.md, "How a switch works"), so a
variant and its base are compared world by world: for each (food distance, seed) run in both, the
difference of the two outcomes (found or not, 1 or 0). The effect of an addition is the mean of
those differences over every shared world -- uniform in distance, like the "whole world" column --
with a 95 % interval from their standard error (normal approximation, clipped to [-1, 1]; ``n`` is
the shared worlds, 40 a distance in the sweep); and, over the shared worlds where both found the
food, the mean difference of the step it was found (negative: the variant finds it sooner). A
positive effect of ``minus-X`` means the shipped model does *better* without ``X``.

The synchrony columns are the gradient → sweeper switch's, the one the adaptive colony makes on its
own evidence (:class:`~swarmbt.experiments.report.SwitchSynchrony`): the median of the worlds'
slowest contact latencies and the worlds with robots never contacted.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .regions import Boundary
from .report import Report, Series
from .store import ResultsStore, RunRow

__all__ = [
    "ALGORITHMS", "AblationRow", "Effect", "Variant", "ablation_of", "ablation_rows", "paired_effect", "variant_of",
]

ALGORITHMS = ("gradient", "sweeper", "adaptive")
"""The algorithms the ablation varies, in table order."""

_KIND_ORDER = {"literal": 0, "switches-off": 1, "shipped": 2, "minus": 3, "plus": 4}


@dataclass(frozen=True)
class Variant:
    """What an ablation scenario name says: its algorithm, its kind and the addition it varies."""

    algorithm: str
    kind: str
    """``shipped``, ``literal``, ``switches-off``, ``minus`` or ``plus``."""
    addition: str | None = None

    @property
    def base(self) -> str | None:
        """The scenario name this variant is compared with (``None``: a headline row)."""
        if self.kind in ("minus", "switches-off"):
            return self.algorithm
        if self.kind == "plus":
            return f"literal-{self.algorithm}"
        return None


_NAME = re.compile(
    r"^(?:(?P<lit>literal)-)?(?P<alg>gradient|sweeper|adaptive)"
    r"(?:-(?P<off>switches-off)|-(?P<sign>minus|plus)-(?P<add>[a-z0-9_]+))?$"
)


def variant_of(name: str) -> Variant | None:
    """The variant a scenario name of the ablation scheme stands for; ``None`` for any other name."""
    m = _NAME.match(name)
    if m is None:
        return None
    literal, alg, off, sign, add = m["lit"], m["alg"], m["off"], m["sign"], m["add"]
    if off:
        return None if literal else Variant(alg, "switches-off")
    if sign == "minus":
        return None if literal else Variant(alg, "minus", add)
    if sign == "plus":
        return Variant(alg, "plus", add) if literal else None
    return Variant(alg, "literal" if literal else "shipped")


@dataclass(frozen=True)
class Effect:
    """The paired difference of success, variant minus base, over the worlds both ran."""

    mean: float
    low: float
    high: float
    worlds: int
    time_mean: float | None = None
    """Mean of ``time_found(variant) - time_found(base)`` over the shared worlds where both found the
    food (``None`` where none did): how much sooner or later the variant finds it."""
    time_worlds: int = 0

    def to_json(self) -> dict[str, Any]:
        return {"mean": round(self.mean, 4), "low": round(self.low, 4), "high": round(self.high, 4),
                "worlds": self.worlds,
                "time_mean": None if self.time_mean is None else round(self.time_mean, 1),
                "time_worlds": self.time_worlds}


def paired_effect(variant: Iterable[RunRow], base: Iterable[RunRow]) -> Effect | None:
    """The mean and 95 % interval of ``found(variant) - found(base)`` over the (distance, seed)
    worlds in both; ``None`` if they share none."""
    by_world = {(round(r.food_distance, 9), r.seed): r for r in base}
    pairs = [(r, by_world[k]) for r in variant if (k := (round(r.food_distance, 9), r.seed)) in by_world]
    n = len(pairs)
    if n == 0:
        return None
    diffs = [int(v.found) - int(b.found) for v, b in pairs]
    mean = sum(diffs) / n
    sd = math.sqrt(sum((d - mean) ** 2 for d in diffs) / (n - 1)) if n > 1 else 0.0
    half = 1.96 * sd / math.sqrt(n)
    times = [v.time_found - b.time_found for v, b in pairs if v.time_found is not None and b.time_found is not None]
    time_mean = sum(times) / len(times) if times else None
    return Effect(mean, max(-1.0, mean - half), min(1.0, mean + half), n, time_mean, len(times))


@dataclass(frozen=True)
class AblationRow:
    """One variant's row of the ablation table."""

    scenario: str
    variant: Variant
    series: Series
    effect: Effect | None
    """Against :attr:`Variant.base` (``None`` for the headline rows, or with no shared worlds)."""
    latency_median: float | None
    unreached_worlds: int | None
    switch_worlds: int | None

    @property
    def boundary(self) -> Boundary | None:
        return self.series.boundary

    def to_json(self) -> dict[str, Any]:
        s = self.series
        return {
            "scenario": self.scenario,
            "algorithm": self.variant.algorithm,
            "kind": self.variant.kind,
            "addition": self.variant.addition,
            "base": self.variant.base,
            "runs": s.whole.runs,
            "near_success": s.near.success_rate,
            "whole_success": s.whole.success_rate,
            "area_success": s.whole_area.success_rate if s.whole_area is not None else None,
            "time_found_mean": s.whole.time_found_mean,
            "time_found_sd": s.whole.time_found_sd,
            "boundary": s.boundary.to_json() if s.boundary is not None else None,
            "effect": self.effect.to_json() if self.effect is not None else None,
            "switch_worlds": self.switch_worlds,
            "contact_latency_median": self.latency_median,
            "never_contacted_worlds": self.unreached_worlds,
        }


def ablation_rows(report: Report, rows: Sequence[RunRow]) -> tuple[AblationRow, ...]:
    """The ablation table of ``report`` (built from ``rows``): one row per scenario whose name follows
    the ablation scheme, by algorithm, then literal, switches off, shipped, each minus, each plus.
    Empty when the runs hold no ablation variant beside a base (a plain reproduction is not one)."""
    named = {s.label: (s, v) for s in report.series if s.grid == {} and (v := variant_of(s.label)) is not None}
    if not any(v.kind in ("minus", "plus", "switches-off") for _, v in named.values()):
        return ()
    by_scenario: dict[str, list[RunRow]] = {}
    for r in rows:
        if r.scenario in named:
            by_scenario.setdefault(r.scenario, []).append(r)
    sync = {s.scenario: s for s in report.switches
            if s.source == "gradient" and s.target == "sweeper" and s.food_distance is None}
    out: list[AblationRow] = []
    for name, (series, v) in named.items():
        base = v.base
        effect = (paired_effect(by_scenario.get(name, []), by_scenario[base])
                  if base is not None and base in by_scenario else None)
        sw = sync.get(name)
        out.append(AblationRow(
            scenario=name, variant=v, series=series, effect=effect,
            latency_median=sw.median_latency if sw is not None else None,
            unreached_worlds=sw.unreached_worlds if sw is not None else None,
            switch_worlds=sw.worlds if sw is not None else None,
        ))
    out.sort(key=lambda r: (ALGORITHMS.index(r.variant.algorithm), _KIND_ORDER[r.variant.kind],
                            r.variant.addition or ""))
    return tuple(out)


def ablation_of(db: Path, report: Report) -> tuple[AblationRow, ...]:
    """The ablation rows of the database at ``db`` (whose report is ``report``); empty, without
    reading the runs again, when no scenario is an ablation variant beside a base."""
    kinds = {v.kind for s in report.series if (v := variant_of(s.label)) is not None}
    if not kinds & {"minus", "plus", "switches-off"}:
        return ()
    with ResultsStore.open(db) as store:
        rows = [r for r in store.iter_rows() if variant_of(r.scenario) is not None]
    return ablation_rows(report, rows)
