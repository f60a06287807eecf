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
from swarmbt.world.arena import Contacts
from swarmbt.world.geometry import NearPairs


def unicycle(
    cmd_x: NDArray[np.float64],
    cmd_y: NDArray[np.float64],
    heading: NDArray[np.float64],
    *,
    max_speed: float,
    max_turn: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """New headings and forward speeds (m/step) for every row."""
    want = pmath.atan2(cmd_y, cmd_x)
    mag = np.sqrt(cmd_x * cmd_x + cmd_y * cmd_y)
    moving = mag > 1e-12
    turn = np.where(moving, np.clip(want, -max_turn, max_turn), 0.0)
    new_heading = heading + turn
    new_heading = np.where(new_heading > np.pi, new_heading - 2 * np.pi, new_heading)
    new_heading = np.where(new_heading <= -np.pi, new_heading + 2 * np.pi, new_heading)
    # how well the robot faces the request after its turn, cos(want − turn): 1 wherever the whole
    # turn fits in one step; where it does not (turn = ±max_turn), cos(want)·cos(turn) +
    # sin(want)·sin(turn), from the command itself, (cmd_x·cos(max_turn) + |cmd_y|·sin(max_turn)) / mag
    facing = np.ones_like(want)
    short = np.flatnonzero(want != turn)
    if len(short):
        sin_t, cos_t = _turn_cos_sin(max_turn)
        cx, cy, m = cmd_x[short], cmd_y[short], mag[short]
        facing[short] = np.maximum((cx * cos_t + np.abs(cy) * sin_t) / np.where(m > 0, m, 1.0), 0.0)
    speed = np.minimum(mag, max_speed) * facing
    speed = np.where(moving, speed, 0.0)
    return new_heading, speed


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
    cap = np.full(speed.shape, np.inf)
    w, i = near.w, near.i
    if len(w):
        d, dx, dy = near.dist, near.dx, near.dy
        closing = (cos_h[w, i] * dx + sin_h[w, i] * dy) / d
        gap = np.maximum(d - 2.0 * body_radius, 0.0)
        ahead = closing > 1e-9
        limit = gap[ahead] / (2.0 * closing[ahead])
        np.minimum.at(cap, (w[ahead], i[ahead]), limit)
    if arena_radius is not None:
        d = np.sqrt(pos[:, :, 0] ** 2 + pos[:, :, 1] ** 2)
        outward = (cos_h * pos[:, :, 0] + sin_h * pos[:, :, 1]) / np.where(d > 0, d, 1.0)
        wall_gap = np.maximum(arena_radius - body_radius - d, 0.0)
        cap = np.minimum(cap, np.where(outward > 1e-9, wall_gap / np.where(outward > 1e-9, outward, 1.0), np.inf))
    if contacts is not None and len(contacts):
        if contacts.reach < body_radius + max_speed:
            raise ValueError("contacts reach too short for the motion governor")
        # the circle's formula for any convex shape: the gap to its nearest point over the speed
        # at which the robot closes on that point (the distance to a convex shape shrinks no faster)
        w, i = contacts.w, contacts.i
        safe = np.where(contacts.norm > 0, contacts.norm, 1.0)
        closing = (cos_h[w, i] * contacts.dx + sin_h[w, i] * contacts.dy) / safe
        gap = np.maximum(contacts.surface - body_radius, 0.0)
        toward = closing > 1e-9
        np.minimum.at(cap, (w[toward], i[toward]), gap[toward] / closing[toward])
    return np.minimum(speed, cap)
