"""Runs files: ``report --csv FILE`` writes the runs table, ``report FILE`` reads it back to the same
report; a compressed file's bytes depend only on the runs; bad files are refused with file and line."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest

from swarmbt.errors import ResultsError
from swarmbt.experiments.report import load_report
from swarmbt.experiments.store import ResultsStore

from .conftest import invoke
from .rows import database_of, run_row

SWITCH = {"from": "gradient", "to": "sweeper", "first": 10, "last": 12, "spread": 2, "robots": 20, "left_behind": 0}
ROWS = [
    run_row(scenario="gradient", food_distance=d, seed=s, found=s < k, time_found=40 + s if s < k else None,
            returned=s, return_rate=0.1 * s if s else None, phases={"gradient": 400},
            switches=[SWITCH] if s else [],
            stopped_by="steps", scenario_hash=f"{d:064}"[:64])
    for d, k in ((1.0, 3), (2.5, 1), (1 / 3, 2))
    for s in range(3)
]


@pytest.fixture
def database(tmp_path: Path) -> Path:
    return database_of(tmp_path / "runs.sqlite", ROWS)


@pytest.mark.parametrize("name", ["runs.csv", "runs.csv.gz"])
def test_a_runs_file_reads_back_every_row_exactly(database: Path, tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    with ResultsStore.open(database) as store:
        assert store.export_csv(path) == len(ROWS)
    with ResultsStore.open(database) as a, ResultsStore.open(path) as b:
        assert list(b.iter_rows()) == list(a.iter_rows())


def test_the_report_of_a_runs_file_is_the_databases(database: Path, tmp_path: Path) -> None:
    path = tmp_path / "runs.csv.gz"
    result = invoke("report", str(database), "--csv", str(path), "--json")
    assert result.exit_code == 0, result.output
    of_file = load_report(path).to_json()
    of_db = load_report(database).to_json()
    for doc in (of_file, of_db):
        doc.pop("database")
        doc.pop("provenance")
    assert of_file == of_db
    assert of_file["algorithms"] and of_file["switches"]
    again = invoke("report", str(path), "--json")
    assert again.exit_code == 0, again.output
    assert json.loads(again.stdout)["runs"] == len(ROWS)
    text = invoke("report", str(path))
    assert f"not recorded for {len(ROWS)} runs (a runs file keeps no provenance" in text.stdout, text.stdout


def test_a_compressed_runs_file_has_the_same_bytes_whenever_written(database: Path, tmp_path: Path) -> None:
    with ResultsStore.open(database) as store:
        store.export_csv(tmp_path / "a.csv.gz")
        store.export_csv(tmp_path / "b.csv.gz")
    a, b = (tmp_path / "a.csv.gz").read_bytes(), (tmp_path / "b.csv.gz").read_bytes()
    assert a == b
    assert gzip.decompress(a).decode().splitlines()[0].startswith("sweep,scenario,")


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def test_an_unknown_column_is_refused_with_a_did_you_mean(database: Path, tmp_path: Path) -> None:
    good = tmp_path / "good.csv"
    with ResultsStore.open(database) as store:
        store.export_csv(good)
    lines = good.read_text().splitlines()
    bad = write(tmp_path / "bad.csv", "\n".join([lines[0].replace("time_found", "time_fuond"), *lines[1:]]))
    with pytest.raises(ResultsError, match=r"bad\.csv:1: unknown column 'time_fuond' \(did you mean 'time_found'\?\)"):
        ResultsStore.open(bad)


def test_a_short_or_wrong_row_is_refused_with_its_line(database: Path, tmp_path: Path) -> None:
    good = tmp_path / "good.csv"
    with ResultsStore.open(database) as store:
        store.export_csv(good)
    lines = good.read_text().splitlines()
    short = write(tmp_path / "short.csv", "\n".join([*lines[:3], lines[3].rsplit(",", 1)[0], *lines[4:]]))
    with pytest.raises(ResultsError, match=r"short\.csv:4: 23 fields, the header has 24"):
        ResultsStore.open(short)
    header = lines[0].split(",")
    fields = lines[1].split(",")
    fields[header.index("found")] = "7"
    wrong = write(tmp_path / "wrong.csv", "\n".join([lines[0], ",".join(fields)]))
    with pytest.raises(ResultsError, match=r"wrong\.csv:2: not a run of the results table"):
        ResultsStore.open(wrong)


def test_a_runs_file_is_read_only_and_a_missing_one_is_named(tmp_path: Path) -> None:
    with pytest.raises(ResultsError, match="read-only"):
        ResultsStore.open(tmp_path / "new.csv", create=True)
    result = invoke("report", str(tmp_path / "none.csv.gz"))
    assert result.exit_code == 2
    assert "none.csv.gz: no such runs file" in result.output
    write(tmp_path / "empty.csv", "")
    assert "empty file" in invoke("report", str(tmp_path / "empty.csv")).output
