"""Per robot, a test of the values it heard for one key, read in place from the batch's pairs.

``hears_signal`` asks whether a robot heard a non-zero value of a signal (at most some bound), and
``hears_role`` how many of its neighbours broadcast a role. Through a view of the robots' pairs
(``ctx.heard(idx)``) each is a dozen NumPy calls: the rows' pairs picked out, their values gathered,
compared, reduced. These kernels read the batch's arrays where they lie: ``indptr`` over every row
of the batch (``indptr[r]:indptr[r + 1]`` are row ``r``'s pairs, senders ascending), ``values`` what
each pair's sender broadcast for the key (:meth:`TickContext.heard_values`), and the rows asked
about. Counts and "any" are exact in every order.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from swarmbt.kernels._compile import choose, compiled

IntArray = NDArray[np.intp]


def any_heard_reference(indptr: IntArray, values: np.ndarray, rows: IntArray, at_most: int) -> NDArray[np.bool_]:
    """Per row of ``rows``, whether one of its pairs brought a value other than 0, and no more than
    ``at_most`` unless ``at_most`` is negative (no bound)."""
    out = np.zeros(len(rows), dtype=np.bool_)
    for i, r in enumerate(np.asarray(rows, dtype=np.intp).tolist()):
        v = values[indptr[r] : indptr[r + 1]]
        hit = v != 0
        if at_most >= 0:
            hit &= v <= at_most
        out[i] = hit.any()
    return out


def count_heard_reference(indptr: IntArray, values: np.ndarray, rows: IntArray, code: int) -> NDArray[np.int64]:
    """Per row of ``rows``, how many of its pairs brought the value ``code``."""
    out = np.zeros(len(rows), dtype=np.int64)
    for i, r in enumerate(np.asarray(rows, dtype=np.intp).tolist()):
        out[i] = np.count_nonzero(values[indptr[r] : indptr[r + 1]] == code)
    return out


@compiled
def _any_heard_loop(indptr: IntArray, values: np.ndarray, rows: IntArray, at_most: int) -> NDArray[np.bool_]:
    out = np.zeros(len(rows), dtype=np.bool_)
    for i in range(len(rows)):
        r = rows[i]
        for p in range(indptr[r], indptr[r + 1]):
            v = values[p]
            if v != 0 and (at_most < 0 or v <= at_most):
                out[i] = True
                break
    return out


@compiled
def _count_heard_loop(indptr: IntArray, values: np.ndarray, rows: IntArray, code: int) -> NDArray[np.int64]:
    out = np.zeros(len(rows), dtype=np.int64)
    for i in range(len(rows)):
        r = rows[i]
        c = 0
        for p in range(indptr[r], indptr[r + 1]):
            if values[p] == code:
                c += 1
        out[i] = c
    return out


def _any_heard_compiled(indptr: IntArray, values: np.ndarray, rows: IntArray, at_most: int) -> NDArray[np.bool_]:
    return _any_heard_loop(np.asarray(indptr, dtype=np.intp), np.ascontiguousarray(values),
                           np.asarray(rows, dtype=np.intp), int(at_most))


def _count_heard_compiled(indptr: IntArray, values: np.ndarray, rows: IntArray, code: int) -> NDArray[np.int64]:
    return _count_heard_loop(np.asarray(indptr, dtype=np.intp), np.ascontiguousarray(values),
                             np.asarray(rows, dtype=np.intp), int(code))


any_heard = choose(any_heard_reference, _any_heard_compiled)
"""``any_heard(indptr, values, rows, at_most) -> (len(rows),) bool``; ``at_most`` -1: no bound."""
count_heard = choose(count_heard_reference, _count_heard_compiled)
"""``count_heard(indptr, values, rows, code) -> (len(rows),) int64``."""

__all__ = ["any_heard", "any_heard_reference", "count_heard", "count_heard_reference"]
