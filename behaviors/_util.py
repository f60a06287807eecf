"""Shared pieces of the node library: parameter checks against the scenario, and row-safe reductions.

Every node computes each robot's result from that robot's rows only, and the two executors call a
node with all rows at once or one row at a time. The helpers here are written so that the result
for a row is bit-identical either way: reductions over the neighbour axis run on C-contiguous
copies (NumPy's pairwise summation depends on memory layout), and a robot never counts itself as a
neighbour even if a radio model forgets to mask the diagonal.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray

from swarmbt.bt.context import IndexArray, KeySpec, TickContext
from swarmbt.bt.node import WorldInfo
from swarmbt.errors import ScenarioError, did_you_mean

TWO_PI = np.float64(2.0 * np.pi)

CLOCK_ANGLE = "clock_angle"
CLOCK_ANGLE_SPEC = KeySpec(
    np.float64,
    0.0,
    "radians the puller's sweep clock has turned since it was last reset (never wrapped)",
)


def require_role(world: WorldInfo, role: str, param: str | tuple[str | int, ...]) -> None:
    """Raise a ``ScenarioError`` on ``param`` unless ``role`` is one of the scenario's roles."""
    if role not in world.roles:
        path = (param,) if isinstance(param, str) else param
        raise ScenarioError(
            f"unknown role '{role}' (roles: {', '.join(world.roles)})",
            path,
            hint=did_you_mean(role, world.roles),
        )


def require_signal(world: WorldInfo, signal: str, param: str, kinds: Iterable[str]) -> None:
    """Raise a ``ScenarioError`` on ``param`` unless ``signal`` is declared with one of ``kinds``."""
    allowed = tuple(kinds)
    kind = world.signals.get(signal)
    if kind is None:
        declared = ", ".join(sorted(world.signals)) or "none"
        raise ScenarioError(
            f"unknown signal '{signal}' (declared signals: {declared})",
            (param,),
            hint=did_you_mean(signal, world.signals),
        )
    if kind not in allowed:
        same_kind = sorted(name for name, k in world.signals.items() if k in allowed)
        hint = did_you_mean(signal, same_kind)
        if hint is None:
            hint = f"declared {' or '.join(allowed)} signals: {', '.join(same_kind) or 'none'}"
        raise ScenarioError(
            f"signal '{signal}' is a {kind}; this node needs a {' or '.join(allowed)}", (param,), hint=hint
        )


def neighbours(ctx: TickContext, idx: IndexArray) -> NDArray[np.bool_]:
    """(len(idx), n): which senders of its world each robot heard this step, never itself."""
    heard = np.asarray(ctx.radio.heard[idx], dtype=bool)
    own = ctx.local[idx]
    return heard & (np.arange(ctx.n)[None, :] != own[:, None])


def sent(ctx: TickContext, idx: IndexArray, key: str) -> np.ndarray:
    """(len(idx), n): the ``key`` value every sender of each robot's world broadcast."""
    return np.asarray(ctx.radio.messages[key])[ctx.world_of[idx]]


def heard_values(ctx: TickContext, idx: IndexArray, key: str) -> tuple[NDArray[np.bool_], np.ndarray]:
    """The neighbour mask and the ``key`` values heard (0 where nothing was heard)."""
    mask = neighbours(ctx, idx)
    values = sent(ctx, idx, key)
    return mask, np.where(mask, values, np.zeros((), dtype=values.dtype))


def row_sum(values: np.ndarray) -> NDArray[np.float64]:
    """Sum over the neighbour axis, the same for a row whether it is ticked alone or in a batch."""
    return np.add.reduce(np.ascontiguousarray(values, dtype=np.float64), axis=1)


def row_count(mask: np.ndarray) -> NDArray[np.int64]:
    """Number of true entries per row."""
    return np.count_nonzero(np.ascontiguousarray(mask), axis=1).astype(np.int64)


