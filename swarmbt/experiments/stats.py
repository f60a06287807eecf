"""Plain summary statistics of the report: mean and sample deviation, median, nearest-rank percentile.

In a module of their own so that every part of the report (the per-distance tables, the robustness
study's points, the switch synchrony) computes them the same way without importing each other.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["mean_sd", "median", "nearest_rank"]


def mean_sd(values: Sequence[float]) -> tuple[float | None, float | None]:
    """Mean and sample standard deviation (n - 1); ``(None, None)`` for no values, sd 0 for one."""
    if not values:
        return None, None
    mean = math.fsum(values) / len(values)
    if len(values) < 2:
        return mean, 0.0
    var = math.fsum((v - mean) ** 2 for v in values) / (len(values) - 1)
    return mean, math.sqrt(var)


def median(values: Sequence[float]) -> float | None:
    """The median (the mean of the two middle values for an even count); ``None`` for no values."""
    if not values:
        return None
    ordered = sorted(values)
    mid = len(ordered) // 2
    if len(ordered) % 2:
        return float(ordered[mid])
    return (ordered[mid - 1] + ordered[mid]) / 2


def nearest_rank(values: Sequence[int], percent: float) -> int | None:
    """The nearest-rank ``percent``-th percentile: the ``ceil(percent/100 · n)``-th smallest value.

    Always one of ``values`` (never interpolated); ``None`` for no values.
    """
    if not values:
        return None
    ordered = sorted(values)
    rank = max(1, math.ceil(percent * len(ordered) / 100))
    return ordered[min(rank, len(ordered)) - 1]
