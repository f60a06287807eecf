"""Work units: worlds of one or more cells that run as one batch, and the function that runs them.

A *unit* is a batch of worlds stepped together by one :class:`~swarmbt.sim.Simulation`. Worlds of
different cells (grid points, even scenario files) share a unit whenever the simulation cannot tell
their cells apart except by where the food lies. What a batch requires was read off the simulation:

* one :class:`~swarmbt.scenario.model.Scenario` for every scalar it uses -- the arena, the nest,
  the food's radius, the swarm's hardware, signals, phases, the step cap and the stop rule -- and
  one set of trees (one runner per phase for all rows);
* per world only the seed and the food centre (``Simulation.food``, one row per world, drawn from
  the world's own seed by :func:`~swarmbt.world.layout.food_positions`).

So :func:`batch_key` is the scenario without ``world.food.distance`` and ``world.food.bearing``
(the food centre, placed per world; only for one endless source -- cells with several sources or
finite ones never share a batch) and without ``name``, ``description``, ``extends`` and ``seed``
(which the simulation never reads: the sweep gives every world its seed); cells with equal keys and
equal trees form a *group*, and a unit takes its worlds from one group. The worker builds the
simulation from the first cell's scenario and gives each world the food centre of its own cell. A
world's result is bit for bit the one it has when run alone, since every random number is keyed by
the world's own seed and robots of different worlds never interact (docs/architecture.md); the tests
in ``tests/experiments/test_pooling.py`` hold every stored column of a pooled sweep against worlds
run one by one.

Why pool: each unit runs until its slowest world stops, and a step costs a fixed part (Python
overhead, paid once per batch) plus a part per world. With one unit per grid point, a sweep with few
seeds per point paid the fixed part once per point for the whole of each point's longest run; with
pooling, a group pays it once per unit (:func:`plan_batches`).

Units are planned per group: the group's worlds cell by cell (seeds in order), cut into as few
units as the size limits allow (``chunk`` worlds, :data:`UNIT_ROBOTS` robots) and then cut further
only while that shortens the estimated wall time on the sweep's workers (:func:`estimated_cost`,
longest-first list scheduling). Units are handed out longest first.

What crosses to a worker is a :class:`UnitTask`: for each cell of the unit its scenario *document*
(the merged, overridden YAML data -- plain dicts and lists, so it pickles anywhere), its content hash
and its seeds. The worker rebuilds each scenario from its document with its own installed swarmbt,
checks that the content hash matches (a worker running a different swarmbt would otherwise write
wrong rows) and that the cells can share a batch, runs the batch and sends back
:class:`UnitResult` messages, each carrying the worker's own provenance
(:mod:`swarmbt.provenance`), so the database records what computed each run even when the workers
are other machines. Workers never see the sweep file, the scenario files or the results database:
nothing but the task and its results travels, so a cluster needs no shared disk.

Results travel as worlds finish, not only when the unit ends: every :data:`FLUSH_STEPS` steps the
worker sends the worlds that have stopped since the last message (a stopped world is frozen, so its
result is final), and at least every :data:`HEARTBEAT_SECONDS` it sends how far the batch has come,
for the progress display. The last message (``final``) holds every world of the unit, so a consumer
that missed a partial message loses nothing; the runner records each world once.

A sweep that stores time series (``series: {every: K}``) sends each world's series with its result:
the unit's batch is watched by a :class:`~swarmbt.timeseries.SeriesRecorder`, whose counts are per
world, so a world's series, like its result, is the one it has when run alone.
"""

from __future__ import annotations

import heapq
import json
import math
import os
import threading
import time
import warnings
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmbt.errors import ScenarioWarning, SwarmBTError
from swarmbt.provenance import provenance
from swarmbt.results import RunResult
from swarmbt.scenario.model import Scenario
from swarmbt.scenario.yamlsafe import PositionMap
from swarmbt.sim import MAX_BATCH
from swarmbt.timeseries import SeriesRecorder
from swarmbt.version import __version__
from swarmbt.world.food import plain_food

from .sweepfile import Sweep

