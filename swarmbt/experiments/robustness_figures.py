"""The robustness study's figures (docs/robustness.md), from a report's robustness points.

Three figures against the failed fraction, one panel per fault mode and one line per algorithm
(the study's own swarm size, food distances pooled): ``robustness_success_rate.png``,
``robustness_time_found.png`` (mean ± sd steps over the runs that found the food) and
``robustness_synchrony.png`` (the median spread of the first colony switch, for the algorithms that
switch). When the study also varied the swarm size, ``robustness_swarm_size.png`` draws the success
rate under the motor failure, one panel per algorithm and one line per swarm size.

Drawn like :mod:`swarmbt.experiments.figures`: matplotlib's object API on an Agg canvas.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from .figure_files import save_figure
from .robustness import STUDY_MODES, Point

MetricOf = Callable[[Point], tuple[float | None, float | None]]

PANELS: tuple[tuple[str, str, MetricOf], ...] = (
    ("success_rate", "success rate", lambda p: (p.success_rate, None)),
    ("time_found", "time food first found (steps)", lambda p: (p.time_found_mean, p.time_found_sd)),
    ("synchrony", "median spread of the first switch (steps)", lambda p: (p.spread_median, None)),
)
TITLES = {
    "complete": "complete failure",
    "motor": "motor failure (partial)",
    "radio": "radio failure",
    "sensors": "sensor failure",
    "message_loss": "message loss (share of messages)",
}


def _line(ax: Any, points: Sequence[Point], metric: MetricOf, label: str) -> bool:
    xs, ys, sds = [], [], []
    for p in sorted(points, key=lambda p: p.fraction):
        y, sd = metric(p)
        if y is None:
            continue
        xs.append(100.0 * p.fraction)
        ys.append(y)
        sds.append(sd or 0.0)
    if xs:
        # every quantity drawn is at least 0: a bar stops there
        lows = [min(sd, y) for sd, y in zip(sds, ys, strict=True)]
        ax.errorbar(xs, ys, yerr=[lows, sds], marker="o", markersize=4, capsize=3, linewidth=1.2, label=label)
    return bool(xs)


def write_robustness_figures(
    points: Sequence[Point], folder: Path, Figure: Any, Canvas: Any, *, dpi: int = 120
) -> list[Path]:
    """Write the figures of ``points`` into ``folder`` (which exists); return the paths written."""
    if not points:
        return []
    written: list[Path] = []
    own = [p for p in points if p.robots is None] or list(points)
    modes = [m for m in STUDY_MODES if any(p.mode == m for p in own)]
    scenarios = list(dict.fromkeys(p.scenario for p in own))
    for stem, ylabel, metric in PANELS:
        if not any(metric(p)[0] is not None for p in own):
            continue
        fig = Figure(figsize=(3.2 * len(modes), 3.4), layout="constrained")
        Canvas(fig)
        axes = fig.subplots(1, len(modes), sharey=True, squeeze=False)[0]
        for ax, mode in zip(axes, modes, strict=True):
            for scenario in scenarios:
                _line(ax, [p for p in own if (p.mode, p.scenario) == (mode, scenario)], metric, scenario)
            ax.set_title(TITLES.get(mode, mode), fontsize="medium")
            ax.set_xlabel("failed (%)")
            ax.grid(True, alpha=0.3)
            if stem == "success_rate":
                ax.set_ylim(-0.05, 1.05)
        axes[0].set_ylabel(ylabel)
        handles, labels = axes[0].get_legend_handles_labels()
        if handles:
            axes[0].legend(handles, labels, fontsize="small")
        written.append(save_figure(fig, folder / f"robustness_{stem}.png", dpi))
    sized = [p for p in points if p.mode in ("motor", "none") and p.robots is not None]
    if sized:
        motor = [p for p in points if p.mode == "motor"]
        fig = Figure(figsize=(3.2 * len(scenarios), 3.4), layout="constrained")
        Canvas(fig)
        axes = fig.subplots(1, len(scenarios), sharey=True, squeeze=False)[0]
        sizes = sorted({p.robots for p in motor}, key=lambda s: -1 if s is None else s)
        for ax, scenario in zip(axes, scenarios, strict=True):
            for size in sizes:
                label = "scenario's own size" if size is None else f"{size} robots"
                _line(
                    ax,
                    [p for p in motor if (p.scenario, p.robots) == (scenario, size)],
                    lambda p: (p.success_rate, None),
                    label,
                )
            ax.set_title(f"{scenario}: motor failure", fontsize="medium")
            ax.set_xlabel("failed (%)")
            ax.set_ylim(-0.05, 1.05)
            ax.grid(True, alpha=0.3)
        axes[0].set_ylabel("success rate")
        axes[0].legend(fontsize="small")
        written.append(save_figure(fig, folder / "robustness_swarm_size.png", dpi))
    return written
