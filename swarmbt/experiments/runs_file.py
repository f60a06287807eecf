"""A runs file: the ``runs`` table of a results database as CSV, optionally gzip-compressed.

When: a study's results kept in a repository or sent to a colleague. A database carries its
write-ahead log, its provenance and its time series and is binary; the runs table alone is all the
report needs to draw the success curves, the region boundaries and the switch tables, and as
``.csv.gz`` it is a few hundred bytes a run. ``swarmbt report --csv FILE`` writes one (compressed
when the name ends in ``.gz``) and ``swarmbt report FILE`` reads one back, exactly: every value
goes through text and back without loss (floats are written with ``repr``).

Reading builds an in-memory database with the results schema and inserts the rows, so everything
that reads a database reads a runs file the same way; it is read-only (a sweep cannot resume into
it). The first line is the header, the columns of :data:`~swarmbt.experiments.store.COLUMNS` in any
order; an empty field is SQL ``NULL``. A compressed file is written with no timestamp, so the same
runs always give the same bytes.
"""

from __future__ import annotations

import csv
import gzip
import io
import sqlite3
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import IO, Any

from swarmbt.errors import ResultsError

__all__ = ["RUNS_FILE_SUFFIXES", "is_runs_file", "read_runs_file", "write_runs_file"]

RUNS_FILE_SUFFIXES = (".csv", ".csv.gz")
"""Names ending in these are runs files, not SQLite databases."""


def is_runs_file(path: str | Path) -> bool:
    """Whether ``path`` names a runs file (by its ending, case-insensitive)."""
    name = Path(path).name.lower()
    return any(name.endswith(s) for s in RUNS_FILE_SUFFIXES)


def _text(path: Path, mode: str) -> IO[str]:
    if path.name.lower().endswith(".gz"):
        if mode == "r":
            return io.TextIOWrapper(gzip.open(path, "rb"), encoding="utf-8", newline="")
        raw = path.open("wb")
        # mtime=0 and no file name: the same rows give the same bytes, whenever they are written
        zipped = gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0)
        return _ClosingBoth(zipped, raw)
    return path.open(mode, encoding="utf-8", newline="")


class _ClosingBoth(io.TextIOWrapper):
    """Text over a gzip stream that also closes the file under it (``GzipFile`` leaves it open)."""

    def __init__(self, zipped: gzip.GzipFile, raw: IO[bytes]) -> None:
        super().__init__(zipped, encoding="utf-8", newline="")
        self._raw = raw

    def close(self) -> None:
        try:
            super().close()
        finally:
            self._raw.close()


def write_runs_file(path: str | Path, columns: Sequence[str], rows: Iterable[Sequence[Any]]) -> int:
    """Write ``rows`` (values in ``columns`` order, ``None`` as an empty field) to ``path``.

    Returns the number of rows written; raises :class:`ResultsError` if the file cannot be written.
    """
    p = Path(path)
    n = 0
    try:
        with _text(p, "w") as fh:
            writer = csv.writer(fh, lineterminator="\n")
            writer.writerow(columns)
            for row in rows:
                writer.writerow(["" if v is None else v for v in row])
                n += 1
    except OSError as exc:
        raise ResultsError(f"{p}: cannot write: {exc.strerror or exc}") from None
    return n


def read_runs_file(path: str | Path, schema: str, columns: Sequence[str]) -> sqlite3.Connection:
    """An in-memory database made by ``schema`` whose ``runs`` table holds the rows of ``path``.

    Raises :class:`ResultsError` (file and line) for a missing or unreadable file, a header without
    every column, an unknown column, or a row that does not fit the table.
    """
    p = Path(path)
    if not p.is_file():
        raise ResultsError(f"{p}: no such runs file")
    conn = sqlite3.connect(":memory:", isolation_level=None)
    conn.row_factory = sqlite3.Row
    conn.executescript(schema)
    try:
        with _text(p, "r") as fh:
            reader = csv.reader(fh)
            header = next(reader, None)
            if header is None:
                raise ResultsError(f"{p}: an empty file, not a runs file (its first line is the header)")
            _check_header(p, header, columns)
            sql = f"INSERT INTO runs ({', '.join(header)}) VALUES ({', '.join('?' * len(header))})"
            conn.execute("BEGIN")
            for values in reader:
                line = reader.line_num
                if len(values) != len(header):
                    raise ResultsError(f"{p}:{line}: {len(values)} fields, the header has {len(header)}")
                try:
                    conn.execute(sql, [None if v == "" else v for v in values])
                except sqlite3.Error as exc:
                    raise ResultsError(f"{p}:{line}: not a run of the results table ({exc})") from None
            conn.execute("COMMIT")
    except (OSError, EOFError, gzip.BadGzipFile, UnicodeDecodeError, csv.Error) as exc:
        conn.close()
        raise ResultsError(f"{p}: cannot read as a runs file: {exc}") from None
    except ResultsError:
        conn.close()
        raise
    return conn


def _check_header(path: Path, header: list[str], columns: Sequence[str]) -> None:
    known = set(columns) | {"id"}
    unknown = [h for h in header if h not in known]
    if unknown:
        import difflib

        close = difflib.get_close_matches(unknown[0], list(columns), n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise ResultsError(f"{path}:1: unknown column '{unknown[0]}'{hint}")
    missing = [c for c in columns if c not in header]
    if missing:
        raise ResultsError(f"{path}:1: the header lacks the column(s) {', '.join(missing)}")
    if len(set(header)) != len(header):
        raise ResultsError(f"{path}:1: a column is named twice")
