"""Proximity sensors as conditions: touching the nest, touching the food, an obstacle ahead.

These are the only facts about the world a robot perceives directly (the paper, section 2); the
world computes them each step before the trees tick.
"""

from __future__ import annotations

import numpy as np

from swarmbt.bt.context import IndexArray, TickContext
from swarmbt.bt.node import Node, NodeParams, register

from ._util import verdict


@register
class AtNest(Node):
    """SUCCESS for robots touching the nest, FAILURE for the others."""

    name = "at_nest"
    kind = "condition"

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return verdict(ctx.senses.at_nest[idx])


@register
class AtFood(Node):
    """SUCCESS for robots touching the food source, FAILURE for the others."""

    name = "at_food"
    kind = "condition"

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return verdict(ctx.senses.at_food[idx])


@register
class ObstacleAhead(Node):
    """SUCCESS for robots whose proximity sensor sees a robot or the wall just ahead, else FAILURE."""

    name = "obstacle_ahead"
    kind = "condition"

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        return verdict(ctx.senses.obstacle_ahead[idx])
