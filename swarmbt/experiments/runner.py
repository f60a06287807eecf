"""Run a sweep into a results database: plan what is missing, run it, commit each unit as it lands.

:func:`run_sweep` is the whole loop. It asks the store which (scenario hash, seed) runs exist, plans
units for the rest (:func:`~swarmbt.experiments.work.plan_units`), hands them to an executor and
commits every unit's rows in one transaction the moment its result arrives, together with the
provenance of the worker that computed them. Rerunning a finished sweep therefore runs nothing;
rerunning an interrupted one runs only what is missing, and because each world's result depends
only on its scenario and seed, the rows are the same as if the sweep had never stopped.

Progress is reported through a callback (the library never prints): after the plan is made and
after each commit, ``progress`` receives a :class:`SweepProgress` with the runs done, the total and
the success counts per scenario.

Ctrl-C (``KeyboardInterrupt``) stops the executor (pending units are cancelled, running ones
abandoned), keeps every committed row, and raises :class:`SweepInterrupted` carrying what was done.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from swarmbt.errors import SwarmBTError

from .executors import SweepExecutor
from .store import ResultsStore, RunRow, now, row_from_result
from .sweepfile import Sweep
from .work import DEFAULT_CHUNK, UnitResult, UnitTask, WorkUnit, make_task, plan_units

__all__ = [
    "ScenarioCount",
    "SweepInterrupted",
    "SweepOutcome",
    "SweepProgress",
    "default_db_path",
    "run_sweep",
]


def default_db_path(sweep: Sweep, base: Path | None = None) -> Path:
    """``./results/<sweep name>.sqlite`` (relative to ``base``, default the working directory)."""
    return (base if base is not None else Path.cwd()) / "results" / f"{sweep.name}.sqlite"


@dataclass(frozen=True)
class ScenarioCount:
    """Runs of one scenario recorded so far (in this sweep's cells) and how many found the food."""

    runs: int = 0
    found: int = 0
    total: int = 0

    @property
    def success_rate(self) -> float | None:
        return self.found / self.runs if self.runs else None


@dataclass(frozen=True)
class SweepProgress:
    """Where a sweep is: ``completed`` of ``total`` runs are in the database.

    ``skipped`` were there before this invocation started, ``done`` were committed by it;
    ``counts`` gives, per scenario name, runs recorded and runs that found the food.
    """

    sweep: str
    total: int
    skipped: int
    done: int
    counts: Mapping[str, ScenarioCount]
    elapsed: float
    units_left: int

    @property
    def completed(self) -> int:
        return self.skipped + self.done


@dataclass(frozen=True)
class SweepOutcome:
    """What a (possibly interrupted) sweep did."""

    sweep: str
    db: Path
    total: int
    skipped: int
    done: int
    counts: Mapping[str, ScenarioCount]
    elapsed: float
    executor: str
    versions: tuple[str, ...] = ()
    complete: bool = True
    worker_seconds: float = 0.0
    workers_seen: int = 0

    @property
    def completed(self) -> int:
        return self.skipped + self.done

    def to_json(self) -> dict[str, Any]:
        return {
            "sweep": self.sweep,
            "db": str(self.db),
            "total": self.total,
            "skipped": self.skipped,
            "done": self.done,
            "complete": self.complete,
            "elapsed": self.elapsed,
            "worker_seconds": self.worker_seconds,
            "executor": self.executor,
            "versions": list(self.versions),
            "counts": {
                k: {"runs": v.runs, "found": v.found, "total": v.total} for k, v in self.counts.items()
            },
        }


@dataclass
class SweepInterrupted(SwarmBTError):
    """The sweep was stopped (Ctrl-C) before it finished; every committed run is kept."""

    outcome: SweepOutcome
    reason: str = field(default="interrupted")

    def __post_init__(self) -> None:
        super().__init__(str(self))

    def __str__(self) -> str:
        o = self.outcome
        return (
            f"{self.reason}: {o.completed} of {o.total} runs of sweep '{o.sweep}' are in {o.db}; "
            "run the same command again to finish the rest"
        )


ProgressFn = Callable[[SweepProgress], None]


@dataclass
class _State:
    sweep: Sweep
    counts: dict[str, list[int]]
    skipped: int
    done: int = 0
    worker_seconds: float = 0.0
    pids: set[tuple[str, int]] = field(default_factory=set)

    def snapshot(self) -> dict[str, ScenarioCount]:
        return {k: ScenarioCount(v[0], v[1], v[2]) for k, v in self.counts.items()}


def run_sweep(
    sweep: Sweep,
    store: ResultsStore,
    executor: SweepExecutor,
    *,
    chunk: int = DEFAULT_CHUNK,
    progress: ProgressFn | None = None,
) -> SweepOutcome:
    """Run every run of ``sweep`` that ``store`` does not hold yet; commit each unit as it finishes.

    Raises :class:`SweepInterrupted` on Ctrl-C (committed runs are kept), and re-raises whatever a
    unit raised after committing the units that finished before it.
    """
    started = time.perf_counter()
    hashes = [c.content_hash for c in sweep.cells]
    recorded = store.found_by_key(hashes)
    planned = sweep.keys()
    counts: dict[str, list[int]] = {name: [0, 0, 0] for name in sweep.scenarios}
    for cell in sweep.cells:
        counts[cell.scenario][2] += len(sweep.seeds)
    for (h, s), found in recorded.items():
        if (h, s) in planned:
            name = sweep.cells[hashes.index(h)].scenario
            counts[name][0] += 1
            counts[name][1] += int(found)
    done_keys = {k for k in recorded if k in planned}
    state = _State(sweep=sweep, counts=counts, skipped=len(done_keys))
    units = plan_units(sweep, done_keys, chunk=chunk)
    token = f"{int(time.time() * 1000):x}"
    tasks = [make_task(sweep, u, token) for u in units]
    by_key: dict[str, tuple[UnitTask, WorkUnit]] = {t.key: (t, u) for t, u in zip(tasks, units, strict=True)}
    left = len(tasks)

    def report() -> None:
        if progress is not None:
            progress(
                SweepProgress(
                    sweep=sweep.name,
                    total=sweep.runs,
                    skipped=state.skipped,
                    done=state.done,
                    counts=state.snapshot(),
                    elapsed=time.perf_counter() - started,
                    units_left=left,
                )
            )

    def outcome(complete: bool) -> SweepOutcome:
        return SweepOutcome(
            sweep=sweep.name,
            db=store.path,
            total=sweep.runs,
            skipped=state.skipped,
            done=state.done,
            counts=state.snapshot(),
            elapsed=time.perf_counter() - started,
            executor=executor.describe(),
            versions=tuple(store.versions()),
            complete=complete,
            worker_seconds=state.worker_seconds,
            workers_seen=len(state.pids),
        )

    if not tasks:
        report()
        return outcome(True)
    try:
        with executor:
            report()  # once the workers are up (a Dask cluster's size is known only then)
            for result in executor.results(tasks):
                _, unit = by_key[result.key]
                rows = _rows(sweep, unit, result)
                # Every row of the unit is in the database now (recorded by this sweep or, rarely, by
                # a second sweep writing the same file), and none was when the plan was made.
                store.insert(rows, provenance=result.provenance or None)
                state.done += len(rows)
                state.worker_seconds += result.seconds
                state.pids.add((result.version, result.pid))
                name = sweep.cells[unit.cell].scenario
                state.counts[name][0] += len(rows)
                state.counts[name][1] += sum(1 for r in rows if r.found)
                left -= 1
                report()
    except KeyboardInterrupt:
        raise SweepInterrupted(outcome(False)) from None
    return outcome(True)


def _rows(sweep: Sweep, unit: WorkUnit, result: UnitResult) -> list[RunRow]:
    cell = sweep.cells[unit.cell]
    if tuple(r.seed for r in result.results) != unit.seeds:
        raise SwarmBTError(f"unit {result.key} came back with other seeds than it was given")
    created = now()
    return [
        row_from_result(
            r,
            sweep=sweep.name,
            scenario=cell.scenario,
            scenario_file=cell.scenario_file,
            scenario_hash=cell.content_hash,
            grid=dict(cell.grid),
            food_distance=cell.food_distance,
            steps=cell.steps,
            version=result.version,
            created=created,
        )
        for r in result.results
    ]
