"""Shipped scenarios run by name from any folder; a file that exists wins over a shipped name."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.errors import ScenarioError
from swarmbt.experiments.sweepfile import load_sweep
from swarmbt.scenario import shipped
from swarmbt.scenario.loader import load_scenario
from tests.shipped import SCENARIOS

RUNNER = CliRunner()


def test_every_shipped_file_is_listed_by_its_stem_with_its_kind() -> None:
    listed = {s.name: s.kind for s in shipped.shipped()}
    assert listed["adaptive"] == "scenario" and listed["search_then_recruit"] == "scenario"
    assert listed["paper"] == "include"
    assert listed["hoff2010-sweep"] == "sweep" and listed["robustness-sweep"] == "sweep"
    on_disk = {p.stem for p in SCENARIOS.rglob("*.yaml")}
    assert set(listed) == on_disk


def test_a_shipped_scenario_loads_by_name_from_another_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    by_name = load_scenario("adaptive")
    assert by_name.model.name == "adaptive"
    assert by_name.content_hash == load_scenario(SCENARIOS / "adaptive.yaml").content_hash


def test_a_file_that_exists_wins_over_the_shipped_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "adaptive").write_text(
        "name: not-the-shipped-one\nextends: paper\nphases:\n  initial: gradient\n  gradient: {tree: gradient}\n",
        encoding="utf-8",
    )
    assert load_scenario("adaptive").model.name == "not-the-shipped-one"


def test_extends_names_the_shipped_include(tmp_path: Path) -> None:
    mine = tmp_path / "mine.yaml"
    mine.write_text("name: mine\nextends: paper\nphases:\n  initial: g\n  g: {tree: gradient}\n", encoding="utf-8")
    loaded = load_scenario(mine)
    assert loaded.model.swarm.comm_range == load_scenario(SCENARIOS / "gradient.yaml").model.swarm.comm_range
    assert "nest_gradient" in loaded.model.signals


def test_an_unknown_name_suggests_the_shipped_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ScenarioError) as err:
        load_scenario("adaptiv")
    assert "no such file" in str(err.value) and "adaptive" in str(err.value)
    result = RUNNER.invoke(app, ["run", "adaptiv"])
    assert result.exit_code == 2


def test_a_shipped_sweep_loads_by_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    sweep = load_sweep("calibration-sweep")
    assert sweep.cells and all(c.loaded.path is not None and c.loaded.path.is_file() for c in sweep.cells)


def test_scenarios_command_lists_them_as_json() -> None:
    result = RUNNER.invoke(app, ["scenarios", "--json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.output)["scenarios"]
    adaptive = next(r for r in rows if r["name"] == "adaptive")
    assert adaptive["kind"] == "scenario" and "gradient" in adaptive["description"]
    assert Path(adaptive["path"]).is_file()
