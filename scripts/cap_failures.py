"""Print, per algorithm and swarm size, the share of failures that ended on the step cap.

    python scripts/cap_failures.py results/scaling.sqlite [--caps results/scaling-caps.sqlite]

A Markdown table (docs/scaling.md, "Size rules"): runs, failures (food not found), failures the cap
stopped, and their share. For the scaling study's gradient worlds, which also stop once their field
has been frozen for ``stop.quiet_for`` steps, a failure on the cap ended while the field was still
growing (:mod:`swarmbt.experiments.caps`). With ``--caps``, a second table: each point of that
database (scenarios/scaling-caps-sweep.yaml: the same cells with the cap doubled), its finds under
the study's cap and under the longer one, seed for seed.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from swarmbt.experiments.caps import cap_points, cap_shares
from swarmbt.experiments.store import ResultsStore


def table(db: str) -> str:
    with ResultsStore.open(db) as store:
        shares = cap_shares(store.rows())
    lines = ["| algorithm | robots | runs | failures | failures on the cap | share |", "|---|---|---|---|---|---|"]
    for s in shares:
        share = "—" if s.share is None else f"{100 * s.share:.0f} %"
        robots = "own" if s.robots is None else str(s.robots)
        lines.append(f"| {s.scenario} | {robots} | {s.runs} | {s.failures} | {s.failures_on_cap} | {share} |")
    return "\n".join(lines)


def caps_table(db: str, caps: str) -> str:
    with ResultsStore.open(db) as store, ResultsStore.open(caps) as longer:
        points = cap_points(store.rows(), longer.rows())
    lines = ["| algorithm | robots | food (m) | seeds | cap | found | longer cap | found | found only later |",
             "|---|---|---|---|---|---|---|---|---|"]
    for p in points:
        robots = "own" if p.robots is None else str(p.robots)
        lines.append(f"| {p.scenario} | {robots} | {p.distance:g} | {p.seeds} | {p.cap:,} | {p.found} | "
                     f"{p.longer:,} | {p.found_longer} | {p.late} |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("db", help="a results database (swarmbt sweep --db)")
    parser.add_argument("--caps", help="a database of the same cells with longer caps (scaling-caps-sweep.yaml)")
    args = parser.parse_args(argv)
    print(table(args.db))
    if args.caps:
        print()
        print(caps_table(args.db, args.caps))


if __name__ == "__main__":
    main()
