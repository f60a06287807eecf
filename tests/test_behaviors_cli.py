"""``swarmbt behaviors NAME``: one node's page or JSON, and a did-you-mean for a name that is not one."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from swarmbt.bt.node import REGISTRY
from swarmbt.cli.app import app

RUNNER = CliRunner()


def test_one_node_as_json_is_its_entry_of_the_whole_list() -> None:
    whole = json.loads(RUNNER.invoke(app, ["behaviors", "--json"]).output)
    one = RUNNER.invoke(app, ["behaviors", "emit_flood", "--json"])
    assert one.exit_code == 0, one.output
    assert json.loads(one.output) == next(d for d in whole if d["name"] == "emit_flood")


def test_one_node_page_shows_its_parameters_and_whole_documentation() -> None:
    result = RUNNER.invoke(app, ["behaviors", "hears_role"])
    assert result.exit_code == 0, result.output
    doc = REGISTRY.get("hears_role").describe()
    assert result.output.startswith("hears_role")
    for p in doc["params"]:
        assert p["name"] in result.output
    assert " ".join(doc["doc"].split()[-6:]) in " ".join(result.output.split())


def test_a_name_that_is_no_node_exits_2_with_a_suggestion() -> None:
    result = RUNNER.invoke(app, ["behaviors", "emit_flod"])
    assert result.exit_code == 2
    assert "emit_flood" in result.output
