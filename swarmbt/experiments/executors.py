"""Where work units run: in this process, on a local process pool, or on a Dask cluster.

Every executor has the same shape: a context manager (start and stop the workers) whose
:meth:`~SweepExecutor.results` takes the sweep's :class:`~swarmbt.experiments.work.UnitTask` list
and yields each :class:`~swarmbt.experiments.work.UnitResult` as soon as it is ready, in whatever
order units finish. The caller (:func:`~swarmbt.experiments.runner.run_sweep`) commits each result
before asking for the next, so the executors never touch the database.

* :class:`InProcessExecutor` -- units one after another in this process (``--workers 1``).
* :class:`PoolExecutor` -- a ``concurrent.futures.ProcessPoolExecutor`` (``--workers N``). Workers
  are started with ``spawn`` (a fresh interpreter: no locks inherited from the parent's threads).
  A worker that dies (killed, out of memory) breaks a process pool; the executor starts a new pool
  and resubmits the units that had not come back, up to ``max_restarts`` times.
* :class:`DaskExecutor` -- a ``distributed.Client`` on an existing scheduler (``--dask ADDRESS``)
  or on a :class:`distributed.LocalCluster` it starts (``--dask local``). Results are gathered by
  the client as futures complete; the scheduler reschedules the units of a worker that dies
  (``distributed.scheduler.allowed-failures``), so a lost worker costs only time.

When the caller stops early (Ctrl-C, an error), leaving the ``with`` block cancels every unit that
has not started and stops the running ones where that is possible (pool workers check a stop flag
every few steps; Dask tasks already running on a remote cluster finish and are discarded).
"""

from __future__ import annotations

import multiprocessing
import os
import uuid
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from types import TracebackType
from typing import Any, Protocol, Self

from swarmbt.errors import MissingExtraError, SwarmBTError

from .work import UnitResult, UnitTask, init_pool_worker, run_unit

__all__ = [
    "ClusterError",
    "DaskExecutor",
    "InProcessExecutor",
    "PoolExecutor",
    "SweepExecutor",
    "default_workers",
    "make_executor",
]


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
        """Each task's result, in completion order. Stopping the iteration early is allowed."""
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
            yield run_unit(task)

    def describe(self) -> str:
        return "in this process"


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
        self.restarts = 0

    def _start(self) -> ProcessPoolExecutor:
        self._pool = ProcessPoolExecutor(
            max_workers=self.workers,
            mp_context=self._ctx,
            initializer=init_pool_worker,
            initargs=(self._stop, os.getpid()),
        )
        return self._pool

    def __enter__(self) -> Self:
        self._start()
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if exc_type is not None:
            self._stop.set()  # running units stop within a few steps
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def results(self, tasks: Sequence[UnitTask]) -> Iterator[UnitResult]:
        pending: dict[str, UnitTask] = {t.key: t for t in tasks}
        while pending:
            pool = self._pool if self._pool is not None else self._start()
            futures: dict[Future[UnitResult], str] = {pool.submit(run_unit, t): k for k, t in pending.items()}
            broken = False
            try:
                waiting = set(futures)
                while waiting:
                    finished, waiting = wait(waiting, return_when=FIRST_COMPLETED)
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
                pool.shutdown(wait=True, cancel_futures=True)
                self._pool = None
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
        futures = [
            client.submit(run_unit, t, key=f"{t.key}-{self._token}", pure=False) for t in tasks
        ]
        remaining = set(futures)
        try:
            for fut in distributed.as_completed(futures):
                result = fut.result()
                remaining.discard(fut)
                fut.release()
                yield result
        finally:
            if remaining:
                client.cancel(list(remaining))

    def describe(self) -> str:
        if self.local:
            return f"on a local Dask cluster of {self.workers} worker{'s' if self.workers != 1 else ''}"
        return f"on the Dask cluster at {self.address} ({self.workers} worker threads)"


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

