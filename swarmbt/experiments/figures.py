"""Fig. 5 of the paper from a :class:`~swarmbt.experiments.report.Report`, as PNG files.

Three plots against food distance, one line per algorithm with ±1 sd error bars: (a) success rate,
(b) time food first found (log scale), (c) return rate once found (log scale). Points with no run
that found the food have no time or return rate and are left out of (b) and (c).

A results database of the robustness study also gets that study's figures
(:mod:`swarmbt.experiments.robustness_figures`), and one whose runs vary the swarm size the scaling
study's ``region_boundaries.png`` (:mod:`swarmbt.experiments.scaling_figures`).

Drawn with matplotlib's object API on an Agg canvas (no pyplot, so no global backend or figure
state is touched in the caller's process). matplotlib is the optional ``plot`` extra.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from swarmbt.errors import MissingExtraError, ResultsError

from .figure_files import save_figure
from .report import Report, Stats
from .scaling_figures import write_scaling_figure

__all__ = ["FIGURES", "write_figures"]

FIGURES: tuple[tuple[str, str, str, bool], ...] = (
    ("success_rate", "(a) success rate", "success rate", False),
    ("time_found", "(b) time food first found", "time found (steps)", True),
    ("return_rate", "(c) return rate once found", "food returned per step", True),
)
"""(file stem, title, y label, log y) of each figure, in the paper's order."""
MAX_LEGEND = 12
"""Most lines a figure names in a legend (a robustness study has dozens: its own figures name them)."""


def _matplotlib() -> tuple[Any, Any]:
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise MissingExtraError("--plots needs matplotlib: pip install 'swarmbt[plot]'") from None
    return Figure, FigureCanvasAgg


def _point(stats: Stats, stem: str) -> tuple[float | None, float | None]:
    if stem == "success_rate":
        return stats.success_rate, stats.success_sd
    if stem == "time_found":
        return stats.time_found_mean, stats.time_found_sd
    return stats.return_rate_mean, stats.return_rate_sd


def write_figures(report: Report, out_dir: str | Path, *, dpi: int = 120) -> list[Path]:
    """Write ``success_rate.png``, ``time_found.png`` and ``return_rate.png`` into ``out_dir``.

    Returns the paths written. Raises :class:`MissingExtraError` without matplotlib and
    :class:`ResultsError` when the report has no runs or the folder cannot be written.
    """
    if not report.series:
        raise ResultsError("the database holds no runs: nothing to plot")
    Figure, Canvas = _matplotlib()
    folder = plot_folder(out_dir)
    written: list[Path] = []
    n = len(report.series)
    for stem, title, ylabel, log in FIGURES:
        fig = Figure(figsize=(6.0, 4.2), layout="constrained")
        Canvas(fig)
        ax = fig.add_subplot()
        floor: list[float] = []
        for i, series in enumerate(report.series):
            xs: list[float] = []
            ys: list[float] = []
            lo: list[float] = []
            hi: list[float] = []
            # a small sideways offset per series keeps overlapping error bars readable
            offset = (i - (n - 1) / 2) * 0.02
            for d, stats in series.by_distance:
                y, sd = _point(stats, stem)
                if y is None or (log and y <= 0):
                    continue
                sd = sd or 0.0
                xs.append(d + offset)
                ys.append(y)
                # a success rate lies in [0, 1]: its bars stop at the ends of the range
                hi.append(min(sd, 1.0 - y) if stem == "success_rate" else sd)
                if stem == "success_rate":
                    lo.append(min(sd, y))
                    continue
                # On a log axis a bar cannot reach zero: one that would runs off the bottom, which
                # is set from the means (not from bars reaching down to 1e-9).
                lo.append(min(sd, y * (1 - 1e-6)) if log else sd)
                floor.append(max(y - sd, y / 5) if log else 0.0)
            if xs:
                ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", markersize=4, capsize=3, linewidth=1.2,
                            label=series.label)
        if log:
            ax.set_yscale("log")
            if floor:
                ax.set_ylim(bottom=min(floor) / 1.5)
        else:
            ax.set_ylim(-0.05, 1.05)
        if report.distances and report.distances[0] < report.near_limit < report.distances[-1]:
            ax.axvline(report.near_limit, color="0.6", linestyle=":", linewidth=1)  # r1–r3 | r4
        ax.set_title(title)
        ax.set_xlabel("food distance from nest (m)")
        ax.set_ylabel(ylabel)
        ax.grid(True, which="major", alpha=0.3)
        handles = ax.get_legend_handles_labels()[0]
        if handles and len(handles) <= MAX_LEGEND:
            ax.legend(fontsize="small")
        path = folder / f"{stem}.png"
        written.append(save_figure(fig, path, dpi))
    if report.robustness:
        from .robustness_figures import write_robustness_figures

        written.extend(write_robustness_figures(report.robustness, folder, Figure, Canvas, dpi=dpi))
    written.extend(write_scaling_figure(report.scaling, folder, Figure, Canvas, level=report.threshold, dpi=dpi))
    return written


def plot_folder(out_dir: str | Path) -> Path:
    """``out_dir``, created if missing; a :class:`ResultsError` naming it when it cannot be."""
    folder = Path(out_dir)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ResultsError(f"{folder}: cannot create: {exc.strerror or exc}") from None
    return folder
