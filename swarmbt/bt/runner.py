"""The executor interface, and the choice of executor (:func:`build_runner`).

Two executors tick the same :data:`~swarmbt.bt.spec.TreeSpec`:

* ``batched`` (:mod:`swarmbt.bt.batched`, the default) ticks every robot in one pass over a flat,
  precompiled tree, emulating py_trees' control flow per robot with index masks;
* ``py_trees`` (:mod:`swarmbt.bt.pytrees_exec`) gives each robot its own real py_trees tree and is
  the oracle the batched executor is tested against.

Both instantiate the leaves the same way (:mod:`swarmbt.bt.leaves`, re-exported here); this module
imports both executors and neither imports it.
"""

from __future__ import annotations

from typing import Literal, Protocol

import numpy as np

from swarmbt.bt.context import IndexArray, KeySpec, TickContext
from swarmbt.bt.leaves import NodeStatusError, instantiate_leaves, leaf_stream, merge_blackboard_keys
from swarmbt.bt.node import Node, WorldInfo
from swarmbt.bt.spec import TreeSpec
from swarmbt.errors import ScenarioError, did_you_mean

__all__ = [
    "EXECUTORS",
    "ExecutorKind",
    "NodeStatusError",
    "TreeRunner",
    "build_runner",
    "instantiate_leaves",
    "leaf_stream",
    "merge_blackboard_keys",
]

ExecutorKind = Literal["batched", "py_trees"]
EXECUTORS: tuple[str, ...] = ("batched", "py_trees")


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
