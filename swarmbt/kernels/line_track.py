"""The sweeper line's direction at a puller, and the turn it has made since the last reading.

``behaviors/line_turns.py``'s ``TrackLine`` in one call: per robot, the heard neighbours *behind*
it on the line (a non-zero value of the nest gradient below its own) give the line's direction,
the world angle from their centroid to the robot: compass + atan2 of minus their summed offsets
(each robot's offsets folded left from +0.0 in pair order, as :meth:`Heard.sum` adds them), wrapped
to (−π, π]. A robot with a compass and someone behind it is *measured*: its wrapped change since
the last reading, kept where no larger than ``max_jump`` (0 where larger, or where there was no
last reading), is added to its line angle, and the direction becomes its last reading. Every other
robot's last reading is forgotten (NaN).

The pair inputs are the whole batch's, read in place: ``indptr`` over every row, the gradient
value each pair's sender broadcast (``values``) and the pairs' offsets; then the rows measured
and, per row of them, its own value, compass, last reading and line angle. The kernel returns the
last readings and line angles updated, with whether each robot was measured; the node reads and
writes the blackboard.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from swarmbt import pmath
from swarmbt.kernels._compile import choose, compiled, flat_f64
from swarmbt.kernels.pmath import atan2_scalar, wrap_angle_scalar
from swarmbt.kernels.reductions import segment_any_reference, segment_sums_reference

F64 = NDArray[np.float64]


def track_line_reference(
    indptr: ArrayLike,
    values: ArrayLike,
    rel_x: ArrayLike,
    rel_y: ArrayLike,
    rows: ArrayLike,
    own: ArrayLike,
    compass: ArrayLike,
    last: ArrayLike,
    angle: ArrayLike,
    max_jump: float,
) -> tuple[NDArray[np.bool_], F64, F64]:
    """``(measured, last_next, angle_next)`` per robot of ``rows`` (module docstring), in NumPy."""
    batch = np.asarray(indptr, dtype=np.intp)
    rows = np.asarray(rows, dtype=np.intp)
    starts, counts = batch[rows], batch[rows + 1] - batch[rows]
    indptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)  # the rows' own pairs
    pairs = np.arange(indptr[-1]) + np.repeat(starts - indptr[:-1], counts)
    values = np.asarray(values)[pairs]
    rel_x, rel_y = np.asarray(rel_x)[pairs], np.asarray(rel_y)[pairs]
    compass = np.asarray(compass, dtype=np.float64)
    behind = (values > 0) & (values < np.repeat(np.asarray(own), np.diff(indptr)))
    rx, ry = np.asarray(rel_x, dtype=np.float64), np.asarray(rel_y, dtype=np.float64)
    sum_x, sum_y = segment_sums_reference(np.stack([np.where(behind, rx, 0.0), np.where(behind, ry, 0.0)]), indptr)
    ok = ~np.isnan(compass) & segment_any_reference(behind, indptr)
    last_next = np.array(last, dtype=np.float64)
    angle_next = np.array(angle, dtype=np.float64)
    last_next[~ok] = np.nan
    mv = np.flatnonzero(ok)
    if len(mv):
        direction = pmath.wrap_angle(compass[mv] + pmath.atan2(-sum_y[mv], -sum_x[mv]))
        before = last_next[mv]
        known = ~np.isnan(before)
        turned = np.where(known, pmath.wrap_angle(direction - np.where(known, before, 0.0)), 0.0)
        turned = np.where(np.abs(turned) <= np.float64(max_jump), turned, 0.0)
        angle_next[mv] += turned
        last_next[mv] = direction
    return ok, last_next, angle_next


@compiled
def _track_line_loop(
    indptr: NDArray[np.intp], values: np.ndarray, rel_x: F64, rel_y: F64, rows: NDArray[np.intp],
    own: NDArray[np.int64], compass: F64, last: F64, angle: F64, max_jump: float,
) -> tuple[NDArray[np.bool_], F64, F64]:
    m = len(rows)
    ok = np.zeros(m, dtype=np.bool_)
    last_next = last.copy()
    angle_next = angle.copy()
    for r in range(m):
        sx = 0.0
        sy = 0.0
        seen = False
        for p in range(indptr[rows[r]], indptr[rows[r] + 1]):
            # the reference adds +0.0 for a pair not behind, which changes no sum (a fold from +0.0
            # never reaches -0.0): skipping it gives the same bits
            if values[p] > 0 and values[p] < own[r]:
                seen = True
                sx += rel_x[p]
                sy += rel_y[p]
        if not seen or math.isnan(compass[r]):
            last_next[r] = np.nan
            continue
        ok[r] = True
        direction = wrap_angle_scalar(compass[r] + atan2_scalar(-sy, -sx))
        before = last[r]
        turned = 0.0
        if not math.isnan(before):
            turned = wrap_angle_scalar(direction - before)
        if not abs(turned) <= max_jump:
            turned = 0.0
        angle_next[r] = angle[r] + turned
        last_next[r] = direction
    return ok, last_next, angle_next


def _track_line_compiled(
    indptr: ArrayLike,
    values: ArrayLike,
    rel_x: ArrayLike,
    rel_y: ArrayLike,
    rows: ArrayLike,
    own: ArrayLike,
    compass: ArrayLike,
    last: ArrayLike,
    angle: ArrayLike,
    max_jump: float,
) -> tuple[NDArray[np.bool_], F64, F64]:
    return _track_line_loop(
        np.ascontiguousarray(indptr, dtype=np.intp), np.ascontiguousarray(values), flat_f64(rel_x), flat_f64(rel_y),
        np.ascontiguousarray(rows, dtype=np.intp), np.ascontiguousarray(own, dtype=np.int64).reshape(-1),
        flat_f64(compass), flat_f64(last), flat_f64(angle), float(max_jump),
    )


track_line = choose(track_line_reference, _track_line_compiled)
"""``track_line(indptr, values, rel_x, rel_y, rows, own, compass, last, angle, max_jump) ->
(measured, last_next, angle_next)``."""

__all__ = ["track_line", "track_line_reference"]
