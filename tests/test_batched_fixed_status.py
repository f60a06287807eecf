"""A leaf with a fixed status (``enabled``), and a subtree such leaves decide, are not ticked by the
batched executor, which writes their statuses instead: the statuses, the tree's result and the leaves
that run are those of the py_trees executor, which ticks them."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from swarmbt.bt import status as st
from swarmbt.bt.context import IndexArray, TickContext
from swarmbt.bt.node import Node, NodeParams, WorldInfo
from swarmbt.bt.runner import EXECUTORS, NodeStatusError, build_runner
from swarmbt.bt.scripted import scripted_registry
from swarmbt.bt.spec import parse_tree
from tests.bt_doubles import blank_context, no_subtrees

WORLD = WorldInfo(signals={}, roles=("walker", "beacon"), robots=3, pullers=0)


class Fixed(Node):
    """Test double: ``code`` for every row; counts the calls of ``update``."""

    name = "fixed"
    kind = "condition"
    primary = "code"
    calls = 0

    class Params(NodeParams):
        code: int = 1

    params: Params

    def fixed_status(self) -> int:
        return self.params.code

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        Fixed.calls += 1
        return st.constant(np.int8(self.params.code), len(idx))


def _runner(kind: str, text: str) -> object:
    reg = scripted_registry()
    reg.register(Fixed)
    spec = parse_tree(yaml.safe_load(text), ("trees", "t"), resolve=no_subtrees, world=WORLD, registry=reg)
    return build_runner(kind, spec, rows=3, tree_name="t", world=WORLD)  # type: ignore[arg-type]


TREE = "{selector: [{sequence: [{fixed: 2}, {scripted: S}]}, {inverter: {fixed: 1}}, {fixed: 3}]}"


@pytest.mark.parametrize("kind", EXECUTORS)
def test_fixed_leaves_give_the_same_statuses(kind: str) -> None:
    Fixed.calls = 0
    runner = _runner(kind, TREE)
    out = runner.tick(blank_context(0, n=3), np.array([0, 2]))  # type: ignore[attr-defined]
    assert out.tolist() == [st.RUNNING] * 2 and out.flags.writeable
    statuses = [s.tolist() for s in runner.node_statuses()]  # type: ignore[attr-defined]
    assert statuses == [[3, 0, 3], [2, 0, 2], [2, 0, 2], [0, 0, 0], [2, 0, 2], [1, 0, 1], [3, 0, 3]]
    assert (Fixed.calls == 0) == (kind == "batched")


def test_a_fixed_leaf_as_the_root_returns_a_writable_array() -> None:
    out = _runner("batched", "{fixed: 1}").tick(blank_context(0, n=3), np.arange(3))  # type: ignore[attr-defined]
    out[0] = st.FAILURE
    assert out.tolist() == [2, 1, 1]


def test_a_fixed_status_that_is_no_status_is_refused() -> None:
    with pytest.raises(NodeStatusError, match="fixed status 0"):
        _runner("batched", "{fixed: 0}")


FOLDED = [
    "{sequence: [{fixed: 1}, {inverter: {fixed: 1}}, {scripted: S}]}",
    "{selector: [{fixed: 2}, {failure_is_success: {fixed: 2}}, {scripted: R}]}",
    "{sequence: [{selector: [{inverter: {fixed: 1}}, {fixed: 1}]},"
    " {sequence: {memory: true, children: [{fixed: 1}]}}]}",
    "{selector: [{fixed: 2}, {scripted: FS}, {fixed: 1}]}",
    "{sequence: [{running_is_failure: {fixed: 3}}, {scripted: S}]}",
]


@pytest.mark.parametrize("tree", FOLDED)
def test_folded_subtrees_match_py_trees(tree: str) -> None:
    # decided subtrees are written without being ticked; the leaves they cut off never run
    seen = []
    for kind in EXECUTORS:
        runner = _runner(kind, tree)
        ticks = [runner.tick(blank_context(t, n=3), rows).tolist()  # type: ignore[attr-defined]
                 for t, rows in enumerate([np.arange(3), np.array([1]), np.array([0, 2])])]
        leaves = runner.leaf_nodes()  # type: ignore[attr-defined]
        updates = {pos: len(leaf.updates) for pos, leaf in leaves.items() if hasattr(leaf, "updates")}
        seen.append((ticks, [s.tolist() for s in runner.node_statuses()], updates))  # type: ignore[attr-defined]
    assert seen[0] == seen[1]
