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
from swarmbt.world.arena import Contacts
from swarmbt.world.geometry import NearPairs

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
    d_nest = np.sqrt(pos[:, :, 0] ** 2 + pos[:, :, 1] ** 2)  # from the origin: the circle's centre
    if world.nest.at == (0.0, 0.0):
        at_nest = d_nest <= world.nest.radius + r
    else:
        nx = pos[:, :, 0] - world.nest.at[0]
        ny = pos[:, :, 1] - world.nest.at[1]
        at_nest = np.sqrt(nx * nx + ny * ny) <= world.nest.radius + r
    if at_food is None:
        fx = pos[:, :, 0] - food[:, None, 0]
        fy = pos[:, :, 1] - food[:, None, 1]
        at_food = np.sqrt(fx * fx + fy * fy) <= scenario.world.sources[0].radius + r

    reach = (2.0 + OBSTACLE_GAP) * r
    if near.near_range < reach:
        raise ValueError("near_range too short for the obstacle sensor")
    cone = _CONE_COS
    cos_h, sin_h = cos_sin
    robot_ahead = np.zeros(pos.shape[:2], dtype=bool)
    w, i = near.w, near.i
    if len(w):
        d = near.dist
        rel_x = cos_h[w, i] * near.dx + sin_h[w, i] * near.dy  # the sender ahead, receiver's frame
        hit = (d <= reach) & (rel_x >= cone * d)
        robot_ahead[w[hit], i[hit]] = True
    ahead = robot_ahead
    if world.arena_kind == "circle":
        # the wall: outward radial direction within the cone and within reach of the body's edge
        gap = world.circle_radius - d_nest
        safe = np.where(d_nest > 0, d_nest, 1.0)
        outward = (cos_h * pos[:, :, 0] + sin_h * pos[:, :, 1]) / safe
        wall_ahead = (gap <= (1.0 + OBSTACLE_GAP) * r) & (outward >= cone)
        ahead = robot_ahead | wall_ahead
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
    out = np.zeros(shape, dtype=bool)
    w, i = contacts.w, contacts.i
    toward = cos_h[w, i] * contacts.dx + sin_h[w, i] * contacts.dy
    hit = (contacts.surface <= (1.0 + OBSTACLE_GAP) * body_radius) & (toward >= _CONE_COS * contacts.norm)
    out[w[hit], i[hit]] = True
    return out
