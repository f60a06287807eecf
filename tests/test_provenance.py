"""Provenance: what computed a result, in ``run --json``, in a sweep's database and in its report."""

from __future__ import annotations

import importlib
import json
import platform
import sqlite3
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy
import pymunk
import pytest
from typer.testing import CliRunner

import swarmbt
from swarmbt import provenance as provenance_module
from swarmbt.cli.app import app
from swarmbt.experiments.executors import PoolExecutor
from swarmbt.experiments.runner import run_sweep
from swarmbt.experiments.store import ResultsStore, RunRow
from swarmbt.experiments.sweepfile import load_sweep
from swarmbt.experiments.work import UnitTask, run_unit
from swarmbt.provenance import describe, fingerprint, provenance
from tests.experiments.rows import run_row

ROOT = Path(__file__).resolve().parent.parent
GRADIENT = ROOT / "scenarios" / "gradient.yaml"
CONTRACT = {"swarmbt", "python", "numpy", "pymunk", "cpu_features"}


def invoke(*args: str) -> Any:
    result = CliRunner().invoke(app, list(args), env={"COLUMNS": "300"})
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    return result


def check_installed(doc: dict[str, Any]) -> None:
    """``doc`` is this process's provenance: the contract keys, the right types, the installed versions."""
    assert set(doc) >= CONTRACT | {"machine", "cpu_baseline"}
    assert doc["swarmbt"] == swarmbt.__version__
    assert doc["python"] == platform.python_version()
    assert doc["numpy"] == numpy.__version__
    assert doc["pymunk"] == pymunk.version
    assert doc["machine"] == platform.machine()
    for key in ("swarmbt", "python", "numpy", "pymunk", "machine"):
        assert isinstance(doc[key], str)
    for key in ("cpu_features", "cpu_baseline"):
        assert isinstance(doc[key], list) and all(isinstance(f, str) for f in doc[key])
    assert doc["cpu_features"] == sorted(doc["cpu_features"])


def write_sweep(folder: Path, *, seeds: int = 2, name: str = "prov") -> Path:
    path = folder / f"{name}-{seeds}.yaml"
    path.write_text(f"name: {name}\nscenarios: [{json.dumps(str(GRADIENT))}]\nseeds: {seeds}\nsteps: 30\n")
    return path


def mixed_row(seed: int, sweep: str = "mixed") -> RunRow:
    return run_row(sweep=sweep, seed=seed, steps=30, steps_run=30)


@pytest.fixture
def fresh_cache() -> Iterator[None]:
    provenance_module._collect.cache_clear()
    yield
    provenance_module._collect.cache_clear()


# -- the document -------------------------------------------------------------------------------------


def test_provenance_names_the_installed_versions_and_numpys_cpu_features() -> None:
    doc = provenance()
    check_installed(doc)
    umath = importlib.import_module("numpy._core._multiarray_umath")
    assert doc["cpu_features"] == sorted(k for k, on in umath.__cpu_features__.items() if on)
    assert doc["cpu_baseline"] == list(umath.__cpu_baseline__)


def test_provenance_is_a_new_copy_of_one_cached_collection() -> None:
    first = provenance()
    first["cpu_features"].append("CHANGED")
    first["numpy"] = "0"
    again = provenance()
    check_installed(again)
    assert again is not first
    assert fingerprint(again) == fingerprint(provenance())
    assert provenance_module._collect.cache_info().currsize == 1


def test_cpu_features_fall_back_to_numpy_1_and_then_to_none(
    monkeypatch: pytest.MonkeyPatch, fresh_cache: None
) -> None:
    numpy1 = ModuleType("numpy1_multiarray_umath")
    numpy1.__dict__.update(__cpu_features__={"SSE2": True, "AVX512F": False, "AVX2": True}, __cpu_baseline__=["SSE"])
    monkeypatch.setitem(sys.modules, numpy1.__name__, numpy1)
    monkeypatch.setattr(provenance_module, "_DISPATCH_MODULES", ("swarmbt_no_such_module", numpy1.__name__))
    doc = provenance()
    assert doc["cpu_features"] == ["AVX2", "SSE2"]
    assert doc["cpu_baseline"] == ["SSE"]
    provenance_module._collect.cache_clear()
    monkeypatch.setattr(provenance_module, "_DISPATCH_MODULES", ("swarmbt_no_such_module",))
    doc = provenance()
    assert doc["cpu_features"] == [] and doc["cpu_baseline"] == []
    assert doc["numpy"] == numpy.__version__


