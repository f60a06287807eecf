"""Reductions over the pairs a robot heard: one value per receiving robot, defined once.

Pairs come grouped by receiver: receiver ``r``'s pairs are ``indptr[r] : indptr[r + 1]`` of every
per-pair array, and within a receiver they are in ascending sender row (as
:class:`swarmbt.world.neighbours.Neighbours` lists them; within one world, ascending sender id).
That order is the definition of every result here:

* **sum** -- the sequential left fold of a receiver's terms in pair order, starting from +0.0::

      acc = 0.0
      for t in terms:
          acc += t

  An empty receiver sums to +0.0. A fold from +0.0 never reaches -0.0, so adding a term 0.0 (of
  either sign) changes no sum: summing a term array with zeros where a mask is false gives the
  bits of summing the masked pairs only.
* **count**, **any** -- how many of a receiver's flags are true, and whether one is (exact).
* **minimum** -- the receiver's first value, then each later one taken where it is less (``<``) or
  NaN, unless a NaN is already held: the least value, the first of equal ones (so of +0.0 and
  -0.0 the first), NaN if any value is NaN. ``empty`` for a receiver without pairs.
* **least non-zero** -- among a receiver's pairs whose value is above zero (and whose flag in
  ``where`` holds), the least value; of the pairs holding it the nearest (least range, by the
  minimum above), of equally near ones the first in pair order (the lowest sender id). The pair
  is :data:`NONE` and the value 0 where there is no such pair, or where the least range is NaN.

Each reduction has a plain reference (``<name>_reference``: NumPy, one vectorised step per pair
position over the receivers that have a pair there, so its order is visibly the definition's) and
a compiled twin, a loop per receiver. Property tests hold the two equal bit for bit. The public
name is the twin, or the reference under ``SWARMBT_KERNELS=reference``
(:mod:`swarmbt.kernels._compile`).

A receiver's result depends on its own pairs only: the same bits whether it is reduced alone or
with the batch, on every machine.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmbt.kernels._compile import choose, compiled

IntArray = NDArray[np.intp]
F64 = NDArray[np.float64]

NONE = -1
"""The pair :func:`least_nonzero` gives a receiver with no matching pair."""


def _positions(indptr: IntArray) -> tuple[IntArray, IntArray]:
    """Each receiver's pair count and first pair, for the references' step per pair position."""
    indptr = np.asarray(indptr, dtype=np.intp)
    return np.diff(indptr), indptr[:-1]


# -- sums -------------------------------------------------------------------------------------------


def segment_sums_reference(terms: F64, indptr: IntArray) -> F64:
    """(k, m) per receiver the left fold from +0.0 of its pairs' ``terms`` (k, pairs), in pair
    order: step ``p`` adds every receiver's ``p``-th term to its sum (module docstring)."""
    terms = np.asarray(terms, dtype=np.float64)
    counts, first = _positions(indptr)
    out = np.zeros((terms.shape[0], len(counts)))
    with np.errstate(over="ignore", invalid="ignore"):  # inf - inf is NaN, as in the compiled loop
        for p in range(int(counts.max(initial=0))):
            rows = np.flatnonzero(counts > p)
            out[:, rows] += terms[:, first[rows] + p]
    return out


@compiled
def _segment_sums_compiled(terms: F64, indptr: IntArray) -> F64:
    k = terms.shape[0]
    m = len(indptr) - 1
    out = np.zeros((k, m))
    for i in range(k):
        for r in range(m):
            acc = 0.0
            for p in range(indptr[r], indptr[r + 1]):
                acc += terms[i, p]
            out[i, r] = acc
    return out


# -- counts and any ----------------------------------------------------------------------------------


def segment_counts_reference(flags: NDArray[np.bool_], indptr: IntArray) -> NDArray[np.int64]:
    """(m,) per receiver how many of its pairs' ``flags`` are true."""
    counts, first = _positions(indptr)
    flags = np.asarray(flags, dtype=np.bool_)
    out = np.zeros(len(counts), dtype=np.int64)
    for p in range(int(counts.max(initial=0))):
        rows = np.flatnonzero(counts > p)
        out[rows] += flags[first[rows] + p]
    return out


