"""The results database: one SQLite file, one row per run, safe to kill at any moment.

Why SQLite: it is in the standard library, one file is easy to copy and archive, and its commits are
atomic -- a transaction is either entirely in the file or not at all, whatever kills the process.
The file is opened in WAL mode (readers such as ``swarmbt report`` never block the writer) with
``synchronous=FULL``, so a committed batch survives even a power cut.

Only the process that owns the sweep writes (the sweep's parent, or the Dask client); workers just
return results. Each finished work unit is inserted in one transaction, so a kill loses at most the
units still running, never a committed run, and never leaves half a row. ``UNIQUE(scenario_hash,
seed)`` makes a run impossible to record twice: inserts are ``INSERT OR IGNORE``, and a rerun of the
same sweep asks :meth:`ResultsStore.done_keys` which runs exist and skips them.

Each unit's result also carries the provenance of the worker that ran it (versions and CPU
features, :mod:`swarmbt.provenance`). The ``provenance`` table keeps one row per sweep and distinct
provenance, with how many of the sweep's runs it contributed, written in the transaction that
inserts those runs. A sweep whose units ran on several kinds of machine has several rows.

The layout (``schema_version`` 1; see docs/experiments.md)::

    runs(id, sweep, scenario, scenario_file, scenario_hash, grid, food_distance, seed, steps,
         found, time_found, returned, return_rate, found_in_phase, phases, state_digest,
         steps_run, swarmbt_version, created, switches, faults, settling, phase_changes, stopped_by, food)
    provenance(sweep, fingerprint, swarmbt, python, numpy, pymunk, machine, cpu_features,
               cpu_baseline, document, runs, first_recorded, last_recorded)
    series(run, every, columns, rows, data)
    meta(key, value)

The ``provenance`` table is additive: a database made before it existed has the same schema
version, is read as it is (no provenance recorded), and gets the table when it is next opened for
writing. Older swarmbt versions ignore the table.

The ``switches`` column (JSON: the run's colony switches, :attr:`RunResult.switches`) is additive in
the same way: a database made before it is read with every run's switches ``None`` (not recorded,
which is not the same as ``[]``, no switch happened), and gets the column (``ALTER TABLE runs ADD
COLUMN switches TEXT``, NULL in its old rows) when it is next opened for writing or written to.
Older swarmbt versions leave it NULL in the rows they add. The ``faults`` column (JSON: the robots a
fault struck, :attr:`RunResult.faults`) and the ``settling`` column (each gradient's settling time
after a strike, :attr:`RunResult.settling`) are additive in exactly the same way, and so are the
``phase_changes`` column (JSON ``{"max", "mean"}``: phase switches per robot,
:attr:`RunResult.phase_changes`), ``stopped_by`` (text: the stop rule that stopped the run, or
``steps``, :attr:`RunResult.stopped_by`) and ``food`` (JSON: one ``{source, found, returned,
units_left}`` per food source, :attr:`RunResult.food`). Each entry of ``switches`` is one occurrence
of a switch, with its ``occurrence`` index (entries recorded before occurrences were counted have
none: read it as 0), and its ``contact_latency`` (``{median, p95, max}``) and ``never_contacted``
(:mod:`swarmbt.world.synchrony`), kept in the entry's JSON with no column of their own. Entries
recorded before those were measured have neither key: read them as not measured (not as 0), as the
report does (its ``contact_worlds``); nothing needs rewriting in an older database.

The ``series`` table (a sweep's optional time series, ``series: {every: K}``) holds one row per run
that has one: ``run`` is the run's ``runs.id``; ``columns`` a JSON list of the series' column names
(``step``, then the counts of :mod:`swarmbt.timeseries`; the seed is the run's); ``rows`` the
number of recorded steps; ``data`` the integers, zlib-compressed, little-endian int64, one
column after the other (:func:`encode_series`). A run's series is inserted in the transaction that
inserts the run, so a run never exists without the series its sweep asked for. The table is
additive like ``provenance``: a database made before it is read as it is (no series), and gets the
table when it is next opened for writing.
"""

from __future__ import annotations

import contextlib
import json
import sqlite3
import zlib
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from datetime import UTC, datetime
from pathlib import Path
from types import TracebackType
from typing import Any, Self

