"""Where work units run: in this process, on a local process pool, or on a Dask cluster.

Every executor has the same shape: a context manager (start and stop the workers) whose
:meth:`~SweepExecutor.results` takes the sweep's :class:`~swarmbt.experiments.work.UnitTask` list
(longest first: units start in that order) and yields each
:class:`~swarmbt.experiments.work.UnitResult` as soon as it is ready, in whatever order units finish:
the partial results a running unit sends as its worlds stop (and its progress messages), then its
final result. The caller (:func:`~swarmbt.experiments.runner.run_sweep`) commits each result before
asking for the next, so the executors never touch the database. A partial result may be lost or
arrive after its unit's final result (which holds every world): nothing is lost either way.

* :class:`InProcessExecutor` -- units one after another in this process (``--workers 1``).
* :class:`PoolExecutor` -- a ``concurrent.futures.ProcessPoolExecutor`` (``--workers N``). Workers
  are started with ``spawn`` (a fresh interpreter: no locks inherited from the parent's threads).
  Partial results come back through a pipe (a ``SimpleQueue``) read by a thread of the parent, so
  that a worker killed while writing one can never block the sweep. A worker that dies (killed, out
  of memory) breaks a process pool; the executor starts a new pool (and pipe) and resubmits the
  units that had not come back, up to ``max_restarts`` times.
* :class:`DaskExecutor` -- a ``distributed.Client`` on an existing scheduler (``--dask ADDRESS``)
  or on a :class:`distributed.LocalCluster` it starts (``--dask local``). Final results are
  gathered by the client as futures complete, partial ones through a ``distributed.Queue`` (through
  the scheduler, so a cluster still needs no shared disk); units are submitted with falling
  priority, so they start longest first. The scheduler reschedules the units of a worker that dies
  (``distributed.scheduler.allowed-failures``), so a lost worker costs only time.

Workers of the pool and of Dask set up their own process before a unit runs (:func:`prepare_worker`):
the C allocator keeps freed memory for the next step when the unit's worlds are large
(:func:`swarmbt.allocator.for_large_worlds`, as the command line does for its own process), unless
``SWARMBT_KEEP_FREED_MEMORY=0`` is in the worker's environment (a pool's and a local cluster's
workers inherit the parent's).

When the caller stops early (Ctrl-C, an error), leaving the ``with`` block cancels every unit that
has not started and stops the running ones where that is possible (pool workers check a stop flag
every few steps; Dask tasks already running on a remote cluster finish and are discarded).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import pickle
import queue
import threading
import uuid
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from types import TracebackType
from typing import Any, Protocol, Self

from swarmbt import allocator
from swarmbt.errors import MissingExtraError, SwarmBTError

from .work import UnitResult, UnitTask, init_pool_worker, iter_unit, run_unit

__all__ = [
    "ClusterError",
    "DaskExecutor",
    "InProcessExecutor",
    "PoolExecutor",
    "SweepExecutor",
    "default_workers",
    "largest_world",
    "make_executor",
    "prepare_worker",
    "run_dask_unit",
]


def largest_world(task: UnitTask) -> int:
    """The robots of the largest world of ``task`` (its cells' ``swarm.robots``; a cell that does
    not set it has the default swarm, which is small)."""
    sizes = [part.document.get("swarm", {}).get("robots", 0) for part in task.parts]
    return max((int(n) for n in sizes if isinstance(n, int)), default=0)


def prepare_worker(task: UnitTask) -> bool:
    """A pool or Dask worker's start-up, before it runs ``task``: the allocator setting for large
    worlds (:func:`swarmbt.allocator.for_large_worlds` of :func:`largest_world`); whether it is in force.

    Called for each unit, it acts once per process: the first large unit applies the setting,
    which then stands for the worker's life (the setting is the process's; it changes no result).
    """
    return allocator.for_large_worlds(largest_world(task))


def run_pool_unit(task: UnitTask) -> UnitResult:
    """Run ``task`` in a pool worker: :func:`prepare_worker`, then the unit."""
    prepare_worker(task)
    return run_unit(task)


class ClusterError(SwarmBTError):
    """The workers could not be started or reached (a pool that keeps dying, a Dask scheduler)."""


def default_workers() -> int:
    """All cores: ``os.cpu_count()`` (1 if unknown)."""
    return os.cpu_count() or 1


class SweepExecutor(Protocol):
    """Runs units somewhere and hands back their results as they complete."""

    name: str
    workers: int

    def __enter__(self) -> Self: ...

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None: ...

    def results(self, tasks: Sequence[UnitTask]) -> Iterator[UnitResult]:
        """Partial and final results of the tasks, as they come. Stopping the iteration early is allowed."""
        ...

    def describe(self) -> str:
        """Where the units run, for people: "in this process", "on a process pool of 2 workers"."""
        ...


class InProcessExecutor:
    """Units one at a time in the calling process (no start-up cost; Ctrl-C stops at once)."""

    name = "in-process"
    workers = 1

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        return None

    def results(self, tasks: Sequence[UnitTask]) -> Iterator[UnitResult]:
        for task in tasks:
            yield from iter_unit(task)

    def describe(self) -> str:
        return "in this process"


POLL_SECONDS = 0.2
"""How often an executor waiting for units looks for partial results."""


class _PartialPipe:
    """The pipe pool workers send partial results through, and the parent's thread reading it.

    Nothing here may ever block the sweep: a worker killed in the middle of writing a message
    would leave a reader waiting forever for the rest, and one killed holding the pipe's write lock
    would block any later writer. So a daemon thread does the reading, and reads only when the pipe
    holds data; it hands whole messages to the sweep through an in-process queue and stops when
    asked (without writing to the pipe). A new pool gets a new pipe.
    """

    IDLE = 0.05  # seconds between two looks at an empty pipe

    def __init__(self, ctx: Any) -> None:
        self.pipe = ctx.SimpleQueue()
        self.inbox: queue.Queue[UnitResult] = queue.Queue()
        self._closing = threading.Event()
        self.thread = threading.Thread(target=self._read, name="swarmbt-partial-results", daemon=True)
        self.thread.start()

    def _read(self) -> None:
        while not self._closing.is_set():
            try:
                if self.pipe.empty():
                    self._closing.wait(self.IDLE)
                    continue
                item = self.pipe.get()
            except Exception:  # the pipe was closed or a message was broken: stop reading
                return
            self.inbox.put(item)

    def drain(self) -> list[UnitResult]:
        """The partial results that have arrived since the last call."""
        out: list[UnitResult] = []
        while True:
            try:
                out.append(self.inbox.get_nowait())
            except queue.Empty:
                return out

    def close(self) -> None:
        """Stop the reader; a reader stuck on a half-written message is left to end with the process."""
        self._closing.set()
        self.thread.join(timeout=2.0)
        if not self.thread.is_alive():
            self.pipe.close()


class PoolExecutor:
    """A local process pool of ``workers`` processes."""

    name = "process-pool"

    def __init__(self, workers: int, *, max_restarts: int = 3) -> None:
        if workers < 1:
            raise ValueError("workers must be at least 1")
        self.workers = workers
        self.max_restarts = max_restarts
        self._ctx = multiprocessing.get_context("spawn")
        self._stop = self._ctx.Event()
        self._pool: ProcessPoolExecutor | None = None
        self._pipe: _PartialPipe | None = None
        self.restarts = 0

    def _start(self) -> tuple[ProcessPoolExecutor, _PartialPipe]:
        self._pipe = _PartialPipe(self._ctx)
        self._pool = ProcessPoolExecutor(
            max_workers=self.workers,
            mp_context=self._ctx,
            initializer=init_pool_worker,
            initargs=(self._stop, os.getpid(), self._pipe.pipe),
        )
        return self._pool, self._pipe

    def _shutdown(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        if self._pipe is not None:
            self._pipe.close()
            self._pipe = None

    def __enter__(self) -> Self:
        self._start()
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if exc_type is not None:
            self._stop.set()  # running units stop within a few steps
        self._shutdown()

    def results(self, tasks: Sequence[UnitTask]) -> Iterator[UnitResult]:
        pending: dict[str, UnitTask] = {t.key: t for t in tasks}
        while pending:
            if self._pool is not None and self._pipe is not None:
                pool, pipe = self._pool, self._pipe
            else:
                pool, pipe = self._start()
            # submitted in the tasks' order (longest first); the pool starts them in that order
            futures: dict[Future[UnitResult], str] = {pool.submit(run_pool_unit, t): k for k, t in pending.items()}
            broken = False
            try:
                waiting = set(futures)
                while waiting:
                    finished, waiting = wait(waiting, timeout=POLL_SECONDS, return_when=FIRST_COMPLETED)
                    for partial in pipe.drain():
                        if partial.key in pending:
                            yield partial
                    for fut in finished:
                        try:
                            result = fut.result()
                        except BrokenProcessPool:
                            broken = True
                            continue
                        del pending[futures[fut]]
                        yield result
                    if broken:
                        break
            finally:
                for fut in futures:
                    fut.cancel()
            if broken:
                self.restarts += 1
                self._shutdown()
                if self.restarts > self.max_restarts:
                    raise ClusterError(
                        f"the process pool broke {self.restarts} times (a worker died each time: killed, "
                        f"or out of memory?); {len(pending)} units did not run"
                    )

    def describe(self) -> str:
        return f"on a process pool of {self.workers} worker{'s' if self.workers != 1 else ''}"


def _distributed() -> Any:
    try:
        import distributed
    except ImportError:
        raise MissingExtraError(
            "--dask needs dask.distributed: pip install 'swarmbt[dask]'"
        ) from None
    return distributed


class DaskExecutor:
    """Units as Dask futures, on an existing cluster (``address``) or a LocalCluster (``"local"``).

    ``workers`` is the LocalCluster's worker count (one single-threaded worker process per core:
    the simulation holds the GIL, so threads would not help); for an existing cluster it is read
    from the scheduler.
    """

    name = "dask"

    def __init__(self, address: str, *, workers: int | None = None, timeout: float = 30.0) -> None:
        _distributed()  # fail before anything is created when the extra is missing
        address = address.strip()
        if not address:
            raise ClusterError("--dask needs a scheduler address (tcp://host:8786) or 'local'")
        self.address = address
        self.local = address == "local"
        self.workers = workers if workers is not None else default_workers()
        self.timeout = timeout
        self.client: Any = None
        self.cluster: Any = None
        self._token = uuid.uuid4().hex[:8]

    def __enter__(self) -> Self:
        distributed = _distributed()
        try:
            if self.local:
                self.cluster = distributed.LocalCluster(
                    n_workers=self.workers,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    silence_logs=40,  # logging.ERROR: the progress bar is the user's view
                )
                self.client = distributed.Client(self.cluster, timeout=self.timeout)
            else:
                self.client = distributed.Client(self.address, timeout=self.timeout)
                self.workers = max(1, sum(self.client.nthreads().values()))
        except (OSError, TimeoutError, ValueError) as exc:
            self._close()
            where = "a local Dask cluster" if self.local else f"the Dask scheduler at {self.address}"
            raise ClusterError(f"cannot start or reach {where}: {exc}") from None
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self._close()

    def _close(self) -> None:
        if self.client is not None:
            try:
                self.client.close()
            finally:
                self.client = None
        if self.cluster is not None:
            try:
                self.cluster.close()
            finally:
                self.cluster = None

    def results(self, tasks: Sequence[UnitTask]) -> Iterator[UnitResult]:
        distributed = _distributed()
        client = self.client
        if client is None:
            raise ClusterError("the Dask executor is not started (use it in a with block)")
        channel = f"swarmbt-partial-{self._token}-{uuid.uuid4().hex[:8]}"
        partials = distributed.Queue(channel, client=client)
        futures = {
            client.submit(
                run_dask_unit, t, channel, key=f"{t.key}-{self._token}", pure=False, priority=len(tasks) - i
            ): t.key
            for i, t in enumerate(tasks)
        }
        remaining = set(futures)
        open_keys = set(futures.values())
        try:
            while remaining:
                try:
                    finished = distributed.wait(
                        list(remaining), timeout=POLL_SECONDS * 5, return_when="FIRST_COMPLETED"
                    ).done
                except TimeoutError:
                    finished = set()
                for blob in partials.get(batch=True):
                    partial: UnitResult = pickle.loads(blob)
                    if partial.key in open_keys:
                        yield partial
                for fut in finished:
                    result = fut.result()
                    remaining.discard(fut)
                    open_keys.discard(futures[fut])
                    fut.release()
                    yield result
        finally:
            if remaining:
                client.cancel(list(remaining))
            with contextlib.suppress(Exception):  # the client may be gone already
                partials.close()

    def describe(self) -> str:
        if self.local:
            return f"on a local Dask cluster of {self.workers} worker{'s' if self.workers != 1 else ''}"
        return f"on the Dask cluster at {self.address} ({self.workers} worker threads)"


def run_dask_unit(task: UnitTask, channel: str) -> UnitResult:
    """Run ``task`` on a Dask worker, sending partial results to the ``distributed.Queue`` ``channel``.

    Queue items must be msgpack-encodable, so each partial result travels pickled (as bytes). A put
    returns once the scheduler holds the item, so every partial result of a unit is in the queue
    before the unit's final result is.
    """
    import distributed

    prepare_worker(task)
    partials = distributed.Queue(channel)
    return run_unit(task, emit=lambda result: partials.put(pickle.dumps(result)))


def make_executor(*, workers: int | None = None, dask: str | None = None) -> SweepExecutor:
    """The executor the CLI options ask for: Dask if ``dask``, else a pool, or in-process for 1 worker."""
    if dask is not None:
        return DaskExecutor(dask, workers=workers)
    n = workers if workers is not None else default_workers()
    if n < 1:
        raise ValueError("workers must be at least 1")
    if n == 1:
        return InProcessExecutor()
    return PoolExecutor(n)

