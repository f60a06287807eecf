"""Print the sensitivity study's tables (docs/sensitivity.md) from its results databases.

    python scripts/sensitivity_tables.py cap results/sensitivity-cap-arena.sqlite
    python scripts/sensitivity_tables.py range results/sensitivity-range.sqlite
    python scripts/sensitivity_tables.py constants results/sensitivity-sweeper.sqlite

``cap``: per algorithm, food distance and arena radius, the share of worlds that found the food by
each step cap (read off runs made once to the largest cap: swarmbt.experiments.sensitivity).
``range``: per radio range, the gradient's success at each food distance and its boundary with the
95 % interval and its label. ``constants``: the sweeper's boundary at each factor of a, c and T.
Each prints a Markdown table; the figures come from ``swarmbt report DB --plots DIR``.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path

from swarmbt.experiments.sensitivity import (
    RANGE_KEY,
    SettingBoundary,
    boundaries_along,
    constant_factors,
    success_by_cap,
)
from swarmbt.experiments.store import ResultsStore, RunRow

TABLE_CAPS = (2000, 5000, 8000, 9000, 10000, 13000, 17000, 30000)


def _rows(db: Path) -> list[RunRow]:
    with ResultsStore.open(db) as store:
        return list(store.iter_rows())


def _metres(x: float) -> str:
    if x == math.inf:
        return "beyond"
    if x == -math.inf:
        return "before"
    return f"{x:.2f}"


def _boundary(p: SettingBoundary) -> str:
    b = p.boundary
    return f"{_metres(b.estimate)} m ({_metres(b.low)}–{_metres(b.high)}), {b.basis}"


def cap_table(rows: Sequence[RunRow]) -> list[str]:
    curves = success_by_cap(rows, TABLE_CAPS)
    caps = [c for c in TABLE_CAPS if all(c in k.caps for k in curves)]
    out = ["| algorithm | food | arena | " + " | ".join(f"≤ {c:,}" for c in caps) + " |",
           "|---|---|---|" + "---|" * len(caps)]
    for k in curves:
        arena = f"{k.arena:g} m" if k.arena is not None else "—"
        cells = " | ".join(f"{round(100 * k.rate(c))} %" for c in caps)
        out.append(f"| {k.scenario} | {k.distance:g} m | {arena} | {cells} |")
    return out


def range_table(rows: Sequence[RunRow]) -> list[str]:
    points = boundaries_along(rows, RANGE_KEY)
    distances = sorted({d for p in points for d in p.distances})
    out = ["| range | " + " | ".join(f"{d:g}" for d in distances) + " | boundary (95 %), label |",
           "|---|" + "---|" * (len(distances) + 1)]
    for p in points:
        found = dict(zip(p.distances, zip(p.found, p.runs, strict=True), strict=True))
        cells = " | ".join(f"{found[d][0]}/{found[d][1]}" if d in found else "—" for d in distances)
        out.append(f"| {p.value:g} m | {cells} | {_boundary(p)} |")
    return out


def constants_table(rows: Sequence[RunRow]) -> list[str]:
    out = ["| constant | factor | variant | found per distance | boundary (95 %), label |", "|---|---|---|---|---|"]
    for name, points in constant_factors(rows).items():
        for p in points:
            found = ", ".join(f"{f}/{n}" for f, n in zip(p.found, p.runs, strict=True))
            out.append(f"| {name} | {p.value:g} | {p.scenario} | {found} | {_boundary(p)} |")
    return out


TABLES = {"cap": cap_table, "range": range_table, "constants": constants_table}


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("table", choices=sorted(TABLES))
    parser.add_argument("db", type=Path)
    args = parser.parse_args(argv)
    for line in TABLES[args.table](_rows(args.db)):
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
