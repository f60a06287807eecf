"""Print the ablation study's tables as Markdown, for docs/ablation.md.

    python scripts/ablation_tables.py results/ablation.sqlite

The numbers are those of ``swarmbt report DB`` (its ablation table: :mod:`swarmbt.experiments.ablation`),
one table per algorithm: success over r1–r3 and over the whole grid (uniform in distance and over
the area), mean time found, the boundary with its 95 % interval, each addition's paired effect on
whole-world success against its base, and for adaptive the gradient → sweeper synchrony.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from swarmbt.cli.ablation import boundary_text
from swarmbt.experiments.ablation import ALGORITHMS, AblationRow, ablation_of
from swarmbt.experiments.report import load_report


def _pct(x: float | None) -> str:
    return "—" if x is None else f"{100 * x:.0f} %"


def _name(r: AblationRow) -> str:
    v = r.variant
    return {"minus": f"shipped − `{v.addition}`", "plus": f"literal + `{v.addition}`"}.get(v.kind, f"**{v.kind}**")


def table(rows: list[AblationRow], algorithm: str) -> list[str]:
    synchrony = algorithm == "adaptive"
    head = "| variant | r1–r3 | whole | area | time found | boundary (m) | effect on whole | effect on time |"
    rule = "|---|---|---|---|---|---|---|---|"
    if synchrony:
        head += " latency | never contacted |"
        rule += "---|---|"
    out = [head, rule]
    for r in rows:
        if r.variant.algorithm != algorithm:
            continue
        s, e = r.series, r.effect
        time = "—" if s.whole.time_found_mean is None else f"{s.whole.time_found_mean:.0f}"
        effect = "—" if e is None else f"{100 * e.mean:+.0f} ({100 * e.low:+.0f} to {100 * e.high:+.0f})"
        sooner = "—" if e is None or e.time_mean is None else f"{e.time_mean:+.0f}"
        line = (f"| {_name(r)} | {_pct(s.near.success_rate)} | {_pct(s.whole.success_rate)} | "
                f"{_pct(s.whole_area.success_rate if s.whole_area is not None else None)} | {time} | "
                f"{boundary_text(r.boundary)} | {effect} | {sooner} |")
        if synchrony:
            latency = "—" if r.latency_median is None else f"{r.latency_median:g}"
            never = "—" if r.unreached_worlds is None else f"{r.unreached_worlds}/{r.switch_worlds}"
            line += f" {latency} | {never} |"
        out.append(line)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("db", type=Path)
    args = parser.parse_args(argv)
    report = load_report(args.db)
    rows = list(ablation_of(args.db, report))
    if not rows:
        print(f"{args.db}: no ablation variants", file=sys.stderr)
        return 1
    for algorithm in ALGORITHMS:
        if any(r.variant.algorithm == algorithm for r in rows):
            print(f"\n### {algorithm}\n")
            print("\n".join(table(rows, algorithm)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
