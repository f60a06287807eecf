"""Export the scaling study's runs into the repository's runs files, a finished size at a time.

    python scripts/scaling_export.py results/scaling.sqlite

Writes ``docs/data/scaling.csv.gz``: every run of each swarm size whose grid is complete (every
cell of ``scenarios/scaling-sweep.yaml`` at that size, every seed), the file `swarmbt report`
redraws the figure from and ``tests/experiments/test_scaling_results.py`` checks. The runs of a size
still under way go to ``docs/data/scaling-in-progress.csv.gz`` instead (removed once none is), so
that another machine carries the study on where this one stopped::

    swarmbt sweep scenarios/scaling-sweep.yaml --only swarm.robots=200 --db results/scaling.sqlite \\
        --resume-from docs/data/scaling-in-progress.csv.gz

Prints, per size, the runs the database holds of the runs the grid has.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from swarmbt.experiments.runs_file import write_runs_file
from swarmbt.experiments.store import COLUMNS, ROBOTS_KEY, ResultsStore
from swarmbt.experiments.sweepfile import load_sweep

REPO = Path(__file__).resolve().parents[1]
SWEEP = REPO / "scenarios" / "scaling-sweep.yaml"
DONE = REPO / "docs" / "data" / "scaling.csv.gz"
IN_PROGRESS = REPO / "docs" / "data" / "scaling-in-progress.csv.gz"
SIZES = (20, 50, 100, 200, 500, 1000)


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("db", help="the study's results database")
    db = parser.parse_args(argv).db
    with ResultsStore.open(db) as store:
        by_key = {(r.scenario_hash, r.seed): r.to_sql() for r in store.iter_rows()}
    done: list[tuple[object, ...]] = []
    under_way: list[tuple[object, ...]] = []
    for n in SIZES:
        wanted = load_sweep(SWEEP, only={ROBOTS_KEY: [n]}).keys()
        have = wanted & by_key.keys()
        if not have:
            continue
        print(f"{n} robots: {len(have)} of {len(wanted)} runs")
        # by cell, then seed: the same runs give the same file, whatever order the workers finished in
        (done if have == wanted else under_way).extend(by_key[key] for key in sorted(have))
    DONE.parent.mkdir(parents=True, exist_ok=True)
    print(f"{write_runs_file(DONE, COLUMNS, done)} runs -> {DONE.relative_to(REPO)}")
    if under_way:
        print(f"{write_runs_file(IN_PROGRESS, COLUMNS, under_way)} runs -> {IN_PROGRESS.relative_to(REPO)}")
    elif IN_PROGRESS.exists():
        IN_PROGRESS.unlink()
        print(f"no size under way: removed {IN_PROGRESS.relative_to(REPO)}")


if __name__ == "__main__":
    main()