def test_describe_is_one_line_naming_versions_machine_and_features() -> None:
    line = describe(provenance())
    assert "\n" not in line
    assert line.startswith(
        f"swarmbt {swarmbt.__version__}, Python {platform.python_version()}, NumPy {numpy.__version__}, "
        f"pymunk {pymunk.version}, {platform.machine()} ["
    )
    assert describe({}) == "swarmbt ?, Python ?, NumPy ?, pymunk ?, unknown machine [no CPU features reported]"


# -- swarmbt run --json ---------------------------------------------------------------------------------


def test_run_json_has_the_provenance_beside_the_existing_keys() -> None:
    result = invoke("run", str(GRADIENT), "--runs", "1", "--steps", "3", "--json")
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert set(document) == {"scenario", "scenario_path", "scenario_hash", "overrides", "runs", "summary", "provenance"}
    check_installed(document["provenance"])
    assert document["provenance"] == provenance()


# -- sweeps, the database and the report -------------------------------------------------------------


def test_a_unit_result_carries_the_provenance_of_the_process_that_ran_it(tmp_path: Path) -> None:
    sweep = load_sweep(write_sweep(tmp_path))
    cell = sweep.cells[0]
    result = run_unit(UnitTask("k", cell.loaded.data, cell.content_hash, (0,)))
    assert result.provenance == provenance()


def test_sweep_stores_its_provenance_and_report_json_returns_it(tmp_path: Path) -> None:
    db = tmp_path / "r.sqlite"
    result = invoke("sweep", str(write_sweep(tmp_path)), "--db", str(db), "--workers", "1")
    assert result.exit_code == 0, result.output
    with ResultsStore.open(db) as store:
        stored = store.provenance()
        assert store.provenance("prov") == stored and store.provenance("other") == []
    assert len(stored) == 1
    entry = stored[0]
    check_installed(entry)
    assert {k: v for k, v in entry.items() if k in provenance()} == provenance()
    assert entry["sweep"] == "prov" and entry["runs"] == 2
    assert entry["fingerprint"] == fingerprint(provenance())
    assert entry["first_recorded"] <= entry["last_recorded"]

    # the same provenance sending more runs is counted, not repeated
    result = invoke("sweep", str(write_sweep(tmp_path, seeds=3)), "--db", str(db), "--workers", "1")
    assert result.exit_code == 0, result.output
    with ResultsStore.open(db) as store:
        assert [(p["sweep"], p["runs"]) for p in store.provenance()] == [("prov", 3)]
        conn = sqlite3.connect(db)
        row = conn.execute("SELECT swarmbt, python, numpy, pymunk, machine, cpu_features FROM provenance").fetchone()
        assert row[:5] == (swarmbt.__version__, platform.python_version(), numpy.__version__, pymunk.version,
                           platform.machine())
        assert json.loads(row[5]) == provenance()["cpu_features"]
        conn.close()

    report = invoke("report", str(db), "--json")
    assert report.exit_code == 0, report.stderr
    doc = json.loads(report.stdout)
    with ResultsStore.open(db) as store:
        assert doc["provenance"] == store.provenance()
    assert doc["runs"] == 3 and doc["sweeps"] == ["prov"]

    text = invoke("report", str(db))
    assert text.exit_code == 0
    assert f"ran on: {describe(provenance())} (3 runs)" in text.stdout
    assert "different environments" not in text.stdout
    assert "not recorded" not in text.stdout


@pytest.mark.slow
def test_provenance_travels_back_from_pool_workers(tmp_path: Path) -> None:
    db = tmp_path / "pool.sqlite"
    sweep = load_sweep(write_sweep(tmp_path))
    with ResultsStore.open(db, create=True) as store:
        outcome = run_sweep(sweep, store, PoolExecutor(1))
        assert outcome.done == 2
        stored = store.provenance()
    assert [(p["sweep"], p["runs"]) for p in stored] == [("prov", 2)]
    check_installed(stored[0])


