"""Shared pieces of the node library: steering and the spring sum.

Every node computes each robot's result from that robot's readings only, and the two executors call
a node with all rows at once or one row at a time. Nodes read what a robot heard through
:mod:`swarmbt.neighbourhood` (``ctx.heard(idx)``): one entry per (receiver, sender) pair, whose
reductions give a row the same bits however it is batched, and cost time in proportion to the pairs
heard rather than to robots squared. The helpers here work on those pairs too: :func:`steer_clear`
looks only at the bodies a robot touches, :func:`spring` sums over the links it is given. The
relative-neighbourhood test of ``line_spring`` is a kernel,
:func:`swarmbt.kernels.relative.relative_neighbourhood`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath
from swarmbt.bt.context import KeySpec, TickContext, read_rows
from swarmbt.neighbourhood import Heard

TWO_PI = np.float64(2.0 * np.pi)

CLOCK_ANGLE = "clock_angle"
CLOCK_ANGLE_SPEC = KeySpec(
    np.float64,
    0.0,
    "radians the puller's sweep clock has turned since it was last reset (never wrapped)",
)


CONTACT_RADII = 3.0
"""Neighbours heard closer than this many body radii (centre to centre) count as touching: the
world will not let a robot drive toward them, so steering must not ask it to."""

SPIN_SPEC = KeySpec(np.int8, 0, "way a blocked robot is turning on the spot (+1 left, -1 right, 0 not)")

_OFFSETS = np.array([0.0] + [s * k * np.pi / 8 for k in range(1, 9) for s in (1.0, -1.0)])


def steer_clear(
    ctx: TickContext, heard: Heard, want: np.ndarray, side: np.ndarray, memory: np.ndarray
) -> NDArray[np.float64]:
    """The direction to ask for instead of ``want`` so as not to drive into a touching body.

    ``heard`` is what the robots being steered heard (``ctx.heard(rows)``, one view row per robot,
    in the order of ``want``); ``want`` the preferred direction in each robot's frame; ``side``
    (+1 left, -1 right) the side to try first; ``memory`` the spin column. Touching bodies are the
    neighbours heard within ``CONTACT_RADII`` body radii and, when the obstacle sensor fires,
    whatever is straight ahead. A direction is free when it makes at least a right angle with
    every touching body, so moving along it does not close on any of them.

    Candidates are ``want`` turned by 0, ±π/8, ±π/4, ... ±π (``side`` first). The robot drives toward
    the first candidate whose motion -- along its heading after the world's turn of at most
    ``max_turn``, at a speed scaled by how well it then faces the candidate -- is free and not nil.
    If none is but some direction is, it turns on the spot toward it, and keeps turning the same
    way (remembered in ``memory``) until it can drive: otherwise the target's side would flip as
    it turns and it would rock back and forth. Hemmed in on every side, it drives where it closes
    least on its neighbours, which the world allows slowly. Touching nothing, it asks for ``want``.

    Only robots that touch something pay for the candidates, and only their touching bodies enter
    them (:meth:`Heard.closer`): the bearings are read at those pairs alone.
    """
    idx = heard.rows
    reach = np.float64(CONTACT_RADII) * np.float64(ctx.hardware.body_radius)
    touching = heard.closer(reach)
    blocked = np.asarray(read_rows(ctx.senses.obstacle_ahead, idx), dtype=bool)
    busy = touching.any() | blocked
    out = np.array(want, dtype=np.float64)
    b = np.flatnonzero(busy)
    if len(b) == 0:
        memory[idx] = 0
        return out
    every = len(b) == len(idx)  # every robot touches something: no rows to pick out
    rows = idx if every else idx[b]
    spun = memory[rows].astype(np.float64)
    if not every:
        memory[idx] = 0
    # each touching body is one (robot, body) pair, senders ascending; the obstacle straight ahead
    # is one more body, at bearing 0, after the others
    position = np.cumsum(busy) - 1  # of each view row among the busy ones
    rp = position.take(touching.receiver)
    bearing = touching.bearing
    ahead = np.flatnonzero(blocked.take(b))
    if len(ahead):
        order = np.argsort(np.concatenate([rp, ahead]), kind="stable")
        rp = np.concatenate([rp, ahead]).take(order)
        bearing = np.concatenate([bearing, np.zeros(len(ahead))]).take(order)
    hw_turn = np.float64(ctx.hardware.max_turn)
    heading, spin = _steer_pairs(hw_turn, out.take(b), np.asarray(side).take(b), rp, bearing, spun)
    memory[rows] = spin.astype(memory.dtype)
    if every:
        return heading
    out[b] = heading
    return out


def _steer_pairs(
    hw_turn: np.float64,
    want: np.ndarray,
    side: np.ndarray,
    rp: NDArray[np.intp],
    pair: NDArray[np.float64],
    spun: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`steer_clear` for robots that touch something: their directions and new spin memory.

    Each touching body (and the obstacle straight ahead, at bearing 0) is one (robot, body) pair:
    ``rp`` the robot of each pair (ascending, every robot at least once), ``pair`` its bearing. The
    closing of every candidate on every pair is one row of a (pairs, 34) array -- the 17 candidate
    motions and the 17 candidates -- and a robot's closing is the maximum over its pairs.
    """
    k = len(want)
    sb, cb = pmath.sincos(pair)
    sb, cb = sb[:, None], cb[:, None]
    # Every robot here has a pair; with one each (the common case) the pairs are the robots.
    single = len(rp) == k

    cand = want[:, None] + side[:, None] * _OFFSETS[None, :]
    cand = pmath.wrap_angle(cand)
    motion = np.minimum(np.maximum(cand, -hw_turn), hw_turn)  # np.clip, for bounds that are not 0
    directions = np.concatenate([motion, cand], axis=1)
    sin_d, cos_d = pmath.sincos(directions)
    # per pair and direction: cos(direction - bearing), the rate the motion closes on that body
    if single:
        closing = cos_d * cb + sin_d * sb
    else:
        first = np.searchsorted(rp, np.arange(k))
        closing = np.maximum.reduceat(cos_d[rp] * cb + sin_d[rp] * sb, first, axis=0)
    c = len(_OFFSETS)

    # a candidate more than a right angle beyond the world's turn gives no forward speed at all:
    # cos(cand − motion), from the cosines and sines already at hand
    drives = cos_d[:, c:] * cos_d[:, :c] + sin_d[:, c:] * sin_d[:, :c] > 1e-9
    move_closing = np.where(drives, closing[:, :c], 2.0)
    can_move = move_closing <= 1e-9
    can_face = closing[:, c:] <= 1e-9

    rows = np.arange(k)
    drive = cand[rows, np.argmax(can_move, axis=1)]
    face = cand[rows, np.argmax(can_face, axis=1)]
    squeeze = cand[rows, np.argmin(move_closing, axis=1)]

    turn = np.where(spun != 0, spun, np.where(face >= 0, 1.0, -1.0))
    moves = can_move.any(axis=1)
    spins = moves < can_face.any(axis=1)  # cannot move, can face
    # straight behind, on the chosen side: the world turns the robot on the spot by max_turn
    behind = turn * np.float64(np.pi)
    heading = np.where(moves, drive, np.where(spins, behind, squeeze))
    return np.asarray(heading, dtype=np.float64), np.where(spins, turn, 0)


def spring(
    ctx: TickContext, heard: Heard, links: NDArray[np.bool_], a: float, b: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per robot, the sweeper's spring summed over the pairs of ``heard`` where ``links`` holds:
    the sums of k·rel_x and k·rel_y, k = a/r_c − b/r, r_c the radio range (F = a·r/r_c − b·r̂,
    written as k·r). Sums in :meth:`Heard.sum`'s order: each robot's terms one by one in sender
    order, from +0.0. The terms are computed for the links only (a robot keeps a few of the pairs
    it heard)."""
    kept = heard.where(links)
    k = np.float64(a) / np.float64(ctx.hardware.comm_range) - np.float64(b) / kept.range
    terms = np.empty((2, len(k)))
    np.multiply(k, kept.rel_x, out=terms[0])
    np.multiply(k, kept.rel_y, out=terms[1])
    fx, fy = kept.sum(terms)
    return fx, fy
