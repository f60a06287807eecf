"""The sensitivity study's figures (docs/sensitivity.md), from a results database's runs.

``swarmbt report DB --plots DIR`` writes each figure whose runs the database holds:

* ``success_by_cap.png`` when the runs vary the arena (``world.arena_radius``): one panel per
  algorithm and food distance, success against the step cap, one line per arena radius
  (:func:`.sensitivity.success_by_cap`);
* ``boundary_by_range.png`` when they vary the radio range (``swarm.comm_range``): each algorithm's
  boundary against the range, 95 % intervals, a filled marker where the boundary is *measured* and
  an open one where it is *calibrated* (:mod:`.calibrated`);
* ``boundary_by_constant.png`` when they scale the sweeper's constants: the sweeper's boundary
  against each constant's factor of its shipped value, one line per constant.

A boundary beyond the grid is an open ▲ at the grid's farthest distance, one before it an open ▼ at
the nearest. Drawn like :mod:`.figures`: matplotlib's object API on an Agg canvas.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from .calibrated import CALIBRATED_BASIS
from .figure_files import save_figure
from .figures import _matplotlib, plot_folder
from .sensitivity import RANGE_KEY, CapCurve, SettingBoundary, boundaries_along, constant_factors, success_by_cap
from .store import RunRow

__all__ = ["CAP_FIGURE", "CONSTANT_FIGURE", "RANGE_FIGURE", "write_sensitivity_figures"]

CAP_FIGURE = "success_by_cap.png"
RANGE_FIGURE = "boundary_by_range.png"
CONSTANT_FIGURE = "boundary_by_constant.png"


def _cap_figure(curves: Sequence[CapCurve], path: Path, Figure: Any, Canvas: Any, dpi: int) -> Path:
    panels = list(dict.fromkeys((c.scenario, c.distance) for c in curves))
    cols = min(2, len(panels))
    rows = math.ceil(len(panels) / cols)
    fig = Figure(figsize=(4.2 * cols, 3.0 * rows), layout="constrained")
    Canvas(fig)
    axes = fig.subplots(rows, cols, squeeze=False, sharex=True, sharey=True)
    for k, (scenario, distance) in enumerate(panels):
        ax = axes[k // cols][k % cols]
        for i, c in enumerate(x for x in curves if (x.scenario, x.distance) == (scenario, distance)):
            label = f"arena {c.arena:g} m" if c.arena is not None else "arena as shipped"
            ax.plot(c.caps, [f / c.runs for f in c.found], marker="o", markersize=3, linewidth=1.2,
                    color=f"C{i % 10}", label=label)
        ax.set_title(f"{scenario}, food at {distance:g} m", fontsize="small")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(True, alpha=0.3)
        ax.axhline(0.2, color="0.6", linestyle=":", linewidth=1)  # the paper's "about 20 %"
    for k in range(len(panels), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("step cap")
    for row in axes:
        row[0].set_ylabel("success rate")
    axes[0][0].legend(fontsize="x-small", loc="lower right")
    fig.suptitle("success against the step cap (dotted: the paper's 20 % beyond 3 m)", fontsize="small")
    return save_figure(fig, path, dpi)


def _boundary_lines(ax: Any, lines: Mapping[str, Sequence[SettingBoundary]]) -> None:
    """One line per entry: estimates with 95 % bars, filled where measured, open where calibrated."""
    for i, (label, points) in enumerate(lines.items()):
        colour = f"C{i % 10}"
        xs, ys, lo, hi = [], [], [], []
        for p in points:
            b = p.boundary
            if not math.isfinite(b.estimate):
                edge = p.distances[-1] if b.estimate > 0 else p.distances[0]
                ax.plot([p.value], [edge], linestyle="none", marker="^" if b.estimate > 0 else "v",
                        markersize=7, markerfacecolor="none", color=colour)
                continue
            low = b.low if math.isfinite(b.low) else p.distances[0]
            high = b.high if math.isfinite(b.high) else p.distances[-1]
            xs.append(p.value)
            ys.append(b.estimate)
            lo.append(max(0.0, b.estimate - low))
            hi.append(max(0.0, high - b.estimate))
            ax.plot([p.value], [b.estimate], linestyle="none", marker="o", markersize=7, color=colour,
                    markerfacecolor="none" if b.basis == CALIBRATED_BASIS else colour)
        if xs:
            ax.errorbar(xs, ys, yerr=[lo, hi], linestyle="-", linewidth=1.2, capsize=3, color=colour, label=label)
        else:
            ax.plot([], [], color=colour, label=f"{label} (no boundary on the grid)")
    ax.grid(True, alpha=0.3)
    ax.text(0.01, 0.99, "open ○ calibrated, ● measured; ▲ beyond the grid, ▼ before it",
            transform=ax.transAxes, va="top", ha="left", fontsize="x-small", color="0.3")


def _range_figure(points: Sequence[SettingBoundary], path: Path, Figure: Any, Canvas: Any, dpi: int) -> Path:
    fig = Figure(figsize=(6.0, 4.2), layout="constrained")
    Canvas(fig)
    ax = fig.add_subplot()
    lines = {s: [p for p in points if p.scenario == s] for s in dict.fromkeys(p.scenario for p in points)}
    _boundary_lines(ax, lines)
    ax.set_xlabel("radio range (m)")
    ax.set_ylabel("boundary: success below 50 % (m)")
    ax.set_title("boundary against the radio range (95 % intervals)")
    ax.legend(fontsize="small", loc="lower right")
    return save_figure(fig, path, dpi)


def _constant_figure(
    by_constant: Mapping[str, Sequence[SettingBoundary]], path: Path, Figure: Any, Canvas: Any, dpi: int,
) -> Path:
    fig = Figure(figsize=(6.0, 4.2), layout="constrained")
    Canvas(fig)
    ax = fig.add_subplot()
    _boundary_lines(ax, {f"{name} × factor": points for name, points in by_constant.items()})
    ax.set_xscale("log", base=2)
    factors = sorted({p.value for points in by_constant.values() for p in points})
    ax.set_xticks(factors, [f"{f:g}" for f in factors])
    ax.set_xticks([], minor=True)
    ax.set_xlabel("factor of the shipped value (a 3.75, c 0.125, T 1000 + 1000 a hop)")
    ax.set_ylabel("sweeper's boundary: success below 50 % (m)")
    ax.set_title("the sweeper's boundary against its constants (95 % intervals)")
    ax.legend(fontsize="small", loc="lower left")
    return save_figure(fig, path, dpi)


def _varies_arena(rows: Sequence[RunRow]) -> bool:
    """Whether some scenario ran in several arenas at one swarm size (the cap-and-arena study; the
    scaling study grows the arena with the swarm, which is not this)."""
    arenas: dict[tuple[str, str], set[str]] = {}
    for r in rows:
        if "world.arena_radius" in r.grid:
            key = (r.scenario, repr(r.grid.get("swarm.robots")))
            arenas.setdefault(key, set()).add(repr(r.grid["world.arena_radius"]))
    return any(len(v) > 1 for v in arenas.values())


def write_sensitivity_figures(rows: Iterable[RunRow], out_dir: str | Path, *, dpi: int = 100) -> list[Path]:
    """Write into ``out_dir`` (created if missing) each figure the runs hold; return the paths written.

    Raises :class:`~swarmbt.errors.MissingExtraError` without matplotlib (only when there is one to draw).
    """
    members = list(rows)
    written: list[Path] = []
    if not members:
        return written
    Figure, Canvas = _matplotlib()
    folder = plot_folder(out_dir)
    if _varies_arena(members):
        written.append(_cap_figure(success_by_cap(members), folder / CAP_FIGURE, Figure, Canvas, dpi))
    along = boundaries_along(members, RANGE_KEY)
    if len({p.value for p in along}) > 1:
        written.append(_range_figure(along, folder / RANGE_FIGURE, Figure, Canvas, dpi))
    constants = constant_factors(members)
    if constants:
        written.append(_constant_figure(constants, folder / CONSTANT_FIGURE, Figure, Canvas, dpi))
    return written
