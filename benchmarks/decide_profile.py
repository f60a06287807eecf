"""Profile or time the batched decide stage of the paper's trees, for comparing two versions.

    python benchmarks/decide_profile.py time --worlds 1        # median ms per tick, per tree
    python benchmarks/decide_profile.py profile --worlds 100   # cProfile: calls and tottime per tick

The states are ``swarmbt bench``'s (:func:`swarmbt.bench.paper_tree_cases` at its checkpoints,
20 robots a world); each tick starts from the same saved blackboard. ``time`` prints JSON,
``profile`` the Python calls per tick and the functions that take longest. To compare two
versions, run each in its own environment, alternating, on the same machine, and compare them
side by side; profiled times are inflated by the profiler (compare calls, not their times).
Never run by the test suite.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import pstats
import time
from typing import Any

import numpy as np

from swarmbt.bench import CHECKPOINTS, paper_tree_cases
from swarmbt.bt.runner import build_runner
from swarmbt.sim import Simulation


def states(worlds: int) -> list[tuple[str, Simulation, Any, dict[str, np.ndarray], Any]]:
    """(tree, simulation, its last tick context, the saved blackboard, a fresh runner) per case
    and checkpoint."""
    out = []
    for case in paper_tree_cases(robots=20):
        loaded = case.scenario
        sim = Simulation(loaded.model, loaded.trees, list(range(worlds)), steps=10**9)
        for point in CHECKPOINTS:
            while sim.step_count < point:
                sim.step()
            saved = {key: sim.bb[key].copy() for key in sim.bb}
            runner = build_runner("batched", loaded.trees[case.tree], rows=sim.rows, tree_name=case.tree,
                                  world=sim.world_info)
            out.append((case.tree, sim, sim.last_ctx, saved, runner))
    return out


def _restore(sim: Simulation, saved: dict[str, np.ndarray]) -> None:
    for key, col in saved.items():
        sim.bb[key][:] = col


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mode", choices=("time", "profile"))
    parser.add_argument("--worlds", type=int, default=1, help="worlds of 20 robots (default 1)")
    parser.add_argument("--ticks", type=int, default=50, help="ticks per checkpoint (default 50)")
    args = parser.parse_args()
    cases = states(args.worlds)
    for _, sim, ctx, saved, runner in cases:  # the untimed first tick: compiled kernels load
        _restore(sim, saved)
        runner.tick(ctx, np.arange(sim.rows, dtype=np.intp))
    clock = time.perf_counter
    per: dict[str, list[float]] = {}
    profile = cProfile.Profile()
    ticks = 0
    for tree, sim, ctx, saved, runner in cases:
        idx = np.arange(sim.rows, dtype=np.intp)
        seconds = []
        for _ in range(args.ticks):
            _restore(sim, saved)
            if args.mode == "profile":
                profile.enable()
            t0 = clock()
            runner.tick(ctx, idx)
            seconds.append(clock() - t0)
            if args.mode == "profile":
                profile.disable()
            ticks += 1
        per.setdefault(tree, []).append(1e3 * float(np.median(seconds)))
    if args.mode == "time":
        trees = {tree: float(np.mean(v)) for tree, v in per.items()}
        print(json.dumps({"worlds": args.worlds, "batched_ms": trees, "total_ms": sum(trees.values())}))
        return
    stats = pstats.Stats(profile)
    calls = stats.total_calls  # type: ignore[attr-defined]
    print(f"worlds={args.worlds}: {calls / ticks:.0f} Python calls per tick (mean over the paper's trees)")
    stats.sort_stats("tottime").print_stats(20)


if __name__ == "__main__":
    main()
