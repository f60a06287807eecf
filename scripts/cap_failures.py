"""Print, per algorithm and swarm size, the share of failures that ended on the step cap.

    python scripts/cap_failures.py results/scaling.sqlite

A Markdown table (docs/scaling.md, "Size rules"): runs, failures (food not found), failures the cap
stopped, and their share. For the scaling study's gradient worlds, which also stop once their field
has been frozen for ``stop.quiet_for`` steps, a failure on the cap ended while the field was still
growing (:mod:`swarmbt.experiments.caps`).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from swarmbt.experiments.caps import cap_shares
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


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("db", help="a results database (swarmbt sweep --db)")
    print(table(parser.parse_args(argv).db))


if __name__ == "__main__":
    main()
