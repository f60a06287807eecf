"""The random walker's step: the turn it means to make, the part it makes now, its motion command.

``behaviors/motion.py``'s ``RandomWalk`` in one call, per robot: with its random number ``u_new``
below ``turn_chance`` it picks a new turn ``(2·u_angle − 1)·max_angle``, else keeps the turn it
remembers; free, it asks for that turn clipped to ±``max_turn`` (turned in one step at full speed)
and remembers the rest. Blocked (its obstacle sensor fires), it turns on the spot -- asks for
straight behind, ``side``·π -- toward a turn of at least a quarter: the one it had started, else
``side``·(π/2 + u_angle·π/2), ``side`` the sign of its turn, or from ``u_side`` (< 0.5: left) when it
had none; it remembers what is left of that turn after this step's ``max_turn``, 0 once the turn is
used up. The command is ``speed`` along the direction asked for (sine and cosine from the portable
math).

The random numbers come in (the node draws them; ``u_side`` is read only for blocked robots with
no turn), so the kernel is plain arithmetic. Returns ``(turn_left, cmd_x, cmd_y)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt import pmath
from swarmbt.kernels._compile import choose, compiled, flat_f64
from swarmbt.kernels.pmath import sincos_scalar

F64 = NDArray[np.float64]

HALF_PI = np.float64(np.pi / 2)
PI = np.float64(np.pi)
_HALF_PI, _PI = float(HALF_PI), float(PI)  # the same numbers, as the compiled loop's floats


def random_walk_reference(
    turn: ArrayLike,
    u_new: ArrayLike,
    u_angle: ArrayLike,
    blocked: ArrayLike,
    u_side: ArrayLike,
    turn_chance: float,
    max_angle: float,
    max_turn: float,
    speed: float,
) -> tuple[F64, F64, F64]:
    """``(turn_left, cmd_x, cmd_y)`` per robot (module docstring), in NumPy."""
    hw_turn = np.float64(max_turn)
    turn = np.asarray(turn).astype(np.float64)
    u_new, u_angle = np.asarray(u_new, dtype=np.float64), np.asarray(u_angle, dtype=np.float64)
    turn = np.where(u_new < turn_chance, (2.0 * u_angle - 1.0) * np.float64(max_angle), turn)
    want = np.minimum(np.maximum(turn, -hw_turn), hw_turn)  # np.clip, for bounds that are not 0
    left = turn - want
    hit = np.flatnonzero(np.asarray(blocked, dtype=bool))
    if len(hit):
        t = turn[hit]
        side = np.where(t > 0, 1.0, -1.0)
        still = np.flatnonzero(t == 0)
        if len(still):
            side[still] = np.where(np.asarray(u_side, dtype=np.float64)[hit[still]] < 0.5, 1.0, -1.0)
        away = side * (HALF_PI + u_angle[hit] * HALF_PI)
        t = np.where(np.abs(t) < HALF_PI, away, t)
        w = side * PI
        rest = t - np.minimum(np.maximum(w, -hw_turn), hw_turn)
        want[hit] = w
        left[hit] = np.where(np.sign(rest) == np.sign(t), rest, 0.0)
    sin, cos = pmath.sincos(want)
    v = np.float64(speed)
    return left, v * cos, v * sin


@compiled
def _clip(x: float, bound: float) -> float:
    """``np.minimum(np.maximum(x, -bound), bound)`` for a bound above 0 (NaN stays NaN)."""
    if x < -bound:
        return -bound
    if x > bound:
        return bound
    return x


@compiled
def _sign(x: float) -> float:
    """``np.sign``: +1, -1, 0 (of either sign), NaN."""
    if x > 0:
        return 1.0
    if x < 0:
        return -1.0
    return x


@compiled
def _random_walk_loop(
    turn: F64, u_new: F64, u_angle: F64, blocked: NDArray[np.bool_], u_side: F64,
    turn_chance: float, max_angle: float, max_turn: float, speed: float,
) -> tuple[F64, F64, F64]:
    m = len(turn)
    left = np.empty(m)
    cmd_x = np.empty(m)
    cmd_y = np.empty(m)
    for r in range(m):
        t = turn[r]
        if u_new[r] < turn_chance:
            t = (2.0 * u_angle[r] - 1.0) * max_angle
        if blocked[r]:
            side = 1.0 if t > 0 else -1.0
            if t == 0:
                side = 1.0 if u_side[r] < 0.5 else -1.0
            if abs(t) < _HALF_PI:
                t = side * (_HALF_PI + u_angle[r] * _HALF_PI)
            want = side * _PI
            rest = t - _clip(want, max_turn)
            s_rest = _sign(rest)
            left[r] = rest if s_rest == _sign(t) else 0.0
        else:
            want = _clip(t, max_turn)
            left[r] = t - want
        sin, cos = sincos_scalar(want)
        cmd_x[r] = speed * cos
        cmd_y[r] = speed * sin
    return left, cmd_x, cmd_y


def _random_walk_compiled(
    turn: ArrayLike,
    u_new: ArrayLike,
    u_angle: ArrayLike,
    blocked: ArrayLike,
    u_side: ArrayLike,
    turn_chance: float,
    max_angle: float,
    max_turn: float,
    speed: float,
) -> tuple[F64, F64, F64]:
    return _random_walk_loop(
        flat_f64(turn), flat_f64(u_new), flat_f64(u_angle), np.ascontiguousarray(blocked, dtype=np.bool_).reshape(-1),
        flat_f64(u_side),
        float(turn_chance), float(max_angle), float(max_turn), float(speed),
    )


random_walk = choose(random_walk_reference, _random_walk_compiled)
"""``random_walk(turn, u_new, u_angle, blocked, u_side, turn_chance, max_angle, max_turn, speed) ->
(turn_left, cmd_x, cmd_y)``."""

__all__ = ["random_walk", "random_walk_reference"]

