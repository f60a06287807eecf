"""Print the tables of docs/robustness.md from the robustness study's results database.

    python scripts/robustness_tables.py results/robustness.sqlite

The report (``swarmbt report DB --plots DIR``) pools the food distances into one point per
algorithm, mode and failed fraction; the page also needs them apart, because a fault matters
differently in each of the paper's regions. This prints, as Markdown:

1. per food distance, the worlds that found the food of the worlds run, for each algorithm, mode and
   failed fraction (the fault-free runs are every mode's 0 %);
2. for the adaptive colony, per mode and fraction, distances pooled: the worlds that switched from
   gradient to sweeper, the share of them whose switch spread over at most 20 steps, and the median
   spread;
3. the motor failure over swarm size, per food distance.
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from collections.abc import Iterable, Sequence

from swarmbt.experiments.robustness import BASELINE, ROBOTS_KEY, STUDY_MODES, fault_point, first_switch_spread
from swarmbt.experiments.stats import median
from swarmbt.experiments.store import ResultsStore, RunRow

ALGORITHMS = ("gradient", "sweeper", "adaptive")
FRACTIONS = (0.0, 0.05, 0.1, 0.2, 0.4)
OWN_SIZE = 20  # the swarm size of the study's scenarios, where the grid does not set swarm.robots
Key = tuple[str, str, float, int | None, float]  # algorithm, mode, fraction, robots, distance


def group(rows: Iterable[RunRow]) -> dict[Key, list[RunRow]]:
    """Rows by (algorithm, mode, fraction, swarm size from the grid or None, food distance)."""
    out: dict[Key, list[RunRow]] = defaultdict(list)
    for row in rows:
        point = fault_point(row.grid.get("faults"))
        if point is None:
            continue
        mode, fraction = point
        robots = row.grid.get(ROBOTS_KEY)
        out[(row.scenario, mode, fraction, robots, row.food_distance)].append(row)
    return out


def found_cell(rows: Sequence[RunRow]) -> str:
    if not rows:
        return "–"
    return f"{sum(r.found for r in rows)}/{len(rows)}"


def cells(groups: dict[Key, list[RunRow]], algorithm: str, mode: str, robots: int | None,
          distances: Sequence[float]) -> list[list[RunRow]]:
    """For each fraction, the rows of that mode (the baseline at 0 %), distances given pooled."""
    out = []
    for fraction in FRACTIONS:
        m = BASELINE if fraction == 0.0 else mode
        out.append([r for d in distances for r in groups.get((algorithm, m, fraction, robots, d), [])])
    return out


def success_tables(groups: dict[Key, list[RunRow]]) -> None:
    distances = sorted({k[4] for k in groups if k[3] is None})
    head = "| mode | algorithm | " + " | ".join(f"{f:.0%}" for f in FRACTIONS) + " |"
    rule = "|---|---|" + "---|" * len(FRACTIONS)
    for d in distances:
        print(f"\nFood at {d:g} m: worlds that found the food, of the worlds run\n")
        print(head)
        print(rule)
        for mode in STUDY_MODES:
            for algorithm in ALGORITHMS:
                row = [found_cell(c) for c in cells(groups, algorithm, mode, None, [d])]
                print(f"| {mode.replace('_', ' ')} | {algorithm} | " + " | ".join(row) + " |")


def synchrony_table(groups: dict[Key, list[RunRow]]) -> None:
    distances = sorted({k[4] for k in groups if k[3] is None})
    print("\nAdaptive, distances pooled: worlds that switched gradient → sweeper, the share of them within "
          "20 steps, and (in brackets) the median spread in steps\n")
    print("| mode | " + " | ".join(f"{f:.0%}" for f in FRACTIONS) + " |")
    print("|---|" + "---|" * len(FRACTIONS))
    for mode in STUDY_MODES:
        out = []
        for rows in cells(groups, "adaptive", mode, None, distances):
            spreads = [s for s in (first_switch_spread(r) for r in rows) if s is not None]
            if not spreads:
                out.append(f"0/{len(rows)}")
                continue
            within = sum(x <= 20 for x in spreads) / len(spreads)
            out.append(f"{len(spreads)}/{len(rows)}, {within:.0%} ({median(spreads) or 0:g})")
        print(f"| {mode.replace('_', ' ')} | " + " | ".join(out) + " |")


def size_tables(groups: dict[Key, list[RunRow]]) -> None:
    sizes = sorted({k[3] for k in groups if k[3] is not None})
    if not sizes:
        return
    distances = sorted({k[4] for k in groups if k[3] is not None})
    for d in distances:
        print(f"\nMotor failure over swarm size, food at {d:g} m (20 robots: the scenarios' own size)\n")
        print("| robots | algorithm | " + " | ".join(f"{f:.0%}" for f in FRACTIONS) + " |")
        print("|---|---|" + "---|" * len(FRACTIONS))
        for robots in sorted([*sizes, None], key=lambda r: OWN_SIZE if r is None else r):
            for algorithm in ALGORITHMS:
                row = [found_cell(c) for c in cells(groups, algorithm, "motor", robots, [d])]
                print(f"| {robots or OWN_SIZE} | {algorithm} | " + " | ".join(row) + " |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("db")
    args = parser.parse_args()
    with ResultsStore.open(args.db) as store:
        rows = store.rows()
    groups = group(rows)
    success_tables(groups)
    synchrony_table(groups)
    size_tables(groups)


if __name__ == "__main__":
    main()
