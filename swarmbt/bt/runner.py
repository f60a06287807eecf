"""The executor interface, and what both executors share: one leaf instance per place in the tree.

Two executors tick the same :data:`~swarmbt.bt.spec.TreeSpec`:

* ``batched`` (:mod:`swarmbt.bt.batched`, the default) ticks every robot in one pass over a flat,
  precompiled tree, emulating py_trees' control flow per robot with index masks;
* ``py_trees`` (:mod:`swarmbt.bt.pytrees_exec`) gives each robot its own real py_trees tree and is
  the oracle the batched executor is tested against.

Both instantiate the leaves the same way -- one :class:`~swarmbt.bt.node.Node` per place in the
tree, shared by all robots, with a random stream named after the tree and that place -- so that a
node draws the same numbers whichever executor calls it.
"""

from __future__ import annotations

from typing import Literal, Protocol

import numpy as np

from swarmbt import rng
from swarmbt.bt.context import IndexArray, KeySpec, TickContext
from swarmbt.bt.node import Node, WorldInfo
from swarmbt.bt.spec import LeafSpec, TreeSpec, iter_nodes
from swarmbt.errors import RegistryError, ScenarioError, SwarmBTError, did_you_mean

ExecutorKind = Literal["batched", "py_trees"]
EXECUTORS: tuple[str, ...] = ("batched", "py_trees")


class NodeStatusError(SwarmBTError):
    """A behaviour node's ``update`` returned something other than SUCCESS, FAILURE or RUNNING."""


class TreeRunner(Protocol):
    """One tree, ticked for a fixed number of robot rows."""

    def tick(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        """Tick the tree once for robots ``idx`` (sorted ascending); the root's int8 status per row."""
        ...

    def halt(self, ctx: TickContext, idx: IndexArray) -> None:
        """Stop the tree (``root.stop(INVALID)``) for robots ``idx`` whose root is not INVALID.

        Called when robots leave the phase that runs this tree, so that running nodes terminate
        and the next tick starts afresh.
        """
        ...

    def blackboard_keys(self) -> dict[str, KeySpec]:
        """Blackboard keys declared by the tree's leaves (union over leaf instances)."""
        ...

    def node_statuses(self) -> list[np.ndarray]:
        """Per node in pre-order (guard conditions included), the last status of every row."""
        ...

    def node_statuses_of(self, rows: IndexArray) -> np.ndarray:
        """(nodes, len(rows)) int8: :meth:`node_statuses` for ``rows`` only (a copy), for recorders."""
        ...

    def leaf_nodes(self) -> dict[str, Node]:
        """The leaf instances by structural position (``"0.2.1"``)."""
        ...


def leaf_stream(tree_name: str, position: str) -> int:
    """The random stream of the leaf at ``position`` of tree ``tree_name``."""
    return rng.stream_id(f"{tree_name}/{position}")


def instantiate_leaves(spec: TreeSpec, *, tree_name: str, world: WorldInfo) -> dict[str, Node]:
    """One set-up node instance per leaf position of ``spec``, keyed by position.

    A subtree used twice gives two instances with different streams: its places differ.
    """
    out: dict[str, Node] = {}
    for pos, node in iter_nodes(spec):
        if isinstance(node, LeafSpec):
            inst = node.node(node.params, stream=leaf_stream(tree_name, pos), path=pos)
            inst.bind(world)
            out[pos] = inst
    return out


def _same_default(a: object, b: object) -> bool:
    """Equal defaults, counting NaN equal to NaN (a key "not measured yet" declared by two nodes)."""
    if a == b:
        return True
    return isinstance(a, float) and isinstance(b, float) and bool(np.isnan(a) and np.isnan(b))


def merge_blackboard_keys(leaves: dict[str, Node]) -> dict[str, KeySpec]:
    """Union of the leaves' declared keys; a key declared with two dtypes or defaults is an error."""
    keys: dict[str, KeySpec] = {}
    for pos, leaf in leaves.items():
        for key, spec in leaf.blackboard_keys().items():
            old = keys.get(key)
            if old is None:
                keys[key] = spec
            elif np.dtype(old.dtype) != np.dtype(spec.dtype) or not _same_default(old.default, spec.default):
                raise RegistryError(
                    f"blackboard key '{key}' is declared with different types or defaults "
                    f"by two nodes of one tree (the second at position '{pos}', {type(leaf).__name__})"
                )
    return keys


def build_runner(
    kind: ExecutorKind, spec: TreeSpec, *, rows: int, tree_name: str, world: WorldInfo
) -> TreeRunner:
    """An executor for ``spec`` over ``rows`` robot rows: ``batched`` (default) or ``py_trees``."""
    if kind == "batched":
        from swarmbt.bt.batched import BatchedRunner

        return BatchedRunner(spec, rows=rows, tree_name=tree_name, world=world)
    if kind == "py_trees":
        from swarmbt.bt.pytrees_exec import PyTreesRunner

        return PyTreesRunner(spec, rows=rows, tree_name=tree_name, world=world)
    raise ScenarioError(
        f"unknown executor {kind!r}; one of {', '.join(EXECUTORS)}", hint=did_you_mean(str(kind), EXECUTORS)
    )
