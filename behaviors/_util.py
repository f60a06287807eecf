"""Shared pieces of the node library: parameter checks, row-safe reductions, steering, spring sums.

Every node computes each robot's result from that robot's rows only, and the two executors call a
node with all rows at once or one row at a time. The helpers here are written so that the result
for a row is bit-identical either way -- and on every machine: sums over the neighbour axis run in
one fixed order (:func:`swarmbt.pmath.row_sums`), angles go through :mod:`swarmbt.pmath` -- and
a robot never counts itself as a neighbour even if a radio model forgets to mask the diagonal.

They are also where the node library spends its time, so they are written for few NumPy calls per
node (at 20 robots a call costs about as much as its arithmetic) and no (rows, n, n) temporaries
(at 2000 robots those dominate): :func:`steer_clear` and :func:`spring_sums` work only on the
pairs that matter, with exactly the arithmetic of the all-pairs formulas they replace. The
relative-neighbourhood test of ``line_spring`` has a module of its own, :mod:`._relative`.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Iterable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmbt import pmath
from swarmbt.bt import status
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


def rows_of(values: np.ndarray, idx: IndexArray) -> np.ndarray:
    """``values[idx]`` for a (rows, n) array: its rows ``idx``, as a new array.

    ``take`` copies each row whole, several times faster than fancy indexing's element-wise
    copy (measured with NumPy 2: 2.5 µs against 20 µs for 2000 rows of 20 booleans), and the
    method is no slower than fancy indexing for a single row either.
    """
    return values.take(idx, axis=0)


def neighbours(ctx: TickContext, idx: IndexArray) -> NDArray[np.bool_]:
    """(len(idx), n): which senders of its world each robot heard this step, never itself."""
    mask = rows_of(ctx.radio.heard, idx)
    if mask.dtype != np.bool_:
        mask = mask.astype(bool)
    mask[np.arange(len(idx)), ctx.local[idx]] = False
    return mask


def sent(ctx: TickContext, idx: IndexArray, key: str) -> np.ndarray:
    """(len(idx), n): the ``key`` value every sender of each robot's world broadcast."""
    return rows_of(np.asarray(ctx.radio.messages[key]), ctx.world_of[idx])


_BITS = {1: np.int8, 2: np.int16, 4: np.int32, 8: np.int64}
_BLEND_SIZE = 8192  # from this many elements the bit blend beats np.where


def fill_outside(mask: NDArray[np.bool_], values: np.ndarray, fill: float | np.number[Any]) -> np.ndarray:
    """``np.where(mask, values, fill)`` for a scalar ``fill``, bit for bit, several times faster.

    ``np.where`` branches on every element, and on a mask as irregular as "which neighbours were
    heard" that costs about 3 ns an element (130 µs for 2000 × 20); blending the bit patterns,
    ``((values ^ fill) & -mask) ^ fill``, costs a few array passes and no branches.
    """
    if np.size(values) < _BLEND_SIZE:
        return np.where(mask, values, fill)  # as quick below a few thousand elements (measured)
    dtype = np.result_type(values, fill)  # the type np.where would give
    ints = _BITS.get(dtype.itemsize)
    if ints is None or dtype.kind not in "iuf" or np.shape(values) != np.shape(mask):
        return np.where(mask, values, fill)
    v = np.ascontiguousarray(values, dtype=dtype)
    bits = v.view(ints)
    f = np.asarray(fill, dtype=dtype).view(ints)
    select = np.asarray(mask, dtype=np.bool_).view(np.uint8).astype(ints)
    np.negative(select, out=select)  # all ones where mask holds, zeros elsewhere
    out = np.bitwise_xor(bits, f)
    out &= select
    out ^= f
    return out.view(v.dtype)


def row_sum(values: np.ndarray) -> NDArray[np.float64]:
    """Sum over the neighbour axis in one fixed order (:func:`swarmbt.pmath.row_sums`): the same
    for a row whether it is ticked alone or in a batch, and on every machine."""
    return pmath.row_sums(values)


_PRODUCT_ROWS = 128  # below this many rows NumPy's own sum is quicker than the product (measured)
_PRODUCT_N = 256  # the product counts in uint8: at most 255 per row


def row_count(mask: np.ndarray) -> NDArray[np.int64]:
    """Number of true entries per row.

    From a hundred rows or so, an integer matrix-vector product with a vector of ones: NumPy's own
    integer loop (never BLAS, whose kernels differ from CPU to CPU), exact, and about half the
    time of NumPy's sum along a short axis (2000 rows of 20: 44 µs against 71 µs).
    """
    m = np.asarray(mask, dtype=np.bool_)
    if m.ndim != 2 or m.shape[0] < _PRODUCT_ROWS or m.shape[1] >= _PRODUCT_N:
        return np.add.reduce(m, axis=-1, dtype=np.int64)
    ones = _ones_u8(m.shape[1])
    return (m.view(np.uint8) @ ones).astype(np.int64)


