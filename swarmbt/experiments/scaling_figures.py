"""The scaling study's figure (docs/scaling.md), from a report's scaling points.

``region_boundaries.png``: each algorithm's region boundary (where its success falls below one
half) against the swarm size, both axes logarithmic, one line per algorithm with its 95 % interval
as error bars. An interval open at an end (the bootstrap found the crossing before or beyond the
grid in some redraws) is drawn to that end of the size's own distance grid. A boundary beyond the
grid (success never fell below one half) is an open ▲ at the grid's farthest distance, one before
it (below one half already at the nearest) an open ▼ at the nearest; neither joins the line.
Through each algorithm's point at the smallest size, two dotted reference lines grow like √N and
like N: on these axes, slopes of one half and one.

Drawn like :mod:`swarmbt.experiments.figures`: matplotlib's object API on an Agg canvas.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .figure_files import save_figure
from .scaling import ScalingPoint

__all__ = ["FIGURE", "write_scaling_figure"]

FIGURE = "region_boundaries.png"
REFERENCES: tuple[tuple[str, float], ...] = (("√N", 0.5), ("N", 1.0))
"""(label, exponent) of the reference lines through the smallest swarm's boundary."""


def _finite(x: float) -> bool:
    return math.isfinite(x) and x > 0


def write_scaling_figure(
    points: Sequence[ScalingPoint], folder: Path, Figure: Any, Canvas: Any, *, level: float = 0.5,
    dpi: int = 120,
) -> list[Path]:
    """Write :data:`FIGURE` into ``folder`` (which exists); return the paths written (none without points)."""
    if not points:
        return []
    fig = Figure(figsize=(6.4, 4.6), layout="constrained")
    Canvas(fig)
    ax = fig.add_subplot()
    sizes = sorted({p.robots for p in points})
    scenarios = list(dict.fromkeys(p.scenario for p in points))
    for i, scenario in enumerate(scenarios):
        colour = f"C{i % 10}"
        own = sorted((p for p in points if p.scenario == scenario), key=lambda p: p.robots)
        xs: list[float] = []
        ys: list[float] = []
        below: list[float] = []
        above: list[float] = []
        for p in own:
            b = p.boundary
            if not _finite(b.estimate):
                edge = p.distances[-1] if b.estimate > 0 else p.distances[0]
                ax.plot([p.robots], [edge], linestyle="none", marker="^" if b.estimate > 0 else "v",
                        markersize=7, markerfacecolor="none", color=colour)
                continue
            low = b.low if _finite(b.low) else p.distances[0]
            high = b.high if _finite(b.high) else p.distances[-1]
            xs.append(p.robots)
            ys.append(b.estimate)
            below.append(max(0.0, b.estimate - low))
            above.append(max(0.0, high - b.estimate))
        if xs:
            ax.errorbar(xs, ys, yerr=[below, above], marker="o", markersize=4, capsize=3, linewidth=1.2,
                        color=colour, label=scenario)
        else:
            ax.plot([], [], marker="o", color=colour, label=f"{scenario} (no boundary on the grid)")
        first = own[0]
        if _finite(first.boundary.estimate) and sizes[-1] > first.robots:
            n0, b0 = first.robots, first.boundary.estimate
            span = [n0, sizes[-1]]
            for name, exponent in REFERENCES:
                ref = [b0 * (n / n0) ** exponent for n in span]
                ax.plot(span, ref, linestyle=":", linewidth=1, color=colour, alpha=0.8)
                ax.annotate(name, (span[-1], ref[-1]), textcoords="offset points", xytext=(3, 0),
                            fontsize="x-small", color=colour, va="center")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(sizes, [f"{n:,}" for n in sizes])
    ax.set_xticks([], minor=True)
    # metres as plain numbers (2, 5, 10), not powers of ten, on the log axis
    from matplotlib.ticker import FuncFormatter

    plain = FuncFormatter(lambda y, _pos: f"{y:g}")
    ax.yaxis.set_major_formatter(plain)
    ax.yaxis.set_minor_formatter(plain)
    ax.set_xlabel("robots")
    ax.set_ylabel(f"boundary: success below {100 * level:g} % (m)")
    ax.set_title("region boundary against swarm size (95 % intervals)")
    ax.grid(True, which="both", alpha=0.3)
    ax.text(0.01, 0.99, "dotted: ∝ √N and ∝ N through the smallest swarm\n"
            "▲ beyond the grid's farthest distance, ▼ before its nearest",
            transform=ax.transAxes, va="top", ha="left", fontsize="x-small", color="0.3")
    ax.legend(fontsize="small", loc="lower right")
    path = folder / FIGURE
    return [save_figure(fig, path, dpi)]
