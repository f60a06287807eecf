"""The paper-style report of a results database: the overall table and the per-distance series.

The paper (section 4) reports, per algorithm, the success rate and the mean ± sd of the time the
food was first found, for food anywhere in regions r1–r3 and anywhere in the whole world; and in
Fig. 5, per food distance, the success rate, the time found and the return rate. This module
computes exactly those numbers from the rows of a results database:

* an *algorithm* (a series) is a scenario name -- plus any grid values other than the food
  distance that vary within that scenario's runs, so a sweep over ``swarm.robots: [10, 20]`` gives
  one series per robot count;
* "r1–r3" is every run with the food at most ``near_limit`` metres from the nest (3 m: the paper
  says the sweeper's reach, r3, ends near 3 m); "whole" is every run;
* the success rate is found / runs; time found and return rate are averaged over the runs that
  found the food (a run that never found it has neither). Over a range of distances the runs are
  pooled, which, with the same number of runs at every distance, is the paper's "average over all
  placements";
* every sd is the sample standard deviation (n - 1; 0 for a single value); the sd of the success
  rate is that of the 0/1 outcomes (Fig. 5a's error bars);
* ``reach`` is the largest distance whose success rate is at least ``threshold`` (50%): for the
  gradient scenario that is the edge of r2, for the sweeper the edge of r3;
* ``boundary`` is where the success rate falls below one half, interpolated between grid points,
  with a 95 % bootstrap interval (:mod:`.regions`);
* ``whole_area`` is "whole" again with the food placed uniformly over the *area* of the world
  rather than uniformly in distance: each distance's runs weigh as the ring of the world that
  distance stands for, out to ``edge`` (the farthest a food centre can lie; see
  :func:`.regions.area_weights`). Time found is then the weighted mean and sd over the runs that
  found the food.

The report also measures how synchronously each colony-level switch spread through the swarm
(:class:`SwitchSynchrony`): per algorithm (scenario name), switch ``from`` → ``to`` and food
distance, and over all distances, in how many worlds the switch happened, the median and the 95th
percentile of its *spread* (steps between the first and the last robot taking it), the share of
those worlds whose spread was at most ``SYNC_STEPS`` (20) steps, and how many left robots behind
in ``from`` at the end of the run. The 95th percentile is the nearest-rank one: of ``n`` spreads in
increasing order, the ``ceil(0.95 n)``-th. Runs recorded before swarmbt stored switches
(``switches`` NULL) are left out of these numbers and counted as not recorded: they are not runs
without a switch. Only each switch's first occurrence (``occurrence`` 0) is counted there: a colony that
switches back and later switches the same way again adds no second entry to these tables; every
occurrence is counted in :class:`RepeatedSwitch` instead (how many worlds took a switch more than
once, and the phase changes per robot).

When the runs vary the swarm size (the grid's ``swarm.robots``), the report also gives each
algorithm's boundary at each size, for the scaling study (:mod:`.scaling`).

A report read from a database also carries the database's provenance entries for its sweeps (what
computed the runs: :meth:`~swarmbt.experiments.store.ResultsStore.provenance`);
:func:`distinct_provenance` merges the entries of equal provenance, and more than one distinct
provenance means the runs came from machines or installations whose results may differ.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from swarmbt.errors import ResultsError

from .calibrated import labelled
from .regions import Boundary, area_weights, boundary
from .robustness import robustness
from .scaling import ScalingPoint, scaling
from .sources import SourceResults, source_results
from .stats import mean_sd, median, nearest_rank
from .store import DISTANCE_KEY, PROVENANCE_EXTRA, ResultsStore, RunRow

__all__ = [
    "DISTANCE_KEY",
    "LOOSE_SYNC_STEPS",
    "NEAR_LIMIT",
    "SYNC_STEPS",
    "RepeatedSwitch",
    "Report",
    "Series",
    "Stats",
    "SwitchSynchrony",
    "build_report",
    "distinct_provenance",
    "load_report",
    "mean_sd",
    "median",
    "nearest_rank",
    "repeated_switches",
    "switch_synchrony",
]

NEAR_LIMIT = 3.0
"""Food distances up to this (metres) make up regions r1–r3."""
SUCCESS_THRESHOLD = 0.5
"""A scenario "works" at a distance when at least this fraction of its runs find the food."""
SYNC_STEPS = 20
"""A switch is "synchronous" in a world when its spread (last robot − first robot) is at most this."""
LOOSE_SYNC_STEPS = 30
"""The looser bound also reported: a switch sent by a flood from two pullers (sweeper → random walk)
has to cross the whole line, up to 20 hops, and each hop costs a step."""


def _weighted_mean_sd(pairs: Sequence[tuple[float, float]]) -> tuple[float | None, float | None]:
    """Weighted mean and sd of ``(weight, value)`` pairs, with the reliability-weights correction."""
    total = sum(w for w, _ in pairs)
    if not pairs or total <= 0:
        return None, None
    mean = sum(w * v for w, v in pairs) / total
    if len(pairs) == 1:
        return mean, 0.0
    squares = sum(w * w for w, _ in pairs)
    denom = total - squares / total
    var = sum(w * (v - mean) ** 2 for w, v in pairs) / denom if denom > 0 else 0.0
    return mean, math.sqrt(max(0.0, var))


@dataclass(frozen=True)
class Stats:
    """Success, time found and return rate over a set of runs."""

    runs: int
    found: int
    success_rate: float | None
    success_sd: float | None
    time_found_mean: float | None
    time_found_sd: float | None
    return_rate_mean: float | None
    return_rate_sd: float | None
    found_in_phase: dict[str, int] = field(default_factory=dict)

    @classmethod
    def of(cls, rows: Sequence[RunRow]) -> Stats:
        found = [r for r in rows if r.found]
        outcomes = [1.0 if r.found else 0.0 for r in rows]
        rate, rate_sd = mean_sd(outcomes)
        t_mean, t_sd = mean_sd([float(r.time_found) for r in found if r.time_found is not None])
        rr_mean, rr_sd = mean_sd([float(r.return_rate) for r in found if r.return_rate is not None])
        phases: dict[str, int] = {}
        for r in found:
            if r.found_in_phase is not None:
                phases[r.found_in_phase] = phases.get(r.found_in_phase, 0) + 1
        return cls(len(rows), len(found), rate, rate_sd, t_mean, t_sd, rr_mean, rr_sd, phases)

    @classmethod
    def weighted(cls, groups: Sequence[tuple[float, Sequence[RunRow]]]) -> Stats:
        """Runs pooled with a weight per group: ``(weight, rows)``, each group's weight shared by its rows.

        The weighted success rate is ``Σ w_g · found_g / runs_g``; time found and return rate are
        weighted means and sds (reliability weights, so equal weights give the plain sample sd).
        """
        rows = [r for _, g in groups for r in g]
        base = cls.of(rows)
        per_run = [(w / len(g), r) for w, g in groups if g for r in g]
        total = sum(w for w, _ in per_run)
        if total <= 0:
            return base
        rate = sum(w for w, r in per_run if r.found) / total
        rate_sd = math.sqrt(max(0.0, rate * (1 - rate)))
        t_mean, t_sd = _weighted_mean_sd(
            [(w, float(r.time_found)) for w, r in per_run if r.found and r.time_found is not None]
        )
        rr_mean, rr_sd = _weighted_mean_sd(
            [(w, float(r.return_rate)) for w, r in per_run if r.found and r.return_rate is not None]
        )
        return replace(
            base,
            success_rate=rate,
            success_sd=rate_sd,
            time_found_mean=t_mean,
            time_found_sd=t_sd,
            return_rate_mean=rr_mean,
            return_rate_sd=rr_sd,
        )

    @property
    def main_phase(self) -> str | None:
        """The phase in which most runs found the food (ties: the first phase listed)."""
        if not self.found_in_phase:
            return None
        return max(self.found_in_phase.items(), key=lambda kv: kv[1])[0]

    def to_json(self) -> dict[str, Any]:
        return {
            "runs": self.runs,
            "found": self.found,
            "success_rate": self.success_rate,
            "success_sd": self.success_sd,
            "time_found_mean": self.time_found_mean,
            "time_found_sd": self.time_found_sd,
            "return_rate_mean": self.return_rate_mean,
            "return_rate_sd": self.return_rate_sd,
            "found_in_phase": dict(self.found_in_phase),
        }


@dataclass(frozen=True)
class Series:
    """One algorithm: its overall numbers and one :class:`Stats` per food distance."""

    label: str
    scenario: str
    grid: dict[str, Any]
    near: Stats
    whole: Stats
    by_distance: tuple[tuple[float, Stats], ...]
    reach: float | None
    boundary: Boundary | None = None
    """Where success falls below one half, with its 95 % interval (``None``: no distances)."""
    whole_area: Stats | None = None
    """"whole" with food placed uniformly over the world's area out to the report's ``edge``."""

    def at(self, distance: float) -> Stats | None:
        for d, s in self.by_distance:
            if math.isclose(d, distance, abs_tol=1e-9):
                return s
        return None

    def to_json(self) -> dict[str, Any]:
        return {
            "scenario": self.scenario,
            "grid": self.grid,
            "near": self.near.to_json(),
            "whole": self.whole.to_json(),
            "reach": self.reach,
            "boundary": self.boundary.to_json() if self.boundary is not None else None,
            "whole_area": self.whole_area.to_json() if self.whole_area is not None else None,
            "by_distance": [{"distance": d, **s.to_json()} for d, s in self.by_distance],
        }


@dataclass(frozen=True)
class SwitchSynchrony:
    """How synchronously one colony switch (``source`` → ``target``) of one algorithm happened.

    Over the runs of ``scenario`` at ``food_distance`` (``None``: at every distance) whose switches
    were recorded (``recorded`` runs): ``worlds`` is how many of them took the switch; the spreads
    (steps from the first to the last robot taking it) of those worlds give ``median_spread``,
    ``p95_spread`` (nearest rank) and ``within`` (spread ≤ :data:`SYNC_STEPS`); ``left_behind_worlds``
    counts the worlds that ended with robots still in ``source``. ``split_worlds`` counts the worlds
    whose radio network was in more than one part when the first robot switched, and
    ``late_split_worlds`` those of the worlds slower than :data:`SYNC_STEPS` that were split: a
    signal cannot reach a robot it has no radio path to, so only those late worlds are explained
    by the network.

    The split is a snapshot of one step; the figures that explain a slow switch are the contact
    ones (:mod:`swarmbt.world.synchrony`), over the ``contact_worlds`` whose switch recorded them
    (runs made before swarmbt measured them have none and are left out of these figures only):
    ``median_latency`` and ``p95_latency`` are the median and nearest-rank 95th percentile over
    those worlds of each world's ``contact_latency.max`` (its slowest robot from first radio path
    to switch), ``unreached_worlds`` counts the worlds with robots ``never_contacted`` and
    ``late_unreached_worlds`` those of them slower than :data:`SYNC_STEPS`.
    """

    scenario: str
    source: str
    target: str
    food_distance: float | None
    recorded: int
    worlds: int
    median_spread: float | None
    p95_spread: int | None
    within: int
    left_behind_worlds: int
    split_worlds: int = 0
    late_split_worlds: int = 0
    within_loose: int = 0
    """Worlds whose spread was at most :data:`LOOSE_SYNC_STEPS`."""
    contact_worlds: int = 0
    median_latency: float | None = None
    p95_latency: int | None = None
    unreached_worlds: int = 0
    late_unreached_worlds: int = 0
    contact_within: int = 0
    """Of the ``contact_worlds``, those whose spread was at most :data:`SYNC_STEPS`."""

    @property
    def share_within(self) -> float | None:
        """The share of the worlds that took the switch whose spread was ≤ :data:`SYNC_STEPS`."""
        return self.within / self.worlds if self.worlds else None

    @property
    def share_within_loose(self) -> float | None:
        """The share of the worlds that took the switch whose spread was ≤ :data:`LOOSE_SYNC_STEPS`."""
        return self.within_loose / self.worlds if self.worlds else None

    @property
    def share_explained(self) -> float | None:
        """The share of worlds within :data:`SYNC_STEPS`, or slower but with a split radio network.

        A world in the second group could not have switched together: some robot had no radio path
        to the first robot that switched.
        """
        return (self.within + self.late_split_worlds) / self.worlds if self.worlds else None

    @property
    def share_unreached(self) -> float | None:
        """The share of the worlds with contact figures within :data:`SYNC_STEPS`, or slower with a
        robot no radio path from a switched robot ever reached (``never_contacted``)."""
        if not self.contact_worlds:
            return None
        return (self.contact_within + self.late_unreached_worlds) / self.contact_worlds

    @classmethod
    def of(
        cls, scenario: str, source: str, target: str, food_distance: float | None, rows: Sequence[RunRow]
    ) -> SwitchSynchrony:
        """The numbers of ``rows`` (runs without recorded switches are not counted)."""
        recorded = [r for r in rows if r.switches is not None]
        taken = [
            s for r in recorded for s in first_occurrences(r.switches)
            if s.get("from") == source and s.get("to") == target
        ]
        spreads = [int(s["spread"]) for s in taken]
        measured = [s for s in taken if isinstance(s.get("contact_latency"), dict)]
        slowest = [int(s["contact_latency"]["max"]) for s in measured if s["contact_latency"].get("max") is not None]
        unreached = [s for s in measured if int(s.get("never_contacted") or 0) > 0]
        return cls(
            scenario=scenario,
            source=source,
            target=target,
            food_distance=food_distance,
            recorded=len(recorded),
            worlds=len(taken),
            median_spread=median(spreads),
            p95_spread=nearest_rank(spreads, 95),
            within=sum(1 for v in spreads if v <= SYNC_STEPS),
            within_loose=sum(1 for v in spreads if v <= LOOSE_SYNC_STEPS),
            left_behind_worlds=sum(1 for s in taken if int(s.get("left_behind") or 0) > 0),
            split_worlds=sum(1 for s in taken if int(s.get("components") or 1) > 1),
            late_split_worlds=sum(
                1 for s in taken if int(s.get("components") or 1) > 1 and int(s["spread"]) > SYNC_STEPS
            ),
            contact_worlds=len(measured),
            median_latency=median(slowest),
            p95_latency=nearest_rank(slowest, 95),
            unreached_worlds=len(unreached),
            late_unreached_worlds=sum(1 for s in unreached if int(s["spread"]) > SYNC_STEPS),
            contact_within=sum(1 for s in measured if int(s["spread"]) <= SYNC_STEPS),
        )

    def to_json(self) -> dict[str, Any]:
        return {
            "scenario": self.scenario,
            "from": self.source,
            "to": self.target,
            "food_distance": self.food_distance,
            "recorded": self.recorded,
            "worlds": self.worlds,
            "median_spread": self.median_spread,
            "p95_spread": self.p95_spread,
            "within_20": self.within,
            "share_within_20": self.share_within,
            "within_30": self.within_loose,
            "share_within_30": self.share_within_loose,
            "share_within_20_or_split": self.share_explained,
            "left_behind_worlds": self.left_behind_worlds,
            "split_worlds": self.split_worlds,
            "late_split_worlds": self.late_split_worlds,
            "contact_worlds": self.contact_worlds,
            "median_latency": self.median_latency,
            "p95_latency": self.p95_latency,
            "unreached_worlds": self.unreached_worlds,
            "late_unreached_worlds": self.late_unreached_worlds,
            "share_within_20_or_unreached": self.share_unreached,
        }


def first_occurrences(switches: Iterable[dict[str, Any]] | None) -> list[dict[str, Any]]:
    """The entries of a run's ``switches`` that are the first occurrence of their ``from`` → ``to``
    pair (``occurrence`` 0; entries recorded before occurrences were counted have none and are
    first). The synchrony tables are over these: a colony that switches back and forth is counted
    once per switch, as before."""
    return [s for s in switches or () if int(s.get("occurrence") or 0) == 0]


def _recorded_by_scenario(rows: Iterable[RunRow]) -> dict[str, list[RunRow]]:
    """The runs whose switches were recorded, by scenario in first-seen order."""
    by_scenario: dict[str, list[RunRow]] = {}
    for r in rows:
        if r.switches is not None:
            by_scenario.setdefault(r.scenario, []).append(r)
    return by_scenario


def switch_synchrony(rows: Iterable[RunRow]) -> tuple[SwitchSynchrony, ...]:
    """The synchrony of every switch that occurs in ``rows``.

    Per scenario (first-seen order) and switch kind (in the order the colony takes them: by the
    earliest step any world took it), one entry per food distance with recorded runs, in increasing
    order, then the all-distances entry (``food_distance`` ``None``). A distance at which the switch
    never happened has an entry with ``worlds`` 0. A scenario with no recorded switch has none.
    """
    out: list[SwitchSynchrony] = []
    for scenario, members in _recorded_by_scenario(rows).items():
        earliest: dict[tuple[str, str], int] = {}
        for r in members:
            for s in first_occurrences(r.switches):
                kind = (str(s["from"]), str(s["to"]))
                earliest[kind] = min(earliest.get(kind, int(s["first"])), int(s["first"]))
        by_d: dict[float, list[RunRow]] = {}
        for r in members:
            by_d.setdefault(round(r.food_distance, 9), []).append(r)
        for source, target in sorted(earliest, key=lambda k: (earliest[k], k)):
            out.extend(SwitchSynchrony.of(scenario, source, target, d, by_d[d]) for d in sorted(by_d))
            out.append(SwitchSynchrony.of(scenario, source, target, None, members))
    return tuple(out)


@dataclass(frozen=True)
class RepeatedSwitch:
    """How often one colony switch of one algorithm recurred: every occurrence counted.

    ``worlds`` took the switch at all, ``repeated`` took it more than once (a colony that switched
    back and then the same way again), ``most`` is the most occurrences in one world, and
    ``phase_changes_max`` / ``phase_changes_mean`` are the most phase changes of one robot and the
    mean over the runs of each run's mean, over the algorithm's runs that record them (an
    oscillating colony shows there).
    """

    scenario: str
    source: str
    target: str
    worlds: int
    repeated: int
    most: int
    phase_changes_max: int | None
    phase_changes_mean: float | None

    def to_json(self) -> dict[str, Any]:
        return {"scenario": self.scenario, "from": self.source, "to": self.target, "worlds": self.worlds,
                "repeated": self.repeated, "most": self.most, "phase_changes_max": self.phase_changes_max,
                "phase_changes_mean": self.phase_changes_mean}


def repeated_switches(rows: Iterable[RunRow]) -> tuple[RepeatedSwitch, ...]:
    """Per algorithm (first-seen order) and switch (by the earliest step a world took it), how many
    worlds took it and how many more than once: the occurrences the synchrony tables leave out."""
    out: list[RepeatedSwitch] = []
    for scenario, members in _recorded_by_scenario(rows).items():
        counts: dict[tuple[str, str], list[int]] = {}
        earliest: dict[tuple[str, str], int] = {}
        for r in members:
            here: dict[tuple[str, str], int] = {}
            for sw in r.switches or ():
                kind = (str(sw["from"]), str(sw["to"]))
                here[kind] = here.get(kind, 0) + 1
                earliest[kind] = min(earliest.get(kind, int(sw["first"])), int(sw["first"]))
            for kind, times in here.items():
                counts.setdefault(kind, []).append(times)
        changes = [r.phase_changes for r in members if r.phase_changes]
        most_changes = max((int(c.get("max", 0)) for c in changes), default=None)
        mean_changes = sum(float(c.get("mean", 0.0)) for c in changes) / len(changes) if changes else None
        for kind in sorted(counts, key=lambda k: (earliest[k], k)):
            per_world = counts[kind]
            out.append(RepeatedSwitch(scenario, kind[0], kind[1], len(per_world), sum(1 for v in per_world if v > 1),
                                      max(per_world), most_changes, mean_changes))
    return tuple(out)


@dataclass(frozen=True)
class Report:
    """Every series of a results database and what the numbers were computed over."""

    series: tuple[Series, ...]
    runs: int
    near_limit: float = NEAR_LIMIT
    threshold: float = SUCCESS_THRESHOLD
    edge: float | None = None
    """The farthest food placement ``whole_area`` weighs up to (``None``: the farthest distance run)."""
    whole_limit: float | None = None
    """"whole" (uniform in distance) counts runs with food at most this far (``None``: every run)."""
    sweeps: tuple[str, ...] = ()
    versions: tuple[str, ...] = ()
    source: str | None = None
    provenance: tuple[dict[str, Any], ...] = ()
    """The stored provenance entries of the report's sweeps (empty if none were recorded)."""
    unrecorded: int | None = None
    """Runs with no recorded provenance (made before swarmbt recorded it); ``None`` if not known."""
    switches: tuple[SwitchSynchrony, ...] = ()
    """The synchrony of every colony switch that occurs (see :func:`switch_synchrony`)."""
    switches_unrecorded: int = 0
    """Runs whose switches were not recorded (made before swarmbt recorded them)."""
    repeats: tuple[RepeatedSwitch, ...] = ()
    """Every occurrence of every switch counted (see :func:`repeated_switches`)."""
    robustness: tuple[Any, ...] = ()
    """The robustness study's points (:func:`swarmbt.experiments.robustness.robustness`), if any."""
    scaling: tuple[ScalingPoint, ...] = ()
    """The scaling study's boundaries per algorithm and swarm size (:func:`.scaling.scaling`), if any."""
    sources: tuple[SourceResults, ...] = ()
    """Per algorithm and food source, for scenarios with several sources or finite ones (:mod:`.sources`)."""
    x_axis: str = DISTANCE_KEY
    """The grid key the per-distance tables and figures run along (``report --group-by``)."""

    def get(self, label: str) -> Series | None:
        for s in self.series:
            if s.label == label:
                return s
        return None

    @property
    def distances(self) -> tuple[float, ...]:
        out = sorted({d for s in self.series for d, _ in s.by_distance})
        return tuple(out)

    def to_json(self) -> dict[str, Any]:
        return {
            "database": self.source,
            "runs": self.runs,
            "sweeps": list(self.sweeps),
            "swarmbt_versions": list(self.versions),
            "near_limit": self.near_limit,
            "area_edge": self.edge,
            "whole_limit": self.whole_limit,
            "success_threshold": self.threshold,
            "distances": list(self.distances),
            "algorithms": {s.label: s.to_json() for s in self.series},
            "provenance": [dict(p) for p in self.provenance],
            "switches": [s.to_json() for s in self.switches],
            "switches_unrecorded": self.switches_unrecorded,
            "repeated_switches": [r.to_json() for r in self.repeats],
            "robustness": [p.to_json() for p in self.robustness],
            "scaling": [p.to_json() for p in self.scaling],
            "sources": [p.to_json() for p in self.sources],
            "x_axis": self.x_axis,
        }

    @property
    def environments(self) -> list[dict[str, Any]]:
        """The distinct provenances of the report's runs (see :func:`distinct_provenance`)."""
        return distinct_provenance(self.provenance)


