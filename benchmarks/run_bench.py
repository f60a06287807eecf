"""Run every benchmark of ``swarmbt bench`` and keep the figures: benchmarks/results/<date>.json.

    python benchmarks/run_bench.py            # the full run (a minute or two)
    python benchmarks/run_bench.py --quick    # rougher figures, a few seconds

The file holds the same JSON document as ``swarmbt bench --json`` (machine, sizes, contract keys,
per-tree and per-batch figures). A second run on the same day gets a numbered name rather than
overwriting the first. Never run by the test suite.
"""

from __future__ import annotations

import argparse
import datetime
import json
from pathlib import Path

from rich.console import Console

from swarmbt.bench import run_all
from swarmbt.cli.bench import summary_table

RESULTS = Path(__file__).resolve().parent / "results"


def result_path(folder: Path, day: datetime.date) -> Path:
    """``<day>.json`` in ``folder``, or ``<day>-2.json``, ``<day>-3.json``, … if taken."""
    path = folder / f"{day.isoformat()}.json"
    n = 2
    while path.exists():
        path = folder / f"{day.isoformat()}-{n}.json"
        n += 1
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer checkpoints, ticks and steps")
    parser.add_argument("--out", type=Path, default=RESULTS, help="folder for the JSON file")
    args = parser.parse_args()
    doc = run_all(args.quick)
    args.out.mkdir(parents=True, exist_ok=True)
    path = result_path(args.out, datetime.date.today())
    path.write_text(json.dumps(doc, indent=2, allow_nan=False) + "\n")
    print(f"wrote {path}")
    Console().print(summary_table(doc))


if __name__ == "__main__":
    main()