@functools.lru_cache(maxsize=8)
def _ones_u8(n: int) -> NDArray[np.uint8]:
    ones = np.ones(n, dtype=np.uint8)
    ones.flags.writeable = False
    return ones


def row_any(mask: np.ndarray) -> NDArray[np.bool_]:
    """Whether each row has a true entry: :func:`row_count` > 0 from a hundred rows or so (for the
    same reason), NumPy's own ``any`` below."""
    m = np.asarray(mask, dtype=np.bool_)
    if m.ndim == 2 and m.shape[0] < _PRODUCT_ROWS:
        return np.asarray(m.any(axis=1), dtype=np.bool_)
    return np.asarray(row_count(m) > 0, dtype=np.bool_)


def verdict(ok: np.ndarray) -> NDArray[np.int8]:
    """SUCCESS where ``ok`` is true, FAILURE elsewhere: ``status.from_bool`` in one NumPy call."""
    if ok.dtype != np.bool_:
        ok = ok.astype(bool)
    return np.subtract(status.FAILURE, ok, dtype=np.int8)


def constant(code: np.int8, m: int) -> NDArray[np.int8]:
    """A fresh int8 array of ``m`` copies of the status ``code``."""
    out = np.empty(m, dtype=np.int8)
    out.fill(code)
    return out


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
    ranges = np.asarray(rows_of(ctx.radio.range, idx), dtype=np.float64)
    return steer_rows(ctx, idx, want, side, ctx.bb[spin_key], neighbours(ctx, idx), ranges)


