"""``swarmbt trees`` and ``swarmbt trees show``, and tree-parameter errors through the CLI's exit codes.

The ``--json`` shape is the contract of docs/contracts.md: ``{"trees": [{"name", "description",
"signals", "roles", "params": {NAME: {"type", "default", "description"}}}]}``.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.scenario.library import describe_library, parse_library_tree
from tests.shipped import ROOT, SCENARIOS

LIBRARY = ROOT / "swarmbt" / "trees"
NAMES = sorted(p.stem for p in LIBRARY.glob("*.yaml"))

runner = CliRunner()


def invoke(*args: str) -> Any:
    result = runner.invoke(app, list(args), env={"COLUMNS": "200"})
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result


# -- listing ---------------------------------------------------------------------------------------------


def test_trees_lists_every_library_tree_with_its_needs_and_parameters() -> None:
    result = invoke("trees")
    assert result.exit_code == 0, result.stderr
    for name in NAMES:
        assert re.search(rf"│ {name}\s", result.stdout), name
    assert "give_up: flood" in result.stdout  # what adaptive_sweeper needs
    assert "spring_a: float = 3.75" in result.stdout
    assert "from sweep:" in result.stdout  # sweeper's parameters come from its subtree


def test_trees_json_has_the_contract_shape() -> None:
    result = invoke("trees", "--json")
    assert result.exit_code == 0, result.stderr
    document = json.loads(result.stdout)
    assert list(document) == ["trees"]
    trees = document["trees"]
    assert [t["name"] for t in trees] == NAMES
    for tree in trees:
        assert set(tree) == {"name", "description", "signals", "roles", "params"}
        assert isinstance(tree["description"], str) and tree["description"]
        assert all(kind in ("gradient", "flood", "gradient or flood") for kind in tree["signals"].values())
        assert isinstance(tree["roles"], list)
        for param in tree["params"].values():
            assert set(param) == {"type", "default", "description"}
            assert param["type"] in ("float", "int", "bool", "str")
    by_name = {t["name"]: t for t in trees}
    adaptive = by_name["adaptive_sweeper"]
    assert adaptive["signals"] == {
        "food_gradient": "gradient", "give_up": "flood", "nest_gradient": "gradient",
        "puller_gradient": "gradient", "sweeping": "flood",
    }
    assert adaptive["roles"] == ["beacon", "walker"]
    assert adaptive["params"]["give_up_turns"] == {
        "type": "float", "default": 2.0,
        "description": "full turns of the line round the nest, as a puller measures it, before it floods give_up",
    }
    assert by_name["random_walk"] == {
        "name": "random_walk",
        "description": by_name["random_walk"]["description"],
        "signals": {},
        "roles": ["walker"],
        "params": {},
    }
    assert by_name["sweep"]["signals"] == {"nest_gradient": "gradient"}
    assert by_name["sweep"]["roles"] == ["beacon"]


@pytest.mark.slow
def test_the_needs_listed_are_exactly_what_a_scenario_must_declare() -> None:
    # declaring exactly the listed signals and roles loads; leaving any one out does not
    from swarmbt.errors import ScenarioError
    from swarmbt.scenario.loader import load_scenario_text

    for tree in describe_library():
        roles = tree["roles"] or ["walker"]

        def text(signals: dict[str, str], roles: list[str], name: str = tree["name"]) -> str:
            decl = {
                s: {"flood": {}} if kind == "flood" else {"gradient": {"source": "at_nest"}}
                for s, kind in signals.items()
            }
            return json.dumps({
                "name": "t", "swarm": {"roles": roles, "initial_role": roles[0]}, "signals": decl,
                "phases": {"initial": "p", "p": {"tree": name}},
            })

        load_scenario_text(text(tree["signals"], roles))
        for missing in tree["signals"]:
            fewer = {k: v for k, v in tree["signals"].items() if k != missing}
            with pytest.raises(ScenarioError, match=f"'{missing}'"):
                load_scenario_text(text(fewer, roles))
        for missing in tree["roles"]:
            if len(roles) > 1:
                others = [r for r in roles if r != missing]
                with pytest.raises(ScenarioError, match=f"role '{missing}'"):
                    load_scenario_text(text(tree["signals"], others))


def test_docs_table_lists_each_trees_own_parameters_with_their_defaults() -> None:
    doc = (ROOT / "docs" / "trees.md").read_text().split("## The tree library", 1)[1]
    rows = {m.group(1): m.group(2) for m in re.finditer(r"^\| `(\w+)` \|([^|]*)\|", doc, re.M)}
    for name in NAMES:
        own = {p.name: p.default for p in parse_library_tree(name).params.values() if p.tree == name}
        shown = dict(re.findall(r"`(\w+)` \(([^)]+)\)", rows[name]))
        assert set(shown) == set(own), name
        for pname, default in own.items():
            if isinstance(default, bool):
                assert shown[pname] == str(default).lower(), (name, pname)
            else:
                assert float(shown[pname]) == default, (name, pname)


# -- show ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_show_prints_the_file_as_shipped(name: str) -> None:
    result = invoke("trees", "show", name)
    assert result.exit_code == 0, result.stderr
    assert result.stdout == (LIBRARY / f"{name}.yaml").read_text()


def test_a_shown_tree_copied_inline_under_a_new_name_loads_and_takes_parameters(tmp_path: Path) -> None:
    shown = invoke("trees", "show", "sweep").stdout
    indented = "".join("    " + line if line.strip() else line for line in shown.splitlines(True))
    scenario = tmp_path / "mine.yaml"
    scenario.write_text(
        f"name: mine\nextends: {SCENARIOS / 'include' / 'paper.yaml'}\nphases:\n  initial: s\n  s:\n"
        f"    tree: {{name: my_sweep, with: {{clock_c: 0.2}}}}\ntrees:\n  my_sweep:\n{indented}"
    )
    result = invoke("tree", str(scenario))
    assert result.exit_code == 0, result.stderr
    assert "phase s: tree my_sweep(clock_c=0.2)" in result.stdout
    assert "clock_force(c=0.2, period_base=1000.0" in result.stdout


def test_show_unknown_tree_is_one_line_with_did_you_mean_and_exit_2() -> None:
    result = invoke("trees", "show", "sweper")
    assert result.exit_code == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("error: no tree 'sweper' in the tree library")
    assert "(did you mean 'sweeper'?)" in lines[0]
    assert "Traceback" not in result.stderr


def test_show_without_a_name_is_a_usage_error() -> None:
    result = invoke("trees", "show")
    assert result.exit_code == 2


# -- tree-parameter errors through the CLI ----------------------------------------------------------------


def _scenario(tmp_path: Path, tree: str, signals: str = "") -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(
        f"name: s\nextends: {SCENARIOS / 'include' / 'paper.yaml'}\n{signals}phases:\n  initial: p\n  p:\n"
        f"    tree: {tree}\n"
    )
    return path


@pytest.mark.parametrize(
    ("tree", "signals", "where", "message"),
    [
        ("{name: sweeper, with: {sprng_a: 3}}", "", "6:43: phases.p.tree.with.sprng_a",
         "tree 'sweeper' has no parameter 'sprng_a'"),
        ("{name: sweeper, with: {spring_a: x}}", "", "6:44: phases.p.tree.with.spring_a",
         "takes a number (float), not a string 'x'"),
        ("{name: sweeper, with: {clock_c: -1}}", "", "6:43: phases.p.tree.with.clock_c",
         "clock_force"),
        ("adaptive_sweeper", "signals:\n  sweeping: {flood: {}}\n", "8:11: phases.p.tree",
         "needs the flood 'give_up'"),
    ],
)
def test_validate_reports_parameter_and_needs_errors_with_exit_2(
    tmp_path: Path, tree: str, signals: str, where: str, message: str
) -> None:
    path = _scenario(tmp_path, tree, signals)
    result = invoke("validate", str(path))
    assert result.exit_code == 2
    assert result.stderr.startswith(f"error: {path}:{where}: "), result.stderr
    assert message in result.stderr
    assert "Traceback" not in result.stderr


def test_unknown_parameter_has_a_did_you_mean(tmp_path: Path) -> None:
    result = invoke("validate", str(_scenario(tmp_path, "{name: sweeper, with: {sprng_a: 3}}")))
    assert "(did you mean 'spring_a'?)" in result.stderr


def test_set_a_parameter_on_a_plainly_named_tree(tmp_path: Path) -> None:
    ok = invoke("validate", str(SCENARIOS / "sweeper.yaml"), "--set", "phases.sweeper.tree.with.spring_a=3")
    assert ok.exit_code == 0, ok.stderr
    assert "trees: sweeper(spring_a=3.0)" in ok.stdout
    bad = invoke("validate", str(SCENARIOS / "sweeper.yaml"), "--set", "phases.sweeper.tree.with.spring_a=[3]")
    assert bad.exit_code == 2
    override = "--set phases.sweeper.tree.with.spring_a=[3]"
    assert bad.stderr.startswith(f"error: {override}: phases.sweeper.tree.with.spring_a")


@pytest.mark.parametrize("args", [["trees"], ["trees", "show"]])
def test_help_has_an_example(args: list[str]) -> None:
    result = invoke(*args, "--help")
    assert result.exit_code == 0
    assert "Example:" in result.stdout
    assert f"swarmbt {' '.join(args)}" in result.stdout
