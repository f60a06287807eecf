"""Tree parameters: declared in a tree, set by a phase's ``with:`` or a subtree reference, checked at load.

Covers the syntax (``params:`` beside ``root:``, ``$NAME`` references), what a setting changes (a
node's parameter, a run's result), that defaults change nothing, and every error with its location.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path
from typing import Any

import pytest

from swarmbt.bt.spec import DecoratorSpec, LeafSpec, TreeSpec, iter_leaves, iter_nodes
from swarmbt.errors import ScenarioError
from swarmbt.scenario.explain import ScenarioErrors
from swarmbt.scenario.library import describe_tree, library_names, parse_library_tree
from swarmbt.scenario.loader import LoadedScenario, load_scenario, load_scenario_text
from swarmbt.scenario.model import tree_key
from swarmbt.sim import run_seeds
from tests.shipped import ROOT, SCENARIOS

LIBRARY = ROOT / "swarmbt" / "trees"


def _load(text: str, *overrides: str, library_dir: Path | None = None) -> LoadedScenario:
    kwargs: dict[str, Any] = {} if library_dir is None else {"library_dir": library_dir}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_scenario_text(text, filename="s.yaml", base_dir=SCENARIOS, overrides=overrides, **kwargs)


def _error(text: str, *overrides: str, library_dir: Path | None = None) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        _load(text, *overrides, library_dir=library_dir)
    return info.value


def _leaf(spec: TreeSpec, name: str) -> LeafSpec:
    found = [leaf for leaf in iter_leaves(spec) if leaf.node.name == name]
    assert found, name
    return found[0]


def _param(spec: TreeSpec, node: str, name: str) -> Any:
    """Parameter ``name`` of the first ``node`` leaf of ``spec`` (pre-order)."""
    return getattr(_leaf(spec, node).params, name)


SWEEPER = """\
name: s
extends: include/paper.yaml
steps: 200
phases:
  initial: sweeper
  sweeper:
    tree: {TREE}
