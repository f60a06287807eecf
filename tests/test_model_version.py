"""Results know their model: the version moves with the golden digests, runs carry it, and a sweep
will not add one model's runs to a database another model made."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.errors import ResultsError
from swarmbt.experiments.store import ResultsStore
from swarmbt.golden import fingerprint, read_entries
from swarmbt.model_version import GOLDEN_FINGERPRINT, MODEL_VERSION
from swarmbt.provenance import provenance
from tests.experiments.rows import database_of, run_row
from tests.shipped import ROOT


def test_the_version_stands_for_the_golden_digests() -> None:
    got = fingerprint(read_entries(ROOT / "tests" / "golden" / "digests.json"))
    assert got == GOLDEN_FINGERPRINT, (
        "the golden digests changed: if an existing digest changed, raise MODEL_VERSION; either way set "
        f"GOLDEN_FINGERPRINT to {got} (python scripts/make_golden.py says which)"
    )


def test_every_run_says_which_model_made_it() -> None:
    assert provenance()["model_version"] == MODEL_VERSION
    result = CliRunner().invoke(app, ["run", str(ROOT / "scenarios" / "gradient.yaml"), "--steps", "2", "--json"])
    assert json.loads(result.stdout)["provenance"]["model_version"] == MODEL_VERSION


def _version_of(db: Path) -> str | None:
    with sqlite3.connect(db) as conn:
        row = conn.execute("SELECT value FROM meta WHERE key = 'model_version'").fetchone()
    return None if row is None else str(row[0])


def test_a_new_database_records_the_model(tmp_path: Path) -> None:
    db = database_of(tmp_path / "r.sqlite", [run_row(seed=0)])
    assert _version_of(db) == str(MODEL_VERSION)


def test_resuming_into_another_models_database_is_refused(tmp_path: Path) -> None:
    db = database_of(tmp_path / "r.sqlite", [run_row(seed=0)])
    with sqlite3.connect(db) as conn:
        conn.execute("UPDATE meta SET value = '0' WHERE key = 'model_version'")
    with pytest.raises(ResultsError, match="model version 0"):
        ResultsStore.open(db, create=True)
    with ResultsStore.open(db) as store:  # reading it is fine: the report says what it holds
        assert store.count() == 1
    sweep = tmp_path / "s.yaml"
    sweep.write_text(f"name: s\nscenarios: [{ROOT / 'scenarios' / 'gradient.yaml'}]\nseeds: 1\nsteps: 3\n",
                     encoding="utf-8")
    result = CliRunner().invoke(app, ["sweep", str(sweep), "--db", str(db)])
    assert result.exit_code == 2
    assert "model version" in result.output and "internal error" not in result.output


def test_a_database_from_before_model_versions_gains_this_one(tmp_path: Path) -> None:
    db = database_of(tmp_path / "r.sqlite", [run_row(seed=0)])
    with sqlite3.connect(db) as conn:
        conn.execute("DELETE FROM meta WHERE key = 'model_version'")
    ResultsStore.open(db, create=True).close()
    assert _version_of(db) == str(MODEL_VERSION)
