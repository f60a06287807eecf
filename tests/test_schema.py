"""The JSON Schema printed by ``swarmbt schema`` accepts valid scenarios and rejects broken ones.

Editors validate files against this schema (docs/editor-setup.md), so it must agree with the loader
on everything a schema can express: keys, types, ranges, required keys.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.scenario.loader import load_scenario
from swarmbt.scenario.model import json_schema
from swarmbt.scenario.yamlsafe import load_yaml_file
from tests.shipped import scenario_files

jsonschema = pytest.importorskip(
    "jsonschema", reason="jsonschema is not installed (pip install 'swarmbt[test]' provides it)"
)

TINY = Path(__file__).parent / "malformed" / "base" / "tiny.yaml"

SCENARIOS = scenario_files()


@pytest.fixture(scope="module")
def validator() -> Any:
    schema = json_schema()
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    return cls(schema)


def test_cli_schema_is_the_model_schema() -> None:
    result = CliRunner().invoke(app, ["schema"])
    assert result.exit_code == 0
    assert json.loads(result.stdout) == json_schema()


def test_schema_declares_draft_2020_12(validator: Any) -> None:
    assert validator.schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert validator.schema["title"] == "swarmbt scenario"


@pytest.mark.parametrize("path", [TINY, *SCENARIOS], ids=lambda p: p.stem)
def test_valid_scenarios_validate(validator: Any, path: Path) -> None:
    data = load_scenario(path).data  # the merged document, extends applied
    errors = sorted(validator.iter_errors(data), key=str)
    assert not errors, [e.message for e in errors]


def _scenario_or_include(path: Path) -> bool:
    """Whether a shipped YAML file is a scenario or an include (not a sweep file)."""
    keys = set(load_yaml_file(path)[0])
    return "scenarios" not in keys or "phases" in keys


SHIPPED_FILES = sorted(p for p in (Path(__file__).parent.parent / "scenarios").rglob("*.yaml")
                       if _scenario_or_include(p))


@pytest.mark.parametrize("path", SHIPPED_FILES, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_every_shipped_file_as_it_is_on_disk_validates(validator: Any, path: Path) -> None:
    """What an editor sees: each file alone, before its extends chain is merged (includes too)."""
    errors = sorted(validator.iter_errors(load_yaml_file(path)[0]), key=str)
    assert not errors, [f"{list(e.path)}: {e.message}" for e in errors]


def test_a_named_scenario_that_extends_nothing_needs_its_phases(validator: Any) -> None:
    data = copy.deepcopy(load_scenario(TINY).data)
    del data["phases"]
    assert not validator.is_valid(data)
    assert validator.is_valid({**data, "extends": "paper"})
    del data["name"]
    assert validator.is_valid(data), "a fragment without a name is what an include is"


def _broken(change: str) -> dict[str, Any]:
    data = copy.deepcopy(load_scenario(TINY).data)
    if change == "negative robots":
        data["swarm"]["robots"] = -1
    elif change == "unknown top key":
        data["swarmm"] = {}
    elif change == "unknown nested key":
        data["swarm"]["robotz"] = 3
    elif change == "text for a number":
        data["swarm"]["comm_range"] = "far"
    elif change == "zero comm range":
        data["swarm"]["comm_range"] = 0
    elif change == "missing name":
        del data["name"]
    elif change == "missing phases":
        del data["phases"]
    elif change == "phase without tree":
        del data["phases"]["search"]["tree"]
    elif change == "switch rule without to":
        del data["phases"]["search"]["switch"][0]["to"]
    elif change == "bad bearing":
        data["world"]["food"]["bearing"] = "north"
    elif change == "bad name":
        data["name"] = "two words"
    elif change == "message loss of one":
        data["swarm"]["message_loss"] = 1.0
    elif change == "signal with unknown kind":
        data["signals"]["give_up"] = {"beacon": {}}
    elif change == "condition with unknown key":
        data["phases"]["search"]["switch"][0]["when"] = {"flod": "give_up"}
    else:  # pragma: no cover
        raise AssertionError(change)
    return data


@pytest.mark.parametrize(
    "change",
    [
        "negative robots",
        "unknown top key",
        "unknown nested key",
        "text for a number",
        "zero comm range",
        "missing phases",
        "phase without tree",
        "switch rule without to",
        "bad bearing",
        "bad name",
        "message loss of one",
        "signal with unknown kind",
        "condition with unknown key",
    ],
)
def test_broken_scenarios_are_rejected(validator: Any, change: str) -> None:
    assert not validator.is_valid(_broken(change))