@compiled
def _segment_counts_compiled(flags: NDArray[np.bool_], indptr: IntArray) -> NDArray[np.int64]:
    m = len(indptr) - 1
    out = np.zeros(m, dtype=np.int64)
    for r in range(m):
        c = 0
        for p in range(indptr[r], indptr[r + 1]):
            if flags[p]:
                c += 1
        out[r] = c
    return out


def segment_any_reference(flags: NDArray[np.bool_], indptr: IntArray) -> NDArray[np.bool_]:
    """(m,) per receiver whether any of its pairs' ``flags`` is true."""
    counts, first = _positions(indptr)
    flags = np.asarray(flags, dtype=np.bool_)
    out = np.zeros(len(counts), dtype=np.bool_)
    for p in range(int(counts.max(initial=0))):
        rows = np.flatnonzero(counts > p)
        out[rows] |= flags[first[rows] + p]
    return out


@compiled
def _segment_any_compiled(flags: NDArray[np.bool_], indptr: IntArray) -> NDArray[np.bool_]:
    m = len(indptr) - 1
    out = np.zeros(m, dtype=np.bool_)
    for r in range(m):
        for p in range(indptr[r], indptr[r + 1]):
            if flags[p]:
                out[r] = True
                break
    return out


# -- minimum ------------------------------------------------------------------------------------------


def segment_min_reference(values: NDArray[Any], indptr: IntArray, empty: Any) -> NDArray[Any]:
    """(m,) per receiver the least of its pairs' ``values`` (module docstring: the first of equal
    values, NaN if any is NaN); ``empty`` (in the values' type) for a receiver without pairs."""
    values = np.asarray(values)
    counts, first = _positions(indptr)
    out = np.full(len(counts), empty, dtype=values.dtype)
    for p in range(int(counts.max(initial=0))):
        rows = np.flatnonzero(counts > p)
        v = values[first[rows] + p]
        if p == 0:
            out[rows] = v
            continue
        held = out[rows]
        take = (held == held) & ((v < held) | (v != v))  # held == held: no NaN held yet
        out[rows[take]] = v[take]
    return out


@compiled
def _segment_min_compiled(values: NDArray[Any], indptr: IntArray, empty: Any) -> NDArray[Any]:
    m = len(indptr) - 1
    out = np.empty(m, dtype=values.dtype)
    for r in range(m):
        lo, hi = indptr[r], indptr[r + 1]
        if lo == hi:
            out[r] = empty
            continue
        acc = values[lo]
        for p in range(lo + 1, hi):
            v = values[p]
            if acc == acc and (v < acc or v != v):
                acc = v
        out[r] = acc
    return out


def segment_min(values: NDArray[Any], indptr: IntArray, empty: Any) -> NDArray[Any]:
    """(m,) per receiver the least of its pairs' ``values``; ``empty`` where it has none (module
    docstring). ``empty`` must be representable in the values' type."""
    values = np.asarray(values)
    if values.dtype == np.bool_:
        return _segment_min(values.view(np.uint8), indptr, np.uint8(bool(empty))).view(np.bool_)
    return _segment_min(values, np.asarray(indptr, dtype=np.intp), values.dtype.type(empty))


# -- least non-zero -----------------------------------------------------------------------------------


def least_nonzero_reference(
    values: NDArray[Any], ranges: F64, where: NDArray[np.bool_], indptr: IntArray
) -> tuple[NDArray[Any], IntArray]:
    """Per receiver the least value above zero of its pairs where ``where`` holds, and the pair
    (position in the pair arrays) that brought it: the nearest of the pairs holding that value,
    then the first in pair order; ``(0, NONE)`` where there is none (module docstring)."""
    values = np.asarray(values)
    ranges = np.asarray(ranges, dtype=np.float64)
    m = len(indptr) - 1
    useful = np.asarray(where, dtype=np.bool_) & (values > 0)
    receiver = np.repeat(np.arange(m), np.diff(indptr))
    big = np.iinfo(values.dtype).max if values.dtype.kind in "iu" else np.inf
    least = segment_min_reference(np.where(useful, values, big), indptr, big)
    tied = useful & (values == least[receiver])
    closest = segment_min_reference(np.where(tied, ranges, np.inf), indptr, np.inf)
    at = np.flatnonzero(tied & (ranges == closest[receiver]))
    pair = np.full(m, NONE, dtype=np.intp)
    pair[receiver[at][::-1]] = at[::-1]  # the first such pair of each receiver (last write wins)
    value = np.where(pair >= 0, least, 0).astype(values.dtype)
    return value, pair


