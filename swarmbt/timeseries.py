"""Per-step time series of a run: how many robots are in each phase and role, carrying, holding
each signal, and how much food has come home (docs/contracts.md, "Series").

Final numbers say *whether* a combination worked; a series says *when* it went wrong: the step
the beacons stopped growing, the moment a flood reached half the swarm. :class:`SeriesRecorder`
watches a :class:`~swarmbt.sim.Simulation` through its observer hook and only reads the blackboard,
so a run with a series gives exactly the results (and state digests) of the same run without one.

Columns, in order: ``seed``, ``step``, ``phase.<name>`` and ``role.<name>`` (robots in each phase
and role), ``carrying`` (robots holding a food unit), ``delivered`` (food units home so far, the
run's ``returned`` at its last step), ``delivered.<k>`` (of those, the units from food source
``k``, the scenario's ``k``-th source: one column per source), ``signal.<gradient>`` (robots holding a non-zero value of
each gradient) and ``flood.<name>`` (robots holding each flood). Every value is an integer.

Recorded steps, per world: step 0 (the start), every ``every``-th step, and the world's last step
(a world that stops early, ``stop.after_found``, stops having rows there). Rows are ordered by
world (in seed order), then step.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from swarmbt.errors import MissingExtraError, ResultsError

if TYPE_CHECKING:
    from swarmbt.sim import Simulation

__all__ = ["SERIES_FORMATS", "SeriesRecorder", "series_columns"]

SERIES_FORMATS = (".csv", ".parquet")
"""File suffixes ``run --series`` writes."""


def series_columns(phases: Sequence[str], roles: Sequence[str], gradients: Sequence[str],
                   floods: Sequence[str], sources: int = 0) -> list[str]:
    """The series' column names for a scenario with these phases, roles and signals, and
    ``sources`` food sources."""
    return [
        "seed",
        "step",
        *(f"phase.{p}" for p in phases),
        *(f"role.{r}" for r in roles),
        "carrying",
        "delivered",
        *(f"delivered.{k}" for k in range(sources)),
        *(f"signal.{g}" for g in gradients),
        *(f"flood.{f}" for f in floods),
    ]


class SeriesRecorder:
    """Collects series rows from one or more simulations of the same scenario (the batches of a run).

    Give :meth:`attach` to :func:`swarmbt.sim.run_scenario` as its ``attach`` hook; after the run,
    :attr:`columns` and :meth:`rows` hold the series, and :meth:`write` saves it.
    """

    def __init__(self, every: int = 1) -> None:
        if isinstance(every, bool) or not isinstance(every, int) or every < 1:
            raise ValueError(f"every must be a whole number of steps, at least 1 (got {every!r})")
        self.every = every
        self.columns: list[str] = []
        self._chunks: list[NDArray[np.int64]] = []
        self._batch = 0

    def attach(self, sim: Simulation) -> None:
        """Start recording ``sim`` (its step 0 is recorded now); called once per batch."""
        columns = series_columns(sim.machine.names, sim.scenario.swarm.roles,
                                 [g.name for g in sim.signals.gradients], [f.name for f in sim.signals.floods],
                                 len(sim.scenario.world.sources))
        if self.columns and columns != self.columns:
            raise ValueError("one series cannot mix scenarios with different phases, roles or signals")
        self.columns = columns
        batch = self._batch
        self._batch += 1
        sim.observe(lambda s: self._record(s, batch))

    def _record(self, sim: Simulation, batch: int) -> None:
        t = sim.step_count
        if t == 0:
            worlds = np.arange(sim.worlds)
        else:
            # the worlds that took this step (a stopped world's end_step stays behind), recorded on
            # the stride or on the step they stopped
            wanted = sim.end_step == t
            if t % self.every != 0:
                wanted &= ~sim.active
            worlds = np.flatnonzero(wanted)
        if len(worlds) == 0:
            return
        self._chunks.append(self._counts(sim, worlds, t, batch))

    def _counts(self, sim: Simulation, worlds: NDArray[np.intp], t: int, batch: int) -> NDArray[np.int64]:
        """One row per world in ``worlds``: (batch, world, seed, step, then the counts)."""
        w, n = sim.worlds, sim.n
        full = len(worlds) == w
        bb = sim.bb

        def per_world(key: str) -> NDArray[Any]:
            table = bb[key].reshape(w, n)
            return table if full else table[worlds]

        phases, roles = len(sim.machine.names), len(sim.scenario.swarm.roles)
        out = np.empty((len(worlds), 4 + len(self.columns) - 2), dtype=np.int64)
        out[:, 0] = batch
        out[:, 1] = worlds
        out[:, 2] = sim.seeds[worlds]
        out[:, 3] = t
        col = 4
        # robots per (world, phase) and per (world, role) in one bincount each
        offset = np.arange(len(worlds))[:, None]
        for key, kinds in (("phase", phases), ("role", roles)):
            codes = per_world(key).astype(np.intp) + offset * kinds
            out[:, col : col + kinds] = np.bincount(codes.ravel(), minlength=len(worlds) * kinds).reshape(-1, kinds)
            col += kinds
        out[:, col] = np.count_nonzero(per_world("carrying"), axis=1)
        out[:, col + 1] = per_world("delivered").sum(axis=1)
        col += 2
        sources = len(sim.scenario.world.sources)
        if sim.food_sources is None:  # one endless source: every unit home came from it
            out[:, col] = out[:, col - 1]
        else:
            out[:, col : col + sources] = sim.food_sources.returned if full else sim.food_sources.returned[worlds]
        col += sources
        for name in [g.name for g in sim.signals.gradients] + [f.name for f in sim.signals.floods]:
            out[:, col] = np.count_nonzero(per_world(name), axis=1)
            col += 1
        return out

    def drain(self) -> NDArray[np.int64]:
        """The rows recorded since the last call, and forget them (for callers that hand rows on
        as worlds finish: a sweep's work unit).

        Columns ``batch``, ``world`` (the world's index in its batch), then :attr:`columns`; rows in
        the order they were recorded (by step, then world). :meth:`rows` afterwards holds only
        what is recorded from now on.
        """
        width = len(self.columns) + 2
        if not self._chunks:
            return np.zeros((0, width), dtype=np.int64)
        table = np.concatenate(self._chunks)
        self._chunks = []
        return table

    def rows(self) -> NDArray[np.int64]:
        """Every recorded row (one column per name in :attr:`columns`), by world then step."""
        width = len(self.columns)
        if not self._chunks:
            return np.zeros((0, width), dtype=np.int64)
        table = np.concatenate(self._chunks)
        # sort by (batch, world in batch, step); the two ordering columns are then dropped
        order = np.lexsort((table[:, 3], table[:, 1], table[:, 0]))
        return table[order, 2:]

    def write(self, path: str | Path) -> int:
        """Write the series to ``path`` (``.csv``, or ``.parquet`` with pyarrow); return the rows written."""
        p = Path(path)
        suffix = p.suffix.lower()
        data = self.rows()
        if suffix == ".parquet":
            pa, pq = _pyarrow()
            table = pa.table({name: data[:, k] for k, name in enumerate(self.columns)})
            try:
                pq.write_table(table, str(p))
            except OSError as exc:
                raise ResultsError(f"{p}: cannot write: {exc}") from None
            return len(data)
        if suffix != ".csv":
            raise ResultsError(f"{p}: a series is written as .csv or .parquet, not '{p.suffix or p.name}'")
        try:
            with p.open("w", newline="", encoding="utf-8") as fh:
                writer = csv.writer(fh)
                writer.writerow(self.columns)
                writer.writerows(data.tolist())
        except OSError as exc:
            raise ResultsError(f"{p}: cannot write: {exc.strerror or exc}") from None
        return len(data)

    def to_pandas(self) -> Any:
        """The series as a pandas DataFrame (needs pandas: ``pip install 'swarmbt[pandas]'``)."""
        pd = require_pandas("a series as a DataFrame")
        return pd.DataFrame(self.rows(), columns=self.columns)


def check_series_path(path: str | Path) -> None:
    """Refuse, before anything runs, a series file that could not be written: a suffix other than
    ``.csv``/``.parquet``, a folder that does not exist, or ``.parquet`` without pyarrow."""
    p = Path(path)
    if p.suffix.lower() not in SERIES_FORMATS:
        raise ResultsError(f"{p}: a series is written as .csv or .parquet, not '{p.suffix or p.name}'")
    if not p.parent.is_dir():
        raise ResultsError(f"{p}: cannot write: the folder {p.parent} does not exist")
    if p.suffix.lower() == ".parquet":
        _pyarrow()


def _pyarrow() -> tuple[Any, Any]:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise MissingExtraError("a Parquet series needs pyarrow: pip install 'swarmbt[parquet]'") from None
    return pa, pq


def require_pandas(what: str) -> Any:
    """The pandas module, or a :class:`MissingExtraError` naming the pip command for ``what``."""
    try:
        import pandas as pd
    except ImportError:
        raise MissingExtraError(f"{what} needs pandas: pip install 'swarmbt[pandas]'") from None
    return pd
