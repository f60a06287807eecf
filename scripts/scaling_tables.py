"""Print the scaling study's tables as Markdown, for docs/scaling.md.

    python scripts/scaling_tables.py docs/data/scaling.csv.gz [--write]     (or the study's database)

The boundaries are those of ``swarmbt report`` (:mod:`swarmbt.experiments.scaling`): per algorithm
and swarm size, where success falls below one half, with its 95 % bootstrap interval, beside the
geometric prediction through the 20-robot boundary (√N for the gradient, N for the sweeper;
docs/scaling.md, "Reach from geometry"). The second table is what each size cost in simulated
robot-steps (each run's steps run × its robots), per algorithm; the third what the study's two
cost rules saved at each size: the gradient's ``stop.quiet_for`` (its frozen worlds would have run
on to the gradient's cap) and the per-algorithm caps (every world that did not find the food would
have run to the size's largest cap, adaptive's, as under one grid-level ``steps``). Both savings
are upper bounds: a world run on might still have found the food and stopped sooner. ``tests/experiments/
test_scaling_results.py`` holds docs/scaling.md's first table to the committed results file.
"""

from __future__ import annotations

import argparse
import math
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path

from swarmbt.experiments.scaling import ScalingPoint, scaling
from swarmbt.experiments.store import ROBOTS_KEY, ResultsStore

GROWTH = {"gradient": 0.5, "sweeper": 1.0}
"""The exponent of the geometric prediction: reach ∝ N^k."""


def metres(x: float | str) -> str:
    return x if isinstance(x, str) else f"{x:.2f}"


def predicted(points: Sequence[ScalingPoint], p: ScalingPoint) -> float | None:
    """The prediction at ``p``'s size through the smallest size's measured boundary, if both exist."""
    k = GROWTH.get(p.scenario)
    base = min((q for q in points if q.scenario == p.scenario), key=lambda q: q.robots)
    b0 = base.boundary.to_json()["estimate"]
    if k is None or isinstance(b0, str):
        return None
    return float(b0) * (p.robots / base.robots) ** k


def complete(points: Sequence[ScalingPoint]) -> list[ScalingPoint]:
    """The points whose every grid distance holds as many runs as the fullest point's (a size still
    running, or resumed part-way, is left out of the boundary table rather than quoted early)."""
    if not points:
        return []
    distances = max(len(p.distances) for p in points)
    seeds = max(max(p.runs) for p in points)
    return [p for p in points if len(p.distances) == distances and min(p.runs) == seeds]


def boundary_table(points: Sequence[ScalingPoint]) -> list[str]:
    points = complete(points)
    out = ["| algorithm | robots | boundary (m) | 95 % interval (m) | predicted (m) | measured / predicted |",
           "|---|---|---|---|---|---|"]
    for p in points:
        b = p.boundary.to_json()
        guess = predicted(points, p)
        ratio = "—" if guess is None or isinstance(b["estimate"], str) else f"{b['estimate'] / guess:.2f}"
        out.append(f"| {p.scenario} | {p.robots} | {metres(b['estimate'])} | {metres(b['low'])}–{metres(b['high'])} | "
                   f"{'—' if guess is None else f'{guess:.2f}'} | {ratio} |")
    return out


def cost_table(db: str) -> list[str]:
    steps: dict[tuple[int, str], int] = defaultdict(int)
    runs: dict[tuple[int, str], int] = defaultdict(int)
    with ResultsStore.open(db) as store:
        for r in store.iter_rows():
            robots = r.grid.get(ROBOTS_KEY)
            if not isinstance(robots, int):
                continue
            steps[(robots, r.scenario)] += r.steps_run * robots
            runs[(robots, r.scenario)] += 1
    sizes = sorted({n for n, _ in steps})
    algorithms = list(dict.fromkeys(s for _, s in sorted(steps)))
    out = ["| robots | " + " | ".join(f"{a} runs | {a} robot-steps" for a in algorithms) + " | all robot-steps |",
           "|---" * (2 * len(algorithms) + 2) + "|"]
    for n in sizes:
        cells = [f"{runs[(n, a)]} | {_sci(steps[(n, a)])}" for a in algorithms]
        out.append(f"| {n} | " + " | ".join(cells) + f" | {_sci(sum(steps[(n, a)] for a in algorithms))} |")
    return out


def savings_table(db: str) -> list[str]:
    run: dict[int, int] = defaultdict(int)
    quiet: dict[int, int] = defaultdict(int)
    one_cap: dict[int, int] = defaultdict(int)
    with ResultsStore.open(db) as store:
        rows = [r for r in store.iter_rows() if isinstance(r.grid.get(ROBOTS_KEY), int)]
    largest: dict[int, int] = defaultdict(int)
    for r in rows:
        largest[r.grid[ROBOTS_KEY]] = max(largest[r.grid[ROBOTS_KEY]], r.steps)
    for r in rows:
        n = r.grid[ROBOTS_KEY]
        run[n] += r.steps_run * n
        if r.stopped_by == "quiet_for":
            quiet[n] += (r.steps - r.steps_run) * n
        if not r.found:
            one_cap[n] += (largest[n] - r.steps_run) * n
    out = ["| robots | robot-steps run | saved by `quiet_for` | saved by both, against one cap for every algorithm |",
           "|---|---|---|---|"]
    for n in sorted(run):
        out.append(f"| {n} | {_sci(run[n])} | {_sci(quiet[n])} ({100 * quiet[n] / (run[n] + quiet[n]):.0f} %) | "
                   f"{_sci(one_cap[n])} ({100 * one_cap[n] / (run[n] + one_cap[n]):.0f} %) |")
    return out


def replace_table(text: str, table: Sequence[str]) -> str:
    """``text`` with the Markdown table whose header line is ``table[0]`` replaced by ``table``."""
    start = text.index(table[0] + "\n")
    end = text.find("\n\n", start)
    return text[:start] + "\n".join(table) + (text[end:] if end >= 0 else "\n")


def write_pages(points: Sequence[ScalingPoint], db: str) -> None:
    """Rewrite the tables docs/scaling.md and docs/scaling-results.md quote, in place."""
    docs = Path(__file__).resolve().parents[1] / "docs"
    page = docs / "scaling.md"
    page.write_text(replace_table(page.read_text(encoding="utf-8"), boundary_table(points)), encoding="utf-8")
    page = docs / "scaling-results.md"
    text = page.read_text(encoding="utf-8")
    for table in (cost_table(db), savings_table(db)):
        text = replace_table(text, table)
    page.write_text(text, encoding="utf-8")


def _sci(x: int) -> str:
    if x == 0:
        return "0"
    e = math.floor(math.log10(x))
    return f"{x / 10 ** e:.2f} × 10^{e}"


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("db", help="the study's results database or runs file")
    parser.add_argument("--write", action="store_true",
                        help="rewrite these tables where docs/scaling.md and docs/scaling-results.md quote them")
    args = parser.parse_args(argv)
    db = args.db
    with ResultsStore.open(db) as store:
        points = scaling(store.iter_rows())
    print("\n".join(boundary_table(points)))
    unfinished = [p for p in points if p not in complete(points)]
    if unfinished:
        print("\nnot yet complete, left out: " + "; ".join(
            f"{p.scenario} at {p.robots} robots ({sum(p.runs)} runs over {len(p.distances)} distances)"
            for p in unfinished))
    print()
    print("\n".join(cost_table(db)))
    print()
    print("\n".join(savings_table(db)))
    if args.write:
        write_pages(points, db)


if __name__ == "__main__":
    main()
