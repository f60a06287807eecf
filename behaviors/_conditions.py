"""Base classes for conditions that read one of the robot's own flags or counters.

A sensor condition (``at_nest``) reads one of ``ctx.senses``; a blackboard condition
(``carrying_food``) reads one boolean blackboard key; a turns condition (``clock_turns_at_least``)
compares an angle the robot has accumulated with a number of full turns. Subclasses name the flag
or the key and keep their own registered name and docstring; no base class is registered.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from swarmbt.nodes import IndexArray, KeySpec, Node, NodeParams, TickContext, read_rows, verdict

from ._util import TWO_PI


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


class TurnsCondition(Node):
    """SUCCESS where the angle in the robot's key ``key`` has reached ``turns`` full turns.

    The key holds radians accumulated by the action that owns it (a clock, a tracked line), so
    the condition only reads it; ``key_spec`` declares the key for a tree that has no owner yet.
    """

    kind = "condition"
    primary = "turns"
    key: ClassVar[str] = ""
    key_spec: ClassVar[KeySpec]

    class Params(NodeParams):
        turns: float = Field(ge=0.0, description="full turns (2π radians each)")

    params: Params

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return {self.key: self.key_spec}

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        angle = ctx.bb[self.key][idx].astype(np.float64)
        return verdict(angle >= np.float64(self.params.turns) * TWO_PI)
