"""The motion command of ``move_along_force``: ``gain`` times the summed force, or standing still.

``behaviors/motion.py``'s ``MoveAlongForce`` in one call, per robot: the command is
``(gain·fx, gain·fy)``, or ``(0, 0)`` where the robot stands still -- its force weaker than
``deadband`` (when that is above 0), or, with ``hold_at_nest``, it touches the nest and is not a
puller and (when ``crowd`` is given, the number of robots at the nest it hears, −1 meaning "not
counted") it hears at most ``nest_crowd`` of them -- except that in a group one larger than that
(``crowd == nest_crowd + 1``) it holds only when its ``coin`` is at least ``leave_chance``, when
``use_coin`` is set.

The node counts the crowd and draws the coins (a robot's coin is the same whoever else draws);
this is the arithmetic and the rule.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt.kernels._compile import choose, compiled, flat_f64

F64 = NDArray[np.float64]


def along_force_reference(
    fx: ArrayLike, fy: ArrayLike, at_nest: ArrayLike, puller: ArrayLike, crowd: ArrayLike, coin: ArrayLike,
    gain: float, deadband: float, hold_at_nest: bool, nest_crowd: int, leave_chance: float, use_coin: bool,
) -> tuple[F64, F64]:
    """``(cmd_x, cmd_y)`` per robot (module docstring), in NumPy."""
    fx = np.asarray(fx).astype(np.float64)
    fy = np.asarray(fy).astype(np.float64)
    g = np.float64(gain)
    still = np.sqrt(fx * fx + fy * fy) < np.float64(deadband) if deadband > 0 else None
    if hold_at_nest:
        hold = np.asarray(at_nest, dtype=bool) & ~np.asarray(puller).astype(bool)
        crowd = np.asarray(crowd)
        counted = hold & (crowd >= 0)
        hold[counted] = crowd[counted] <= nest_crowd
        if use_coin:
            small = counted & (crowd == nest_crowd + 1)
            hold[small] = np.asarray(coin, dtype=np.float64)[small] >= np.float64(leave_chance)
        still = hold if still is None else still | hold
    if still is None:
        return g * fx, g * fy
    return np.where(still, 0.0, g * fx), np.where(still, 0.0, g * fy)


@compiled
def _along_force_loop(
    fx: F64, fy: F64, at_nest: NDArray[np.bool_], puller: NDArray[np.bool_], crowd: NDArray[np.int64], coin: F64,
    gain: float, deadband: float, hold_at_nest: bool, nest_crowd: int, leave_chance: float, use_coin: bool,
) -> tuple[F64, F64]:
    m = len(fx)
    cmd_x = np.empty(m)
    cmd_y = np.empty(m)
    for r in range(m):
        still = deadband > 0 and math.sqrt(fx[r] * fx[r] + fy[r] * fy[r]) < deadband
        if hold_at_nest and at_nest[r] and not puller[r]:
            hold = True
            if crowd[r] >= 0:
                hold = crowd[r] <= nest_crowd
                if use_coin and crowd[r] == nest_crowd + 1:
                    hold = coin[r] >= leave_chance
            still = still or hold
        if still:
            cmd_x[r] = 0.0
            cmd_y[r] = 0.0
        else:
            cmd_x[r] = gain * fx[r]
            cmd_y[r] = gain * fy[r]
    return cmd_x, cmd_y


def _along_force_compiled(
    fx: ArrayLike, fy: ArrayLike, at_nest: ArrayLike, puller: ArrayLike, crowd: ArrayLike, coin: ArrayLike,
    gain: float, deadband: float, hold_at_nest: bool, nest_crowd: int, leave_chance: float, use_coin: bool,
) -> tuple[F64, F64]:
    def flags(a: ArrayLike) -> NDArray[np.bool_]:
        return np.ascontiguousarray(np.asarray(a).astype(bool, copy=False)).reshape(-1)

    return _along_force_loop(
        flat_f64(fx), flat_f64(fy),
        flags(at_nest), flags(puller), np.ascontiguousarray(crowd, dtype=np.int64).reshape(-1),
        flat_f64(coin), float(gain), float(deadband), bool(hold_at_nest),
        int(nest_crowd), float(leave_chance), bool(use_coin),
    )


along_force = choose(along_force_reference, _along_force_compiled)
"""``along_force(fx, fy, at_nest, puller, crowd, coin, gain, deadband, hold_at_nest, nest_crowd,
leave_chance, use_coin) -> (cmd_x, cmd_y)``."""

__all__ = ["along_force", "along_force_reference"]
