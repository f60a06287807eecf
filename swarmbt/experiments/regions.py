"""Region boundaries with confidence intervals, and food placements weighted by area.

Used when a report has to say *where* an algorithm stops working, not only how often it works:
``swarmbt reproduce`` gives the paper's r2 (gradient) and r3 (sweeper) this way, and the scaling
study draws how they grow with the swarm.

**The boundary** of a success curve measured on a grid of food distances is the distance at which
success first falls below one half, found by linear interpolation between the last grid point at
or above one half and the first below it. It is model-free (no logistic fit, which diverges on the
sweeper's near step from 100 % to 0 %) and never leaves the measured range: a curve below one half
at its first point has its boundary *before* the grid, one that never falls below has it *beyond*.

**Its 95 % interval** is a parametric bootstrap: every distance's success count is redrawn from a
binomial with that distance's measured rate and run count (the same as resampling its runs), the
boundary is found again, and the 2.5th and 97.5th percentiles of :data:`BOOTSTRAP` redraws are
the interval. The generator is seeded, so the interval is the same on every call.

**Area weights** turn a distance grid into food placed uniformly over the area of a disc: the
grid point at distance ``d_i`` stands for the ring between the midpoints to its neighbours (the
first from ``d_0``, the last out to ``edge``), and weighs as that ring's area,
``m_i² − m_{i−1}²``. Uniform in distance (the plain mean over equal runs per point) is what the
grid itself gives; uniform over the area gives far placements the weight a random position in
the world gives them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise

import numpy as np

__all__ = ["BOOTSTRAP", "Boundary", "area_weights", "boundary", "crossing"]

BOOTSTRAP = 2000
"""Bootstrap redraws behind a boundary's interval."""

LEVEL = 0.5
"""The success rate that marks a region's edge: "works" means succeeds in at least half the runs."""


def crossing(distances: Sequence[float], rates: Sequence[float], level: float = LEVEL) -> float:
    """Where the curve ``rates(distances)`` first falls below ``level``, linearly interpolated.

    ``-inf`` if it is below at the first distance, ``+inf`` if it never falls below. ``distances``
    must be increasing.
    """
    prev_d: float | None = None
    prev_p = 0.0
    for d, p in zip(distances, rates, strict=True):
        if p < level:
            if prev_d is None:
                return float("-inf")
            return prev_d + (prev_p - level) / (prev_p - p) * (d - prev_d)
        prev_d, prev_p = d, p
    return float("inf")


@dataclass(frozen=True)
class Boundary:
    """A region boundary: the estimate and its 95 % interval, in metres.

    An infinite value means "before the first grid point" (``-inf``) or "beyond the last" (``inf``).
    ``basis`` says whether the runs it comes from used a default chosen with it in view
    (``calibrated``, the keys in ``calibrated_by``) or not (``measured``): :mod:`.calibrated`.
    """

    estimate: float
    low: float
    high: float
    basis: str = "measured"
    calibrated_by: tuple[str, ...] = ()

    @staticmethod
    def _json(x: float) -> float | str:
        if x == float("inf"):
            return "beyond"
        if x == float("-inf"):
            return "before"
        return round(x, 4)

    def to_json(self) -> dict[str, float | str | list[str]]:
        return {"estimate": self._json(self.estimate), "low": self._json(self.low), "high": self._json(self.high),
                "basis": self.basis, "calibrated_by": list(self.calibrated_by)}


def boundary(
    distances: Sequence[float],
    found: Sequence[int],
    runs: Sequence[int],
    *,
    level: float = LEVEL,
    redraws: int = BOOTSTRAP,
    seed: int = 0,
) -> Boundary:
    """The boundary of a success curve (``found[i]`` of ``runs[i]`` at ``distances[i]``) and its interval."""
    d = [float(x) for x in distances]
    if any(b <= a for a, b in pairwise(d)):
        raise ValueError("distances must be increasing")
    n = np.asarray(runs, dtype=np.int64)
    if len(n) != len(d) or len(found) != len(d) or np.any(n <= 0):
        raise ValueError("need found and runs (> 0) for every distance")
    p = np.asarray(found, dtype=np.float64) / n
    estimate = crossing(d, p.tolist(), level)
    rng = np.random.default_rng(seed)
    draws = rng.binomial(n, p, size=(redraws, len(d))) / n
    values = np.array([crossing(d, row.tolist(), level) for row in draws])
    low, high = np.percentile(values, [2.5, 97.5], method="inverted_cdf")
    return Boundary(estimate, float(low), float(high))


def area_weights(distances: Sequence[float], edge: float) -> list[float]:
    """Each grid distance's share of the ring from ``distances[0]`` to ``edge`` (they sum to 1)."""
    d = [float(x) for x in distances]
    if not d:
        return []
    if any(b <= a for a, b in pairwise(d)):
        raise ValueError("distances must be increasing")
    outer = max(edge, d[-1])
    bounds = [d[0]] + [(a + b) / 2 for a, b in pairwise(d)] + [outer]
    areas = [hi * hi - lo * lo for lo, hi in pairwise(bounds)]
    total = sum(areas)
    if total <= 0:
        return [1.0 / len(d)] * len(d)
    return [a / total for a in areas]