__all__ = [
    "DEFAULT_CHUNK",
    "FLUSH_STEPS",
    "HEARTBEAT_SECONDS",
    "UNIT_ROBOTS",
    "Batch",
    "TaskPart",
    "UnitCancelled",
    "UnitResult",
    "UnitTask",
    "WorkUnit",
    "batch_groups",
    "batch_key",
    "estimated_cost",
    "iter_unit",
    "make_task",
    "plan_batches",
    "plan_units",
    "run_unit",
    "split_even",
]

DEFAULT_CHUNK = MAX_BATCH
"""Most worlds in one work unit: the simulation's largest batch."""
UNIT_ROBOTS = 20 * MAX_BATCH
"""Most robots in one work unit (256 worlds of the paper's 20 robots), so that a sweep of big swarms
keeps each batch's arrays to the size a paper-sized batch has."""
OVERHEAD_ROBOTS = 400
"""The part of a batch's step that does not grow with the batch, in robots' worth of per-robot cost
(measured on the paper's scenarios: a step of one 20-robot world costs about as much as the
per-world part of twenty more). Only used to plan units; it never changes a result."""
FLUSH_STEPS = 100
"""Steps between two messages carrying worlds that stopped: few enough messages (one database commit
each) for the runner, soon enough that a kill loses little."""
HEARTBEAT_SECONDS = 1.0
"""Longest time between two progress messages of a running unit."""


class UnitCancelled(SwarmBTError):
    """A running unit was stopped because the sweep is stopping (Ctrl-C) or its parent died."""


# -- planning (the client side) -------------------------------------------------------------------------


@dataclass(frozen=True)
class WorkUnit:
    """Seeds ``seeds`` of cell ``cell`` (an index into ``Sweep.cells``)."""

    cell: int
    seeds: tuple[int, ...]


@dataclass(frozen=True)
class Batch:
    """Worlds that run as one simulation: for each cell taking part, the seeds it runs.

    Every cell of a batch belongs to one group of :func:`batch_groups`. World ``i`` of the batch is
    the ``i``-th (cell, seed) pair of :meth:`worlds`.
    """

    parts: tuple[WorkUnit, ...]

    def worlds(self) -> list[tuple[int, int]]:
        """(cell, seed) of each world, in batch order."""
        return [(p.cell, s) for p in self.parts for s in p.seeds]

    @property
    def size(self) -> int:
        return sum(len(p.seeds) for p in self.parts)


def batch_key(model: Scenario) -> str:
    """What two scenarios must have in common for their worlds to run in one batch (module docstring).

    The canonical JSON of the validated scenario without the keys the simulation takes per world
    (the food's distance and bearing) or never reads (``name``, ``description``, ``extends``,
    ``seed``). Everything else -- including any key added to the format later -- has to be equal,
    so an unknown difference keeps two cells apart rather than pooling them wrongly.
    """
    doc = model.model_dump(mode="json")
    for key in ("name", "description", "extends", "seed"):
        doc.pop(key, None)
    food = doc.get("world", {}).get("food", {})
    if not plain_food(model):  # several sources, or ones that run out: placed with their units, per cell
        food = {}
    food.pop("distance", None)
    food.pop("bearing", None)
    return json.dumps(doc, sort_keys=True, separators=(",", ":"))


def batch_groups(sweep: Sweep) -> list[list[int]]:
    """The sweep's cells (indices) grouped by what can share a batch; groups and cells in sweep order.

    Two cells are in one group when their :func:`batch_key` and their trees are equal.
    """
    by_key: dict[str, list[tuple[Any, list[int]]]] = {}
    order: list[list[int]] = []
    for cell in sweep.cells:
        candidates = by_key.setdefault(batch_key(cell.loaded.model), [])
        for trees, members in candidates:
            if trees == cell.loaded.trees:
                members.append(cell.index)
                break
        else:
            candidates.append((cell.loaded.trees, [cell.index]))
            order.append(candidates[-1][1])
    return order


def split_even(items: Sequence[int], chunk: int) -> list[tuple[int, ...]]:
    """``items`` in consecutive chunks of at most ``chunk``, as equal in size as possible."""
    if chunk < 1:
        raise ValueError("chunk must be at least 1")
    if not items:
        return []
    return _split_into(items, math.ceil(len(items) / chunk))


