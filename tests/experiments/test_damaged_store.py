"""A damaged results database is reported as damaged (exit 2), and a sweep will not resume into it."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.errors import ResultsError
from swarmbt.experiments.store import ResultsStore
from tests.experiments.rows import database_of, run_row

PAGE = 4096


def _database(tmp_path: Path, runs: int = 400) -> Path:
    db = database_of(tmp_path / "r.sqlite", [run_row(seed=s, phases={"gradient": {"note": "x" * 200}})
                                             for s in range(runs)])
    with sqlite3.connect(db) as conn:  # fold the write-ahead log into the file, as a closed sweep leaves it
        conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    return db


def _zero_page(db: Path, page: int) -> None:
    with db.open("r+b") as f:
        f.seek((page - 1) * PAGE)
        f.write(b"\0" * PAGE)


@pytest.mark.parametrize("page", [3, "last"])
def test_a_page_overwritten_by_zeros_is_reported_as_damage(tmp_path: Path, page: int | str) -> None:
    db = _database(tmp_path)
    pages = db.stat().st_size // PAGE
    assert pages > 10
    _zero_page(db, pages - 1 if page == "last" else int(page))
    with pytest.raises(ResultsError, match="damaged") as err:
        ResultsStore.open(db)
    assert ".recover" in str(err.value)
    with pytest.raises(ResultsError, match="damaged"):
        ResultsStore.open(db, create=True)  # what a resumed sweep asks for
    result = CliRunner().invoke(app, ["report", str(db)])
    assert result.exit_code == 2
    assert "damaged" in result.output and "internal error" not in result.output


def test_an_intact_database_opens_and_reads_every_row(tmp_path: Path) -> None:
    db = _database(tmp_path, runs=50)
    with ResultsStore.open(db) as store:
        assert store.count() == 50


def test_a_file_that_is_no_database_is_still_told_apart_from_a_damaged_one(tmp_path: Path) -> None:
    junk = tmp_path / "junk.sqlite"
    junk.write_bytes(b"this is text, not SQLite\n" * 300)
    with pytest.raises(ResultsError, match="not a swarmbt results database"):
        ResultsStore.open(junk)
