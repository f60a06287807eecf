"""A saved result says what ran: the scenario's path, its content hash and the --set overrides."""

from __future__ import annotations

import json

from typer.testing import CliRunner

import swarmbt
from swarmbt.cli.app import app
from swarmbt.scenario.loader import load_scenario
from tests.shipped import SCENARIOS

RUNNER = CliRunner()
GRADIENT = SCENARIOS / "gradient.yaml"


def test_run_json_names_the_file_the_hash_and_the_overrides() -> None:
    result = RUNNER.invoke(app, ["run", str(GRADIENT), "--steps", "3", "--set", "swarm.robots=6",
                                 "--set", "world.food.distance=1.25", "--json"])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.output)
    assert list(doc)[:4] == ["scenario", "scenario_path", "scenario_hash", "overrides"]
    assert doc["scenario"] == "gradient" and doc["scenario_path"] == str(GRADIENT)
    assert doc["overrides"] == {"swarm.robots": 6, "world.food.distance": 1.25}
    variant = load_scenario(GRADIENT, ["swarm.robots=6", "world.food.distance=1.25"])
    assert doc["scenario_hash"] == variant.content_hash != load_scenario(GRADIENT).content_hash


def test_the_python_api_and_trace_say_the_same() -> None:
    report = swarmbt.run(GRADIENT, steps=3, set={"swarm.robots": 6})
    doc = report.to_json()
    assert doc["overrides"] == {"swarm.robots": 6}
    assert doc["scenario_hash"] == load_scenario(GRADIENT, ["swarm.robots=6"]).content_hash
    loaded = swarmbt.load(GRADIENT, set={"swarm.robots": 6})
    again = swarmbt.run(loaded, steps=3, set={"world.food.distance": 1.5}).to_json()
    assert again["overrides"] == {"swarm.robots": 6, "world.food.distance": 1.5}
    traced = swarmbt.trace(GRADIENT, robots=0, steps="1:2", set={"swarm.robots": 6}).to_json()
    assert traced["scenario_hash"] == doc["scenario_hash"] and traced["overrides"] == {"swarm.robots": 6}
    assert traced["scenario_path"] == str(GRADIENT)


def test_a_run_without_overrides_gives_an_empty_mapping() -> None:
    result = RUNNER.invoke(app, ["run", str(GRADIENT), "--steps", "2", "--json"])
    assert json.loads(result.output)["overrides"] == {}
