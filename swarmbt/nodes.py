"""Everything a behaviour node's author imports, in one public module.

A node is a :class:`Node` subclass with a name, a kind, a ``Params`` model (a :class:`NodeParams`)
and an ``update(ctx, idx)`` that returns one status per robot (docs/behaviors.md, "Writing and
testing your own node")::

    import numpy as np
    from pydantic import Field

    from swarmbt.nodes import GradientRef, IndexArray, Node, NodeParams, TickContext, register, verdict

    @register
    class NearSource(Node):
        \"\"\"SUCCESS for robots one hop from a source of gradient ``signal``.\"\"\"

        name = "near_source"
        kind = "condition"
        primary = "signal"

        class Params(NodeParams):
            signal: GradientRef = Field(description="a gradient declared under signals:")

        def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
            return verdict(ctx.bb[self.params.signal][idx] == 2)

A parameter typed :data:`RoleRef`, :data:`PhaseRef`, :data:`SignalRef`, :data:`GradientRef` or
:data:`FloodRef` is checked against the scenario when it loads, with a did-you-mean, so such a node
needs no ``setup``; ``setup`` (given the :class:`WorldInfo`, raising :class:`ScenarioError`) is for
checks of other kinds.

The names live in :mod:`swarmbt.bt` (the executors' layer) and are re-exported here so that a
node's imports do not change when the modules behind them move. The built-in nodes in
``behaviors/`` import from here too.
"""

from __future__ import annotations

from swarmbt.bt import status
from swarmbt.bt.context import IndexArray, KeySpec, TickContext, all_rows, read_rows, write_rows
from swarmbt.bt.flood_keys import EPOCHS, flood_version_keys
from swarmbt.bt.node import Node, NodeParams, WorldInfo, register
from swarmbt.bt.refs import FloodRef, GradientRef, PhaseRef, Reference, RoleRef, SignalRef
from swarmbt.bt.status import constant, verdict
from swarmbt.errors import ScenarioError, SwarmBTError

__all__ = [
    "EPOCHS",
    "FloodRef",
    "GradientRef",
    "IndexArray",
    "KeySpec",
    "Node",
    "NodeParams",
    "PhaseRef",
    "Reference",
    "RoleRef",
    "ScenarioError",
    "SignalRef",
    "SwarmBTError",
    "TickContext",
    "WorldInfo",
    "all_rows",
    "constant",
    "flood_version_keys",
    "read_rows",
    "register",
    "status",
    "verdict",
    "write_rows",
]
