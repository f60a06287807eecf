"""Proximity sensors as conditions: touching the nest, touching the food, an obstacle ahead.

These are the only facts about the world a robot perceives directly (the paper, section 2); the
world computes them each step before the trees tick.
"""

from __future__ import annotations

from swarmbt.nodes import register

from ._conditions import SenseCondition


@register
class AtNest(SenseCondition):
    """SUCCESS for robots touching the nest, FAILURE for the others."""

    name = "at_nest"
    sense = "at_nest"


@register
class AtFood(SenseCondition):
    """SUCCESS for robots touching the food source, FAILURE for the others."""

    name = "at_food"
    sense = "at_food"


@register
class ObstacleAhead(SenseCondition):
    """SUCCESS for robots whose proximity sensor sees a robot or the wall just ahead, else FAILURE."""

    name = "obstacle_ahead"
    sense = "obstacle_ahead"
