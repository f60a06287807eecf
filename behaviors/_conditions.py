"""Base classes for conditions that read one of the robot's own flags.

A sensor condition (``at_nest``) reads one of ``ctx.senses``; a blackboard condition
(``carrying_food``) reads one boolean blackboard key. Subclasses name the flag and keep their own
registered name and docstring; neither base class is registered.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from swarmbt.bt.context import IndexArray, TickContext, read_rows
from swarmbt.bt.node import Node, NodeParams

from ._util import verdict


class SenseCondition(Node):
    """SUCCESS where the sensor named by ``sense`` fires for the robot, FAILURE elsewhere."""

    kind = "condition"
    sense: ClassVar[str] = ""

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return verdict(read_rows(getattr(ctx.senses, self.sense), idx))


class FlagCondition(Node):
    """SUCCESS where the robot's boolean blackboard key ``key`` is set, FAILURE elsewhere."""

    kind = "condition"
    key: ClassVar[str] = ""

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return verdict(read_rows(ctx.bb[self.key], idx))
