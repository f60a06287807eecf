"""Counter-based random numbers.

Every random number in swarmbt is a pure function of (world seed, step, stream, robot, draw):
a splitmix64-style hash of those integers. There is no generator state to advance, so a world's
trajectory cannot depend on which batch it runs in, on the executor that ticks its trees (each robot
alone, or all robots at once), or on the process. ``stream`` names the consumer -- a behaviour node
(from its position in its tree), the message-loss model, the initial placement -- so that two
consumers never share numbers.

Never use Python's ``random`` or ``np.random``'s global state anywhere in the simulation.
"""

from __future__ import annotations

import zlib
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt import pmath

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_S30, _S27, _S31, _S11 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(11)
_TO_UNIT = 1.0 / float(1 << 53)


def stream_id(name: str) -> int:
    """A stable 32-bit stream number for a consumer's name (the same in every process)."""
    return zlib.crc32(name.encode("utf-8"))


def _mix(x: NDArray[np.uint64]) -> NDArray[np.uint64]:
    """splitmix64's finaliser, in place on ``x`` (a fresh array, or a scalar)."""
    x ^= x >> _S30
    x *= _M1
    x ^= x >> _S27
    x *= _M2
    x ^= x >> _S31
    return x


def prefix_u64(seed: ArrayLike, step: int, stream: int) -> NDArray[np.uint64]:
    """The part of :func:`hash_u64` that depends on (seed, step, stream) only.

    Many robots of a world draw from the same stream in the same step: the prefix can then be
    computed once per world and shared (``finish_u64(prefix[world], robot, draw)``), with the same
    bits as ``hash_u64``. It is ``stream_prefix_u64(step_prefix_u64(seed, step), stream)``.
    """
    return stream_prefix_u64(step_prefix_u64(seed, step), stream)


def step_prefix_u64(seed: ArrayLike, step: int) -> NDArray[np.uint64]:
    """The part of :func:`hash_u64` that depends on (seed, step) only: one per world and step."""
    with np.errstate(over="ignore"):
        s = np.asarray(seed, dtype=np.uint64)
        h = _mix(s * _GOLDEN + np.uint64(0x632BE59BD9B4E019))
        return _mix(h ^ (np.uint64(step & 0xFFFFFFFFFFFF) * _GOLDEN))


def stream_prefix_u64(step_prefix: ArrayLike, stream: int) -> NDArray[np.uint64]:
    """:func:`prefix_u64` from a :func:`step_prefix_u64`."""
    with np.errstate(over="ignore"):
        return _mix(np.asarray(step_prefix, dtype=np.uint64) ^ (np.uint64(stream & 0xFFFFFFFF) * _M1))


def finish_u64(prefix: ArrayLike, robot: ArrayLike, draw: int = 0) -> NDArray[np.uint64]:
    """:func:`hash_u64` from a :func:`prefix_u64`; ``prefix`` and ``robot`` broadcast."""
    return finish_draws_u64(prefix, robot, (draw,))[0]


def finish_draws_u64(prefix: ArrayLike, robot: ArrayLike, draws: Sequence[int]) -> list[NDArray[np.uint64]]:
    """:func:`finish_u64` for several ``draws`` at once, sharing the part that does not depend on
    the draw."""
    with np.errstate(over="ignore"):
        r = np.asarray(robot, dtype=np.uint64)
        h = _mix(np.asarray(prefix, dtype=np.uint64) ^ ((r + np.uint64(1)) * _M2))
        return [_mix(h ^ np.uint64(draw & 0xFFFFFFFF)) for draw in draws]


def hash_u64(seed: ArrayLike, step: int, stream: int, robot: ArrayLike, draw: int = 0) -> NDArray[np.uint64]:
    """64 random bits per element; ``seed`` and ``robot`` broadcast against each other."""
    return finish_u64(prefix_u64(seed, step, stream), robot, draw)


def to_unit(bits: NDArray[np.uint64]) -> NDArray[np.float64]:
    """Uniform floats in [0, 1) from 64 random bits each (their top 53)."""
    out: NDArray[np.float64] = (bits >> _S11).astype(np.float64)
    out *= _TO_UNIT
    return out


def uniform(seed: ArrayLike, step: int, stream: int, robot: ArrayLike, draw: int = 0) -> NDArray[np.float64]:
    """Uniform floats in [0, 1), one per element of the broadcast of ``seed`` and ``robot``."""
    return to_unit(hash_u64(seed, step, stream, robot, draw))


def normal(seed: ArrayLike, step: int, stream: int, robot: ArrayLike, draw: int = 0) -> NDArray[np.float64]:
    """Standard normal floats (Box-Muller over two independent uniform draws)."""
    u1 = uniform(seed, step, stream, robot, 2 * draw)
    u2 = uniform(seed, step, stream, robot, 2 * draw + 1)
    # 1 - u1 is exact (u1 is a multiple of 2**-53 below 1), so log(1 - u1) is log1p(-u1)
    return np.sqrt(-2.0 * pmath.log(1.0 - u1)) * pmath.cos(2.0 * np.pi * u2)
