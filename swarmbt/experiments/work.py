"""Work units: one cell's seeds in chunks, and the function every executor runs on them.

A *unit* is one (scenario, grid point) cell and a chunk of its seeds; it runs as one batched
:class:`~swarmbt.sim.Simulation` call (``run_seeds``), so its worlds share the batch cost. Units are
small enough (``chunk`` seeds, 50 by default) that two workers stay balanced and a killed worker
loses little, and large enough that batching pays.

What crosses to a worker is a :class:`UnitTask`: the scenario *document* (the merged, overridden
YAML data -- plain dicts and lists, so it pickles anywhere), its content hash and the seeds. The
worker rebuilds the scenario from the document with its own installed swarmbt, checks that the
content hash matches (a worker running a different swarmbt would otherwise write wrong rows), runs
the seeds and sends back a :class:`UnitResult`, which carries the worker's own provenance
(:mod:`swarmbt.provenance`: its versions and CPU features), so the database records what computed
each run even when the workers are other machines. Workers never see the sweep file, the scenario
files or the results database: nothing but the task and its result travels, so a cluster needs no
shared disk.

Units are ordered chunk-first (the first chunk of every cell, then the second ...), so an
interrupted sweep already holds some runs of every grid point.
"""

from __future__ import annotations

import math
import os
import threading
import time
import warnings
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from swarmbt import __version__
from swarmbt.errors import ScenarioWarning, SwarmBTError
from swarmbt.provenance import provenance
from swarmbt.results import RunResult
from swarmbt.scenario.yamlsafe import PositionMap

from .sweepfile import Sweep

__all__ = [
    "DEFAULT_CHUNK",
    "UnitCancelled",
    "UnitResult",
    "UnitTask",
    "WorkUnit",
    "plan_units",
    "run_unit",
    "split_even",
]

DEFAULT_CHUNK = 50
"""Most seeds in one work unit."""


class UnitCancelled(SwarmBTError):
    """A running unit was stopped because the sweep is stopping (Ctrl-C) or its parent died."""


@dataclass(frozen=True)
class WorkUnit:
    """Seeds ``seeds`` of cell ``cell`` (an index into ``Sweep.cells``)."""

    cell: int
    seeds: tuple[int, ...]


@dataclass(frozen=True)
class UnitTask:
    """What a worker receives: everything needed to run a unit, as plain picklable data."""

    key: str
    document: dict[str, Any]
    content_hash: str
    seeds: tuple[int, ...]


@dataclass(frozen=True)
class UnitResult:
    """What a worker sends back: one result per seed, in seed order, and who produced them.

    ``provenance`` is the worker's :func:`~swarmbt.provenance.provenance`, taken where the worlds ran.
    """

    key: str
    results: tuple[RunResult, ...]
    version: str
    seconds: float
    pid: int
    provenance: dict[str, Any] = field(default_factory=dict)


def split_even(items: Sequence[int], chunk: int) -> list[tuple[int, ...]]:
    """``items`` in consecutive chunks of at most ``chunk``, as equal in size as possible."""
    if chunk < 1:
        raise ValueError("chunk must be at least 1")
    if not items:
        return []
    parts = math.ceil(len(items) / chunk)
    base, extra = divmod(len(items), parts)
    out: list[tuple[int, ...]] = []
    start = 0
    for i in range(parts):
        size = base + (1 if i < extra else 0)
        out.append(tuple(items[start : start + size]))
        start += size
    return out


def plan_units(
    sweep: Sweep, done: Iterable[tuple[str, int]] = (), *, chunk: int = DEFAULT_CHUNK
) -> list[WorkUnit]:
    """The units still to run: every cell's seeds not in ``done`` ((hash, seed) pairs), chunked.

    Units come chunk-first across cells, so that the first few finished units cover every cell.
    """
    finished = set(done)
    per_cell: list[list[WorkUnit]] = []
    for cell in sweep.cells:
        todo = [s for s in sweep.seeds if (cell.content_hash, s) not in finished]
        per_cell.append([WorkUnit(cell.index, part) for part in split_even(todo, chunk)])
    out: list[WorkUnit] = []
    for round_ in range(max((len(u) for u in per_cell), default=0)):
        out.extend(units[round_] for units in per_cell if round_ < len(units))
    return out


