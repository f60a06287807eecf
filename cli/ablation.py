"""The ablation table of ``swarmbt report``: one row per variant of the ablation sweep, with each
addition's paired effect (:mod:`swarmbt.experiments.ablation`)."""

from __future__ import annotations

from collections.abc import Sequence

from rich.table import Table

from swarmbt.experiments.ablation import AblationRow
from swarmbt.experiments.regions import Boundary


def _pct(x: float | None) -> str:
    return "—" if x is None else f"{100 * x:.0f}%"


def _end(x: float) -> str:
    if x == float("inf"):
        return "beyond"
    if x == float("-inf"):
        return "before"
    return f"{x:.2f}"


def boundary_text(b: Boundary | None) -> str:
    """``3.37 (3.36–3.37), calibrated``: a boundary, its 95 % interval and its label, short."""
    if b is None:
        return "—"
    return f"{_end(b.estimate)} ({_end(b.low)}–{_end(b.high)}), {b.basis}"


def _variant(row: AblationRow) -> str:
    v = row.variant
    if v.kind == "minus":
        return f"shipped − {v.addition}"
    if v.kind == "plus":
        return f"literal + {v.addition}"
    return v.kind


def ablation_table(rows: Sequence[AblationRow]) -> Table:
    """Success over r1–r3 and the whole world both ways, time found, the boundary, the paired effect
    on whole-world success against the variant's base, and the gradient → sweeper synchrony."""
    table = Table(title="ablation: every variant, and each addition's paired effect")
    for header, justify in (
        ("algorithm", "left"), ("variant", "left"), ("runs", "right"), ("r1–r3", "right"),
        ("whole (distance)", "right"), ("whole (area)", "right"), ("time found", "right"),
        ("boundary (m, 95 %)", "right"), ("effect on whole, 95 %", "right"), ("effect on time", "right"),
        ("latency median", "right"), ("never contacted", "right"),
    ):
        table.add_column(header, justify=justify)  # type: ignore[arg-type]
    for r in rows:
        s = r.series
        e = r.effect
        effect = "—" if e is None else f"{100 * e.mean:+.0f} ({100 * e.low:+.0f} to {100 * e.high:+.0f})"
        w = s.whole
        time = "—" if w.time_found_mean is None else f"{w.time_found_mean:.0f} ± {w.time_found_sd or 0:.0f}"
        table.add_row(
            r.variant.algorithm, _variant(r), str(s.whole.runs), _pct(s.near.success_rate),
            _pct(s.whole.success_rate), _pct(s.whole_area.success_rate if s.whole_area is not None else None),
            time, boundary_text(r.boundary), effect,
            "—" if e is None or e.time_mean is None else f"{e.time_mean:+.0f}",
            "—" if r.latency_median is None else f"{r.latency_median:g}",
            "—" if r.unreached_worlds is None else f"{r.unreached_worlds}/{r.switch_worlds}",
        )
    table.caption = ("effect: paired difference in whole-world success (points) against the base, world by world "
                     "(shipped − X against shipped, literal + X against literal); effect on time: mean difference "
                     "of the step food was found, over the worlds both found it in (negative: sooner); "
                     "latency: the gradient → sweeper "
                     "switch's median over worlds of the slowest robot's contact latency (steps); never contacted: "
                     "worlds with robots no radio path to a switched robot ever reached, of the worlds that switched")
    return table
