"""How long the sweeper's line is, per swarm size, through its first turn.

    python scripts/sweeper_line.py --robots 20 50 100 --seeds 10

When: explaining the scaling study's sweeper boundaries (docs/scaling-results.md). The N
prediction assumes the line stretches to N robots about 0.17 m apart, s(N) = 0.17·N m. This runs
the sweeper on the study's settings for each size (arena N/4 m, hop limits) with the food out of
reach (0.9 × the arena radius) for one turn of the line, T(N) = 1000 + 200·N steps, and measures
every ``--every`` steps what the whole world holds: the **reach**, the farthest robot joined to the
nest by radio links (range 1.5 m, hop after hop; the line's end sweeps a circle of that radius),
the robots so joined, the farthest robot of all, and the **spacing**, the median distance from a
joined robot to its nearest neighbour. Metrics see the whole world; the robots do not. Prints a
Markdown row per size and checkpoint: medians over the seeds.
"""

from __future__ import annotations

import argparse
import statistics
from collections.abc import Sequence

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

import swarmbt.api as api
from swarmbt.experiments.scaling import study_settings as study
from swarmbt.sim import Simulation, run_scenario

SWEEP = "scenarios/scaling-sweep.yaml"

RANGE = 1.5
"""The shipped radio range r_c (m)."""


def study_settings(n: int) -> dict[str, object]:
    """The scaling study's settings for the sweeper at ``n`` robots (scenarios/scaling-sweep.yaml), the
    food out of reach, for one turn of the line."""
    settings: dict[str, object] = dict(study(SWEEP, n, "sweeper.yaml"))
    settings["world.food.distance"] = round(0.9 * n / 4, 2)  # 0.9 x the arena's radius, N/4 m
    settings["steps"] = 1000 + 200 * n
    return settings


def line_of(points: np.ndarray, nest: np.ndarray) -> tuple[float, int, float, float]:
    """(reach, robots joined to the nest, farthest robot, median nearest-neighbour spacing)."""
    dist = np.hypot(*(points - nest).T)
    tree = cKDTree(points)
    pairs = tree.query_pairs(RANGE, output_type="ndarray")
    n = len(points)
    graph = csr_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    seeds = np.flatnonzero(dist <= RANGE)  # robots the nest's own neighbours
    joined = np.isin(label, label[seeds]) if len(seeds) else np.zeros(n, dtype=bool)
    near, _ = tree.query(points, k=2)
    spacing = float(np.median(near[joined, 1])) if joined.any() else 0.0
    return (float(dist[joined].max()) if joined.any() else 0.0, int(joined.sum()), float(dist.max()), spacing)


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, nargs="+", default=[20, 50, 100])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--checkpoints", type=int, default=4, help="rows per size, evenly through the turn")
    args = parser.parse_args(argv)
    print("| robots | step | reach (m) | s(N) (m) | robots joined | farthest robot (m) | spacing (m) |")
    print("|---|---|---|---|---|---|---|")
    for n in args.robots:
        settings = study_settings(n)
        steps = int(settings["steps"])  # type: ignore[call-overload]
        marks = {round(steps * (i + 1) / args.checkpoints) for i in range(args.checkpoints)}
        seen: dict[int, list[tuple[float, int, float, float]]] = {t: [] for t in marks}

        def attach(sim: Simulation, seen: dict[int, list[tuple[float, int, float, float]]] = seen) -> None:
            nest = np.asarray(sim.scenario.world.nest.at, dtype=float)

            def observe(s: Simulation) -> None:
                if s.step_count in seen:
                    seen[s.step_count].extend(line_of(s.pos[w], nest) for w in range(s.worlds))

            sim.observe(observe)

        run_scenario(api.load("scenarios/sweeper.yaml", set=settings), seed=0, runs=args.seeds, attach=attach)
        for t in sorted(seen):
            rows = seen[t]
            med = [statistics.median(r[i] for r in rows) for i in range(4)]
            print(f"| {n} | {t} | {med[0]:.2f} | {0.17 * n:.1f} | {med[1]:g} | {med[2]:.2f} | {med[3]:.3f} |")


if __name__ == "__main__":
    main()