import numpy as np
from numpy.typing import NDArray

from swarmbt.errors import MissingExtraError, ResultsError
from swarmbt.model_version import MODEL_VERSION
from swarmbt.provenance import fingerprint
from swarmbt.results import RunResult

from .runs_file import is_runs_file, read_runs_file, write_runs_file

__all__ = [
    "DISTANCE_KEY",
    "PROVENANCE_EXTRA",
    "ROBOTS_KEY",
    "SCHEMA_VERSION",
    "ResultsStore",
    "RunRow",
    "RunSeries",
    "StoredSeries",
    "decode_series",
    "encode_series",
    "row_from_result",
]

SCHEMA_VERSION = 1

DISTANCE_KEY = "world.food.distance"
"""The grid key of the food's distance (a row's ``food_distance`` is its value, varied or not)."""
ROBOTS_KEY = "swarm.robots"
"""The grid key of the swarm size (a row's ``grid`` holds it only when its sweep set it)."""

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (
    key   TEXT PRIMARY KEY,
    value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS runs (
    id              INTEGER PRIMARY KEY,
    sweep           TEXT    NOT NULL,
    scenario        TEXT    NOT NULL,
    scenario_file   TEXT    NOT NULL,
    scenario_hash   TEXT    NOT NULL,
    grid            TEXT    NOT NULL,
    food_distance   REAL    NOT NULL,
    seed            INTEGER NOT NULL,
    steps           INTEGER NOT NULL,
    found           INTEGER NOT NULL CHECK (found IN (0, 1)),
    time_found      INTEGER,
    returned        INTEGER NOT NULL,
    return_rate     REAL,
    found_in_phase  TEXT,
    phases          TEXT    NOT NULL,
    state_digest    TEXT    NOT NULL,
    steps_run       INTEGER NOT NULL,
    swarmbt_version TEXT    NOT NULL,
    created         TEXT    NOT NULL,
    switches        TEXT,
    faults          TEXT,
    settling        TEXT,
    phase_changes   TEXT,
    stopped_by      TEXT,
    food            TEXT,
    UNIQUE (scenario_hash, seed)
);
CREATE INDEX IF NOT EXISTS runs_by_scenario ON runs (scenario, food_distance);
"""

_PROVENANCE_SCHEMA = """
CREATE TABLE IF NOT EXISTS provenance (
    sweep          TEXT    NOT NULL,
    fingerprint    TEXT    NOT NULL,
    swarmbt        TEXT    NOT NULL,
    python         TEXT    NOT NULL,
    numpy          TEXT    NOT NULL,
    pymunk         TEXT    NOT NULL,
    machine        TEXT    NOT NULL,
    cpu_features   TEXT    NOT NULL,
    cpu_baseline   TEXT    NOT NULL,
    document       TEXT    NOT NULL,
    runs           INTEGER NOT NULL,
    first_recorded TEXT    NOT NULL,
    last_recorded  TEXT    NOT NULL,
    PRIMARY KEY (sweep, fingerprint)
);
"""

_SERIES_SCHEMA = """
CREATE TABLE IF NOT EXISTS series (
    run     INTEGER PRIMARY KEY REFERENCES runs (id),
    every   INTEGER NOT NULL,
    columns TEXT    NOT NULL,
    rows    INTEGER NOT NULL,
    data    BLOB    NOT NULL
);
"""

_PROVENANCE_TEXT = ("swarmbt", "python", "numpy", "pymunk", "machine")
_PROVENANCE_LISTS = ("cpu_features", "cpu_baseline")
PROVENANCE_EXTRA = ("sweep", "fingerprint", "runs", "first_recorded", "last_recorded")
"""Keys :meth:`ResultsStore.provenance` adds to each stored provenance document."""

COLUMNS: tuple[str, ...] = (
    "sweep",
    "scenario",
    "scenario_file",
    "scenario_hash",
    "grid",
    "food_distance",
    "seed",
    "steps",
    "found",
    "time_found",
    "returned",
    "return_rate",
    "found_in_phase",
    "phases",
    "state_digest",
    "steps_run",
    "swarmbt_version",
    "created",
    "switches",
    "faults",
    "settling",
    "phase_changes",
    "stopped_by",
    "food",
)
_JSON_COLUMNS = frozenset({"grid", "phases", "switches", "faults", "settling", "phase_changes", "food"})
ADDITIVE = ("switches", "faults", "settling", "phase_changes", "stopped_by", "food")
"""Columns added after the layout's first version: NULL (read as ``None``) where not recorded, and
added (``ALTER TABLE runs ADD COLUMN … TEXT``) to an older database opened for writing."""


@dataclass(frozen=True)
class RunRow:
    """One row of ``runs``: which run (sweep, scenario, hash, grid point, seed) and its metrics.

    ``grid`` holds the cell's grid values by dotted key; ``food_distance`` is the scenario's
    first food source's distance from the nest after the grid (``Cell.food_distance`` in
    :mod:`swarmbt.experiments.sweepfile`: its ``world.food.distance``, whether or not the grid varies
    it); ``steps`` is the
    step cap, ``steps_run`` the steps the world actually ran. ``switches`` lists the run's colony
    switches (``from``, ``to``, ``first``, ``last``, ``spread``, ``robots``, ``left_behind``),
    ``faults`` the robots a fault struck (``mode``, ``robot``, ``step``) and ``settling`` each
    gradient's settling after a strike (``signal``, ``after``, ``steps``), ``phase_changes`` the
    phase switches per robot (``max``, ``mean``); each is ``None`` for a run recorded before swarmbt
    stored it. A switch is listed once per occurrence (``occurrence``: 0, 1, ... per pair).
    """

    sweep: str
    scenario: str
    scenario_file: str
    scenario_hash: str
    grid: dict[str, Any]
    food_distance: float
    seed: int
    steps: int
    found: bool
    time_found: int | None
    returned: int
    return_rate: float | None
    found_in_phase: str | None
    phases: dict[str, Any]
    state_digest: str
    steps_run: int
    swarmbt_version: str
    created: str
    switches: list[dict[str, Any]] | None = None
    faults: list[dict[str, Any]] | None = None
    settling: list[dict[str, Any]] | None = None
    phase_changes: dict[str, Any] | None = None
    stopped_by: str | None = None
    food: list[dict[str, Any]] | None = None

    def to_json(self) -> dict[str, Any]:
        return asdict(self)

    def to_sql(self) -> tuple[Any, ...]:
        values = []
        for name in COLUMNS:
            v = getattr(self, name)
            if name in _JSON_COLUMNS and v is not None:
                v = json.dumps(v, sort_keys=True, separators=(",", ":"), allow_nan=False)
            elif name == "found":
                v = int(bool(v))
            values.append(v)
        return tuple(values)

    @classmethod
    def from_sql(cls, row: sqlite3.Row) -> RunRow:
        data = {name: row[name] for name in COLUMNS}
        data["grid"] = json.loads(data["grid"])
        data["phases"] = json.loads(data["phases"])
        for name in ADDITIVE:
            if data[name] is not None and name in _JSON_COLUMNS:
                data[name] = json.loads(data[name])
        data["found"] = bool(data["found"])
        return cls(**data)


assert tuple(f.name for f in fields(RunRow)) == COLUMNS


def encode_series(rows: NDArray[np.int64]) -> bytes:
    """A series table (one row per recorded step) as the ``series.data`` blob: little-endian int64,
    column after column (a column's neighbouring values are alike, which zlib packs well),
    compressed with zlib."""
    data = np.ascontiguousarray(np.asarray(rows, dtype=np.int64).T).astype("<i8", copy=False)
    return zlib.compress(data.tobytes(), 6)


def decode_series(blob: bytes, rows: int, columns: int) -> NDArray[np.int64]:
    """The table :func:`encode_series` packed: ``rows`` × ``columns`` int64."""
    flat = np.frombuffer(zlib.decompress(blob), dtype="<i8")
    if flat.size != rows * columns:
        raise ResultsError(f"a stored series holds {flat.size} numbers, not {rows} × {columns}")
    return flat.reshape(columns, rows).T.astype(np.int64)


@dataclass(frozen=True)
class RunSeries:
    """One run's time series, as it is inserted: its stride, column names and rows."""

    every: int
    columns: tuple[str, ...]
    rows: NDArray[np.int64]


@dataclass(frozen=True)
class StoredSeries:
    """One stored run's time series with what identifies the run (:meth:`ResultsStore.iter_series`).

    ``columns`` starts with ``step``; ``rows`` has one row per recorded step, in step order.
    """

    sweep: str
    scenario: str
    scenario_hash: str
    food_distance: float
    seed: int
    every: int
    columns: tuple[str, ...]
    rows: NDArray[np.int64]


def _json(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def now() -> str:
    """The current UTC time, ISO 8601 with seconds (the ``created`` column)."""
    return datetime.now(UTC).isoformat(timespec="seconds")


def row_from_result(
    result: RunResult,
    *,
    sweep: str,
    scenario: str,
    scenario_file: str,
    scenario_hash: str,
    grid: dict[str, Any],
    food_distance: float,
    steps: int,
    version: str,
    created: str | None = None,
) -> RunRow:
    """The database row of one :class:`RunResult`."""
    return RunRow(
        sweep=sweep,
        scenario=scenario,
        scenario_file=scenario_file,
        scenario_hash=scenario_hash,
        grid=dict(grid),
        food_distance=float(food_distance),
        seed=result.seed,
        steps=steps,
        found=result.found,
        time_found=result.time_found,
        returned=result.returned,
        return_rate=result.return_rate,
        found_in_phase=result.found_in_phase,
        phases=result.phases,
        state_digest=result.state_digest,
        steps_run=result.steps_run,
        swarmbt_version=version,
        created=created if created is not None else now(),
        switches=[dict(s) for s in result.switches],
        faults=[dict(f) for f in result.faults],
        settling=[dict(e) for e in result.settling],
        phase_changes=dict(result.phase_changes),
        stopped_by=result.stopped_by,
        food=[dict(f) for f in result.food],
    )


class ResultsStore:
    """A results database file. Open it with :meth:`open` (or :meth:`create`), use it as a context.

    Not shared between threads or processes: each process opens its own; SQLite serialises writers
    (a second sweep writing the same file waits up to ``timeout`` seconds for each commit).
    """

    def __init__(self, conn: sqlite3.Connection, path: Path) -> None:
        self.conn = conn
        self.path = path
        self._has_provenance = False
        self._has_series = False
        self._missing: set[str] = set()  # additive columns this database does not have (yet)

    # -- opening ------------------------------------------------------------------------------------

    @classmethod
    def open(cls, path: str | Path, *, create: bool = False, timeout: float = 30.0) -> ResultsStore:
        """Open the database at ``path``; with ``create``, make it (and its folder) if missing.

        Raises :class:`ResultsError` for a missing file (without ``create``), a file that is not a
        SQLite database, or a database of another layout or schema version.
        """
        p = Path(path)
        if is_runs_file(p):
            return cls._of_runs_file(p, create=create)
        if p.is_dir():
            raise ResultsError(f"{p}: is a directory, not a results database")
        if not p.exists():
            if not create:
                raise ResultsError(f"{p}: no such results database")
            try:
                p.parent.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise ResultsError(f"{p}: cannot create its folder: {exc.strerror or exc}") from None
        try:
            conn = sqlite3.connect(p, timeout=timeout, isolation_level=None)
        except sqlite3.Error as exc:
            raise ResultsError(f"{p}: cannot open: {exc}") from None
        conn.row_factory = sqlite3.Row
        store = cls(conn, p)
        try:
            if p.stat().st_size > 0:
                store._check_integrity()
            store._prepare(create=create)
        except sqlite3.DatabaseError as exc:
            conn.close()
            raise ResultsError(f"{p}: not a swarmbt results database ({exc})") from None
        except ResultsError:
            conn.close()
            raise
        return store

    @classmethod
    def _of_runs_file(cls, p: Path, *, create: bool) -> ResultsStore:
        """A read-only store over a runs file (:mod:`swarmbt.experiments.runs_file`)."""
        if create:
            raise ResultsError(
                f"{p}: a runs file (.csv, .csv.gz) is read-only: sweep into an SQLite database (.sqlite)"
            )
        conn = read_runs_file(p, _SCHEMA + _PROVENANCE_SCHEMA + _SERIES_SCHEMA, COLUMNS)
        store = cls(conn, p)
        store._has_provenance = True
        store._has_series = True
        return store

    def _check_integrity(self) -> None:
        """Refuse a damaged database: SQLite's own ``integrity_check`` over every page.

        A page overwritten (a disk fault, a copy cut short) may otherwise surface much later as a
        ``malformed`` error in the middle of a report, or not at all, with rows silently missing.
        Reading and resuming both refuse such a file, so nothing is added to it; its intact rows can
        be salvaged into a new file with ``sqlite3 DB .recover | sqlite3 NEW`` (docs/experiments.md).
        """
        try:
            problems = [r[0] for r in self.conn.execute("PRAGMA integrity_check(20)")]
        except sqlite3.DatabaseError as exc:
            if "file is not a database" in str(exc) or "encrypted" in str(exc):
                raise  # not a database at all: reported as such by open()
            problems = [str(exc)]
        if problems != ["ok"]:
            shown = "; ".join(problems[:3]) + (f"; and {len(problems) - 3} more" if len(problems) > 3 else "")
            raise ResultsError(
                f"{self.path}: the results database is damaged (SQLite's integrity check: {shown}); "
                f"salvage its intact rows with: sqlite3 {self.path} .recover | sqlite3 RECOVERED.sqlite"
            )

    def _prepare(self, *, create: bool) -> None:
        c = self.conn
        tables = {r[0] for r in c.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        if "runs" in tables or "meta" in tables:
            version = None
            if "meta" in tables:
                got = c.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
                version = got[0] if got else None
            if version != str(SCHEMA_VERSION) or "runs" not in tables:
                raise ResultsError(
                    f"{self.path}: results database of schema version {version or 'unknown'}; this "
                    f"swarmbt reads version {SCHEMA_VERSION}"
                )
        elif tables:
            raise ResultsError(f"{self.path}: an SQLite database, but not a swarmbt results database")
        elif not create:
            raise ResultsError(f"{self.path}: an empty database, not a swarmbt results database")
        if create:
            c.execute("PRAGMA journal_mode = WAL")
        c.execute("PRAGMA synchronous = FULL")
        if not tables:
            from swarmbt.version import __version__

            # One script, one transaction: another process never sees tables without the meta rows.
            c.executescript(
                "BEGIN IMMEDIATE;"
                + _SCHEMA
                + _PROVENANCE_SCHEMA
                + _SERIES_SCHEMA
                + f"INSERT OR IGNORE INTO meta (key, value) VALUES ('schema_version', '{SCHEMA_VERSION}');"
                f"INSERT OR IGNORE INTO meta (key, value) VALUES ('created', '{now()}');"
                f"INSERT OR IGNORE INTO meta (key, value) VALUES ('created_by', 'swarmbt {__version__}');"
                f"INSERT OR IGNORE INTO meta (key, value) VALUES ('model_version', '{MODEL_VERSION}');"
                "COMMIT;"
            )
            self._has_provenance = True
            self._has_series = True
            return
        if create:
            self._same_model()
        self._missing = self._absent_columns()
        if create and self._missing:
            # A database from before these columns were recorded: opened for writing, it gains
            # them (NULL in its old rows). If they cannot be added now, the first insert adds them.
            self._add_columns()
        if "provenance" in tables:
            self._has_provenance = True
        elif create:
            # A database from before provenance was recorded: opened for writing, it gains the table
            # (opened for reading, it is left as it is). If it cannot be added now, the first
            # insert that records a provenance adds it.
            try:
                c.execute(_PROVENANCE_SCHEMA)
            except sqlite3.OperationalError:
                pass
            else:
                self._has_provenance = True
        if "series" in tables:
            self._has_series = True
        elif create:
            # As for provenance: a database from before series were stored gains the table when
            # opened for writing; if it cannot be added now, the first insert with series adds it.
            try:
                c.execute(_SERIES_SCHEMA)
            except sqlite3.OperationalError:
                pass
            else:
                self._has_series = True

    def _same_model(self) -> None:
        """Refuse to add runs of this model to a database another model made (writers only).

        A database from before model versions were recorded cannot be checked; it gains this
        version now, and later writers are held to it.
        """
        got = self.conn.execute("SELECT value FROM meta WHERE key = 'model_version'").fetchone()
        if got is None:
            with contextlib.suppress(sqlite3.OperationalError):
                self.conn.execute("INSERT OR IGNORE INTO meta (key, value) VALUES ('model_version', ?)",
                                  (str(MODEL_VERSION),))
            return
        if str(got[0]) != str(MODEL_VERSION):
            raise ResultsError(
                f"{self.path}: made by model version {got[0]}; this swarmbt computes model version "
                f"{MODEL_VERSION}, whose worlds go differently: adding its runs would mix two models in one "
                "table. Write to a new database (swarmbt sweep ... --db NEW.sqlite), or rerun the sweep"
            )

    def _absent_columns(self) -> set[str]:
        have = {r[1] for r in self.conn.execute("PRAGMA table_info(runs)")}
        return {name for name in ADDITIVE if name not in have}

    def _add_columns(self) -> None:
        """Add the missing additive columns (another writer may have just added some)."""
        for name in sorted(self._missing):
            with contextlib.suppress(sqlite3.OperationalError):
                self.conn.execute(f"ALTER TABLE runs ADD COLUMN {name} TEXT")
        self._missing = self._absent_columns()

    def _select(self) -> str:
        """The ``SELECT`` of every column of ``runs``; ``NULL AS <name>`` for an additive column the
        database does not have."""
        names = tuple(f"NULL AS {name}" if name in self._missing else name for name in COLUMNS)
        return f"SELECT {', '.join(names)} FROM runs ORDER BY id"

    def close(self) -> None:
        self.conn.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    # -- writing ------------------------------------------------------------------------------------

    def insert(
        self,
        rows: Sequence[RunRow],
        *,
        provenance: Mapping[str, Any] | None = None,
        series: Sequence[RunSeries | None] | None = None,
    ) -> int:
        """Insert ``rows`` in one transaction; rows whose (hash, seed) exist are skipped.

        ``provenance`` (a :func:`~swarmbt.provenance.provenance` document: what computed the rows)
        is recorded for each sweep that gained rows, in the same transaction, and counted against
        the rows it added. ``series``, if given, holds each row's time series (or ``None``), in the
        order of ``rows``; a run that already has a stored series keeps it. Returns how many rows
        were new. Either every row (and its provenance and series) is committed or, if anything
        fails or the process is interrupted, none is.
        """
        if not rows:
            return 0
        if series is not None and len(series) != len(rows):
            raise ValueError(f"{len(series)} series for {len(rows)} rows")
        c = self.conn
        placeholders = ", ".join("?" for _ in COLUMNS)
        sql = f"INSERT OR IGNORE INTO runs ({', '.join(COLUMNS)}) VALUES ({placeholders})"
        by_sweep: dict[str, list[RunRow]] = {}
        for r in rows:
            by_sweep.setdefault(r.sweep, []).append(r)
        added = 0
        c.execute("BEGIN IMMEDIATE")
        try:
            if provenance is not None and not self._has_provenance:
                c.execute(_PROVENANCE_SCHEMA)
            for name in sorted(self._absent_columns()):
                c.execute(f"ALTER TABLE runs ADD COLUMN {name} TEXT")
            for sweep, members in by_sweep.items():
                before = c.total_changes
                c.executemany(sql, [r.to_sql() for r in members])
                new = c.total_changes - before
                added += new
                if provenance is not None and new:
                    self._record_provenance(sweep, provenance, new)
            if series is not None and any(x is not None for x in series):
                if not self._has_series:
                    c.execute(_SERIES_SCHEMA)
                c.executemany(
                    "INSERT OR IGNORE INTO series (run, every, columns, rows, data) "
                    "SELECT id, ?, ?, ?, ? FROM runs WHERE scenario_hash = ? AND seed = ?",
                    [
                        (x.every, _json(list(x.columns)), len(x.rows), encode_series(x.rows), r.scenario_hash,
                         r.seed)
                        for r, x in zip(rows, series, strict=True)
                        if x is not None
                    ],
                )
                self._has_series = True
        except BaseException:
            c.execute("ROLLBACK")
            raise
        c.execute("COMMIT")
        self._missing = set()
        if provenance is not None:
            self._has_provenance = True
        return added

    def _record_provenance(self, sweep: str, document: Mapping[str, Any], runs: int) -> None:
        doc = dict(document)
        stamp = now()
        text = [str(doc.get(key, "")) for key in _PROVENANCE_TEXT]
        lists = [_json(list(doc.get(key) or [])) for key in _PROVENANCE_LISTS]
        self.conn.execute(
            "INSERT INTO provenance (sweep, fingerprint, swarmbt, python, numpy, pymunk, machine, "
            "cpu_features, cpu_baseline, document, runs, first_recorded, last_recorded) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
            "ON CONFLICT (sweep, fingerprint) DO UPDATE SET "
            "runs = runs + excluded.runs, last_recorded = excluded.last_recorded",
            (sweep, fingerprint(doc), *text, *lists, _json(doc), runs, stamp, stamp),
        )

    # -- reading ------------------------------------------------------------------------------------

    def done_keys(self, hashes: Iterable[str] | None = None) -> set[tuple[str, int]]:
        """The (scenario hash, seed) pairs already recorded (of ``hashes`` only, if given)."""
        return set(self.found_by_key(hashes))

    def found_by_key(self, hashes: Iterable[str] | None = None) -> dict[tuple[str, int], bool]:
        """``found`` of every recorded run by (scenario hash, seed) (of ``hashes`` only, if given)."""
        if hashes is None:
            cur = self.conn.execute("SELECT scenario_hash, seed, found FROM runs")
            return {(r[0], r[1]): bool(r[2]) for r in cur}
        wanted = sorted(set(hashes))
        out: dict[tuple[str, int], bool] = {}
        for start in range(0, len(wanted), 500):
            part = wanted[start : start + 500]
            cur = self.conn.execute(
                "SELECT scenario_hash, seed, found FROM runs "
                f"WHERE scenario_hash IN ({', '.join('?' * len(part))})",
                part,
            )
            out.update(((r[0], r[1]), bool(r[2])) for r in cur)
        return out

    def count(self) -> int:
        return int(self.conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0])

    def rows(self) -> list[RunRow]:
        """Every run, in insertion order."""
        return list(self.iter_rows())

    def iter_rows(self) -> Iterator[RunRow]:
        for r in self.conn.execute(self._select()):
            yield RunRow.from_sql(r)

    def versions(self) -> list[str]:
        """The swarmbt versions that produced the recorded runs."""
        return [r[0] for r in self.conn.execute("SELECT DISTINCT swarmbt_version FROM runs ORDER BY 1")]

    def meta(self) -> dict[str, str]:
        return {r[0]: r[1] for r in self.conn.execute("SELECT key, value FROM meta")}

    def provenance(self, sweep: str | None = None) -> list[dict[str, Any]]:
        """What computed the recorded runs: one entry per sweep and distinct provenance.

        Each entry is the provenance document as the worker sent it (``swarmbt``, ``python``,
        ``numpy``, ``pymunk``, ``cpu_features``, ``machine``, ``cpu_baseline``, ...) plus
        :data:`PROVENANCE_EXTRA`: ``sweep``, ``fingerprint`` (equal for equal provenances), ``runs``
        (how many of the sweep's runs it computed), ``first_recorded`` and ``last_recorded`` (UTC,
        ISO 8601). Oldest first; only ``sweep``'s entries if given. Empty for a database made
        before provenance was recorded.
        """
        exists = self.conn.execute(
            "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'provenance'"
        ).fetchone()
        if exists is None:
            return []
        sql = "SELECT sweep, fingerprint, document, runs, first_recorded, last_recorded FROM provenance"
        params: tuple[str, ...] = ()
        if sweep is not None:
            sql += " WHERE sweep = ?"
            params = (sweep,)
        sql += " ORDER BY rowid"
        out: list[dict[str, Any]] = []
        for r in self.conn.execute(sql, params):
            entry: dict[str, Any] = json.loads(r["document"])
            entry.update(
                sweep=r["sweep"],
                fingerprint=r["fingerprint"],
                runs=int(r["runs"]),
                first_recorded=r["first_recorded"],
                last_recorded=r["last_recorded"],
            )
            out.append(entry)
        return out

    def series_count(self) -> int:
        """How many runs have a stored time series (0 for a database made before series were stored)."""
        if not self._series_table():
            return 0
        return int(self.conn.execute("SELECT COUNT(*) FROM series").fetchone()[0])

    def series_strides(self) -> list[int]:
        """The strides (``every``) the stored series were recorded with, ascending."""
        if not self._series_table():
            return []
        return [int(r[0]) for r in self.conn.execute("SELECT DISTINCT every FROM series ORDER BY 1")]

    def series_columns(self) -> list[str]:
        """Every column name of the stored series (``step`` first), in the order first stored."""
        if not self._series_table():
            return []
        out: dict[str, None] = {}
        for (text,) in self.conn.execute("SELECT DISTINCT columns FROM series ORDER BY run"):
            out.update(dict.fromkeys(json.loads(text)))
        return list(out)

    def iter_series(self) -> Iterator[StoredSeries]:
        """Every stored time series, with the run it belongs to, in the order the runs were recorded."""
        if not self._series_table():
            return
        sql = (
            "SELECT r.sweep, r.scenario, r.scenario_hash, r.food_distance, r.seed, s.every, s.columns, "
            "s.rows, s.data FROM series AS s JOIN runs AS r ON r.id = s.run ORDER BY r.id"
        )
        for r in self.conn.execute(sql):
            columns = tuple(json.loads(r["columns"]))
            yield StoredSeries(
                sweep=r["sweep"],
                scenario=r["scenario"],
                scenario_hash=r["scenario_hash"],
                food_distance=float(r["food_distance"]),
                seed=int(r["seed"]),
                every=int(r["every"]),
                columns=columns,
                rows=decode_series(r["data"], int(r["rows"]), len(columns)),
            )

    def _series_table(self) -> bool:
        return self._has_series or self.conn.execute(
            "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'series'"
        ).fetchone() is not None

    # -- export -------------------------------------------------------------------------------------

    def export_csv(self, path: str | Path) -> int:
        """Write every run to a runs file: CSV of the table's columns, the JSON columns as JSON text,
        gzip-compressed when ``path`` ends in ``.gz`` (:mod:`swarmbt.experiments.runs_file`; the
        report reads it back).

        Returns the number of rows written.
        """
        return write_runs_file(path, COLUMNS, (tuple(r) for r in self.conn.execute(self._select())))

    def export_parquet(self, path: str | Path) -> int:
        """Write every run to a Parquet file (needs pyarrow: ``pip install swarmbt[parquet]``)."""
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise MissingExtraError(
                "Parquet export needs pyarrow: pip install 'swarmbt[parquet]'"
            ) from None
        types = {
            "sweep": pa.string(),
            "scenario": pa.string(),
            "scenario_file": pa.string(),
            "scenario_hash": pa.string(),
            "grid": pa.string(),
            "food_distance": pa.float64(),
            "seed": pa.int64(),
            "steps": pa.int64(),
            "found": pa.bool_(),
            "time_found": pa.int64(),
            "returned": pa.int64(),
            "return_rate": pa.float64(),
            "found_in_phase": pa.string(),
            "phases": pa.string(),
            "state_digest": pa.string(),
            "steps_run": pa.int64(),
            "swarmbt_version": pa.string(),
            "created": pa.string(),
            "switches": pa.string(),
            "faults": pa.string(),
            "settling": pa.string(),
            "phase_changes": pa.string(),
            "stopped_by": pa.string(),
            "food": pa.string(),
        }
        columns: dict[str, list[Any]] = {name: [] for name in COLUMNS}
        for r in self.conn.execute(self._select()):
            for name in COLUMNS:
                v = r[name]
                columns[name].append(bool(v) if name == "found" else v)
        schema = pa.schema([(name, types[name]) for name in COLUMNS])
        table = pa.Table.from_pydict(columns, schema=schema)
        try:
            pq.write_table(table, str(path))
        except OSError as exc:
            raise ResultsError(f"{path}: cannot write: {exc}") from None
        return table.num_rows
