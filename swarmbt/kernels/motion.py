"""The motion stage's per-robot arithmetic: the unicycle's turn and speed, and the governor's caps.

Run once a step over every robot (:mod:`swarmbt.world.motion` states the model):

* :func:`unicycle` -- a requested velocity ``(cmd_x, cmd_y)`` in the robot's frame becomes the new
  heading (a turn toward the request of at most ``max_turn``, wrapped into (-π, π]) and a forward
  speed (the request's length, at most ``max_speed``, times how well the robot faces it after the
  turn); a request shorter than 1e-12 is no move and no turn;
* :func:`speed_caps` -- the proximity reflex's cap on each robot's forward speed from the bodies
  ahead of it (half the gap over the speed it closes at) and from the circular wall (the gap over
  the speed it closes at), ``inf`` where nothing is ahead.

The references are the NumPy code the world ran before (IEEE basic operations and the portable
``atan2``); the compiled twins one loop over the robots (and the near pairs), with NumPy's
``minimum``/``maximum`` spelled out (a NaN in either operand is the result, else the lesser or
greater, the second of equal ones: -0.0 and 0.0 are equal) and its ``clip`` (NaN, and a value
equal to a bound, stay as they are). Property tests hold the twins to the references.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath
from swarmbt.kernels._compile import choose, compiled
from swarmbt.kernels.pmath import atan2_scalar

F64 = NDArray[np.float64]
IntArray = NDArray[np.intp]

_TWO_PI = 2 * np.pi
_MOVING = 1e-12  # shorter requests are no move and no turn
_CLOSING = 1e-9  # slower closing speeds cap nothing


def unicycle_reference(cmd_x: F64, cmd_y: F64, heading: F64, max_speed: float, max_turn: float,
                       sin_turn: float, cos_turn: float) -> tuple[F64, F64]:
    """New headings and forward speeds (m/step) for every row; ``sin_turn``, ``cos_turn`` are the
    portable sine and cosine of ``max_turn``."""
    want = pmath.atan2(cmd_y, cmd_x)
    mag = np.sqrt(cmd_x * cmd_x + cmd_y * cmd_y)
    moving = mag > _MOVING
    turn = np.where(moving, np.clip(want, -max_turn, max_turn), 0.0)
    new_heading = heading + turn
    new_heading = np.where(new_heading > np.pi, new_heading - _TWO_PI, new_heading)
    new_heading = np.where(new_heading <= -np.pi, new_heading + _TWO_PI, new_heading)
    # how well the robot faces the request after its turn, cos(want − turn): 1 wherever the whole
    # turn fits in one step; where it does not (turn = ±max_turn), cos(want)·cos(turn) +
    # sin(want)·sin(turn), from the command itself, (cmd_x·cos(max_turn) + |cmd_y|·sin(max_turn)) / mag
    facing = np.ones_like(want)
    short = np.flatnonzero(want != turn)
    if len(short):
        cx, cy, m = cmd_x[short], cmd_y[short], mag[short]
        facing[short] = np.maximum((cx * cos_turn + np.abs(cy) * sin_turn) / np.where(m > 0, m, 1.0), 0.0)
    speed = np.minimum(mag, max_speed) * facing
    speed = np.where(moving, speed, 0.0)
    return new_heading, speed


@compiled
def _least(a: float, b: float) -> float:
    """NumPy's ``minimum`` of two floats (of equal ones, such as -0.0 and 0.0, the second)."""
    return a if (a < b or a != a) else b


@compiled
def _greatest(a: float, b: float) -> float:
    """NumPy's ``maximum`` of two floats (of equal ones the second)."""
    return a if (a > b or a != a) else b


@compiled
def _clip(a: float, lo: float, hi: float) -> float:
    """NumPy's ``clip`` of a float: ``lo`` below it, ``hi`` above, else ``a`` itself (NaN, and a
    value equal to a bound, such as -0.0 against 0.0, stay as they are)."""
    if a < lo:
        return lo
    if a > hi:
        return hi
    return a


