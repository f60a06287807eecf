"""The sweeper's spring, pair by pair, and the per-receiver sums every force kernel shares.

For a neighbour heard at relative position r = (rel_x, rel_y), range |r|, the spring is
F = a·r/r_c − b·r̂ = k·r with k = a/r_c − b/|r| (r_c the radio range): attractive beyond
(b/a)·r_c, repulsive inside it. ``spring_force`` and ``line_spring`` both sum it over the links a
robot keeps; the terms here are theirs to the bit (``a/r_c`` once, then ``− b/range`` per pair, then
the two products).

**The sum order.** A receiver's pairs come sorted by sender row ascending, and its sum is the
sequential left fold from +0.0 (``acc = 0.0; for t in terms: acc += t``); no pairs give +0.0. That
order is defined on the pairs alone, so a robot's sum is the same however the rows are batched.
The sums are :func:`swarmbt.kernels.reductions.segment_sums`'s, in both versions: the reference
folds with ``segment_sums_reference``, the compiled loop calls the compiled twin.

Pair arrays are CSR-like: ``indptr`` (receivers + 1,) with receiver ``k``'s pairs at
``indptr[k]:indptr[k + 1]``, as :class:`swarmbt.world.neighbours.Neighbours` and ``Heard`` hold them.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt.kernels._compile import choose, compiled
from swarmbt.kernels.reductions import _segment_sums_compiled, segment_sums_reference

F64 = NDArray[np.float64]
IntArray = NDArray[np.intp]


def _f64(x: ArrayLike) -> F64:
    return np.ascontiguousarray(x, dtype=np.float64)


def _indptr(indptr: ArrayLike) -> IntArray:
    return np.ascontiguousarray(indptr, dtype=np.intp)


# -- the spring ------------------------------------------------------------------------------------------


def spring_terms_reference(
    rel_x: ArrayLike, rel_y: ArrayLike, distance: ArrayLike, a: float, b: float, comm_range: float
) -> tuple[F64, F64]:
    """Per pair, the spring k·rel_x and k·rel_y, k = a/r_c − b/range (``behaviors._util.spring``'s
    terms)."""
    k = np.float64(a) / np.float64(comm_range) - np.float64(b) / _f64(distance)
    return k * _f64(rel_x), k * _f64(rel_y)


@compiled
def _spring_terms_loop(rel_x: F64, rel_y: F64, distance: F64, a: float, b: float, comm_range: float) -> tuple[F64, F64]:
    pull = a / comm_range
    tx = np.empty(len(distance))
    ty = np.empty(len(distance))
    for p in range(len(distance)):
        k = pull - b / distance[p]
        tx[p] = k * rel_x[p]
        ty[p] = k * rel_y[p]
    return tx, ty


def _spring_terms_compiled(
    rel_x: ArrayLike, rel_y: ArrayLike, distance: ArrayLike, a: float, b: float, comm_range: float
) -> tuple[F64, F64]:
    return _spring_terms_loop(_f64(rel_x), _f64(rel_y), _f64(distance), float(a), float(b), float(comm_range))


spring_terms = choose(spring_terms_reference, _spring_terms_compiled)
"""``spring_terms(rel_x, rel_y, range, a, b, comm_range) -> (tx, ty)``, one term per pair."""


def spring_sums_reference(
    indptr: ArrayLike,
    rel_x: ArrayLike,
    rel_y: ArrayLike,
    distance: ArrayLike,
    links: ArrayLike,
    a: float,
    b: float,
    comm_range: float,
) -> tuple[F64, F64]:
    """Per receiver, the spring summed over its pairs where ``links`` holds: the pairs kept, their
    :func:`spring_terms_reference`, and both components folded by ``segment_sums_reference``."""
    keep = np.flatnonzero(np.asarray(links, dtype=np.bool_))
    ptr = np.searchsorted(keep, _indptr(indptr))  # the kept pairs before each receiver's first
    tx, ty = spring_terms_reference(
        _f64(rel_x).take(keep), _f64(rel_y).take(keep), _f64(distance).take(keep), a, b, comm_range
    )
    sums = segment_sums_reference(np.stack([tx, ty]), ptr)
    return sums[0], sums[1]


@compiled
def _spring_sums_loop(
    indptr: IntArray,
    rel_x: F64,
    rel_y: F64,
    distance: F64,
    links: NDArray[np.bool_],
    a: float,
    b: float,
    comm_range: float,
) -> tuple[F64, F64]:
    pull = a / comm_range
    terms = np.zeros((2, len(distance)))  # a pair left out adds +0.0, which changes no sum
    for p in range(len(distance)):
        if links[p]:
            k = pull - b / distance[p]
            terms[0, p] = k * rel_x[p]
            terms[1, p] = k * rel_y[p]
    sums = _segment_sums_compiled(terms, indptr)
    return sums[0], sums[1]


def _spring_sums_compiled(
    indptr: ArrayLike,
    rel_x: ArrayLike,
    rel_y: ArrayLike,
    distance: ArrayLike,
    links: ArrayLike,
    a: float,
    b: float,
    comm_range: float,
) -> tuple[F64, F64]:
    return _spring_sums_loop(
        _indptr(indptr),
        _f64(rel_x),
        _f64(rel_y),
        _f64(distance),
        np.ascontiguousarray(links, dtype=np.bool_),
        float(a),
        float(b),
        float(comm_range),
    )


spring_sums = choose(spring_sums_reference, _spring_sums_compiled)
"""``spring_sums(indptr, rel_x, rel_y, range, links, a, b, comm_range) -> (fx, fy)``: per receiver,
the spring summed over the pairs where ``links`` holds, in the sum order of the module docstring."""

__all__ = [
    "spring_sums",
    "spring_sums_reference",
    "spring_terms",
    "spring_terms_reference",
]