def distinct_provenance(entries: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """Stored provenance entries merged by fingerprint, first-seen order: one per distinct provenance.

    Each is the provenance document with ``fingerprint``, ``runs`` (summed over the merged
    entries) and ``sweeps`` (the sweeps it ran runs of).
    """
    merged: dict[str, dict[str, Any]] = {}
    for entry in entries:
        key = str(entry.get("fingerprint", ""))
        if key not in merged:
            doc = {k: v for k, v in entry.items() if k not in PROVENANCE_EXTRA}
            merged[key] = {**doc, "fingerprint": key, "runs": 0, "sweeps": []}
        m = merged[key]
        m["runs"] += int(entry.get("runs", 0))
        sweep = entry.get("sweep")
        if sweep is not None and sweep not in m["sweeps"]:
            m["sweeps"].append(sweep)
    return list(merged.values())


def _label(scenario: str, extras: dict[str, Any]) -> str:
    if not extras:
        return scenario
    inner = ", ".join(f"{k}={json.dumps(v) if not isinstance(v, str) else v}" for k, v in extras.items())
    return f"{scenario} [{inner}]"


def build_report(
    rows: Iterable[RunRow],
    *,
    near_limit: float = NEAR_LIMIT,
    threshold: float = SUCCESS_THRESHOLD,
    source: str | None = None,
    edge: float | None = None,
    whole_limit: float | None = None,
    group_by: str | None = None,
) -> Report:
    """The report of ``rows``: one series per scenario (and non-distance grid point), in first-seen order.

    ``group_by`` names a grid key to run the per-distance tables along instead of the food distance
    (a sweep over worlds with several sources, whose first source's distance says little); every
    run must have a number for it. The r1–r3 and whole-range numbers stay by food distance.
    """
    all_rows = list(rows)
    axis = DISTANCE_KEY if group_by is None else group_by

    def x_of(r: RunRow) -> float:
        if group_by is None:
            return r.food_distance
        v = r.grid.get(group_by)
        if isinstance(v, bool) or not isinstance(v, int | float):
            known = sorted({k for row in all_rows for k in row.grid})
            raise ResultsError(
                f"--group-by {group_by}: run {r.scenario} seed {r.seed} has "
                + ("no such grid key" if group_by not in r.grid else f"the value {v!r}, not a number")
                + f" (grid keys: {', '.join(known) or 'none'})"
            )
        return float(v)

    # Grid keys that take more than one value within a scenario split it into several series;
    # a key with one value (a sweep that fixes swarm.robots, say) names nothing.
    values: dict[str, dict[str, set[str]]] = {}
    for r in all_rows:
        per_key = values.setdefault(r.scenario, {})
        for k, v in r.grid.items():
            if k not in (DISTANCE_KEY, axis):
                per_key.setdefault(k, set()).add(json.dumps(v, sort_keys=True))
    varying = {name: {k for k, vs in per_key.items() if len(vs) > 1} for name, per_key in values.items()}
    groups: dict[tuple[str, str], list[RunRow]] = {}
    extras_of: dict[tuple[str, str], dict[str, Any]] = {}
    sweeps: list[str] = []
    versions: set[str] = set()
    key_of: dict[int, tuple[str, str]] = {}
    for r in all_rows:
        extras = {k: v for k, v in r.grid.items() if k in varying[r.scenario]}
        key = (r.scenario, json.dumps(extras, sort_keys=True))
        key_of[id(r)] = key
        groups.setdefault(key, []).append(r)
        extras_of.setdefault(key, extras)
        if r.sweep not in sweeps:
            sweeps.append(r.sweep)
        versions.add(r.swarmbt_version)
    series: list[Series] = []
    for key, members in groups.items():
        by_d: dict[float, list[RunRow]] = {}
        for r in members:
            by_d.setdefault(round(x_of(r), 9), []).append(r)
        per_distance = tuple((d, Stats.of(by_d[d])) for d in sorted(by_d))
        reach = None
        for d, s in per_distance:
            if s.success_rate is not None and s.success_rate >= threshold:
                reach = d
        ds = [d for d, _ in per_distance]
        found_runs = [(st.found, st.runs) for _, st in per_distance]
        bound = (
            labelled(boundary(ds, [f for f, _ in found_runs], [n for _, n in found_runs], level=threshold), members)
            if ds and all(n > 0 for _, n in found_runs)
            else None
        )
        weights = area_weights(ds, edge if edge is not None else (ds[-1] if ds else 0.0))
        series.append(
            Series(
                label=_label(key[0], extras_of[key]),
                scenario=key[0],
                grid=extras_of[key],
                near=Stats.of([r for r in members if r.food_distance <= near_limit + 1e-9]),
                whole=Stats.of(
                    [r for r in members if whole_limit is None or r.food_distance <= whole_limit + 1e-9]
                ),
                by_distance=per_distance,
                reach=reach,
                boundary=bound,
                whole_area=Stats.weighted([(w, by_d[d]) for w, d in zip(weights, ds, strict=True)]),
            )
        )
    return Report(
        series=tuple(series),
        runs=len(all_rows),
        near_limit=near_limit,
        threshold=threshold,
        edge=edge,
        whole_limit=whole_limit,
        sweeps=tuple(sweeps),
        versions=tuple(sorted(versions)),
        source=source,
        switches=switch_synchrony(all_rows),
        switches_unrecorded=sum(1 for r in all_rows if r.switches is None),
        repeats=repeated_switches(all_rows),
        robustness=robustness(all_rows),
        scaling=scaling(all_rows, level=threshold),
        sources=source_results(all_rows, lambda r: _label(key_of[id(r)][0], extras_of[key_of[id(r)]])),
        x_axis=axis,
    )


def load_report(
    db: str | Path,
    *,
    near_limit: float = NEAR_LIMIT,
    threshold: float = SUCCESS_THRESHOLD,
    keys: set[tuple[str, int]] | None = None,
    edge: float | None = None,
    whole_limit: float | None = None,
    group_by: str | None = None,
) -> Report:
    """The report of the database at ``db`` (only the runs whose (hash, seed) is in ``keys``, if given).

    The report carries the provenance entries of its sweeps; without ``keys`` it also counts the
    runs that have none (``unrecorded``).
    """
    with ResultsStore.open(db) as store:
        rows = store.iter_rows()
        if keys is not None:
            rows = (r for r in rows if (r.scenario_hash, r.seed) in keys)
        report = build_report(rows, near_limit=near_limit, threshold=threshold, source=str(db), edge=edge,
                              whole_limit=whole_limit, group_by=group_by)
        entries = tuple(p for p in store.provenance() if p["sweep"] in report.sweeps)
    unrecorded = None if keys is not None else max(0, report.runs - sum(int(p["runs"]) for p in entries))
    return replace(report, provenance=entries, unrecorded=unrecorded)
