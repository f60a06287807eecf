"""The world's signal relay, one step of it: every robot's gradient and flood keys from what it heard.

Run once a step for each gradient and each plain flood (:meth:`swarmbt.world.signals.SignalLayer.update`),
over the links heard (``indptr``, ``senders``: :class:`~swarmbt.world.neighbours.Neighbours`'
compressed rows) and the message every robot broadcast (one value per row):

* **gradient** -- a robot's new value is one more than the least value in ``1 .. cap - 1`` it
  heard (``cap`` the gradient's ``max_hops``), 0 if it heard none; a source (``source``) is 1.
  Only ``active`` rows are written: the value and its counters, ``zero_for`` (steps in a row at
  0) and ``nonzero_for`` (steps in a row not at 0), which wrap as int32 does;
* **flood** -- a robot holds the flood once it has heard it from anyone: ``value |= heard any``,
  active rows only.

Integers and flags only: every order gives the same result. The reference is the NumPy version
the world ran before (a gather of the sent values per pair, a masked minimum over each receiver's
pairs, then ``np.copyto`` of the active rows); the compiled twin one loop over the rows with no
array made per step. Both write in place, so that a step of a small world is one call.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from swarmbt.kernels._compile import choose, compiled
from swarmbt.kernels.reductions import segment_any_reference, segment_min_reference

IntArray = NDArray[np.intp]
I32 = NDArray[np.int32]
Bools = NDArray[np.bool_]


def gradient_step_reference(indptr: IntArray, senders: IntArray, message: I32, cap: int, source: Bools,
                            active: Bools, value: I32, zero_for: I32, nonzero_for: I32) -> None:
    """One step of a gradient, in place (module docstring): ``value``, ``zero_for`` and
    ``nonzero_for`` of the ``active`` rows."""
    sent = np.asarray(message).reshape(-1).take(senders)
    held = np.where((sent > 0) & (sent < cap), sent, np.asarray(cap, dtype=sent.dtype))
    least = segment_min_reference(held, indptr, sent.dtype.type(cap)).astype(np.int32)
    new = np.where(least < cap, least + 1, 0).astype(np.int32)
    new[source] = 1
    np.copyto(value, new, where=active)
    zero = value == 0
    np.copyto(zero_for, np.where(zero, zero_for + 1, 0), where=active)
    np.copyto(nonzero_for, np.where(zero, 0, nonzero_for + 1), where=active)


@compiled
def _gradient_step_compiled(indptr: IntArray, senders: IntArray, message: I32, cap: int, source: Bools,
                            active: Bools, value: I32, zero_for: I32, nonzero_for: I32) -> None:
    for r in range(len(indptr) - 1):
        if not active[r]:
            continue
        if source[r]:
            v = 1
        else:
            least = cap
            for p in range(indptr[r], indptr[r + 1]):
                s = message[senders[p]]
                if 0 < s < least:
                    least = s
            v = least + 1 if least < cap else 0
        value[r] = v
        if v == 0:
            zero_for[r] = zero_for[r] + 1
            nonzero_for[r] = 0
        else:
            zero_for[r] = 0
            nonzero_for[r] = nonzero_for[r] + 1


def flood_step_reference(indptr: IntArray, senders: IntArray, message: Bools, active: Bools, value: Bools) -> None:
    """One step of a plain flood, in place: ``value |= heard any`` on the ``active`` rows."""
    got = segment_any_reference(np.asarray(message).reshape(-1).take(senders), indptr)
    np.copyto(value, value | got, where=active)


@compiled
def _flood_step_compiled(indptr: IntArray, senders: IntArray, message: Bools, active: Bools, value: Bools) -> None:
    for r in range(len(indptr) - 1):
        if not active[r] or value[r]:
            continue
        for p in range(indptr[r], indptr[r + 1]):
            if message[senders[p]]:
                value[r] = True
                break


_gradient_step = choose(gradient_step_reference, _gradient_step_compiled)
_flood_step = choose(flood_step_reference, _flood_step_compiled)


def gradient_step(indptr: IntArray, senders: IntArray, message: NDArray[np.integer], cap: int, source: Bools,
                  active: Bools, value: I32, zero_for: I32, nonzero_for: I32) -> None:
    """One step of a gradient over the links heard, in place on the ``active`` rows of ``value``
    and its counters (int32 columns; ``message`` one int32 value per row, flattened)."""
    _gradient_step(indptr, senders, np.ascontiguousarray(message, dtype=np.int32).reshape(-1), int(cap),
                   source, active, value, zero_for, nonzero_for)


def flood_step(indptr: IntArray, senders: IntArray, message: Bools, active: Bools, value: Bools) -> None:
    """One step of a plain flood over the links heard, in place on the ``active`` rows of ``value``."""
    _flood_step(indptr, senders, np.ascontiguousarray(message, dtype=np.bool_).reshape(-1), active, value)


__all__ = ["flood_step", "flood_step_reference", "gradient_step", "gradient_step_reference"]
