"""The stored time series of a results database, summed up over seeds and drawn against the step.

A sweep with ``series: {every: K}`` stores each run's series (:mod:`swarmbt.timeseries`, the
``series`` table of :mod:`~swarmbt.experiments.store`). :func:`series_bands` reduces them, for
each chosen column and each (algorithm, food distance), to the median over the seeds and the band
between the 25th and the 75th percentile (:data:`BAND`); :func:`write_series_figures` draws one
PNG per column, one panel per food distance, one line and shaded band per algorithm.

The runs of one (algorithm, food distance) are read on one grid of steps: every K-th step up to
the longest run's last step (coarser when that would exceed :data:`MAX_POINTS` points), and that
last step. A run is read at a grid step as its latest recorded row at or before it, so a world that
stopped early (``stop.after_found``) keeps its final counts to the end of the plot: a stopped world
is frozen, and the median at a step is over every seed, not only over the worlds still running.

Drawn, like Fig. 5 (:mod:`~swarmbt.experiments.figures`), with matplotlib's object API on an Agg
canvas; matplotlib is the optional ``plot`` extra.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from swarmbt.errors import ResultsError, did_you_mean

from .figure_files import save_figure
from .figures import _matplotlib, plot_folder
from .store import ResultsStore, StoredSeries

__all__ = [
    "BAND",
    "MAX_POINTS",
    "SeriesBand",
    "choose_series_columns",
    "default_series_columns",
    "series_bands",
    "write_series_figures",
]

BAND = (25.0, 75.0)
"""The percentiles over seeds the shaded band spans (the interquartile range)."""
MAX_POINTS = 2000
"""Most grid steps one line is drawn with."""


@dataclass(frozen=True)
class SeriesBand:
    """One column of one (algorithm, food distance) over its seeds: the median and the band.

    ``steps`` is the grid (module docstring); ``median``, ``low`` and ``high`` (the :data:`BAND`
    percentiles) have one value per grid step; ``runs`` is how many seeds they are taken over.
    """

    column: str
    scenario: str
    food_distance: float
    steps: NDArray[np.int64]
    median: NDArray[np.float64]
    low: NDArray[np.float64]
    high: NDArray[np.float64]
    runs: int


def default_series_columns(available: Sequence[str]) -> list[str]:
    """What ``report --series`` plots without ``--series-column``: robots per phase, and food home."""
    return [c for c in available if c.startswith("phase.")] + [c for c in ("delivered",) if c in available]


def choose_series_columns(db: str | Path, available: Sequence[str], columns: Sequence[str] | None) -> list[str]:
    """``columns`` (default :func:`default_series_columns`), checked against the stored ``available``.

    Raises :class:`ResultsError` when nothing is stored or a column is unknown (with a did-you-mean
    and the stored columns).
    """
    if not available:
        raise ResultsError(
            f"{db}: no time series stored; a sweep stores them with `series: {{every: K}}` in its "
            "sweep file or `swarmbt sweep --series-every K`"
        )
    chosen = list(dict.fromkeys(columns)) if columns else default_series_columns(available)
    for c in chosen:
        if c not in available:
            guess = did_you_mean(c, available)
            hint = f" (did you mean '{guess}'?)" if guess else ""
            raise ResultsError(
                f"{db}: no stored series has the column '{c}'{hint}; the stored columns are "
                f"{', '.join(available)}"
            )
    return chosen


def _grid(last: int, every: int) -> NDArray[np.int64]:
    stride = max(every, math.ceil(last / MAX_POINTS))
    grid = np.arange(0, last + 1, stride, dtype=np.int64)
    return grid if grid[-1] == last else np.append(grid, np.int64(last))


def series_bands(stored: Iterable[StoredSeries], columns: Sequence[str]) -> list[SeriesBand]:
    """The median and :data:`BAND` of each column in ``columns``, per (algorithm, food distance).

    Algorithms in the order their first run was recorded, distances ascending; a group whose
    runs have no such column (the gradient algorithm has no ``phase.sweeper``) has no band.
    """
    groups: dict[tuple[str, float], list[StoredSeries]] = {}
    for s in stored:
        groups.setdefault((s.scenario, s.food_distance), []).append(s)
    order = list(dict.fromkeys(name for name, _ in groups))
    out: list[SeriesBand] = []
    for column in columns:
        for name in order:
            for distance in sorted(d for n, d in groups if n == name):
                runs = [s for s in groups[(name, distance)] if column in s.columns]
                if not runs:
                    continue
                last = max(int(s.rows[-1, 0]) for s in runs if len(s.rows))
                grid = _grid(last, min(s.every for s in runs))
                table = np.empty((len(runs), len(grid)), dtype=np.float64)
                for i, s in enumerate(runs):
                    # the latest recorded row at or before each grid step (step 0 is always recorded)
                    at = np.searchsorted(s.rows[:, 0], grid, side="right") - 1
                    table[i] = s.rows[np.maximum(at, 0), s.columns.index(column)]
                low, median, high = np.percentile(table, [BAND[0], 50.0, BAND[1]], axis=0)
                out.append(SeriesBand(column, name, distance, grid, median, low, high, len(runs)))
    return out


_LABELS = {
    "phase": "robots in phase {}",
    "role": "robots with role {}",
    "signal": "robots holding {}",
    "flood": "robots holding {}",
}


def _ylabel(column: str) -> str:
    if column == "carrying":
        return "robots carrying food"
    if column == "delivered":
        return "food units home"
    kind, _, name = column.partition(".")
    return _LABELS.get(kind, "{}").format(name or column)


def _filename(column: str) -> str:
    return "series-" + "".join(ch if ch.isalnum() or ch in "._-" else "_" for ch in column) + ".png"


def write_series_figures(
    db: str | Path, out_dir: str | Path, columns: Sequence[str] | None = None, *, dpi: int = 110
) -> list[Path]:
    """Plot the stored series of ``db``: ``series-<column>.png`` in ``out_dir`` for each column.

    ``columns`` defaults to :func:`default_series_columns`. Raises :class:`ResultsError` when the
    database holds no series or a column is not among the stored ones (naming them), and
    :class:`~swarmbt.errors.MissingExtraError` without matplotlib. Returns the paths written.
    """
    with ResultsStore.open(db) as store:
        chosen = choose_series_columns(db, [c for c in store.series_columns() if c != "step"], columns)
        Figure, Canvas = _matplotlib()
        bands = series_bands(store.iter_series(), chosen)
        # one colour per algorithm in every figure, whichever columns it has
        scenarios = list(dict.fromkeys(
            r[0] for r in store.conn.execute("SELECT r.scenario FROM series AS s JOIN runs AS r ON r.id = s.run "
                                             "ORDER BY r.id")
        ))
    folder = plot_folder(out_dir)
    written: list[Path] = []
    for column in chosen:
        mine = [b for b in bands if b.column == column]
        distances = sorted({b.food_distance for b in mine})
        ncols = min(4, len(distances))
        nrows = math.ceil(len(distances) / ncols)
        fig = Figure(figsize=(2.9 * ncols + 1.4, 2.2 * nrows + 0.9), layout="constrained")
        Canvas(fig)
        axes = fig.subplots(nrows, ncols, sharex=True, sharey=True, squeeze=False)
        for k, distance in enumerate(distances):
            ax = axes[k // ncols][k % ncols]
            for b in mine:
                if b.food_distance != distance:
                    continue
                colour = f"C{scenarios.index(b.scenario)}"
                ax.fill_between(b.steps, b.low, b.high, color=colour, alpha=0.25, linewidth=0)
                ax.plot(b.steps, b.median, color=colour, linewidth=1.2, label=b.scenario)
            ax.set_title(f"food at {distance:g} m", fontsize="small")
            ax.grid(True, alpha=0.3)
            ax.tick_params(labelsize="small")
        for k in range(len(distances), nrows * ncols):
            axes[k // ncols][k % ncols].set_visible(False)
        runs = sorted({b.runs for b in mine})
        seeds = f"{runs[0]}" if len(runs) == 1 else f"{runs[0]}–{runs[-1]}"
        fig.suptitle(
            f"{column}: median over {seeds} seeds, shaded {BAND[0]:g}–{BAND[1]:g} %", fontsize="medium"
        )
        fig.supxlabel("step", fontsize="small")
        fig.supylabel(_ylabel(column), fontsize="small")
        handles: dict[str, object] = {}
        for row in axes:
            for ax in row:
                for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
                    handles.setdefault(label, h)
        if handles:
            fig.legend(list(handles.values()), list(handles), loc="outside right upper", fontsize="small")
        path = folder / _filename(column)
        written.append(save_figure(fig, path, dpi))
    return written