def rotate(x: np.ndarray, y: np.ndarray, angle: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotate vectors (x, y) anticlockwise by ``angle`` radians, elementwise."""
    c = np.cos(angle)
    s = np.sin(angle)
    return c * x - s * y, s * x + c * y


CONTACT_RADII = 3.0
"""Neighbours heard closer than this many body radii (centre to centre) count as touching: the
world will not let a robot drive toward them, so steering must not ask it to."""

SPIN_SPEC = KeySpec(np.int8, 0, "way a blocked robot is turning on the spot (+1 left, -1 right, 0 not)")

_OFFSETS = np.array([0.0] + [s * k * np.pi / 8 for k in range(1, 9) for s in (1.0, -1.0)])


def steer_clear(
    ctx: TickContext, idx: IndexArray, want: np.ndarray, side: np.ndarray, spin_key: str
) -> NDArray[np.float64]:
    """The direction to ask for instead of ``want`` so as not to drive into a touching body.

    ``want`` is the preferred direction in each robot's frame; ``side`` (+1 left, -1 right) the side
    to try first. Touching bodies are the neighbours heard within ``CONTACT_RADII`` body radii and,
    when the obstacle sensor fires, whatever is straight ahead. A direction is free when it makes at
    least a right angle with every touching body, so moving along it does not close on any of them.

    Candidates are ``want`` turned by 0, ±π/8, ±π/4, ... ±π (``side`` first). The robot drives toward
    the first candidate whose motion -- along its heading after the world's turn of at most
    ``max_turn``, at a speed scaled by how well it then faces the candidate -- is free and not nil.
    If none is but some direction is, it turns on the spot toward it, and keeps turning the same
    way (remembered in ``spin_key``) until it can drive: otherwise the target's side would flip as
    it turns and it would rock back and forth. Hemmed in on every side, it drives where it closes
    least on its neighbours, which the world allows slowly. Touching nothing, it asks for ``want``.
    """
    reach = np.float64(CONTACT_RADII) * np.float64(ctx.hardware.body_radius)
    ranges = np.asarray(ctx.radio.range[idx], dtype=np.float64)
    touching = neighbours(ctx, idx) & (ranges < reach)
    blocked = np.asarray(ctx.senses.obstacle_ahead[idx], dtype=bool)
    touching = np.concatenate([touching, blocked[:, None]], axis=1)
    busy = touching.any(axis=1)
    memory = ctx.bb[spin_key]
    memory[idx[~busy]] = 0
    out = np.array(want, dtype=np.float64)
    if busy.any():
        b = np.flatnonzero(busy)
        bearings = np.asarray(ctx.radio.bearing[idx[b]], dtype=np.float64)
        bearings = np.concatenate([bearings, np.zeros((len(b), 1))], axis=1)
        out[b] = _steer(ctx, idx[b], out[b], side[b], touching[b], bearings, memory)
    return out


def _steer(
    ctx: TickContext,
    idx: IndexArray,
    want: np.ndarray,
    side: np.ndarray,
    touching: NDArray[np.bool_],
    bearings: NDArray[np.float64],
    memory: np.ndarray,
) -> NDArray[np.float64]:
    """:func:`steer_clear` for robots that touch something."""
    hw_turn = np.float64(ctx.hardware.max_turn)
    cand = want[:, None] + side[:, None] * _OFFSETS[None, :]
    cand = np.arctan2(np.sin(cand), np.cos(cand))
    motion = np.clip(cand, -hw_turn, hw_turn)
    cb = np.cos(bearings)[:, None, :]
    sb = np.sin(bearings)[:, None, :]

    def closing(directions: np.ndarray) -> NDArray[np.float64]:
        """Per candidate, the most it closes on any touching body (cosine; -2 when none)."""
        c = np.cos(directions)[:, :, None] * cb + np.sin(directions)[:, :, None] * sb
        return np.asarray(np.where(touching[:, None, :], c, -2.0).max(axis=2), dtype=np.float64)

    # a candidate more than a right angle beyond the world's turn gives no forward speed at all
    drives = np.cos(cand - motion) > 1e-9
    move_closing = np.where(drives, closing(motion), 2.0)
    can_move = move_closing <= 1e-9
    can_face = closing(cand) <= 1e-9

    def pick(choice: np.ndarray) -> NDArray[np.float64]:
        return np.take_along_axis(cand, choice[:, None], axis=1)[:, 0]

    drive = pick(np.argmax(can_move, axis=1))
    face = pick(np.argmax(can_face, axis=1))
    squeeze = pick(np.argmin(move_closing, axis=1))

    spun = memory[idx].astype(np.float64)
    turn = np.where(spun != 0, spun, np.where(face >= 0, 1.0, -1.0))
    moves = can_move.any(axis=1)
    spins = ~moves & can_face.any(axis=1)
    memory[idx] = np.where(spins, turn, 0).astype(memory.dtype)
    # straight behind, on the chosen side: the world turns the robot on the spot by max_turn
    behind = turn * np.float64(np.pi)
    return np.asarray(np.where(moves, drive, np.where(spins, behind, squeeze)), dtype=np.float64)
