"""Typed references (``swarmbt.nodes``: RoleRef, PhaseRef, SignalRef, GradientRef, FloodRef) are
checked centrally when a tree loads: the same messages and did-you-mean for every node, each wrong
reference of a file reported in one pass, and a user's node needs no ``setup`` to get them."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pydantic import Field

from swarmbt.bt.refs import reference_errors
from swarmbt.bt.scripted import IsolatedRegistry
from swarmbt.bt.spec import parse_named_tree, parse_tree
from swarmbt.errors import ScenarioError
from swarmbt.nodes import (
    GradientRef,
    IndexArray,
    Node,
    NodeParams,
    RoleRef,
    TickContext,
    WorldInfo,
    verdict,
)
from swarmbt.scenario.explain import ScenarioErrors
from swarmbt.scenario.loader import load_scenario
from swarmbt.testing import node_params
from tests.shipped import SCENARIOS

WORLD = WorldInfo(
    signals={"nest_gradient": "gradient", "food_gradient": "gradient", "give_up": "flood"},
    roles=("walker", "beacon"),
    robots=4,
    pullers=0,
    phases=("gradient", "sweeper"),
)
TREE = ("trees", "t")


def _no_subtrees(name: str, path: Any) -> Any:
    raise AssertionError(f"no subtree expected: {name}")


def _error(data: Any) -> ScenarioError:
    with pytest.raises(ScenarioError) as err:
        parse_tree(data, TREE, resolve=_no_subtrees, world=WORLD)
    return err.value


@pytest.mark.parametrize(
    ("node", "expected"),
    [
        (
            {"role_is": "becon"},
            "trees.t.role_is: unknown role 'becon' (roles: walker, beacon) (did you mean 'beacon'?)",
        ),
        (
            {"spring_force": {"roles": ["walker", "walkr"]}},
            "trees.t.spring_force.roles[1]: unknown role 'walkr' (roles: walker, beacon) (did you mean 'walker'?)",
        ),
        (
            {"phase_is": "sweep"},
            "trees.t.phase_is: unknown phase 'sweep' (phases: gradient, sweeper) (did you mean 'sweeper'?)",
        ),
        (
            {"follow_gradient": "nest_gradiant"},
            "trees.t.follow_gradient: unknown signal 'nest_gradiant' (declared signals: food_gradient, give_up, "
            "nest_gradient) (did you mean 'nest_gradient'?)",
        ),
        (
            {"signal_nonzero": "give_op"},
            "trees.t.signal_nonzero: unknown signal 'give_op' (declared signals: food_gradient, give_up, "
            "nest_gradient) (did you mean 'give_up'?)",
        ),
        (
            {"emit_flood": "nest_gradient"},
            "trees.t.emit_flood: signal 'nest_gradient' is a gradient; this node needs a flood "
            "(declared flood signals: give_up)",
        ),
        (
            {"move_along_force": {"nest_signal": "give_up"}},
            "trees.t.move_along_force.nest_signal: signal 'give_up' is a flood; this node needs a gradient "
            "(declared gradient signals: food_gradient, nest_gradient)",
        ),
    ],
    ids=["role", "role in a list", "phase", "gradient", "any signal", "flood of another kind", "optional gradient"],
)
def test_each_kind_of_reference_has_its_message_and_did_you_mean(node: dict[str, Any], expected: str) -> None:
    assert str(_error(node)) == expected


def test_every_wrong_reference_of_one_node_is_reported_before_its_own_checks() -> None:
    err = _error({"hears_role": {"role": "becon", "at_least": 3, "at_most": 1}})
    assert [e.to_json()["path"] for e in getattr(err, "errors", [err])] == ["trees.t.hears_role.role"]
    both = _error({"spring_force": {"roles": ["becon", "walkr"]}})
    assert isinstance(both, ScenarioErrors)
    assert [e.hint for e in both.errors] == ["beacon", "walker"]
    # references right, the node's own check still runs
    assert "at_most (1) is below at_least (3)" in str(_error({"hears_role": {"role": "beacon", "at_least": 3,
                                                                           "at_most": 1}}))


THREE_WRONG = """name: three
extends: PAPER
phases:
  initial: search
  search: {tree: mine}
