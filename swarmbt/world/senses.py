"""Proximity sensors: at the nest, at a food source that is there, obstacle ahead; and the pullers' compass.

These are the only facts about the world a robot perceives directly (the paper's "sensors for
nest, food, and obstacles in direct proximity"). A robot touches the nest or food when its body
overlaps the disc. An obstacle is ahead when another robot's body, the wall or an obstacle of
``world.obstacles`` is within ``OBSTACLE_GAP`` body radii of its own body, within ``OBSTACLE_CONE`` of
straight ahead (for a wall or an obstacle: the direction to its nearest point).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath
from swarmbt.bt.context import Senses
from swarmbt.kernels.contacts import contacts_ahead
from swarmbt.kernels.senses import proximity
from swarmbt.pairs import NearPairs
from swarmbt.world.arena import Contacts

if TYPE_CHECKING:
    from swarmbt.scenario.model import Scenario

OBSTACLE_GAP = 1.0  # body radii of free space that still counts as "obstacle ahead"
OBSTACLE_CONE = np.pi / 4  # half-angle of the forward sensing cone
_CONE_COS = float(pmath.cos(OBSTACLE_CONE))


def sense(
    scenario: Scenario,
    pos: NDArray[np.float64],
    heading: NDArray[np.float64],
    cos_sin: tuple[NDArray[np.float64], NDArray[np.float64]],
    food: NDArray[np.float64],
    near: NearPairs,
    puller: NDArray[np.bool_],
    contacts: Contacts | None = None,
    at_food: NDArray[np.bool_] | None = None,
) -> Senses:
    """Senses for every row (worlds × n flattened).

    ``cos_sin`` are the cosines and sines of ``heading`` (the simulation computes them once a step);
    ``near`` the pairs closer than at least the obstacle sensor's reach
    (:meth:`swarmbt.world.neighbours.Neighbours.near_pairs`); ``contacts`` the robots near an
    obstacle or a non-circular wall (:meth:`swarmbt.world.arena.Arena.contacts`), ``None`` in a
    world without any. ``at_food`` (worlds, n), when given, is who touches a food source that is
    there (:meth:`swarmbt.world.food.FoodSources.touching`, for several sources, or sources that
    appear late or run out); without it a robot is at the food when it touches the one endless source at ``food``.
    """
    r = scenario.swarm.body_radius
    world = scenario.world
    reach = (2.0 + OBSTACLE_GAP) * r
    if near.near_range < reach:
        raise ValueError("near_range too short for the obstacle sensor")
    cos_h, sin_h = cos_sin
    shape = pos.shape[:2]
    x, y, c, s = (np.ascontiguousarray(v, dtype=np.float64).reshape(-1)
                  for v in (pos[:, :, 0], pos[:, :, 1], cos_h, sin_h))
    rows = near.w * shape[1] + near.i if len(near.w) else near.w
    food_xy = np.asarray(food, dtype=np.float64).reshape(-1, 2)
    at_nest, touching, ahead = proximity(
        x, y, c, s, shape[1], float(world.nest.at[0]), float(world.nest.at[1]), world.nest.radius + r,
        np.ascontiguousarray(food_xy[:, 0]), np.ascontiguousarray(food_xy[:, 1]),
        np.nan if at_food is not None else world.sources[0].radius + r, rows, near.dist, near.dx, near.dy,
        reach, _CONE_COS, world.circle_radius if world.arena_kind == "circle" else np.inf, (1.0 + OBSTACLE_GAP) * r,
    )
    at_food = touching.reshape(shape) if at_food is None else at_food
    ahead = ahead.reshape(shape)
    if contacts is not None and len(contacts):
        ahead = ahead | obstacles_ahead(contacts, cos_h, sin_h, r, pos.shape[:2])
    compass = np.where(puller, heading, np.nan)
    return Senses(
        at_nest=at_nest.reshape(-1),
        at_food=at_food.reshape(-1),
        obstacle_ahead=ahead.reshape(-1),
        compass=compass.reshape(-1),
    )


def obstacles_ahead(
    contacts: Contacts,
    cos_h: NDArray[np.float64],
    sin_h: NDArray[np.float64],
    body_radius: float,
    shape: tuple[int, ...],
) -> NDArray[np.bool_]:
    """(worlds, n): an obstacle or a non-circular wall is ahead, as the circular wall is: its surface
    within (1 + ``OBSTACLE_GAP``) body radii of the robot's centre, and the direction to its nearest
    point within the forward cone."""
    n = shape[-1]
    c, s = (np.ascontiguousarray(v, dtype=np.float64).reshape(-1) for v in (cos_h, sin_h))
    rows = contacts.w * n + contacts.i
    flags = contacts_ahead(rows, contacts.dx, contacts.dy, contacts.norm, contacts.surface, c, s,
                           (1.0 + OBSTACLE_GAP) * body_radius, _CONE_COS, len(c))
    return flags.reshape(shape)
