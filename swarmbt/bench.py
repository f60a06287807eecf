"""Measured performance on this machine (``swarmbt bench``).

Two families of figures:

* **world step** -- the cost of one whole step (sense, hear, signals, decide, switch, act, physics,
  broadcast) for 1 × 20, 100 × 20 and 1 × 1000 robots, next to its floor: the time spent inside
  pymunk's own ``Space.step`` for the same bodies in the same run. The trees are a one-node random
  walk, so decide costs little; ``ratio`` = step / floor.
* **executors** -- ticks of the paper's trees (the shipped ``gradient``, ``sweeper`` and ``adaptive``
  phase trees) by the batched executor and by the py_trees executor on the same states, same run:
  ``executor_speedup_1x20`` and ``executor_speedup_100x20`` (contract keys).

Nothing here is asserted by the test suite: benchmarks report, they do not pass or fail.
"""

from __future__ import annotations

import platform
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from swarmbt.bt import status
from swarmbt.bt.context import KeySpec, TickContext
from swarmbt.scenario.model import Scenario
from swarmbt.sim import Simulation


class _Wander:
    """A one-node tree: top speed, heading re-drawn at random now and then, stop at obstacles."""

    def __init__(self) -> None:
        self.stream = 1

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return {}

    def tick(self, ctx: TickContext, idx: np.ndarray) -> np.ndarray:
        turn = np.where(ctx.uniform(self.stream, idx) < 0.1, (ctx.uniform(self.stream, idx, 1) - 0.5) * 3.0, 0.0)
        v = np.where(ctx.senses.obstacle_ahead[idx], 0.0, ctx.hardware.max_speed)
        ctx.set_motion(idx, v * np.cos(turn) + 1e-3, v * np.sin(turn) + np.where(v == 0, 0.01, 0.0))
        return np.full(len(idx), status.RUNNING, dtype=np.int8)

    def halt(self, ctx: TickContext, idx: np.ndarray) -> None:
        pass


def _bench_scenario(robots: int) -> Scenario:
    return Scenario.model_validate(
        {
            "name": "bench",
            "world": {"arena_radius": 5.0, "food": {"distance": 2.0}},
            "swarm": {"robots": robots},
            "signals": {
                "nest_gradient": {"gradient": {"source": "at_nest", "relay": "all"}},
                "food_gradient": {"gradient": {"source": "at_food", "relay": "all"}},
            },
            "phases": {"initial": "wander", "wander": {"tree": "wander"}},
        }
    )


def world_step(worlds: int, robots: int, *, steps: int = 100, warmup: int = 20) -> dict[str, Any]:
    """Mean milliseconds per whole step and per pymunk floor, for ``worlds`` × ``robots``."""
    factory: Callable[..., Any] = lambda *a, **k: _Wander()  # noqa: E731
    sim = Simulation(_bench_scenario(robots), {"wander": None}, list(range(worlds)), steps=10**9,
                     runner_factory=factory)
    for _ in range(warmup):
        sim.step()
    sim.physics.timed = True
    sim.physics.floor_seconds = 0.0
    t0 = time.perf_counter()
    for _ in range(steps):
        sim.step()
    total = time.perf_counter() - t0
    floor = sim.physics.floor_seconds
    return {
        "worlds": worlds,
        "robots": robots,
        "steps": steps,
        "step_ms": 1e3 * total / steps,
        "floor_ms": 1e3 * floor / steps,
        "ratio": total / floor if floor > 0 else None,
    }


def machine() -> dict[str, Any]:
    import os

    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "numpy": np.__version__,
    }


def run_world_benchmarks(steps: int = 100) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for worlds, robots, n in ((1, 20, steps * 5), (100, 20, steps), (1, 1000, max(steps // 5, 10))):
        out[f"world_step_{worlds}x{robots}"] = world_step(worlds, robots, steps=n)
    return out
