"""Experiments at scale: sweeps into a resumable results database, and the paper-style report.

The pieces, each in its own module:

* :mod:`~swarmbt.experiments.sweepfile` -- the sweep file (scenarios × grid × seeds), loaded and
  checked up front into cells;
* :mod:`~swarmbt.experiments.work` -- work units (a cell and a chunk of its seeds) and the
  function workers run;
* :mod:`~swarmbt.experiments.executors` -- in-process, process pool, Dask;
* :mod:`~swarmbt.experiments.store` -- the SQLite results database;
* :mod:`~swarmbt.experiments.runner` -- :func:`run_sweep`, the resumable loop;
* :mod:`~swarmbt.experiments.report` and :mod:`~swarmbt.experiments.figures` -- the table and Fig. 5;
* :mod:`~swarmbt.experiments.seriesplot` -- the stored time series over seeds, against the step;
* :mod:`~swarmbt.experiments.scaling` and :mod:`~swarmbt.experiments.scaling_figures` -- the region
  boundary of each algorithm at each swarm size, and its figure;
* :mod:`~swarmbt.experiments.reproduce` -- the paper's evaluation and its published numbers.

Typical use::

    sweep = load_sweep("scenarios/hoff2010-sweep.yaml")
    with ResultsStore.open("results/hoff2010.sqlite", create=True) as store:
        run_sweep(sweep, store, make_executor(workers=2))
    report = load_report("results/hoff2010.sqlite")
"""

from __future__ import annotations

from .executors import DaskExecutor, InProcessExecutor, PoolExecutor, SweepExecutor, make_executor
from .report import Report, Series, Stats, build_report, load_report
from .runner import SweepInterrupted, SweepOutcome, SweepProgress, default_db_path, run_sweep
from .store import ResultsStore, RunRow
from .sweepfile import Cell, Sweep, SweepFile, load_sweep
from .work import DEFAULT_CHUNK, WorkUnit, plan_units

__all__ = [
    "DEFAULT_CHUNK",
    "Cell",
    "DaskExecutor",
    "InProcessExecutor",
    "PoolExecutor",
    "Report",
    "ResultsStore",
    "RunRow",
    "Series",
    "Stats",
    "Sweep",
    "SweepExecutor",
    "SweepFile",
    "SweepInterrupted",
    "SweepOutcome",
    "SweepProgress",
    "WorkUnit",
    "build_report",
    "default_db_path",
    "load_report",
    "load_sweep",
    "make_executor",
    "plan_units",
    "run_sweep",
]
