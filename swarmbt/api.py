"""The Python API for notebooks and scripts: ``swarmbt.load``, ``run``, ``series``, ``trace`` and ``open_results``.

Each function mirrors a command (docs/contracts.md, "Python API") and goes through the same code as it:
:func:`run` calls :func:`swarmbt.sim.run_scenario` exactly as ``swarmbt run`` does, so a run here and
the same run on the command line give the same numbers and the same ``state_digest``. ``set`` is a
mapping of dotted keys to values, applied as ``--set`` overrides are, except that the values are
Python values already (``{"swarm.robots": 40}``), not YAML text. Errors are the library's own:
:class:`~swarmbt.errors.ScenarioError` naming the file, line and column or the ``set`` key that is
wrong, :class:`~swarmbt.errors.ResultsError` for a results database, and
:class:`~swarmbt.errors.MissingExtraError` (with the pip command) when pandas is needed and missing.

``import swarmbt`` does not import this module: the names are resolved on first use
(``swarmbt/__init__.py``), so a command's start-up does not pay for NumPy and pymunk it may not need.
See docs/python-api.md.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from swarmbt.errors import Location, ScenarioError
from swarmbt.experiments.store import COLUMNS, ResultsStore, RunRow
from swarmbt.results import RunReport
from swarmbt.scenario.loader import LoadedScenario, build_scenario, existing_or_shipped, load_document
from swarmbt.scenario.model import Scenario
from swarmbt.scenario.overrides import set_value
from swarmbt.timeseries import SeriesRecorder, require_pandas
from swarmbt.tracing.trace import Trace

__all__ = ["Results", "load", "open_results", "run", "series", "trace"]

Source = str | Path | LoadedScenario
Overrides = Mapping[str, Any] | None


def load(path: str | Path, set: Overrides = None) -> LoadedScenario:
    """Load and check the scenario at ``path``, with ``set`` overrides applied before validation.

    Returns the :class:`~swarmbt.scenario.loader.LoadedScenario` every command works on
    (``.model`` is the validated scenario, ``.data`` the merged document). A legal but doubtful
    scenario issues a :class:`~swarmbt.errors.ScenarioWarning` through :mod:`warnings`.
    """
    data, positions = load_document(path)
    return _build(data, positions, existing_or_shipped(path), set)


def _build(
    data: dict[str, Any], positions: Any, path: Path | None, overrides: Overrides, *, base: Mapping[str, Any] = {}
) -> LoadedScenario:
    """Apply ``overrides`` to a merged document and validate it, as the loader does for ``--set``."""
    if overrides is None:
        overrides = {}
    if not isinstance(overrides, Mapping):
        raise TypeError(f"set must be a mapping of dotted keys to values, not {type(overrides).__name__}")
    data = copy.deepcopy(data)
    positions = positions.copy()
    top_level = [f.alias or name for name, f in Scenario.model_fields.items()]
    for key, value in overrides.items():
        source = f"set[{key!r}]"
        if not isinstance(key, str):
            raise ScenarioError("a set key is a dotted scenario key, as a string", location=Location(source))
        keys = [part.strip() for part in key.split(".")]
        if any(not part for part in keys):
            raise ScenarioError(f"empty segment in key '{key}'", location=Location(source))
        set_value(data, positions, keys, copy.deepcopy(value), source=source, top_level=top_level)
    loaded = build_scenario(data, positions, path=path)
    return replace(loaded, overrides={**base, **{str(k): v for k, v in overrides.items()}})


def _scenario(source: Source, overrides: Overrides) -> LoadedScenario:
    if isinstance(source, LoadedScenario):
        if not overrides:
            return source
        return _build(source.data, source.positions, source.path, overrides, base=source.overrides)
    if isinstance(source, str | Path):
        return load(source, overrides)
    raise TypeError(f"expected a scenario path or a loaded scenario, not {type(source).__name__}")


def _count(name: str, value: Any, *, optional: bool = False, least: int = 1) -> None:
    if optional and value is None:
        return
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise ValueError(f"{name} must be a whole number, at least {least} (got {value!r})")


def run(
    path_or_loaded: Source,
    *,
    runs: int = 1,
    seed: int | None = None,
    steps: int | None = None,
    set: Overrides = None,
    executor: str = "batched",
) -> RunReport:
    """Run ``runs`` worlds (seeds ``seed … seed + runs - 1``; default: the scenario's seed), as
    ``swarmbt run`` does.

    Returns a :class:`~swarmbt.results.RunReport`: ``.runs`` is one
    :class:`~swarmbt.results.RunResult` per world, ``.to_json()`` the ``run --json`` document and
    ``.to_pandas()`` one row per run.
    """
    from swarmbt.sim import run_scenario

    _count("runs", runs)
    _count("seed", seed, optional=True, least=0)
    _count("steps", steps, optional=True)
    loaded = _scenario(path_or_loaded, set)
    return run_scenario(loaded, seed=seed, runs=runs, steps=steps, executor=executor)


def trace(
    path_or_loaded: Source,
    *,
    robots: int | Sequence[int],
    seed: int | None = None,
    steps: str | tuple[int, int | None] | None = None,
    when: str | None = None,
    set: Overrides = None,
    executor: str = "batched",
) -> Trace:
    """Trace ``robots`` of one world, tick by tick, as ``swarmbt trace`` does.

    ``steps`` is the window, ``"A:B"`` or ``(A, B)`` (default: every step to the scenario's cap),
    ``when`` a ``--when`` condition. Returns a :class:`~swarmbt.tracing.trace.Trace`: ``.records``
    (the ``trace --json`` records), ``.to_json()`` the document, ``.result`` the world's run result
    (the same ``state_digest`` as ``swarmbt.run(..., seed=seed, steps=B)``). A bad robot, window or
    condition raises :class:`~swarmbt.errors.ScenarioError` before anything runs.
    """
    from swarmbt.tracing.trace import trace_scenario

    _count("seed", seed, optional=True, least=0)
    chosen = [robots] if isinstance(robots, int) else list(robots)
    for robot in chosen:
        _count("robot", robot, least=0)
    loaded = _scenario(path_or_loaded, set)
    return trace_scenario(loaded, chosen, seed=seed, steps=steps, when=when, executor=executor)


def series(
    path_or_loaded: Source,
    *,
    runs: int = 1,
    seed: int | None = None,
    steps: int | None = None,
    every: int = 1,
    set: Overrides = None,
    executor: str = "batched",
) -> Any:
    """The time series of ``runs`` worlds as a pandas DataFrame, as ``swarmbt run --series`` writes it.

    Columns ``seed``, ``step``, ``phase.<name>``, ``role.<name>``, ``carrying``, ``delivered``,
    ``signal.<gradient>``, ``flood.<name>`` (:mod:`swarmbt.timeseries`); rows for step 0, every
    ``every``-th step and each world's last step. Needs pandas, checked before anything runs.
    """
    from swarmbt.sim import run_scenario

    require_pandas("swarmbt.series")
    _count("runs", runs)
    _count("seed", seed, optional=True, least=0)
    _count("steps", steps, optional=True)
    _count("every", every)
    loaded = _scenario(path_or_loaded, set)
    recorder = SeriesRecorder(every)
    run_scenario(loaded, seed=seed, runs=runs, steps=steps, executor=executor, attach=recorder.attach)
    return recorder.to_pandas()


@dataclass(frozen=True)
class Results:
    """Every run of a results database, read once (the database is closed again at once).

    ``rows`` are the stored :class:`~swarmbt.experiments.store.RunRow` objects, in the order they
    were recorded; ``path`` is the database file. :meth:`series_to_pandas` reads the stored time
    series.
    """

    path: Path
    rows: list[RunRow] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.rows)

    def grid_keys(self) -> list[str]:
        """The dotted grid keys any run was recorded with, sorted."""
        return sorted({key for row in self.rows for key in row.grid})

    def to_pandas(self) -> Any:
        """One row per run: the database's columns (docs/experiments.md), then ``grid.<key>`` for
        each grid key (empty where a run's sweep did not vary it).

        ``grid``, ``phases`` and ``switches`` are Python objects in their cells (``switches`` is
        ``None`` for runs recorded before swarmbt stored them); ``time_found`` is a nullable
        integer column. Needs pandas.
        """
        pd = require_pandas("a results database as a DataFrame")
        keys = self.grid_keys()
        records = []
        for row in self.rows:
            record = row.to_json()
            for key in keys:
                record[f"grid.{key}"] = row.grid.get(key)
            records.append(record)
        frame = pd.DataFrame.from_records(records, columns=[*COLUMNS, *(f"grid.{k}" for k in keys)])
        frame["time_found"] = frame["time_found"].astype("Int64")
        frame["return_rate"] = frame["return_rate"].astype("float64")
        return frame

    def series_to_pandas(self) -> Any:
        """The stored time series (``swarmbt sweep --series-every K``): one row per run per recorded step.

        Columns ``sweep``, ``scenario``, ``scenario_hash``, ``food_distance``, ``seed``, ``every``
        (the stride it was recorded with), ``step``, then the series columns of
        :mod:`swarmbt.timeseries` (``phase.<name>``, ``role.<name>``, ``carrying``, ``delivered``,
        ``signal.<gradient>``, ``flood.<name>``), in the order first stored; runs in the order they
        were recorded, each by step. The counts are nullable integers: a scenario without a phase
        another scenario has gets ``<NA>`` there, not 0. ``(scenario_hash, seed)`` is the key to join
        with :meth:`to_pandas`. Empty (with the first seven columns) when the database holds no
        series. Reads the database again (it is not kept open); needs pandas.
        """
        import numpy as np

        pd = require_pandas("a results database's series as a DataFrame")
        keys = ["sweep", "scenario", "scenario_hash", "food_distance", "seed", "every", "step"]
        with ResultsStore.open(self.path) as store:
            names = [c for c in store.series_columns() if c != "step"]
            parts: list[Any] = []
            for s in store.iter_series():
                n = len(s.rows)
                part = {
                    "sweep": [s.sweep] * n,
                    "scenario": [s.scenario] * n,
                    "scenario_hash": [s.scenario_hash] * n,
                    "food_distance": np.full(n, s.food_distance),
                    "seed": np.full(n, s.seed, dtype=np.int64),
                    "every": np.full(n, s.every, dtype=np.int64),
                }
                for k, column in enumerate(s.columns):
                    part[column] = s.rows[:, k]
                parts.append(pd.DataFrame(part))
        if not parts:
            return pd.DataFrame({k: pd.Series(dtype="object" if k in keys[:3] else "int64") for k in keys})
        frame = pd.concat(parts, ignore_index=True)
        frame = frame.reindex(columns=[*keys, *names])
        frame["food_distance"] = frame["food_distance"].astype("float64")
        for column in names:
            frame[column] = frame[column].astype("Int64")
        return frame


def open_results(db: str | Path) -> Results:
    """Read every run of the results database ``db`` (made by ``swarmbt sweep`` or ``reproduce``).

    Raises :class:`~swarmbt.errors.ResultsError` for a missing file or one that is not a results
    database. The file is only read: it is neither changed nor kept open.
    """
    with ResultsStore.open(db) as store:
        rows = store.rows()
    return Results(Path(db), rows)