def _split_into(items: Sequence[Any], parts: int) -> list[tuple[Any, ...]]:
    """``items`` in ``parts`` consecutive pieces whose sizes differ by at most one."""
    base, extra = divmod(len(items), parts)
    out: list[tuple[Any, ...]] = []
    start = 0
    for i in range(parts):
        size = base + (1 if i < extra else 0)
        out.append(tuple(items[start : start + size]))
        start += size
    return out


def plan_units(
    sweep: Sweep, done: Iterable[tuple[str, int]] = (), *, chunk: int = 50
) -> list[WorkUnit]:
    """The runs still to do, one cell at a time: every cell's seeds not in ``done`` ((hash, seed)
    pairs), in chunks of at most ``chunk``, chunk-first across cells.

    The unpooled plan, kept for callers that want one cell per unit; sweeps run
    :func:`plan_batches`.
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


def estimated_cost(steps: int, worlds: int, robots: int) -> float:
    """The planner's estimate of a unit's cost: its step cap times its per-step cost, in robot-steps.

    A batch's step costs a fixed part (:data:`OVERHEAD_ROBOTS`) plus a part per robot; the cap is an
    upper bound on the unit's length (it ends when its last world stops), and with many worlds one
    of them usually runs to the cap. Used to cut and order units, and for the ETA; never for results.
    """
    return float(steps) * (OVERHEAD_ROBOTS + worlds * robots)


def _makespan(costs: Sequence[float], workers: int) -> float:
    """Wall time of running units of these costs on ``workers``, longest first, each on the first
    worker to come free (what a process pool or a Dask scheduler does with a priority order)."""
    loads = [0.0] * max(1, min(workers, len(costs)))
    heapq.heapify(loads)
    for c in sorted(costs, reverse=True):
        heapq.heappush(loads, heapq.heappop(loads) + c)
    return max(loads)


@dataclass
class _Group:
    """One group's worlds still to run, what sizes its units, and into how many units it is cut."""

    worlds: list[tuple[int, int]]
    steps: int
    robots: int
    parts: int = 1

    def unit_costs(self) -> list[float]:
        base, extra = divmod(len(self.worlds), self.parts)
        sizes = [base + 1] * extra + [base] * (self.parts - extra)
        return [estimated_cost(self.steps, s, self.robots) for s in sizes if s]