"""


def _sweeper(tree: str) -> str:
    return SWEEPER.replace("{TREE}", tree)


# -- the shipped library declares its constants ------------------------------------------------------


def test_library_trees_declare_the_paper_constants_with_their_shipped_values() -> None:
    sweep = describe_tree("sweep")["params"]
    assert {k: v["default"] for k, v in sweep.items()} == {
        "spring_a": 3.75, "spring_b": 0.25, "clock_c": 0.125, "clock_period_base": 1000.0,
        "clock_period_per_hop": 1000.0, "move_gain": 0.5, "nest_crowd": 1, "nest_leave_chance": 0.5,
        "stall_turns": 1.0, "relative_springs": True, "pullers_apart": True, "line_stalled": True,
        "nest_coin": True, "clock_waits_for_nest": True,
    }
    assert {k: v["default"] for k, v in describe_tree("beacon")["params"].items()} == {
        "beacon_crowd": 5, "beacon_leave_chance": 0.2, "nest_anchor": True, "food_anchor": True,
    }
    assert {k: v["default"] for k, v in describe_tree("walker")["params"].items()} == {
        "walker_join_min": 1, "walker_join_max": 2, "nest_beacon_chance": 0.2, "walker_join_rule": True,
        "nest_beacons": True, "food_anchor": True,
    }
    # a tree exposes its subtrees' parameters: sweeper declares none itself
    assert set(describe_tree("sweeper")["params"]) == set(sweep) | {
        "beacon_crowd", "beacon_leave_chance", "walker_join_min", "walker_join_max", "nest_beacon_chance",
        "nest_anchor", "food_anchor", "walker_join_rule", "nest_beacons",
    }


@pytest.mark.parametrize("name", library_names())
def test_every_declared_parameter_is_used_and_documented(name: str) -> None:
    text = (LIBRARY / f"{name}.yaml").read_text()
    parsed = parse_library_tree(name)
    own = [p for p in parsed.params.values() if p.tree == name]
    for param in own:
        assert re.search(rf"\${param.name}\b", text), f"{name}: {param.name} is declared but never used"
        assert param.description, f"{name}: {param.name} has no description"
    assert parsed.description


def test_defaults_fill_the_node_parameters_as_the_literal_values_did() -> None:
    spec = parse_library_tree("sweep").spec
    assert (_param(spec, "line_spring", "a"), _param(spec, "line_spring", "b")) == (3.75, 0.25)
    clock = _leaf(spec, "clock_force").params
    assert clock.model_dump(include={"c", "period_base", "period_per_hop"}) == {
        "c": 0.125, "period_base": 1000.0, "period_per_hop": 1000.0,
    }
    assert isinstance(_param(spec, "clock_force", "period_base"), float)
    # the parameters a tree sets are the ones it set before it had parameters, and its switch
    assert clock.model_fields_set == {"c", "period_base", "period_per_hop", "signal", "wait_for_nest"}


# -- setting parameters from a phase ------------------------------------------------------------------


def test_with_changes_the_node_parameter_and_the_tree_key() -> None:
    plain = _load(_sweeper("sweeper"))
    tuned = _load(_sweeper("{name: sweeper, with: {spring_a: 3, beacon_leave_chance: 0.5}}"))
    assert set(plain.trees) == {"sweeper"}
    key = "sweeper(beacon_leave_chance=0.5, spring_a=3.0)"
    assert set(tuned.trees) == {key}
    assert tuned.model.phases.phases["sweeper"].tree == key
    assert _param(plain.trees["sweeper"], "line_spring", "a") == 3.75
    assert _param(tuned.trees[key], "line_spring", "a") == 3.0
    assert _param(tuned.trees[key], "chance", "p") == 0.5
    assert plain.content_hash != tuned.content_hash


def test_with_changes_a_runs_result() -> None:
    text = (SCENARIOS / "gradient.yaml").read_text()
    plain = _load(text, "steps=150")
    eager = _load(text, "steps=150", "phases.gradient.tree.with.nest_beacon_chance=0.9")
    a = run_seeds(plain.model, plain.trees, [3], steps=150)[0]
    b = run_seeds(eager.model, eager.trees, [3], steps=150)[0]
    assert a.state_digest != b.state_digest


def test_defaults_set_explicitly_are_the_plain_tree_bit_for_bit() -> None:
    text = (SCENARIOS / "sweeper.yaml").read_text()
    plain = _load(text, "steps=120")
    explicit = _load(text, "steps=120", "phases.sweeper.tree.with={spring_a: 3.75, clock_period_base: 1000}")
    assert set(explicit.trees) == {"sweeper"}
    assert explicit.model.phases.phases["sweeper"].tree_ref == "sweeper"
    assert explicit.content_hash == plain.content_hash
    a = run_seeds(plain.model, plain.trees, [0], steps=120)[0]
    b = run_seeds(explicit.model, explicit.trees, [0], steps=120)[0]
    assert a.state_digest == b.state_digest


def test_an_integer_for_a_float_is_the_same_setting() -> None:
    a = _load(_sweeper("{name: sweeper, with: {spring_a: 3}}"))
    b = _load(_sweeper("{name: sweeper, with: {spring_a: 3.0}}"))
    assert set(a.trees) == set(b.trees) == {"sweeper(spring_a=3.0)"}
    assert a.content_hash == b.content_hash


def test_two_phases_may_run_one_tree_with_different_values() -> None:
    text = """\
name: s
extends: include/paper.yaml
signals: {give_up: {flood: {}}}
phases:
  initial: a
  a:
    tree: {name: sweep, with: {clock_c: 0.3}}
    switch: [{to: b, when: {flood: give_up}}]
  b:
    tree: sweep
"""
    loaded = _load(text)
    assert set(loaded.trees) == {"sweep(clock_c=0.3)", "sweep"}
    assert _param(loaded.trees["sweep(clock_c=0.3)"], "clock_force", "c") == 0.3
    assert _param(loaded.trees["sweep"], "clock_force", "c") == 0.125


def test_tree_key_is_sorted_and_plain_without_settings() -> None:
    assert tree_key("sweeper", {}) == "sweeper"
    assert tree_key("t", {"b": True, "a": 1.5, "c": "x"}) == 't(a=1.5, b=true, c="x")'


def test_shipped_scenarios_keep_their_tree_names() -> None:
    for name in ("adaptive", "gradient", "sweeper", "random_walk"):
        loaded = load_scenario(SCENARIOS / f"{name}.yaml")
        assert all("(" not in key for key in loaded.trees), loaded.trees


# -- declaring parameters in a tree of your own -------------------------------------------------------


INLINE = """\
name: s
swarm: {robots: 4, pullers: 1}
phases:
  initial: p
  p:
    tree: {TREE}
trees:
  outer:
    params:
      p: {type: float, default: 0.25, description: chance handed down}
      patience: {type: int, default: 7}
    root:
      sequence:
        - timeout: {steps: $patience, child: random_walk}
        - subtree: {name: inner, with: {q: $p}}
  inner:
    params:
      q: {type: float, default: 0.5}
    root:
      chance: $q