@compiled
def _least_nonzero_compiled(
    values: NDArray[Any], ranges: F64, where: NDArray[np.bool_], indptr: IntArray
) -> tuple[NDArray[Any], IntArray]:
    m = len(indptr) - 1
    value = np.zeros(m, dtype=values.dtype)
    pair = np.full(m, NONE, dtype=np.intp)
    for r in range(m):
        lo, hi = indptr[r], indptr[r + 1]
        found = False
        least = values[lo] if lo < hi else value[r]
        for p in range(lo, hi):  # the least useful value (exact: no NaN is useful)
            v = values[p]
            if where[p] and v > 0 and (not found or v < least):
                least = v
                found = True
        if not found:
            continue
        closest = np.inf
        first = True
        for p in range(lo, hi):  # the least range of the pairs holding it: segment_min's rule
            if where[p] and values[p] == least:
                d = ranges[p]
                if first:
                    closest = d
                    first = False
                elif closest == closest and (d < closest or d != d):
                    closest = d
        for p in range(lo, hi):  # the first of them at that range
            if where[p] and values[p] == least and ranges[p] == closest:
                pair[r] = p
                value[r] = least
                break
    return value, pair


def least_nonzero(
    values: NDArray[Any], ranges: F64, where: NDArray[np.bool_] | None, indptr: IntArray
) -> tuple[NDArray[Any], IntArray]:
    """Per receiver the least value above zero heard (of the pairs where ``where`` holds; all when
    ``None``) and its pair, ties to the nearest sender, then the lowest sender id (module
    docstring); ``(0, NONE)`` where there is none. Flags (bool values) give True and its pair."""
    values = np.asarray(values)
    ok = np.ones(len(values), dtype=np.bool_) if where is None else np.asarray(where, dtype=np.bool_)
    indptr = np.asarray(indptr, dtype=np.intp)
    ranges = np.asarray(ranges, dtype=np.float64)
    if values.dtype == np.bool_:
        value, pair = _least_nonzero(values.view(np.uint8), ranges, ok, indptr)
        return value.view(np.bool_), pair
    return _least_nonzero(values, ranges, ok, indptr)


# -- the public names ---------------------------------------------------------------------------------


def segment_sums(terms: F64, indptr: IntArray) -> F64:
    """(k, m) per receiver the left fold from +0.0 of its pairs' ``terms`` (k, pairs) in pair
    order (module docstring). Several quantities summed at once -- a vector's x and y -- share
    one call."""
    terms = np.ascontiguousarray(terms, dtype=np.float64)
    if terms.ndim != 2:
        raise ValueError(f"terms must be (k, pairs), got shape {terms.shape}")
    return _segment_sums(terms, np.asarray(indptr, dtype=np.intp))


def segment_counts(flags: NDArray[np.bool_], indptr: IntArray) -> NDArray[np.int64]:
    """(m,) per receiver how many of its pairs' ``flags`` are true."""
    return _segment_counts(np.asarray(flags, dtype=np.bool_), np.asarray(indptr, dtype=np.intp))


def segment_any(flags: NDArray[np.bool_], indptr: IntArray) -> NDArray[np.bool_]:
    """(m,) per receiver whether any of its pairs' ``flags`` is true."""
    return _segment_any(np.asarray(flags, dtype=np.bool_), np.asarray(indptr, dtype=np.intp))


_segment_sums = choose(segment_sums_reference, _segment_sums_compiled)
_segment_counts = choose(segment_counts_reference, _segment_counts_compiled)
_segment_any = choose(segment_any_reference, _segment_any_compiled)
_segment_min = choose(segment_min_reference, _segment_min_compiled)
_least_nonzero = choose(least_nonzero_reference, _least_nonzero_compiled)

__all__ = [
    "NONE",
    "least_nonzero",
    "least_nonzero_reference",
    "segment_any",
    "segment_any_reference",
    "segment_counts",
    "segment_counts_reference",
    "segment_min",
    "segment_min_reference",
    "segment_sums",
    "segment_sums_reference",
]