def make_task(sweep: Sweep, unit: WorkUnit, token: str = "") -> UnitTask:
    """The :class:`UnitTask` for ``unit``; ``token`` makes keys unique to one sweep invocation."""
    cell = sweep.cells[unit.cell]
    key = f"swarmbt-{token}-{cell.content_hash[:16]}-{unit.seeds[0]}-{len(unit.seeds)}"
    return UnitTask(key=key, document=cell.loaded.data, content_hash=cell.content_hash, seeds=unit.seeds)


# -- the worker side ----------------------------------------------------------------------------------

_CACHE: dict[str, tuple[Any, Any]] = {}
_CACHE_SIZE = 64
_STOP: Any = None  # a multiprocessing Event in pool workers; None elsewhere
_CHECK_EVERY = 10  # steps between checks of the stop flag


def _scenario(task: UnitTask) -> tuple[Any, Any]:
    """The (model, trees) of ``task``'s document, built once per worker process and hash."""
    hit = _CACHE.get(task.content_hash)
    if hit is not None:
        return hit
    from swarmbt.scenario.loader import build_scenario

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ScenarioWarning)
        loaded = build_scenario(task.document, PositionMap())
    if loaded.content_hash != task.content_hash:
        raise SwarmBTError(
            f"worker (pid {os.getpid()}, swarmbt {__version__}) built scenario "
            f"'{loaded.model.name}' with content hash {loaded.content_hash[:12]}, but the sweep expects "
            f"{task.content_hash[:12]}: the worker runs a different swarmbt than the client"
        )
    if len(_CACHE) >= _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[task.content_hash] = (loaded.model, loaded.trees)
    return loaded.model, loaded.trees


def run_unit(task: UnitTask) -> UnitResult:
    """Run one unit: every seed of ``task`` batched in one simulation. Runs on a worker.

    In a process-pool worker the run checks every few steps whether the sweep is stopping and
    raises :class:`UnitCancelled` if so; elsewhere it runs to the end.
    """
    from swarmbt.sim import run_seeds

    started = time.perf_counter()
    model, trees = _scenario(task)
    progress: Callable[[int, int], None] | None = None
    stop = _STOP
    if stop is not None:

        def progress(step: int, cap: int) -> None:
            if step % _CHECK_EVERY == 0 and stop.is_set():
                raise UnitCancelled("the sweep is stopping")

    results = run_seeds(model, trees, list(task.seeds), progress=progress)
    if [r.seed for r in results] != list(task.seeds):  # pragma: no cover - a broken simulation
        raise SwarmBTError(f"unit {task.key}: results are not one per seed in order")
    return UnitResult(
        key=task.key,
        results=tuple(results),
        version=__version__,
        seconds=time.perf_counter() - started,
        pid=os.getpid(),
        provenance=provenance(),
    )


def init_pool_worker(stop: Any, parent_pid: int) -> None:
    """Process-pool worker initializer: ignore Ctrl-C, obey the stop flag, die with the parent.

    Ctrl-C reaches every process of the terminal's process group; the parent handles it and sets
    ``stop``, which running units check (cooperative cancel, no tracebacks from workers). A
    watchdog thread ends the worker if the parent disappears (killed with SIGKILL), so no orphan
    keeps computing runs nobody will record.
    """
    import signal

    global _STOP
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _STOP = stop

    def watch() -> None:
        while True:
            if os.getppid() != parent_pid:
                os._exit(1)
            time.sleep(0.5)

    threading.Thread(target=watch, name="swarmbt-parent-watch", daemon=True).start()