"""


def _inline(tree: str, trees: str = "") -> str:
    text = INLINE.replace("{TREE}", tree)
    return text + trees


def test_inline_trees_declare_parameters_and_pass_them_down() -> None:
    loaded = _load(_inline("outer"))
    spec = loaded.trees["outer"]
    assert _param(spec, "chance", "p") == 0.25  # inner's q <- outer's p
    timeouts = [n for _, n in iter_nodes(spec) if isinstance(n, DecoratorSpec) and n.kind == "timeout"]
    assert timeouts[0].params["steps"] == 7


def test_a_phase_value_reaches_the_subtree_through_the_reference() -> None:
    loaded = _load(_inline("{name: outer, with: {p: 0.75, patience: 3}}"))
    spec = loaded.trees["outer(p=0.75, patience=3)"]
    assert _param(spec, "chance", "p") == 0.75
    timeouts = [n for _, n in iter_nodes(spec) if isinstance(n, DecoratorSpec)]
    assert timeouts[0].params["steps"] == 3


def test_a_reference_value_holds_over_the_phase_value() -> None:
    # the phase sets inner's own q, but outer's reference sets q from $p: the reference wins
    loaded = _load(_inline("{name: outer, with: {q: 0.9}}"))
    assert _param(loaded.trees["outer(q=0.9)"], "chance", "p") == 0.25
    direct = _load(_inline("{name: inner, with: {q: 0.9}}"))
    assert _param(direct.trees["inner(q=0.9)"], "chance", "p") == 0.9


# -- errors: the phase's with: ---------------------------------------------------------------------------


def test_unknown_parameter_is_located_with_did_you_mean() -> None:
    err = _error(_sweeper("{name: sweeper, with: {spring_aa: 3}}"))
    assert str(err).startswith("s.yaml:7:45: phases.sweeper.tree.with.spring_aa: tree 'sweeper' has no parameter")
    assert err.hint == "spring_a"
    assert "its parameters: beacon_crowd," in err.message


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ('"3"', "parameter 'spring_a' of tree 'sweep' takes a number (float), not a string '3'"),
        ("true", "takes a number (float), not a boolean"),
        ("[1]", "expected true or false, a whole number, a number or text, got a list"),
    ],
)
def test_wrong_type_for_a_float_parameter(value: str, expected: str) -> None:
    err = _error(_sweeper(f"{{name: sweeper, with: {{spring_a: {value}}}}}"))
    assert str(err).startswith("s.yaml:7:")
    assert "phases.sweeper.tree.with.spring_a" in str(err)
    assert expected in str(err)


def test_wrong_type_for_an_int_parameter() -> None:
    err = _error(_sweeper("{name: sweeper, with: {beacon_crowd: 4.0}}"))
    assert "phases.sweeper.tree.with.beacon_crowd: parameter 'beacon_crowd' is a whole number: write 4" in str(err)
    err = _error(_sweeper("{name: sweeper, with: {beacon_crowd: 4.5}}"))
    assert "takes a whole number (int), not a number 4.5" in str(err)


def test_a_value_the_node_refuses_is_reported_where_it_was_set() -> None:
    text = _sweeper("\n      name: sweeper\n      with:\n        clock_c: -1")
    err = _error(text)
    assert str(err).startswith("s.yaml:10:18: phases.sweeper.tree.with.clock_c: parameter 'clock_c' of tree 'sweep'")
    assert "clock_force.c" in err.message  # where it is used
    assert "greater than or equal to 0" in err.message
    err = _error(_sweeper("{name: sweeper, with: {beacon_leave_chance: 1.5}}"))
    assert "phases.sweeper.tree.with.beacon_leave_chance" in str(err) and "node 'chance'" in str(err)


def test_unknown_tree_and_unknown_reference_keys() -> None:
    err = _error(_sweeper("{name: sweepr}"))
    assert str(err).startswith("s.yaml:7:18: phases.sweeper.tree.name: unknown tree 'sweepr'")
    assert err.hint == "sweeper"
    err = _error(_sweeper("{name: sweeper, wth: {spring_a: 3}}"))
    assert "phases.sweeper.tree.wth: unknown key 'wth'" in str(err)
    assert err.hint == "with"


def test_override_errors_name_the_override() -> None:
    text = (SCENARIOS / "sweeper.yaml").read_text()
    err = _error(text, "phases.sweeper.tree.with.springa=3")
    assert str(err).startswith("--set phases.sweeper.tree.with.springa=3: phases.sweeper.tree.with.springa:")
    assert err.hint == "spring_a"


# -- errors: signals and roles a library tree needs, at the user's phase ---------------------------------


ADAPTIVE = """\
name: s
extends: include/paper.yaml
signals:
  sweeping: {flood: {}}
  puller_gradient: {gradient: {source: puller, relay: all}}