def steer_rows(
    ctx: TickContext,
    idx: IndexArray,
    want: np.ndarray,
    side: np.ndarray,
    memory: np.ndarray,
    mask: NDArray[np.bool_],
    ranges: NDArray[np.float64],
    bearings: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """:func:`steer_clear` for a node that already holds the rows' neighbour ``mask`` and ``ranges``.

    ``memory`` is the spin column; ``bearings`` (the rows' ``radio.bearing``) is read when not given.
    Only robots that touch something pay for the candidates, and only their touching bodies enter
    the sums: a robot touches a few bodies, not all ``n`` senders of its world.
    """
    reach = np.float64(CONTACT_RADII) * np.float64(ctx.hardware.body_radius)
    touching = mask & (ranges < reach)
    blocked = np.asarray(ctx.senses.obstacle_ahead[idx], dtype=bool)
    busy = row_any(touching) | blocked
    out = np.array(want, dtype=np.float64)
    b = np.flatnonzero(busy)
    if len(b) == 0:
        memory[idx] = 0
        return out
    every = len(b) == len(idx)  # every robot touches something: no rows to pick out
    rows = idx if every else idx[b]
    spun = memory[rows].astype(np.float64)
    busy_want = out
    if not every:
        memory[idx] = 0
        busy_want, side, touching, blocked = out[b], side[b], rows_of(touching, b), blocked[b]
        if bearings is not None:
            bearings = rows_of(bearings, b)
    if bearings is None:
        bearings = rows_of(ctx.radio.bearing, rows)
    hw_turn = np.float64(ctx.hardware.max_turn)
    heading, spin = _steer(hw_turn, busy_want, side, touching, blocked, np.asarray(bearings, dtype=np.float64), spun)
    memory[rows] = spin.astype(memory.dtype)
    if every:
        return heading
    out[b] = heading
    return out


def _steer(
    hw_turn: np.float64,
    want: np.ndarray,
    side: np.ndarray,
    touching: NDArray[np.bool_],
    blocked: NDArray[np.bool_],
    bearings: NDArray[np.float64],
    spun: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`steer_clear` for robots that touch something: their directions and new spin memory.

    Each touching body (and the obstacle straight ahead, at bearing 0) is one (robot, body) pair;
    the closing of every candidate on every pair is one row of a (pairs, 34) array -- the 17
    candidate motions and the 17 candidates -- and a robot's closing is the maximum over its pairs.
    """
    k = len(want)
    if blocked.any():  # the obstacle ahead is one more body, at bearing 0, after the others
        ext = np.concatenate([touching, blocked[:, None]], axis=1)
        rp, jp = np.nonzero(ext)  # row-major: each robot's pairs are consecutive
        pair = np.concatenate([bearings, np.zeros((k, 1))], axis=1)[rp, jp]
    else:
        rp, jp = np.nonzero(touching)
        pair = bearings[rp, jp]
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


_FRESH_BYTES = 65536  # arrays up to this size are allocated afresh (cheap); larger ones are reused

_SCRATCH = threading.local()


def scratch(shape: tuple[int, ...], count: int, name: str, dtype: type[np.generic] = np.float64) -> list[np.ndarray]:
    """``count`` scratch arrays of ``shape`` and ``dtype``, kept per thread under ``name``, each
    starting on a 64-byte boundary (:func:`aligned_empty`).

    Every caller writes what it reads, so the reuse changes no result; it saves the page faults of
    fresh arrays of (rows × n) values, which cost as much as the arithmetic on them.
    """
    pool: dict[str, list[np.ndarray]] | None = getattr(_SCRATCH, "pool", None)
    if pool is None:
        pool = _SCRATCH.pool = {}
    bufs = pool.get(name)
    if bufs is None or bufs[0].shape != shape or len(bufs) != count or bufs[0].dtype != dtype:
        bufs = pool[name] = [aligned_empty(shape, dtype) for _ in range(count)]
    return bufs


_ALIGN = 64  # bytes: a cache line, and the widest vector load


def aligned_empty(shape: tuple[int, ...], dtype: type[np.generic] = np.float64) -> np.ndarray:
    """``np.empty(shape, dtype)`` whose data starts on a 64-byte boundary.

    Large NumPy arrays come from ``mmap`` with their data 16 bytes into a page, so every vector
    load of a loop over them straddles two cache lines; over the relative search's arrays the
    aligned ones are about 7 % quicker (measured, NumPy 2.4 on x86-64). Values are unaffected.
    """
    item = np.dtype(dtype)
    nbytes = int(np.prod(shape, dtype=np.int64)) * item.itemsize
    raw = np.empty(nbytes + _ALIGN, dtype=np.uint8)
    start = -raw.ctypes.data % _ALIGN
    return raw[start : start + nbytes].view(item).reshape(shape)


def spring_sums(
    mask: NDArray[np.bool_],
    ranges: NDArray[np.float64],
    rel_x: NDArray[np.float64],
    rel_y: NDArray[np.float64],
    a_over_rc: np.float64,
    b: np.float64,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per row, the sums of k·rel_x and k·rel_y over the links in ``mask``, k = a/r_c − b/r.

    The spring law of the sweeper (F = a·r/r_c − b·r̂, written as k·r). Each link's term is
    computed only where ``mask`` holds (a robot keeps a few links of its n senders) and placed in
    an otherwise zero array, so the sum runs over exactly the terms, and in exactly the order, of
    summing ``where(mask, k * rel, 0)`` across the row (:func:`row_sum`). From a few dozen rows the
    terms are laid out sender by sender, both sums together, and summed down that layout by
    :func:`swarmbt.pmath.column_sums`: the same numbers in the same order, several times faster. A ``mask`` whose
    transpose is C-contiguous (as :func:`._relative.relative_links` returns it) is read as it lies.
    """
    m, n = mask.shape
    big = 2 * mask.size * 8 > _FRESH_BYTES
    if m >= _LANE_ROWS:
        # Both sums at once, laid out (2, n, m): x terms, then y terms, each row one sender.
        if mask.T.flags.c_contiguous:  # sender-major already (relative_links gives it so)
            cells = np.flatnonzero(mask.T)
            at = _transposed_cells(n, m).take(cells)
        else:
            at = np.flatnonzero(mask)
            cells = _transposed_cells(m, n).take(at)
        k = a_over_rc - b / np.ravel(ranges)[at]
        terms = scratch((2, n, m), 1, "spring_lanes")[0] if big else np.empty((2, n, m))
        terms.fill(0.0)
        flat = terms.reshape(-1)
        flat[cells] = k * np.ravel(rel_x)[at]
        flat[cells + n * m] = k * np.ravel(rel_y)[at]
        both = pmath.column_sums(terms)
        return both[0], both[1]
    at = np.flatnonzero(mask)
    k = a_over_rc - b / np.ravel(ranges)[at]
    terms = scratch((m, n), 1, "spring")[0] if big else np.empty((m, n))
    sums = []
    for rel in (rel_x, rel_y):
        terms.fill(0.0)
        terms.reshape(-1)[at] = k * np.ravel(rel)[at]
        sums.append(row_sum(terms))
    return sums[0], sums[1]


_LANE_ROWS = 64  # from this many rows the sender-by-sender layout is the quicker (measured)


@functools.lru_cache(maxsize=8)
def _transposed_cells(m: int, n: int) -> NDArray[np.intp]:
    """For each flat cell ``row * n + j`` of an (m, n) array, its flat cell ``j * m + row`` in the
    transposed (n, m) layout: one lookup instead of a division per link (batch sizes repeat)."""
    cells = np.arange(n * m, dtype=np.intp).reshape(n, m).T.ravel()
    cells.flags.writeable = False
    return cells
