"""Collision steering: the direction a robot asks for instead of the one it wants, so as not to drive
into a body it touches (``behaviors/_util.py``'s ``steer_clear``, whose arithmetic this is).

Inputs, one entry per robot steered: ``want`` (the preferred direction in the robot's frame),
``side`` (+1 left, −1 right: the side tried first), ``spun`` (the spin memory: the way a blocked
robot is turning on the spot, 0 if it is not) and ``blocked`` (its obstacle sensor fires); and the
touching bodies as pair arrays: ``indptr`` (robots + 1,) and ``bearing`` (pairs,), robot ``k``'s
touching neighbours at ``indptr[k]:indptr[k + 1]`` (the pairs heard closer than the contact reach,
senders ascending). The obstacle straight ahead counts as one more body, at bearing 0, after them.

Candidates are ``want`` turned by 0, ±π/8, ... ±π (``side`` first), wrapped to (−π, π]. A direction
is free of a body when it makes at least a right angle with it: cos(direction − bearing) ≤ 1e-9,
computed as cos·cos_b + sin·sin_b. The robot drives toward the first candidate whose motion (the
candidate clamped to ±``max_turn``) is free of every body and gives forward speed; failing that, if
some candidate can be faced, it turns on the spot (heading ±π, the way ``spun`` remembers, else
toward that candidate's side) and remembers the way; hemmed in, it takes the candidate whose
motion closes least. A robot touching nothing keeps ``want`` and forgets its spin.

Returns ``(heading, spin)``: the direction to ask for (float64) and the new spin memory (int8).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt import pmath
from swarmbt.kernels._compile import choose, compiled
from swarmbt.kernels.pmath import sincos_scalar, wrap_angle_scalar

F64 = NDArray[np.float64]
IntArray = NDArray[np.intp]

OFFSETS = np.array([0.0] + [s * k * np.pi / 8 for k in range(1, 9) for s in (1.0, -1.0)])
"""The candidates' turns from ``want`` (times ``side``): 0, +π/8, −π/8, ..., +π, −π."""

FREE = 1e-9
"""A direction closes on a body when the cosine of the angle between them exceeds this."""

_PI = float(np.float64(np.pi))


def _inputs(
    indptr: ArrayLike, bearing: ArrayLike, blocked: ArrayLike, want: ArrayLike, side: ArrayLike, spun: ArrayLike
) -> tuple[IntArray, F64, NDArray[np.bool_], F64, F64, F64]:
    return (
        np.ascontiguousarray(indptr, dtype=np.intp),
        np.ascontiguousarray(bearing, dtype=np.float64),
        np.ascontiguousarray(blocked, dtype=np.bool_),
        np.ascontiguousarray(want, dtype=np.float64),
        np.ascontiguousarray(side, dtype=np.float64),
        np.ascontiguousarray(spun, dtype=np.float64),
    )


def steer_reference(
    indptr: ArrayLike,
    bearing: ArrayLike,
    blocked: ArrayLike,
    want: ArrayLike,
    side: ArrayLike,
    spun: ArrayLike,
    max_turn: float,
) -> tuple[F64, NDArray[np.int8]]:
    """The steering of the module docstring in NumPy: the closing of every candidate on every body
    is one row of a (bodies, 34) array (17 motions, 17 candidates), a robot's the maximum over its
    bodies."""
    ptr, bear, blk, wnt, sd, spn = _inputs(indptr, bearing, blocked, want, side, spun)
    count = np.diff(ptr)
    heading = wnt.copy()
    spin = np.zeros(len(wnt), dtype=np.int8)
    busy = np.flatnonzero((count > 0) | blk)
    if len(busy) == 0:
        return heading, spin
    # one body per touching pair, and one at bearing 0 for each robot blocked ahead, after its pairs
    ahead = blk.take(busy).astype(np.intp)
    bodies = count.take(busy) + ahead
    robot = np.repeat(np.arange(len(busy)), bodies)
    first = np.zeros(len(busy), dtype=np.intp)
    np.cumsum(bodies[:-1], out=first[1:])
    body_bearing = np.zeros(len(robot))
    own = np.arange(len(robot)) - np.repeat(first, bodies) < np.repeat(count.take(busy), bodies)
    body_bearing[own] = bear  # the pairs of the busy robots are every pair, in order
    sb, cb = pmath.sincos(body_bearing)

    hw = np.float64(max_turn)
    cand = pmath.wrap_angle(wnt.take(busy)[:, None] + sd.take(busy)[:, None] * OFFSETS[None, :])
    motion = np.minimum(np.maximum(cand, -hw), hw)
    sin_d, cos_d = pmath.sincos(np.concatenate([motion, cand], axis=1))
    closing = np.maximum.reduceat(cos_d[robot] * cb[:, None] + sin_d[robot] * sb[:, None], first, axis=0)
    c = len(OFFSETS)
    drives = cos_d[:, c:] * cos_d[:, :c] + sin_d[:, c:] * sin_d[:, :c] > FREE
    move_closing = np.where(drives, closing[:, :c], 2.0)
    can_move = move_closing <= FREE
    can_face = closing[:, c:] <= FREE

    rows = np.arange(len(busy))
    drive = cand[rows, np.argmax(can_move, axis=1)]
    face = cand[rows, np.argmax(can_face, axis=1)]
    squeeze = cand[rows, np.argmin(move_closing, axis=1)]
    remembered = spn.take(busy)
    turn = np.where(remembered != 0, remembered, np.where(face >= 0, 1.0, -1.0))
    moves = can_move.any(axis=1)
    spins = moves < can_face.any(axis=1)
    heading[busy] = np.where(moves, drive, np.where(spins, turn * np.float64(np.pi), squeeze))
    spin[busy] = np.where(spins, turn, 0.0)
    return heading, spin