phases:
  initial: sweeper
  sweeper:
    tree: adaptive_sweeper
"""


def test_undeclared_signal_of_a_library_tree_is_reported_at_the_phase() -> None:
    err = _error(ADAPTIVE)
    assert not isinstance(err, ScenarioErrors)
    assert str(err).startswith("s.yaml:9:11: phases.sweeper.tree: tree 'adaptive_sweeper' needs the flood 'give_up'")
    assert "declare it under signals:, e.g. give_up: {flood: {}}" in err.message
    assert "swarmbt/trees" not in str(err)


def test_every_missing_signal_and_role_is_reported_with_what_to_declare() -> None:
    text = """\
name: s
swarm: {roles: [walker, scout]}
signals:
  food_gradient: {flood: {}}
phases:
  initial: g
  g:
    tree: gradient
"""
    err = _error(text)
    assert isinstance(err, ScenarioErrors)
    lines = str(err).splitlines()
    assert len(lines) == 3
    assert all(line.startswith("s.yaml:8:11: phases.g.tree: tree 'gradient' needs") for line in lines)
    assert "needs 'food_gradient' to be a gradient" in lines[0] and "declares a flood" in lines[0]
    assert "needs the gradient 'nest_gradient'" in lines[1]
    assert "{gradient: {source: SOURCE}}" in lines[1] and "at_nest" in lines[1]
    assert "needs the role 'beacon'" in lines[2] and "roles: [walker, scout, beacon]" in lines[2]


def test_a_library_tree_used_from_an_inline_tree_is_reported_at_the_phase() -> None:
    text = ADAPTIVE.replace("tree: adaptive_sweeper", "tree: mine") + (
        "trees:\n  mine:\n    sequence: [{subtree: adaptive_sweeper}]\n"
    )
    err = _error(text)
    assert str(err).startswith("s.yaml:9:11: phases.sweeper.tree: tree 'mine' needs the flood 'give_up'")
    assert "its subtree 'adaptive_sweeper'" in err.message


def test_an_unknown_signal_in_your_own_tree_stays_at_your_line() -> None:
    text = ADAPTIVE.replace("tree: adaptive_sweeper", "tree: mine") + (
        "trees:\n  mine:\n    sequence: [{emit_flood: give_upp}]\n"
    )
    err = _error(text)
    assert str(err).startswith("s.yaml:12:29: trees.mine.sequence[0].emit_flood: unknown signal 'give_upp'")


# -- errors: declarations and references -----------------------------------------------------------------


def _library(tmp_path: Path, **files: str) -> Path:
    lib = tmp_path / "trees"
    lib.mkdir()
    for name, text in files.items():
        (lib / f"{name}.yaml").write_text(text)
    return lib


PHASE_T = "name: s\nswarm: {robots: 4, pullers: 1}\nphases:\n  initial: p\n  p:\n    tree: t\n"


@pytest.mark.parametrize(
    ("tree", "where", "message", "hint"),
    [
        ("params:\n  x: {type: flaot, default: 1}\nroot: random_walk\n", "2:13", "unknown parameter type 'flaot'",
         "float"),
        ("params:\n  x: {type: int, default: 0.5}\nroot: random_walk\n", "2:27",
         "parameter 'x' of tree 't' takes a whole number (int); its default is a number 0.5", None),
        ("params:\n  x: {type: int, defualt: 1}\nroot: random_walk\n", "2:27",
         "a parameter declaration has the keys type, default, description, not 'defualt'", "default"),
        ("params:\n  x: {type: int}\nroot: random_walk\n", "2:3", "parameter 'x' needs 'default'", None),
        ("params:\n  x: {type: int, default: 1}\nsequence: [random_walk]\n", "3:1",
         "not 'sequence'; its nodes go under 'root:'", None),
        ("description: a tree\n", "1:1", "a tree with a description or params puts its nodes under 'root:'", None),
        ("params:\n  x: {type: int, default: 1}\nroot: random_walk\nlabel: t\n", "4:8",
         "a tree that declares parameters has the keys description, params, root, not 'label'", None),
        ("params:\n  chance_p: {type: float, default: 0.1}\nroot: {chance: $chanse_p}\n", "3:16",
         "$chanse_p names no parameter of tree 't' (its parameters: chance_p)", "chance_p"),
        ("root: {chance: $ p}\n", "1:16", "'$ p' is not a parameter reference", None),
        ("params:\n  '2x': {type: int, default: 1}\nroot: random_walk\n", "2:3",
         "parameter names are letters, digits and '_'", None),
    ],
)
def test_declaration_errors_are_located_in_the_tree_file(
    tmp_path: Path, tree: str, where: str, message: str, hint: str | None
) -> None:
    lib = _library(tmp_path, t=tree)
    err = _error(PHASE_T, library_dir=lib)
    assert str(err).startswith(f"{lib / 't.yaml'}:{where}: "), str(err)
    assert message in err.message
    assert err.hint == hint


def test_one_name_declared_unlike_in_two_subtrees_is_an_error(tmp_path: Path) -> None:
    lib = _library(
        tmp_path,
        t="root:\n  sequence: [{subtree: a}, {subtree: b}]\n",
        a="params:\n  p: {type: float, default: 0.1}\nroot: {chance: $p}\n",
        b="params:\n  p: {type: float, default: 0.2}\nroot: {chance: $p}\n",
    )
    err = _error(PHASE_T, library_dir=lib)
    assert str(err).startswith(f"{lib / 'b.yaml'}:2:3: trees.b.params.p: parameter 'p' is declared by tree 'a'")
    # declared alike, one value reaches both
    (lib / "b.yaml").write_text("params:\n  p: {type: float, default: 0.1}\nroot: {chance: $p}\n")
    loaded = _load(PHASE_T.replace("tree: t", "tree: {name: t, with: {p: 0.6}}"), library_dir=lib)
    assert [leaf.params.model_dump()["p"] for leaf in iter_leaves(loaded.trees["t(p=0.6)"])] == [0.6, 0.6]


def test_subtree_reference_errors(tmp_path: Path) -> None:
    lib = _library(
        tmp_path,
        t="root:\n  subtree: {name: a, with: {q: 0.3}}\n",
        a="params:\n  p: {type: float, default: 0.1}\nroot: {chance: $p}\n",
    )
    err = _error(PHASE_T, library_dir=lib)
    assert str(err).startswith(f"{lib / 't.yaml'}:2:32: trees.t.root.subtree.with.q: tree 'a' has no parameter 'q'")
    (lib / "t.yaml").write_text("root:\n  subtree: {nam: a}\n")
    err = _error(PHASE_T, library_dir=lib)
    assert "a subtree reference has the keys name and with, not 'nam'" in err.message
    assert err.hint == "name"


# -- sweeps and the JSON Schema -------------------------------------------------------------------------


def test_a_sweep_grid_sets_a_tree_parameter_of_a_plainly_named_tree(tmp_path: Path) -> None:
    from swarmbt.experiments.sweepfile import load_sweep

    (tmp_path / "include").mkdir()
    (tmp_path / "include" / "paper.yaml").write_text((SCENARIOS / "include" / "paper.yaml").read_text())
    (tmp_path / "sweeper.yaml").write_text((SCENARIOS / "sweeper.yaml").read_text())
    path = tmp_path / "sweep.yaml"
    path.write_text(
        "name: springs\nscenarios: [sweeper.yaml]\nseeds: 1\nsteps: 10\n"
        "grid:\n  phases.sweeper.tree.with.spring_a: [2.0, 3.75, 3]\n"
    )
    sweep = load_sweep(path)
    assert [sorted(c.loaded.trees) for c in sweep.cells] == [
        ["sweeper(spring_a=2.0)"], ["sweeper"], ["sweeper(spring_a=3.0)"],
    ]
    values = [_param(next(iter(c.loaded.trees.values())), "line_spring", "a") for c in sweep.cells]
    assert values == [2.0, 3.75, 3.0]


def test_the_json_schema_knows_the_long_tree_form() -> None:
    jsonschema = pytest.importorskip("jsonschema")
    from swarmbt.scenario.model import json_schema

    validator = jsonschema.Draft202012Validator(json_schema())
    data = _load(_sweeper("{name: sweeper, with: {spring_a: 3}}")).data
    assert validator.is_valid(data)
    data["phases"]["sweeper"]["tree"] = {"name": "sweeper", "with": {"spring_a": [3]}}
    assert not validator.is_valid(data)
    data["phases"]["sweeper"]["tree"] = {"name": "sweeper", "wiht": {}}
    assert not validator.is_valid(data)
