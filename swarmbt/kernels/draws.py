"""A node's random numbers for one tick: :func:`swarmbt.rng.uniform` of many robots in one call.

``ctx.uniforms(stream, idx, draws)`` asks, per robot of ``idx`` and per draw, for
``rng.uniform(seed of its world, step, stream, robot, draw)``. In NumPy that is some twenty calls on
small arrays (the splitmix64 finaliser is five operations, applied four times), tens of
microseconds at any size; the compiled twin does the same integer arithmetic robot by robot.

The hash is :mod:`swarmbt.rng`'s, operation for operation: the reference calls that module's own
functions, the twin uses its constants, and ``tests/kernels/test_draws_kernel.py`` holds both to
``rng.uniform`` bit for bit. The input is each world's *step key*, ``rng.step_prefix_u64(seed,
step)``, which a tick context computes once a step; then per robot its world, its index within
the world, and the stream and draws.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from swarmbt import rng
from swarmbt.kernels._compile import choose, compiled
from swarmbt.rng import _M1, _M2, _S11, _S27, _S30, _S31, _TO_UNIT  # the hash this kernel compiles

U64 = NDArray[np.uint64]
F64 = NDArray[np.float64]

_ONE = np.uint64(1)


def _stream_key(stream: int) -> np.uint64:
    """``(stream & 0xFFFFFFFF) * M1`` modulo 2**64: the stream's part of the prefix."""
    return np.uint64(((stream & 0xFFFFFFFF) * int(_M1)) & 0xFFFFFFFFFFFFFFFF)


def uniforms_reference(
    step_keys: U64, world: NDArray[np.intp], robot: NDArray[np.intp], stream: int, draws: Sequence[int]
) -> F64:
    """(len(draws), m) uniform floats in [0, 1): row ``d`` for draw ``draws[d]`` of each robot."""
    prefix = rng.stream_prefix_u64(np.asarray(step_keys, dtype=np.uint64)[world], stream)
    bits = rng.finish_draws_u64(prefix, robot, draws)
    out = np.empty((len(draws), len(prefix)))
    for d, b in enumerate(bits):
        out[d] = rng.to_unit(b)
    return out


@compiled
def _mix(x: np.uint64) -> np.uint64:
    x ^= x >> _S30
    x *= _M1
    x ^= x >> _S27
    x *= _M2
    x ^= x >> _S31
    return x


@compiled
def _uniforms_loop(step_keys: U64, world: NDArray[np.intp], robot: NDArray[np.intp], stream_key: np.uint64,
                   draws: U64) -> F64:
    m = len(world)
    out = np.empty((len(draws), m))
    for i in range(m):
        prefix = _mix(step_keys[world[i]] ^ stream_key)
        h = _mix(prefix ^ ((np.uint64(robot[i]) + _ONE) * _M2))
        for d in range(len(draws)):
            out[d, i] = np.float64(_mix(h ^ draws[d]) >> _S11) * _TO_UNIT
    return out


def _uniforms_compiled(
    step_keys: U64, world: NDArray[np.intp], robot: NDArray[np.intp], stream: int, draws: Sequence[int]
) -> F64:
    codes = np.array([d & 0xFFFFFFFF for d in draws], dtype=np.uint64)
    return _uniforms_loop(
        np.ascontiguousarray(step_keys, dtype=np.uint64), np.ascontiguousarray(world, dtype=np.intp),
        np.ascontiguousarray(robot, dtype=np.intp), _stream_key(stream), codes,
    )


uniforms = choose(uniforms_reference, _uniforms_compiled)
"""``uniforms(step_keys, world, robot, stream, draws) -> (len(draws), m)`` floats in [0, 1)."""

__all__ = ["uniforms", "uniforms_reference"]
