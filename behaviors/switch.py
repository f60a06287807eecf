"""Switches: a tree parameter that turns one of the model's additions to the paper on or off.

An addition that is a branch of a tree, or a condition of one, is gated by ``enabled`` on a
boolean tree parameter (``enabled: $walker_join_rule``), so that one tree serves every variant of
the ablation (docs/ablation.md) instead of a copy per variant. The gate takes the place of the
condition it guards -- ``sequence: [{enabled: $x}, C]`` where C stood (C only while on), or
``selector: [{inverter: {enabled: $x}}, C]`` (C waived while off) -- so no other node of the tree
moves: every node keeps its position, hence its random stream, and the same seed draws the same
numbers whichever switches are set.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from swarmbt.nodes import IndexArray, Node, NodeParams, TickContext, constant, register, status


@register
class Enabled(Node):
    """SUCCESS for every robot while ``value`` is true, FAILURE while it is false.

    Meant for a boolean tree parameter (``enabled: $sweeping_flood``): it reads nothing of the
    robot, so every robot of a tree gets the same answer.
    """

    name = "enabled"
    kind = "condition"
    primary = "value"

    class Params(NodeParams):
        value: bool = Field(description="the switch: true for SUCCESS, false for FAILURE")

    params: Params

    def fixed_status(self) -> np.int8:
        """The status of every robot, every tick: the batched executor writes it without calling
        :meth:`update`."""
        return status.SUCCESS if self.params.value else status.FAILURE

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return constant(self.fixed_status(), len(idx))