trees:
  mine:
    sequence:
      - role_is: becon
      - phase_is: serch
      - selector:
          - follow_gradient: {signal: food_gradiant}
          - random_walk
"""


def test_a_file_with_three_wrong_references_is_reported_in_one_pass(tmp_path: Path) -> None:
    path = tmp_path / "three.yaml"
    path.write_text(THREE_WRONG.replace("PAPER", str((SCENARIOS / "include" / "paper.yaml").resolve())),
                    encoding="utf-8")
    with pytest.raises(ScenarioErrors) as err:
        load_scenario(path)
    found = {e.to_json()["path"]: (e.location.line, e.location.column, e.hint) for e in err.value.errors}
    assert found == {
        "trees.mine.sequence[0].role_is": (9, 18, "beacon"),
        "trees.mine.sequence[1].phase_is": (10, 19, "search"),
        "trees.mine.sequence[2].selector[0].follow_gradient.signal": (12, 39, "food_gradient"),
    }
    assert all(e.location.file == str(path) for e in err.value.errors)


class FollowOrFlee(Node):
    """SUCCESS while the robot's own value of ``signal`` is non-zero (a user's node, not registered).

    Its references are typed and it has no ``setup``: the loader checks them.
    """

    name = "follow_or_flee"
    kind = "condition"
    primary = "signal"

    class Params(NodeParams):
        signal: GradientRef = Field(description="a gradient declared under signals:")
        avoid: list[RoleRef] = Field(default=[], description="roles to keep away from")

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return verdict(ctx.bb[self.params.signal][idx] != 0)


def test_a_user_node_with_typed_references_gets_the_central_check() -> None:
    registry = IsolatedRegistry()
    registry.register(FollowOrFlee)
    with pytest.raises(ScenarioErrors) as err:
        parse_tree({"follow_or_flee": {"signal": "give_up", "avoid": ["becon"]}}, TREE, resolve=_no_subtrees,
                   world=WORLD, registry=registry)
    assert [str(e) for e in err.value.errors] == [
        "trees.t.follow_or_flee.signal: signal 'give_up' is a flood; this node needs a gradient "
        "(declared gradient signals: food_gradient, nest_gradient)",
        "trees.t.follow_or_flee.avoid[0]: unknown role 'becon' (roles: walker, beacon) (did you mean 'beacon'?)",
    ]
    # the testing helpers check a ready-made Params the same way
    with pytest.raises(ScenarioError, match="unknown signal 'nest'"):
        node_params(FollowOrFlee, FollowOrFlee.Params(signal="nest"), world=WORLD)
    ok = FollowOrFlee.Params(signal="nest_gradient", avoid=["beacon"])
    assert reference_errors(ok, WORLD) == []


def test_references_are_marked_in_the_schema_and_the_description() -> None:
    schema = FollowOrFlee.Params.model_json_schema()
    assert schema["properties"]["signal"]["x-swarmbt-ref"] == "signal:gradient"
    assert schema["properties"]["avoid"]["items"]["x-swarmbt-ref"] == "role"
    params = {p["name"]: p for p in FollowOrFlee.describe()["params"]}
    assert params["signal"]["x-swarmbt-ref"] == "signal:gradient"
    assert params["signal"]["type"] == "str"
    assert params["avoid"]["type"] == "list[str]"


def test_a_tree_parameter_that_fills_a_reference_says_what_it_names() -> None:
    tree = {
        "params": {
            "home": {"type": "str", "default": "nest_gradient", "description": "gradient to follow"},
            "crowd": {"type": "str", "default": "beacon"},
            "at_least": {"type": "int", "default": 2},
        },
        "root": {
            "sequence": [{"follow_gradient": "$home"}, {"hears_role": {"role": "$crowd", "at_least": "$at_least"}}]
        },
    }
    parsed = parse_named_tree("t", tree, TREE, resolve=_no_subtrees, world=None)
    described = {name: p.describe() for name, p in parsed.params.items()}
    assert described["home"]["x-swarmbt-ref"] == "signal:gradient"
    assert described["crowd"]["x-swarmbt-ref"] == "role"
    assert "x-swarmbt-ref" not in described["at_least"]
    json.dumps(described)  # as swarmbt trees --json prints it
