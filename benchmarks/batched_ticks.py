"""Time the batched executor alone on the paper's trees: for comparing two versions of the code.

    python benchmarks/batched_ticks.py            # 100 worlds × 20 robots, JSON on stdout
    python benchmarks/batched_ticks.py --worlds 1

The executor ratio of ``swarmbt bench`` moves with whatever else the machine is doing, and it
moves the py_trees side more than the batched one, so two versions measured on different days do
not compare. This measures only what a change to the node library or the batched executor
touches: the median batched tick of each of the paper's phase trees at the benchmark's
checkpoints (the same states as ``swarmbt bench``). To compare two versions, install each in its
own environment and run this script under each in turn, several times, alternating, on the same
machine; compare the totals. Never run by the test suite.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from swarmbt.bench import CHECKPOINTS, paper_tree_cases
from swarmbt.bt.runner import build_runner
from swarmbt.sim import Simulation


def batched_ticks(worlds: int, ticks: int, robots: int = 20) -> dict[str, list[float]]:
    """Median milliseconds per batched tick of each paper tree at each checkpoint."""
    out: dict[str, list[float]] = {}
    for case in paper_tree_cases(robots=robots):
        loaded = case.scenario
        sim = Simulation(loaded.model, loaded.trees, list(range(worlds)), steps=10**9)
        idx = np.arange(sim.rows, dtype=np.intp)
        per: list[float] = []
        for point in CHECKPOINTS:
            while sim.step_count < point:
                sim.step()
            ctx = sim.last_ctx
            assert ctx is not None
            saved = {key: sim.bb[key].copy() for key in sim.bb}
            runner = build_runner("batched", loaded.trees[case.tree], rows=sim.rows, tree_name=case.tree,
                                  world=sim.world_info)
            seconds = []
            for t in range(ticks + 1):
                for key, col in saved.items():
                    sim.bb[key][:] = col
                t0 = time.perf_counter()
                runner.tick(ctx, idx)
                if t:  # the first tick is untimed, as in swarmbt bench
                    seconds.append(time.perf_counter() - t0)
            for key, col in saved.items():
                sim.bb[key][:] = col
            per.append(1e3 * float(np.median(seconds)))
        out[case.tree] = per
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=100, help="worlds of 20 robots (default 100)")
    parser.add_argument("--ticks", type=int, default=60, help="timed ticks per checkpoint (default 60)")
    args = parser.parse_args()
    trees = batched_ticks(args.worlds, args.ticks)
    total = sum(float(np.mean(v)) for v in trees.values())
    print(json.dumps({"worlds": args.worlds, "checkpoints": list(CHECKPOINTS), "batched_ms": trees,
                      "total_ms": total}))


if __name__ == "__main__":
    main()
