"""``validate`` reports every mistake it can find in one pass, each once, whatever stage finds it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.errors import ScenarioError
from swarmbt.scenario.explain import ScenarioErrors
from swarmbt.scenario.loader import load_scenario
from tests.shipped import SCENARIOS

PAPER = (SCENARIOS / "include" / "paper.yaml").resolve()
RUNNER = CliRunner()

# each file: its text, and the key paths of the mistakes seeded in it, from every stage
CORPUS: dict[str, tuple[str, set[str]]] = {
    "format and checks": ("""name: stages
extends: PAPER
swarm: {robotz: 3, pullers: -1}
phases:
  initial: search
  search:
    tree: mine
    switch:
      - {to: serch, when: {flood: nope}}
trees:
  mine:
    sequence:
      - role_is: scout
faults:
  - {mode: motor, role: ghost, fraction: 0.2, at: 5}
""", {"swarm.robotz", "swarm.pullers", "phases.search.switch[0].to", "phases.search.switch[0].when.flood",
      "trees.mine.sequence[0].role_is", "faults[0].role"}),
    "a tree used twice": ("""name: dup2
extends: PAPER
phases:
  initial: search
  search: {tree: mine}
trees:
  mine:
    sequence:
      - role_is: scout
      - hears_role: {role: beacon, at_lest: 2}
""", {"trees.mine.sequence[0].role_is", "trees.mine.sequence[1].hears_role.at_lest"}),
    "a model rule after bad values": ("""name: rules
extends: PAPER
steps: -5
swarm: {robots: 3, pullers: 5, body_radius: "big"}
phases:
  initial: g
  g: {tree: gradient, switch: [{to: nowhere, when: {in_phase_for: 3}}]}
""", {"steps", "swarm.body_radius", "swarm"}),
}
"""The last case shows the limit: a rule between values of a section (pullers ≤ robots) holds the
whole section back, so the checks that need a valid scenario (the switch's target) wait for it."""


def _errors(tmp_path: Path, text: str) -> list[ScenarioError]:
    path = tmp_path / "s.yaml"
    path.write_text(text.replace("PAPER", str(PAPER)), encoding="utf-8")
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    exc = err.value
    return list(exc.errors) if isinstance(exc, ScenarioErrors) else [exc]


@pytest.mark.parametrize("case", list(CORPUS))
def test_every_seeded_mistake_is_reported_once_in_one_pass(tmp_path: Path, case: str) -> None:
    text, expected = CORPUS[case]
    found = _errors(tmp_path, text)
    paths = [e.to_json()["path"] for e in found]
    assert set(paths) == expected, [str(e) for e in found]
    assert len(paths) == len(set(paths)), f"reported twice: {paths}"
    assert all(e.location.line is not None for e in found)


def test_a_missing_key_is_not_papered_over_with_invented_errors(tmp_path: Path) -> None:
    found = _errors(tmp_path, f"name: m\nextends: {PAPER}\nphases:\n  initial: g\n  g: {{switch: []}}\n")
    assert [e.message for e in found] == ["missing required key 'tree'"]


def test_validate_json_gives_the_errors_as_records(tmp_path: Path) -> None:
    text, expected = CORPUS["format and checks"]
    path = tmp_path / "s.yaml"
    path.write_text(text.replace("PAPER", str(PAPER)), encoding="utf-8")
    result = RUNNER.invoke(app, ["validate", str(path), "--json"])
    assert result.exit_code == 2
    doc = json.loads(result.output)
    assert doc["ok"] is False and {e["path"] for e in doc["errors"]} == expected
    robotz = next(e for e in doc["errors"] if e["path"] == "swarm.robotz")
    assert robotz == {"file": str(path), "line": 3, "column": 9, "path": "swarm.robotz",
                      "message": "unknown key 'robotz'", "hint": "robots"}


def test_validate_json_of_a_good_file_is_ok() -> None:
    result = RUNNER.invoke(app, ["validate", str(SCENARIOS / "adaptive.yaml"), "--json"])
    assert result.exit_code == 0
    doc = json.loads(result.output)
    assert doc["ok"] is True and doc["errors"] == [] and len(doc["content_hash"]) == 64
