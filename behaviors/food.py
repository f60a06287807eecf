"""Food: carrying it, picking it up at the food source, dropping it at the nest.

A robot can hold one food unit. The paper's food source is unlimited (section 4); a source with
``units`` runs out, but the nodes never see how many units are left: ``pick_up_food`` reaches for a
unit by setting ``carrying``, and the world (:mod:`swarmbt.world.food`) hands out the units after
the decide stage, taking back the reach of robots there was no unit left for (the lowest robot
indices win). Dropping at the nest counts one delivery in the robot's own ``delivered`` key, from
which the run's return rate is measured; the world remembers which source each unit came from.
"""

from __future__ import annotations

import numpy as np

from swarmbt.nodes import IndexArray, Node, NodeParams, TickContext, register, verdict

from ._conditions import FlagCondition


@register
class CarryingFood(FlagCondition):
    """SUCCESS for robots holding a food unit, FAILURE for empty-handed ones."""

    name = "carrying_food"
    key = "carrying"


@register
class PickUpFood(Node):
    """Take one food unit: SUCCESS if the robot touches the food and holds nothing, else FAILURE.

    A FAILURE leaves the robot unchanged, so ``pick_up_food`` can sit first in a selector and let
    the robot go on searching when it is not at the food.
    """

    name = "pick_up_food"
    kind = "action"

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        carrying = ctx.bb["carrying"]
        ok = ctx.senses.at_food[idx] & ~carrying[idx].astype(bool)
        carrying[idx[ok]] = True
        return verdict(ok)


@register
class DropFood(Node):
    """Deliver the food unit held: SUCCESS if the robot touches the nest and carries food, else FAILURE.

    On SUCCESS ``carrying`` becomes false and ``delivered`` grows by one.
    """

    name = "drop_food"
    kind = "action"

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        carrying = ctx.bb["carrying"]
        ok = ctx.senses.at_nest[idx] & carrying[idx].astype(bool)
        rows = idx[ok]
        carrying[rows] = False
        ctx.bb["delivered"][rows] += 1
        return verdict(ok)