@compiled
def _unicycle_compiled(cmd_x: F64, cmd_y: F64, heading: F64, max_speed: float, max_turn: float,
                       sin_turn: float, cos_turn: float) -> tuple[F64, F64]:
    m = len(cmd_x)
    new_heading = np.empty(m)
    speed = np.empty(m)
    for r in range(m):
        cx = cmd_x[r]
        cy = cmd_y[r]
        want = atan2_scalar(cy, cx)
        mag = math.sqrt(cx * cx + cy * cy)
        moving = mag > _MOVING
        turn = 0.0
        if moving:
            turn = _clip(want, -max_turn, max_turn)
        h = heading[r] + turn
        if h > np.pi:
            h = h - _TWO_PI
        if h <= -np.pi:
            h = h + _TWO_PI
        new_heading[r] = h
        facing = 1.0
        if want != turn:
            facing = _greatest((cx * cos_turn + abs(cy) * sin_turn) / (mag if mag > 0 else 1.0), 0.0)
        speed[r] = _least(mag, max_speed) * facing if moving else 0.0
    return new_heading, speed


def speed_caps_reference(cos_h: F64, sin_h: F64, x: F64, y: F64, receivers: IntArray, dist: F64, dx: F64,
                         dy: F64, body_radius: float, wall: float) -> F64:
    """(rows,) each robot's speed cap from the near pairs (``receivers`` rows, their distances and
    world-frame offsets) and, where ``wall`` is finite, from the circular wall of that radius;
    ``cos_h``, ``sin_h``, ``x``, ``y`` one value per row."""
    cap = np.full(cos_h.shape, np.inf)
    if len(receivers):
        closing = (cos_h[receivers] * dx + sin_h[receivers] * dy) / dist
        gap = np.maximum(dist - 2.0 * body_radius, 0.0)
        ahead = closing > _CLOSING
        np.minimum.at(cap, receivers[ahead], gap[ahead] / (2.0 * closing[ahead]))
    if math.isfinite(wall):
        d = np.sqrt(x**2 + y**2)
        outward = (cos_h * x + sin_h * y) / np.where(d > 0, d, 1.0)
        wall_gap = np.maximum(wall - body_radius - d, 0.0)
        toward = outward > _CLOSING
        cap = np.minimum(cap, np.where(toward, wall_gap / np.where(toward, outward, 1.0), np.inf))
    return cap


@compiled
def _speed_caps_compiled(cos_h: F64, sin_h: F64, x: F64, y: F64, receivers: IntArray, dist: F64, dx: F64,
                         dy: F64, body_radius: float, wall: float) -> F64:
    cap = np.full(len(cos_h), np.inf)
    two_r = 2.0 * body_radius
    for p in range(len(receivers)):
        r = receivers[p]
        closing = (cos_h[r] * dx[p] + sin_h[r] * dy[p]) / dist[p]
        if closing > _CLOSING:
            gap = _greatest(dist[p] - two_r, 0.0)
            cap[r] = _least(cap[r], gap / (2.0 * closing))
    if math.isfinite(wall):
        inner = wall - body_radius
        for r in range(len(cap)):
            d = math.sqrt(x[r] * x[r] + y[r] * y[r])
            outward = (cos_h[r] * x[r] + sin_h[r] * y[r]) / (d if d > 0 else 1.0)
            limit = np.inf
            if outward > _CLOSING:
                limit = _greatest(inner - d, 0.0) / outward
            cap[r] = _least(cap[r], limit)
    return cap


unicycle = choose(unicycle_reference, _unicycle_compiled)
"""``unicycle(cmd_x, cmd_y, heading, max_speed, max_turn, sin_turn, cos_turn) -> (heading, speed)``,
one flat float64 array each (module docstring)."""
speed_caps = choose(speed_caps_reference, _speed_caps_compiled)
"""``speed_caps(cos_h, sin_h, x, y, receivers, dist, dx, dy, body_radius, wall) -> cap`` over flat
rows; ``wall`` inf for no circular wall (module docstring)."""

__all__ = ["speed_caps", "speed_caps_reference", "unicycle", "unicycle_reference"]
