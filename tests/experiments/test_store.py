"""The results database: unique runs, all-or-nothing batches, layout checks, CSV and Parquet export."""

from __future__ import annotations

import csv
import json
import sqlite3
from pathlib import Path

import pytest

from swarmbt.errors import ResultsError
from swarmbt.experiments.store import COLUMNS, ResultsStore, RunRow


def row(seed: int, *, scenario_hash: str = "h" * 64, found: bool = True, sweep: str = "s") -> RunRow:
    return RunRow(
        sweep=sweep,
        scenario="gradient",
        scenario_file="gradient.yaml",
        scenario_hash=scenario_hash,
        grid={"world.food.distance": 1.5},
        food_distance=1.5,
        seed=seed,
        steps=4000,
        found=found,
        time_found=40 + seed if found else None,
        returned=3 if found else 0,
        return_rate=0.01 if found else None,
        found_in_phase="gradient" if found else None,
        phases={"gradient": {"first": 0, "last": 0, "spread": 0, "robots": 20}},
        state_digest=f"{seed:064x}",
        steps_run=2040 + seed if found else 4000,
        swarmbt_version="0.1.0",
        created="2026-01-01T00:00:00+00:00",
    )


def test_a_run_is_recorded_once_whatever_is_inserted_again(tmp_path: Path) -> None:
    db = tmp_path / "sub" / "r.sqlite"
    with ResultsStore.open(db, create=True) as store:
        assert store.insert([row(0), row(1)]) == 2
        assert store.insert([row(1), row(2)]) == 1
        assert store.count() == 3
        assert store.done_keys() == {("h" * 64, 0), ("h" * 64, 1), ("h" * 64, 2)}
        assert store.found_by_key(["h" * 64, "other"])[("h" * 64, 0)] is True
        assert store.rows()[0] == row(0)  # every field survives the round trip
    conn = sqlite3.connect(db)
    assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    with pytest.raises(sqlite3.IntegrityError):
        conn.execute("INSERT INTO runs SELECT * FROM runs WHERE seed = 0")


def test_a_failing_batch_leaves_nothing_behind(tmp_path: Path) -> None:
    db = tmp_path / "r.sqlite"
    with ResultsStore.open(db, create=True) as store:
        store.insert([row(0)])
        # the third row cannot be bound, after the first two were already written in the transaction
        bad = RunRow(**{**row(5).to_json(), "steps": object()})
        with pytest.raises(sqlite3.Error):
            store.insert([row(3), row(4), bad])
        assert store.count() == 1
        assert store.insert([row(3)]) == 1  # and the connection is usable afterwards


def test_opening_something_that_is_not_a_results_database_is_bad_input(tmp_path: Path) -> None:
    with pytest.raises(ResultsError, match="no such results database"):
        ResultsStore.open(tmp_path / "missing.sqlite")
    assert not (tmp_path / "missing.sqlite").exists()
    text = tmp_path / "notes.sqlite"
    text.write_text("hello, this is not SQLite at all" * 10)
    with pytest.raises(ResultsError, match="not a swarmbt results database"):
        ResultsStore.open(text)
    other = tmp_path / "other.sqlite"
    sqlite3.connect(other).execute("CREATE TABLE t (x)")
    with pytest.raises(ResultsError, match="not a swarmbt results database"):
        ResultsStore.open(other, create=True)
    future = tmp_path / "future.sqlite"
    with ResultsStore.open(future, create=True):
        pass
    c = sqlite3.connect(future)
    c.execute("UPDATE meta SET value = '99' WHERE key = 'schema_version'")
    c.commit()
    with pytest.raises(ResultsError, match="schema version 99"):
        ResultsStore.open(future)


def test_csv_export_has_every_column_and_row(tmp_path: Path) -> None:
    db = tmp_path / "r.sqlite"
    with ResultsStore.open(db, create=True) as store:
        store.insert([row(0), row(1, found=False)])
        assert store.export_csv(tmp_path / "runs.csv") == 2
    with (tmp_path / "runs.csv").open(newline="") as fh:
        lines = list(csv.DictReader(fh))
    assert tuple(lines[0]) == COLUMNS
    assert [(r["seed"], r["found"], r["time_found"]) for r in lines] == [("0", "1", "40"), ("1", "0", "")]
    assert json.loads(lines[0]["grid"]) == {"world.food.distance": 1.5}


def test_parquet_export_round_trips(tmp_path: Path) -> None:
    pq = pytest.importorskip("pyarrow.parquet")
    db = tmp_path / "r.sqlite"
    with ResultsStore.open(db, create=True) as store:
        store.insert([row(0), row(1, found=False)])
        assert store.export_parquet(tmp_path / "runs.parquet") == 2
    table = pq.read_table(tmp_path / "runs.parquet")
    assert table.column_names == list(COLUMNS)
    assert table.column("found").to_pylist() == [True, False]
    assert table.column("time_found").to_pylist() == [40, None]
