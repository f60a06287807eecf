"""The sweeper clock: the pullers' clock force and the advance of their clock hand.

A puller feels F_c = c·R(θ)·N̂: size ``c``, pointing at world angle θ + π/2, which in its own frame
(heading anticlockwise from east, from its compass) is θ + π/2 − heading. θ then advances by 2π/T,
T = period_base + period_per_hop × hops, but only while the puller knows its hop count to the nest
(hops > 0): ``behaviors/forces.py``'s ``ClockForce``, whose arithmetic this is, operation for
operation, with the angle's sine and cosine from the portable math.

The inputs are the pullers' own arrays (one entry per puller: robots without a compass are the
node's business); the outputs are the force to add to ``force_x``/``force_y`` and the new θ.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt import pmath
from swarmbt.kernels._compile import choose, compiled, flat_f64
from swarmbt.kernels.pmath import sincos_scalar

F64 = NDArray[np.float64]

HALF_PI = float(np.float64(np.pi / 2))
TWO_PI = float(np.float64(2.0 * np.pi))


def clock_force_reference(
    theta: ArrayLike,
    heading: ArrayLike,
    hops: ArrayLike,
    c: float,
    period_base: float,
    period_per_hop: float,
    wait_for_nest: bool = True,
) -> tuple[F64, F64, F64]:
    """``(fx, fy, theta_next)`` per puller: c·cos and c·sin of θ + π/2 − heading, and θ + 2π/T where
    hops > 0 (θ unchanged elsewhere; everywhere with ``wait_for_nest`` false, the paper's clock)."""
    th = np.asarray(theta, dtype=np.float64)
    h = np.asarray(hops)
    direction = th + np.float64(HALF_PI) - np.asarray(heading, dtype=np.float64)
    sin, cos = pmath.sincos(direction)
    cc = np.float64(c)
    period = np.float64(period_base) + np.float64(period_per_hop) * h.astype(np.float64)
    moves = (h > 0) | (not wait_for_nest)
    return cc * cos, cc * sin, np.where(moves, th + np.float64(TWO_PI) / period, th)


@compiled
def _clock_force_loop(
    theta: F64, heading: F64, hops: F64, c: float, period_base: float, period_per_hop: float, wait: bool
) -> tuple[F64, F64, F64]:
    m = len(theta)
    fx = np.empty(m)
    fy = np.empty(m)
    nxt = np.empty(m)
    for i in range(m):
        sin, cos = sincos_scalar(theta[i] + HALF_PI - heading[i])
        fx[i] = c * cos
        fy[i] = c * sin
        if hops[i] > 0 or not wait:
            nxt[i] = theta[i] + TWO_PI / (period_base + period_per_hop * hops[i])
        else:
            nxt[i] = theta[i]
    return fx, fy, nxt


def _clock_force_compiled(
    theta: ArrayLike,
    heading: ArrayLike,
    hops: ArrayLike,
    c: float,
    period_base: float,
    period_per_hop: float,
    wait_for_nest: bool = True,
) -> tuple[F64, F64, F64]:
    th = flat_f64(theta)
    hd = flat_f64(heading)
    hp = flat_f64(hops)  # hop counts: integers, exact
    return _clock_force_loop(th, hd, hp, float(c), float(period_base), float(period_per_hop), bool(wait_for_nest))


clock_force = choose(clock_force_reference, _clock_force_compiled)
"""``clock_force(theta, heading, hops, c, period_base, period_per_hop, wait_for_nest=True) ->
(fx, fy, theta_next)``."""

__all__ = ["clock_force", "clock_force_reference"]
