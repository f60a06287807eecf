"""A tree's leaves as both executors make them: one :class:`~swarmbt.bt.node.Node` per place in the
tree, shared by all robots, with a random stream named after the tree and that place, so that a node
draws the same numbers whichever executor calls it; the union of their blackboard keys; and the
error for a node that returns a status no tree knows.

Its own module so that both executors (:mod:`swarmbt.bt.batched`, :mod:`swarmbt.bt.pytrees_exec`)
can import it while :mod:`swarmbt.bt.runner`, which chooses between them, imports them: no cycle.
"""

from __future__ import annotations

import numpy as np

from swarmbt import rng
from swarmbt.bt.context import KeySpec
from swarmbt.bt.node import Node, WorldInfo
from swarmbt.bt.spec import LeafSpec, TreeSpec, iter_nodes
from swarmbt.errors import RegistryError, SwarmBTError


class NodeStatusError(SwarmBTError):
    """A behaviour node's ``update`` returned something other than SUCCESS, FAILURE or RUNNING."""



def leaf_stream(tree_name: str, position: str) -> int:
    """The random stream of the leaf at ``position`` of tree ``tree_name``.

    ``tree_name`` may be a phase's tree key with its parameter settings (``sweeper(spring_a=3.0)``):
    the settings are left out, so a tree draws the same numbers at a place whatever its parameter
    values, and two variants of a tree run on one seed are paired (docs/ablation.md).
    """
    plain = tree_name.partition("(")[0]
    return rng.stream_id(f"{plain}/{position}")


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