def plan_batches(
    sweep: Sweep,
    done: Iterable[tuple[str, int]] = (),
    *,
    chunk: int = DEFAULT_CHUNK,
    workers: int = 1,
) -> list[Batch]:
    """The runs still to do (not in ``done``: (hash, seed) pairs) as pooled units, longest first.

    Each group of :func:`batch_groups` is cut into the fewest units that hold at most ``chunk``
    worlds (and :data:`MAX_BATCH`) and at most :data:`UNIT_ROBOTS` robots; then, while cutting the
    group whose units are the costliest once more shortens the estimated wall time on ``workers``
    (:func:`_makespan`), it is cut. Fewer, bigger units pay the per-step overhead fewer times; more
    units keep every worker busy to the end. Within a group, worlds are taken cell by cell, so a
    unit holds neighbouring grid points (whose worlds tend to last alike) and whole runs of seeds.
    """
    if chunk < 1:
        raise ValueError("chunk must be at least 1")
    if workers < 1:
        raise ValueError("workers must be at least 1")
    finished = set(done)
    groups: list[_Group] = []
    for members in batch_groups(sweep):
        worlds = [
            (i, s) for i in members for s in sweep.seeds if (sweep.cells[i].content_hash, s) not in finished
        ]
        if not worlds:
            continue
        model = sweep.cells[members[0]].loaded.model
        robots = model.swarm.robots
        limit = max(1, min(chunk, MAX_BATCH, UNIT_ROBOTS // robots))
        groups.append(_Group(worlds, int(model.steps), robots, math.ceil(len(worlds) / limit)))
    if not groups:
        return []

    def makespan() -> float:
        return _makespan([c for g in groups for c in g.unit_costs()], workers)

    best = makespan()
    while True:
        splittable = [g for g in groups if g.parts < len(g.worlds)]
        if not splittable:
            break
        g = max(splittable, key=lambda g: max(g.unit_costs()))
        g.parts += 1
        trial = makespan()
        if trial < best * (1.0 - 1e-9):
            best = trial
        else:
            g.parts -= 1
            break

    batches: list[tuple[float, int, Batch]] = []
    for g in groups:
        for piece in _split_into(g.worlds, g.parts):
            parts: list[WorkUnit] = []
            for cell, seed in piece:
                if parts and parts[-1].cell == cell:
                    parts[-1] = WorkUnit(cell, (*parts[-1].seeds, seed))
                else:
                    parts.append(WorkUnit(cell, (seed,)))
            batch = Batch(tuple(parts))
            batches.append((estimated_cost(g.steps, batch.size, g.robots), len(batches), batch))
    batches.sort(key=lambda item: (-item[0], item[1]))
    return [b for _, _, b in batches]


# -- what travels -----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TaskPart:
    """One cell's share of a unit: its scenario document, content hash and seeds."""

    document: dict[str, Any]
    content_hash: str
    seeds: tuple[int, ...]


@dataclass(frozen=True)
class UnitTask:
    """What a worker receives: everything needed to run a unit, as plain picklable data.

    ``document``, ``content_hash`` and ``seeds`` are the unit's first cell; ``more`` holds the
    further cells whose worlds run in the same batch, after the first cell's, in order.
    ``series_every``: record each world's time series with this stride (``None``: no series).
    """

    key: str
    document: dict[str, Any]
    content_hash: str
    seeds: tuple[int, ...]
    more: tuple[TaskPart, ...] = ()
    series_every: int | None = None

    @property
    def parts(self) -> tuple[TaskPart, ...]:
        return (TaskPart(self.document, self.content_hash, self.seeds), *self.more)

    @property
    def worlds(self) -> int:
        return len(self.seeds) + sum(len(p.seeds) for p in self.more)


@dataclass(frozen=True)
class UnitResult:
    """What a worker sends back: results of the unit's worlds, and who produced them.

    A ``final`` result holds every world of the unit in task order; a partial one (``final`` False)
    holds the worlds that stopped since the previous message, ``worlds`` giving each one's index in
    the task (possibly none: a progress message). ``step`` is how many steps the batch has run.
    ``provenance`` is the worker's :func:`~swarmbt.provenance.provenance`, taken where the worlds ran.
    With a task's ``series_every``, ``series`` holds each result's time series (same order as
    ``results``): an int64 array with one row per recorded step and one column per name of
    ``series_columns`` (``step``, then the counts of :mod:`swarmbt.timeseries`; no ``seed``).
    """

    key: str
    results: tuple[RunResult, ...]
    version: str
    seconds: float
    pid: int
    provenance: dict[str, Any] = field(default_factory=dict)
    worlds: tuple[int, ...] | None = None
    final: bool = True
    step: int = 0
    series: tuple[NDArray[np.int64], ...] = field(default=(), compare=False)
    series_columns: tuple[str, ...] = ()

    def indices(self) -> tuple[int, ...]:
        """The task index of each result (``worlds``, or 0, 1, … for a final result)."""
        return self.worlds if self.worlds is not None else tuple(range(len(self.results)))


def make_task(sweep: Sweep, unit: WorkUnit | Batch, token: str = "") -> UnitTask:
    """The :class:`UnitTask` for ``unit``; ``token`` makes keys unique to one sweep invocation."""
    parts = unit.parts if isinstance(unit, Batch) else (unit,)
    first = sweep.cells[parts[0].cell]
    size = sum(len(p.seeds) for p in parts)
    key = f"swarmbt-{token}-{first.content_hash[:16]}-{parts[0].seeds[0]}-{size}"
    more = tuple(
        TaskPart(sweep.cells[p.cell].loaded.data, sweep.cells[p.cell].content_hash, p.seeds) for p in parts[1:]
    )
    return UnitTask(
        key=key,
        document=first.loaded.data,
        content_hash=first.content_hash,
        seeds=parts[0].seeds,
        more=more,
        series_every=sweep.series_every,
    )


# -- the worker side ----------------------------------------------------------------------------------

_CACHE: dict[str, tuple[Any, Any]] = {}
_CACHE_SIZE = 64
_STOP: Any = None  # a multiprocessing Event in pool workers; None elsewhere
_PARTIAL: Any = None  # a multiprocessing SimpleQueue for partial results in pool workers; None elsewhere
_CHECK_EVERY = 10  # steps between checks of the stop flag


def _scenario(part: TaskPart) -> tuple[Any, Any]:
    """The (model, trees) of ``part``'s document, built once per worker process and hash."""
    hit = _CACHE.get(part.content_hash)
    if hit is not None:
        return hit
    from swarmbt.scenario.loader import build_scenario

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ScenarioWarning)
        loaded = build_scenario(part.document, PositionMap())
    if loaded.content_hash != part.content_hash:
        raise SwarmBTError(
            f"worker (pid {os.getpid()}, swarmbt {__version__}) built scenario "
            f"'{loaded.model.name}' with content hash {loaded.content_hash[:12]}, but the sweep expects "
            f"{part.content_hash[:12]}: the worker runs a different swarmbt than the client"
        )
    if len(_CACHE) >= _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[part.content_hash] = (loaded.model, loaded.trees)
    return loaded.model, loaded.trees


def _simulation(task: UnitTask) -> Any:
    """The batch of ``task``: the first cell's scenario, every world with its own seed and food.

    Checks, on the worker's own build of each scenario, that the cells can share a batch (the
    client planned it so; a different swarmbt on the worker might not agree).
    """
    from swarmbt.sim import Simulation
    from swarmbt.world.layout import food_positions

    built = [(_scenario(p), p) for p in task.parts]
    (model, trees), _ = built[0]
    key = batch_key(model)
    for (m, t), p in built[1:]:
        if batch_key(m) != key or t != trees:
            raise SwarmBTError(
                f"unit {task.key}: scenario '{m.name}' ({p.content_hash[:12]}) cannot share a batch with "
                f"'{model.name}' ({task.content_hash[:12]}): they differ in more than the food's place"
            )
    seeds = [s for p in task.parts for s in p.seeds]
    sim = Simulation(model, trees, seeds)
    if len(built) > 1:
        # The one per-world quantity the cells differ in (batch_key): each world's food centre,
        # drawn from its own seed as its own cell's simulation would draw it.
        food = np.concatenate(
            [food_positions(m, np.asarray(p.seeds, dtype=np.uint64)) for (m, _), p in built]
        )
        if food.shape != sim.food.shape:  # pragma: no cover - a changed simulation
            raise SwarmBTError(f"unit {task.key}: food positions of shape {food.shape}, not {sim.food.shape}")
        sim.food = food
    return sim


def iter_unit(task: UnitTask) -> Iterator[UnitResult]:
    """Run one unit, yielding partial results as worlds stop and the final result at the end.

    Partial results come every :data:`FLUSH_STEPS` steps when worlds have stopped since the last
    one, and progress-only ones at least every :data:`HEARTBEAT_SECONDS`; which worlds a partial
    result holds depends only on the steps, never on the clock. In a process-pool worker the run
    checks every few steps whether the sweep is stopping and raises :class:`UnitCancelled` if so.
    With the task's ``series_every``, each world's time series travels with its result
    (:class:`_WorldSeries`).
    """
    started = time.perf_counter()
    sim = _simulation(task)
    series = _WorldSeries(sim, task.series_every) if task.series_every is not None else None
    stop = _STOP
    prov = provenance()
    sent = np.zeros(sim.worlds, dtype=bool)
    last_flush = 0
    last_beat = time.monotonic()

    def message(worlds: Sequence[int] | None, results: Sequence[RunResult], final: bool) -> UnitResult:
        rows: tuple[NDArray[np.int64], ...] = ()
        columns: tuple[str, ...] = ()
        if series is not None and results:
            rows = series.take(range(sim.worlds) if worlds is None else worlds)
            columns = series.columns
        return UnitResult(
            key=task.key,
            results=tuple(results),
            version=__version__,
            seconds=time.perf_counter() - started,
            pid=os.getpid(),
            provenance=prov,
            worlds=None if worlds is None else tuple(int(w) for w in worlds),
            final=final,
            step=int(sim.step_count),
            series=rows,
            series_columns=columns,
        )

    while not sim.done:
        sim.step()
        t = sim.step_count
        if stop is not None and t % _CHECK_EVERY == 0 and stop.is_set():
            raise UnitCancelled("the sweep is stopping")
        if sim.done:
            break
        if t - last_flush >= FLUSH_STEPS:
            new = [int(w) for w in np.flatnonzero(~sim.active & ~sent)]
            if new:
                sent[new] = True
                last_flush = t
                last_beat = time.monotonic()
                yield message(new, sim.results(new), False)
                continue
        if time.monotonic() - last_beat >= HEARTBEAT_SECONDS:
            last_beat = time.monotonic()
            yield message((), (), False)
    results = sim.results()
    expected = [s for p in task.parts for s in p.seeds]
    if [r.seed for r in results] != expected:  # pragma: no cover - a broken simulation
        raise SwarmBTError(f"unit {task.key}: results are not one per seed in order")
    yield message(None, results, True)


class _WorldSeries:
    """The time series of every world of a unit, kept per world so that each travels with its result.

    A :class:`~swarmbt.timeseries.SeriesRecorder` watches the batch; :meth:`take` moves the rows
    recorded since the last call into per-world lists (cheap: a stable sort of the new rows by
    world) and returns the whole series of the worlds asked for. A stopped world's series is final,
    as its result is: the recorder writes its last row at the step it stops and none after. The
    recorder only reads the simulation, so a unit with series gives the results it gives without.
    """

    def __init__(self, sim: Any, every: int) -> None:
        self.recorder = SeriesRecorder(every)
        self.recorder.attach(sim)
        self.columns = tuple(self.recorder.columns[1:])  # step and the counts; the seed is the run's
        self._parts: list[list[NDArray[np.int64]]] = [[] for _ in range(sim.worlds)]

    def take(self, worlds: Iterable[int]) -> tuple[NDArray[np.int64], ...]:
        table = self.recorder.drain()
        if len(table):
            table = table[np.argsort(table[:, 1], kind="stable")]  # by world; steps stay in order
            ids, starts = np.unique(table[:, 1], return_index=True)
            for w, piece in zip(ids.tolist(), np.split(table, starts[1:]), strict=True):
                self._parts[w].append(piece[:, 3:])  # drop batch, world and seed
        width = len(self.columns)
        return tuple(
            np.concatenate(self._parts[w]) if self._parts[w] else np.zeros((0, width), dtype=np.int64)
            for w in worlds
        )


def run_unit(task: UnitTask, emit: Callable[[UnitResult], None] | None = None) -> UnitResult:
    """Run one unit to its end and return its final result. Runs on a worker.

    Partial results go to ``emit`` if given, else (in a process-pool worker) to the pool's partial
    queue, else nowhere: the final result holds every world anyway.
    """
    send = emit
    if send is None and _PARTIAL is not None:
        send = _PARTIAL.put
    for result in iter_unit(task):
        if result.final:
            return result
        if send is not None:
            send(result)
    raise SwarmBTError(f"unit {task.key} ended without a final result")  # pragma: no cover


def init_pool_worker(stop: Any, parent_pid: int, partial: Any = None) -> None:
    """Process-pool worker initializer: ignore Ctrl-C, obey the stop flag, die with the parent.

    Ctrl-C reaches every process of the terminal's process group; the parent handles it and sets
    ``stop``, which running units check (cooperative cancel, no tracebacks from workers). A
    watchdog thread ends the worker if the parent disappears (killed with SIGKILL), so no orphan
    keeps computing runs nobody will record. ``partial`` is the queue partial results go to.
    """
    import signal

    global _STOP, _PARTIAL
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _STOP = stop
    _PARTIAL = partial

    def watch() -> None:
        while True:
            if os.getppid() != parent_pid:
                os._exit(1)
            time.sleep(0.5)

    threading.Thread(target=watch, name="swarmbt-parent-watch", daemon=True).start()
