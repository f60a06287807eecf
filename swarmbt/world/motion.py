"""Unicycle motion: a requested velocity in the robot's frame becomes a bounded turn and a speed.

Nodes ask for a velocity (``cmd_x`` ahead, ``cmd_y`` to the left, metres per step). A robot can
turn at most ``max_turn`` radians in a step and drives only forwards: it first turns toward the
requested direction, then drives at the requested speed (capped at ``max_speed``) scaled by how well
it now faces that direction. A robot asked to go backwards turns on the spot.

Below every tree sits a reflex, as on real swarm robots whose firmware stops the wheels when the
proximity sensors fire: :func:`governor` caps each robot's forward speed so that it cannot close
more than half the gap to any body in front of it, or more than the gap to the wall or to an obstacle,
in one step.
It uses only what the robot's own proximity sensors measure (the range and direction of bodies
within a few centimetres), and it keeps bodies from overlapping far better than discrete contact
detection alone could at 1 s steps.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath
from swarmbt.kernels import motion as motion_kernels
from swarmbt.kernels.contacts import contact_speed_caps
from swarmbt.pairs import NearPairs
from swarmbt.world.arena import Contacts


def unicycle(
    cmd_x: NDArray[np.float64],
    cmd_y: NDArray[np.float64],
    heading: NDArray[np.float64],
    *,
    max_speed: float,
    max_turn: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """New headings and forward speeds (m/step) for every row (:func:`swarmbt.kernels.motion.unicycle`)."""
    sin_t, cos_t = _turn_cos_sin(max_turn)
    cx, cy, h = (_flat(v) for v in (cmd_x, cmd_y, heading))
    new_heading, speed = motion_kernels.unicycle(cx, cy, h, float(max_speed), float(max_turn), sin_t, cos_t)
    return new_heading.reshape(np.shape(heading)), speed.reshape(np.shape(heading))


def _flat(v: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.ascontiguousarray(v, dtype=np.float64).reshape(-1)


@functools.lru_cache(maxsize=16)
def _turn_cos_sin(max_turn: float) -> tuple[float, float]:
    """sin and cos of the largest turn (one per scenario: computed once)."""
    sin, cos = pmath.sincos(max_turn)
    return float(sin), float(cos)


def governor(
    speed: NDArray[np.float64],
    cos_sin: tuple[NDArray[np.float64], NDArray[np.float64]],
    pos: NDArray[np.float64],
    near: NearPairs,
    *,
    body_radius: float,
    arena_radius: float | None,
    max_speed: float,
    contacts: Contacts | None = None,
) -> NDArray[np.float64]:
    """Cap forward speeds (worlds, n) so no robot drives into a body ahead, the wall or an obstacle.

    ``cos_sin`` holds the cosines and sines of the headings the robots will drive along. Needs
    ``near`` to hold every pair closer than 3 body radii + 2 × max_speed (:meth:`Neighbours.near_pairs
    <swarmbt.world.neighbours.Neighbours.near_pairs>`). ``arena_radius``: the circular wall's, or
    ``None`` when the wall is among the ``contacts`` (every robot whose centre lies within a body
    radius + max_speed of an obstacle's or a non-circular wall's surface, at the positions ``pos``).
    """
    if near.near_range < 3.0 * body_radius + 2.0 * max_speed:
        raise ValueError("near_range too short for the motion governor")
    cos_h, sin_h = cos_sin
    shape = speed.shape
    rows = near.w * shape[-1] + near.i if len(near.w) else near.w
    c, s, x, y = (_flat(v) for v in (cos_h, sin_h, pos[:, :, 0], pos[:, :, 1]))
    wall = np.inf if arena_radius is None else float(arena_radius)
    cap = motion_kernels.speed_caps(c, s, x, y, rows, near.dist, near.dx, near.dy, float(body_radius), wall)
    cap = cap.reshape(shape)
    if contacts is not None and len(contacts):
        if contacts.reach < body_radius + max_speed:
            raise ValueError("contacts reach too short for the motion governor")
        # the circle's formula for any convex shape: the gap to its nearest point over the speed
        # at which the robot closes on that point (the distance to a convex shape shrinks no faster)
        rows = contacts.w * shape[-1] + contacts.i
        cap = contact_speed_caps(cap.reshape(-1), rows, contacts.dx, contacts.dy, contacts.norm, contacts.surface,
                                 c, s, float(body_radius)).reshape(shape)
    return np.minimum(speed, cap)
