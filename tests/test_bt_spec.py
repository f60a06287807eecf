"""Tree YAML -> TreeSpec: every syntax form, and every error with its key path and did-you-mean."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import yaml
from pydantic import Field

from swarmbt.bt.context import IndexArray, TickContext
from swarmbt.bt.display import render_tree
from swarmbt.bt.node import Node, NodeParams, WorldInfo
from swarmbt.bt.scripted import IsolatedRegistry, Scripted, ScriptedSilent
from swarmbt.bt.spec import (
    CompositeSpec,
    DecoratorSpec,
    KeyPath,
    LeafSpec,
    TreeSpec,
    iter_leaves,
    iter_nodes,
    parse_tree,
)
from swarmbt.errors import ScenarioError, did_you_mean

WORLD = WorldInfo(signals={"nest_gradient": "gradient", "give_up": "flood"}, roles=("walker", "beacon"),
                  robots=20, pullers=2)
BASE: KeyPath = ("trees", "t")


class _Leaf(Node):
    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return np.ones(len(idx), dtype=np.int8)


class HearsRole(_Leaf):
    """Hears at least ``at_least`` robots of ``role``."""

    name = "hears_role"
    kind = "condition"
    primary = "role"

    class Params(NodeParams):
        role: str
        at_least: int = Field(default=1, ge=1)

    params: Params

    def setup(self, world: WorldInfo) -> None:
        if self.params.role not in world.roles:
            raise ScenarioError(
                f"unknown role '{self.params.role}'",
                ("role",),
                hint=did_you_mean(self.params.role, world.roles),
            )


class FollowGradient(_Leaf):
    name = "follow_gradient"
    primary = "signal"

    class Params(NodeParams):
        signal: str
        gain: float = 1.0
        offsets: tuple[float, ...] = ()

    params: Params

    def setup(self, world: WorldInfo) -> None:
        if self.params.signal not in world.signals:
            raise ScenarioError(f"unknown signal '{self.params.signal}'", ("signal",))


class Wander(_Leaf):
    name = "wander"


class NeedsThing(_Leaf):
    name = "needs_thing"

    class Params(NodeParams):
        thing: int


REGISTRY = IsolatedRegistry()
for _cls in (HearsRole, FollowGradient, Wander, NeedsThing, Scripted, ScriptedSilent):
    REGISTRY.register(_cls)


def _library(trees: dict[str, Any]) -> Any:
    def resolve(name: str, path: KeyPath) -> tuple[Any, KeyPath]:
        if name not in trees:
            raise ScenarioError(f"no tree named '{name}'", path, hint=did_you_mean(name, trees))
        return trees[name], ("library", name)

    return resolve


def parse(text: str | Any, trees: dict[str, Any] | None = None) -> TreeSpec:
    data = yaml.safe_load(text) if isinstance(text, str) else text
    return parse_tree(data, BASE, resolve=_library(trees or {}), world=WORLD, registry=REGISTRY)


def error(text: str | Any, trees: dict[str, Any] | None = None) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        parse(text, trees)
    return info.value


# -- leaves ----------------------------------------------------------------------------------------


def test_bare_string_leaf() -> None:
    spec = parse("wander")
    assert isinstance(spec, LeafSpec)
    assert spec.node is Wander
    assert spec.label == ""
    assert spec.path == BASE


def test_leaf_with_parameter_mapping() -> None:
    spec = parse("{hears_role: {role: beacon, at_least: 5}}")
    assert isinstance(spec, LeafSpec) and spec.node is HearsRole
    assert spec.params == HearsRole.Params(role="beacon", at_least=5)


def test_primary_shorthand_and_null_value() -> None:
    spec = parse("{hears_role: beacon}")
    assert isinstance(spec, LeafSpec)
    assert spec.params == HearsRole.Params(role="beacon")
    null = parse("{wander: null}")
    assert isinstance(null, LeafSpec) and null.node is Wander


def test_list_parameters_become_tuples() -> None:
    spec = parse("{follow_gradient: {signal: nest_gradient, offsets: [0.5, 1]}}")
    assert isinstance(spec, LeafSpec)
    assert spec.params.offsets == (0.5, 1.0)  # type: ignore[attr-defined]


def test_import_path_leaf() -> None:
    spec = parse("{'swarmbt.bt.scripted:Scripted': {script: SF}}")
    assert isinstance(spec, LeafSpec) and spec.node is Scripted
    assert spec.params.script == "SF"  # type: ignore[attr-defined]


def test_labels_on_every_kind() -> None:
    spec = parse(
        """
        label: root
        selector:
          - {hears_role: beacon, label: near a beacon}
          - {inverter: wander, label: not wandering}
        """
    )
    assert isinstance(spec, CompositeSpec)
    assert spec.label == "root"
    assert [c.label for c in spec.children] == ["near a beacon", "not wandering"]


# -- composites and decorators ---------------------------------------------------------------------


def test_sequence_and_selector_forms() -> None:
    short = parse("{sequence: [wander, {hears_role: beacon}]}")
    assert isinstance(short, CompositeSpec)
    assert short.kind == "sequence" and not short.memory and len(short.children) == 2
    assert short.children[1].path == (*BASE, "sequence", 1)
    long = parse("{selector: {memory: true, children: [wander]}}")
    assert isinstance(long, CompositeSpec)
    assert long.kind == "selector" and long.memory
    assert long.children[0].path == (*BASE, "selector", "children", 0)


def test_parallel_forms() -> None:
    default = parse("{parallel: {children: [wander, wander]}}")
    assert isinstance(default, CompositeSpec)
    assert (default.policy, default.synchronise, default.selected) == ("success_on_all", True, ())
    one = parse("{parallel: {policy: success_on_one, children: [wander, wander]}}")
    assert isinstance(one, CompositeSpec)
    assert (one.policy, one.synchronise) == ("success_on_one", False)
    picked = parse(
        "{parallel: {policy: success_on_selected, synchronise: false, selected: [1],"
        " children: [wander, wander]}}"
    )
    assert isinstance(picked, CompositeSpec)
    assert (picked.policy, picked.synchronise, picked.selected) == ("success_on_selected", False, (1,))
    listed = parse("{parallel: [wander]}")
    assert isinstance(listed, CompositeSpec) and listed.policy == "success_on_all"


@pytest.mark.parametrize(
    "kind",
    ["inverter", "success_is_failure", "failure_is_success", "failure_is_running", "running_is_failure",
     "running_is_success", "success_is_running"],
)
def test_simple_decorators(kind: str) -> None:
    spec = parse({kind: "wander"})
    assert isinstance(spec, DecoratorSpec)
    assert spec.kind == kind and dict(spec.params) == {}
    assert spec.child.path == (*BASE, kind)


def test_parameterised_decorators() -> None:
    oneshot = parse("{oneshot: {child: wander}}")
    assert isinstance(oneshot, DecoratorSpec) and dict(oneshot.params) == {"policy": "on_success"}
    completion = parse("{oneshot: {policy: on_completion, child: wander}}")
    assert isinstance(completion, DecoratorSpec) and completion.params["policy"] == "on_completion"
    repeat = parse("{repeat: {times: 3, child: wander}}")
    assert isinstance(repeat, DecoratorSpec) and dict(repeat.params) == {"times": 3}
    retry = parse("{retry: {times: 2, child: wander}}")
    assert isinstance(retry, DecoratorSpec) and dict(retry.params) == {"times": 2}
    timeout = parse("{timeout: {steps: 30, child: wander}}")
    assert isinstance(timeout, DecoratorSpec) and dict(timeout.params) == {"steps": 30}
    assert timeout.child.path == (*BASE, "timeout", "child")


def test_eternal_guard_condition_is_a_subtree() -> None:
    spec = parse("{eternal_guard: {condition: {sequence: [{hears_role: beacon}, wander]}, child: wander}}")
    assert isinstance(spec, DecoratorSpec) and spec.kind == "eternal_guard"
    assert isinstance(spec.condition, CompositeSpec)
    assert spec.condition.path == (*BASE, "eternal_guard", "condition")
    # The condition comes first in positions and pre-order: it ticks before the child.
    assert [pos for pos, _ in iter_nodes(spec)] == ["", "0", "0.0", "0.1", "1"]
    assert [leaf.node for leaf in iter_leaves(spec)] == [HearsRole, Wander, Wander]


# -- subtrees --------------------------------------------------------------------------------------


def test_subtrees_resolve_with_their_own_key_paths_and_labels() -> None:
    trees = {
        "explore": {"selector": ["wander", {"subtree": "home"}]},
        "home": {"follow_gradient": "nest_gradient"},
    }
    spec = parse("{sequence: [{subtree: explore, label: exploring}, {subtree: home}]}", trees)
    assert isinstance(spec, CompositeSpec)
    explore, home = spec.children
    assert isinstance(explore, CompositeSpec) and explore.label == "exploring"
    assert explore.path == ("library", "explore")
    assert explore.children[1].path == ("library", "home")
    assert isinstance(home, LeafSpec) and home.node is FollowGradient


def test_subtree_cycle_names_the_chain() -> None:
    trees = {"a": {"sequence": ["wander", {"subtree": "b"}]}, "b": {"inverter": {"subtree": "a"}}}
    err = error("{subtree: a}", trees)
    assert "subtree cycle: a -> b -> a" in err.message
    assert err.path == ("library", "b", "inverter", "subtree")


def test_unknown_subtree_error_comes_from_the_resolver() -> None:
    err = error("{subtree: explor}", {"explore": "wander"})
    assert err.path == (*BASE, "subtree")
    assert err.hint == "explore"


# -- errors ----------------------------------------------------------------------------------------


def test_unknown_node_suggests_node_names_and_keywords() -> None:
    err = error("{sequence: [wander, wandr]}")
    assert err.path == (*BASE, "sequence", 1)
    assert err.hint == "wander"
    err = error("{sequnce: [wander]}")
    assert err.path == (*BASE, "sequnce")
    assert err.hint == "sequence"
    assert "did you mean 'sequence'" in str(err)


def test_unknown_parameter() -> None:
    err = error("{hears_role: {role: beacon, at_lest: 2}}")
    assert err.path == (*BASE, "hears_role", "at_lest")
    assert err.hint == "at_least"
    assert "has no parameter 'at_lest'" in err.message


def test_missing_parameter() -> None:
    err = error("{needs_thing: {}}")
    assert err.path == (*BASE, "needs_thing")
    assert "needs parameter 'thing'" in err.message
    bare = error("{selector: [needs_thing]}")
    assert bare.path == (*BASE, "selector", 0)


def test_wrong_parameter_types() -> None:
    err = error("{hears_role: {role: beacon, at_least: '3'}}")
    assert err.path == (*BASE, "hears_role", "at_least")
    assert "valid integer" in err.message
    err = error("{hears_role: {role: beacon, at_least: 0}}")
    assert err.path == (*BASE, "hears_role", "at_least")
    shorthand = error("{hears_role: 3}")
    assert shorthand.path == (*BASE, "hears_role")
    nested = error("{follow_gradient: {signal: nest_gradient, offsets: [1, x]}}")
    assert nested.path == (*BASE, "follow_gradient", "offsets", 1)


def test_scalar_for_a_node_without_primary() -> None:
    err = error("{needs_thing: 3}")
    assert err.path == (*BASE, "needs_thing")
    assert "no primary parameter" in err.message and "thing" in err.message


def test_setup_errors_are_anchored_at_the_parameter() -> None:
    err = error("{sequence: [{hears_role: {role: walkr}}]}")
    assert err.path == (*BASE, "sequence", 0, "hears_role", "role")
    assert err.hint == "walker"
    short = error("{hears_role: walkr}")
    assert short.path == (*BASE, "hears_role")
    signal = error("{follow_gradient: food_gradient}")
    assert signal.path == (*BASE, "follow_gradient")
    assert "unknown signal" in signal.message


def test_parallel_errors() -> None:
    err = error("{parallel: {policy: success_on_al, children: [wander]}}")
    assert err.path == (*BASE, "parallel", "policy") and err.hint == "success_on_all"
    err = error("{parallel: {policy: success_on_selected, selected: [0, 2], children: [wander, wander]}}")
    assert err.path == (*BASE, "parallel", "selected", 1)
    assert "out of range" in err.message
    err = error("{parallel: {policy: success_on_selected, children: [wander]}}")
    assert err.path == (*BASE, "parallel") and "needs 'selected'" in err.message
    err = error("{parallel: {selected: [0], children: [wander]}}")
    assert err.path == (*BASE, "parallel", "selected")
    err = error("{parallel: {policy: success_on_selected, selected: [0, 0], children: [wander]}}")
    assert err.path == (*BASE, "parallel", "selected", 1) and "twice" in err.message
    err = error("{parallel: {policy: success_on_one, synchronise: true, children: [wander]}}")
    assert err.path == (*BASE, "parallel", "synchronise")


def test_counts_must_be_whole_and_positive() -> None:
    assert error("{repeat: {times: 0, child: wander}}").path == (*BASE, "repeat", "times")
    assert error("{retry: {times: 2.0, child: wander}}").path == (*BASE, "retry", "times")
    assert error("{timeout: {steps: '3', child: wander}}").path == (*BASE, "timeout", "steps")
    assert error("{timeout: {steps: true, child: wander}}").path == (*BASE, "timeout", "steps")


def test_structure_errors() -> None:
    assert error("{sequence: []}").path == (*BASE, "sequence")
    assert error("{selector: {children: []}}").path == (*BASE, "selector", "children")
    both = error("{sequence: [wander], selector: [wander]}")
    assert both.path == (*BASE, "selector") and "exactly one type key" in both.message
    assert error("{sequence: {memory: 'yes', children: [wander]}}").path == (*BASE, "sequence", "memory")
    typo = error("{sequence: {memroy: true, children: [wander]}}")
    assert typo.path == (*BASE, "sequence", "memroy") and typo.hint == "memory"
    assert "needs 'child'" in error("{oneshot: {policy: on_success}}").message
    assert error("{oneshot: {policy: once, child: wander}}").path == (*BASE, "oneshot", "policy")
    assert error("{eternal_guard: wander}").path == (*BASE, "eternal_guard")
    assert error("{label: 3, sequence: [wander]}").path == (*BASE, "label")
    assert "besides 'label'" in error("{label: x}").message
    assert "not a number" in error(3).message
    assert error([]).path == BASE
    assert "needs children" in error("sequence").message
    assert "decorates a child" in error("inverter").message
    assert error("{sequence: wander}").path == (*BASE, "sequence")


def test_bad_import_path() -> None:
    err = error("{'no_such_module_xyz:Thing': {}}")
    assert err.path == (*BASE, "no_such_module_xyz:Thing")
    assert "cannot import" in err.message


# -- display ---------------------------------------------------------------------------------------


def test_render_tree_shows_py_trees_structure_names_and_parameters() -> None:
    spec = parse(
        """
        selector:
          - sequence: {memory: true, children: [{hears_role: {role: beacon, at_least: 5}}, wander]}
          - eternal_guard:
              condition: {hears_role: beacon, label: near a beacon}
              child: {timeout: {steps: 30, child: wander}}
          - parallel: {policy: success_on_one, children: [wander, {inverter: wander}]}
        """
    )
    text = render_tree(spec, title="phase gradient", unicode=False)
    lines = text.splitlines()
    assert lines[0] == "phase gradient"
    assert lines[1] == "[o] selector"
    assert "    {-} sequence" in lines
    assert "        --> hears_role(role=beacon, at_least=5)" in lines
    assert "    -^- eternal_guard" in lines
    assert "        --> condition: near a beacon" in lines
    assert "        -^- timeout(steps=30)" in lines
    assert "    /_/ parallel(success_on_one)" in lines
    assert "            --> wander" in lines


def test_specs_are_frozen_hashable_and_compare_by_value() -> None:
    text = "{selector: [{repeat: {times: 2, child: wander}}, {hears_role: beacon}]}"
    a, b = parse(text), parse(text)
    assert a == b and hash(a) == hash(b)
    assert a != parse("{selector: [{repeat: {times: 3, child: wander}}, {hears_role: beacon}]}")
    with pytest.raises(AttributeError):
        a.label = "x"  # type: ignore[misc]