def test_several_distinct_provenances_are_each_recorded_once_and_the_report_says_so(tmp_path: Path) -> None:
    db = tmp_path / "mixed.sqlite"
    here = provenance()
    other = {**here, "numpy": "1.26.4", "cpu_features": ["SSE", "SSE2"]}
    with ResultsStore.open(db, create=True) as store:
        assert store.insert([mixed_row(0), mixed_row(1)], provenance=here) == 2
        assert store.insert([mixed_row(2)], provenance=other) == 1
        assert store.insert([mixed_row(3), mixed_row(2)], provenance=here) == 1
        assert store.insert([mixed_row(3)], provenance=other) == 0  # added no run: not counted
        assert store.insert([mixed_row(4, sweep="second")], provenance=here) == 1
        stored = store.provenance()
    assert [(p["sweep"], p["numpy"], p["runs"]) for p in stored] == [
        ("mixed", here["numpy"], 3),
        ("mixed", "1.26.4", 1),
        ("second", here["numpy"], 1),
    ]
    doc = json.loads(invoke("report", str(db), "--json").stdout)
    assert [(p["sweep"], p["runs"]) for p in doc["provenance"]] == [("mixed", 3), ("mixed", 1), ("second", 1)]

    text = invoke("report", str(db)).stdout
    assert f"ran on: {describe(here)} (4 runs)" in text  # one line per distinct provenance
    assert f"ran on: {describe(other)} (1 run)" in text
    assert text.count("ran on:") == 2
    assert "computed in 2 different environments (they differ in cpu_features, numpy)" in text
    assert "results may differ between machines" in text


# -- databases made before provenance was recorded ---------------------------------------------------


def test_a_database_without_the_provenance_table_opens_resumes_and_reports(tmp_path: Path) -> None:
    db = tmp_path / "old.sqlite"
    assert invoke("sweep", str(write_sweep(tmp_path)), "--db", str(db), "--workers", "1").exit_code == 0
    conn = sqlite3.connect(db)
    conn.execute("DROP TABLE provenance")
    conn.commit()
    conn.close()

    with ResultsStore.open(db) as store:
        assert store.count() == 2 and store.provenance() == []
    report = invoke("report", str(db), "--json")
    assert report.exit_code == 0, report.stderr
    assert json.loads(report.stdout)["provenance"] == []
    text = invoke("report", str(db))
    assert text.exit_code == 0
    assert "ran on: not recorded for 2 runs (made before swarmbt recorded provenance)" in text.stdout
    tables = {r[0] for r in sqlite3.connect(db).execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    assert "provenance" not in tables  # reading leaves the file as it is

    # resuming runs only the missing seed, and records the provenance of what it ran
    result = invoke("sweep", str(write_sweep(tmp_path, seeds=3)), "--db", str(db), "--workers", "1")
    assert result.exit_code == 0, result.output
    assert "1 new run; 2 already in the database" in result.stdout
    with ResultsStore.open(db) as store:
        assert store.count() == 3
        assert [(p["sweep"], p["runs"]) for p in store.provenance()] == [("prov", 1)]
        assert store.meta()["schema_version"] == "1"
    text = invoke("report", str(db))
    assert f"ran on: {describe(provenance())} (1 run)" in text.stdout
    assert "ran on: not recorded for 2 runs" in text.stdout
    doc = json.loads(invoke("report", str(db), "--json").stdout)
    assert doc["runs"] == 3 and [p["runs"] for p in doc["provenance"]] == [1]


def test_an_old_database_written_through_the_library_gains_the_table_on_first_insert(tmp_path: Path) -> None:
    db = tmp_path / "old.sqlite"
    with ResultsStore.open(db, create=True) as store:
        store.insert([mixed_row(0)])
    conn = sqlite3.connect(db)
    conn.execute("DROP TABLE provenance")
    conn.commit()
    conn.close()
    with ResultsStore.open(db) as store:  # opened for reading: no table is added
        assert store.insert([mixed_row(1)]) == 1
        assert store.provenance() == []
        assert store.insert([mixed_row(2)], provenance=provenance()) == 1
        assert [(p["sweep"], p["runs"]) for p in store.provenance()] == [("mixed", 1)]