@compiled
def _steer_loop(
    indptr: IntArray, bearing: F64, blocked: NDArray[np.bool_], want: F64, side: F64, spun: F64, max_turn: float
) -> tuple[F64, NDArray[np.int8]]:
    m = len(want)
    c = len(OFFSETS)
    heading = np.empty(m)
    spin = np.zeros(m, dtype=np.int8)
    cand = np.empty(c)
    sin_d = np.empty(2 * c)
    cos_d = np.empty(2 * c)
    closing = np.empty(2 * c)
    for k in range(m):
        lo, hi = indptr[k], indptr[k + 1]
        if lo == hi and not blocked[k]:
            heading[k] = want[k]
            continue
        for j in range(c):
            cand[j] = wrap_angle_scalar(want[k] + side[k] * OFFSETS[j])
            a = cand[j]
            motion = a if a >= -max_turn else -max_turn
            motion = motion if motion <= max_turn else max_turn
            sin_d[j], cos_d[j] = sincos_scalar(motion)
            sin_d[c + j], cos_d[c + j] = sincos_scalar(a)
        for d in range(2 * c):
            closing[d] = -np.inf
        for p in range(lo, hi + (1 if blocked[k] else 0)):
            sb, cb = sincos_scalar(bearing[p] if p < hi else 0.0)
            for d in range(2 * c):
                v = cos_d[d] * cb + sin_d[d] * sb
                if v > closing[d]:
                    closing[d] = v
        drive_at = -1
        face_at = -1
        least_at = 0
        least = np.inf
        for j in range(c):
            drives = cos_d[c + j] * cos_d[j] + sin_d[c + j] * sin_d[j] > FREE
            move_closing = closing[j] if drives else 2.0
            if drive_at < 0 and move_closing <= FREE:
                drive_at = j
            if face_at < 0 and closing[c + j] <= FREE:
                face_at = j
            if move_closing < least:
                least = move_closing
                least_at = j
        if drive_at >= 0:
            heading[k] = cand[drive_at]
            continue
        if face_at >= 0:
            turn = spun[k]
            if turn == 0:
                turn = 1.0 if cand[face_at] >= 0 else -1.0
            heading[k] = turn * _PI
            spin[k] = np.int8(turn)
        else:
            heading[k] = cand[least_at]
    return heading, spin


def _steer_compiled(
    indptr: ArrayLike,
    bearing: ArrayLike,
    blocked: ArrayLike,
    want: ArrayLike,
    side: ArrayLike,
    spun: ArrayLike,
    max_turn: float,
) -> tuple[F64, NDArray[np.int8]]:
    return _steer_loop(*_inputs(indptr, bearing, blocked, want, side, spun), float(max_turn))


steer = choose(steer_reference, _steer_compiled)
"""``steer(indptr, bearing, blocked, want, side, spun, max_turn) -> (heading, spin)``."""

__all__ = ["FREE", "OFFSETS", "steer", "steer_reference"]
