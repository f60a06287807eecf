"""Time swarmbt.pmath against NumPy's own (CPU-dependent) functions, at the sizes the world uses.

    python benchmarks/portable_math.py         # a table on stdout
    python benchmarks/portable_math.py --json

Sizes: 20 values (one world's robots, or one robot's neighbours), 2000 (100 worlds × 20 robots)
and 40000 (100 worlds × 20 × 20 pairs: the radio's bearings). Each figure is the best of five
repeats of the median call, in microseconds. What this costs a whole step is in
``swarmbt bench``'s world-step figures; this shows where it comes from. Never run by the tests.
"""

from __future__ import annotations

import argparse
import json
import timeit
from collections.abc import Callable

import numpy as np

from swarmbt import pmath, rng

SIZES = (20, 2000, 40000)


def _inputs(n: int, draw: int, scale: float) -> np.ndarray:
    return (rng.uniform(7, 0, rng.stream_id("bench/pmath"), np.arange(n), draw) - 0.5) * scale


def _time(call: Callable[[], object], n: int) -> float:
    number = max(10, 200_000 // max(n, 1) // 10)
    return min(timeit.repeat(call, number=number, repeat=5)) / number * 1e6


def _cases(n: int) -> dict[str, Callable[[], object]]:
    x, y = _inputs(n, 0, 8.0), _inputs(n, 1, 8.0)
    u = _inputs(n, 2, 1.0) + 0.5
    return {
        "numpy sin + cos": lambda: (np.sin(x), np.cos(x)),
        "pmath.sincos": lambda: pmath.sincos(x),
        "numpy arctan2": lambda: np.arctan2(y, x),
        "pmath.atan2": lambda: pmath.atan2(y, x),
        "numpy log": lambda: np.log(u),
        "pmath.log": lambda: pmath.log(u),
        "numpy hypot": lambda: np.hypot(x, y),
        "pmath.hypot": lambda: pmath.hypot(x, y),
    }


def measure() -> dict[str, dict[str, float]]:
    return {str(n): {name: _time(call, n) for name, call in _cases(n).items()} for n in SIZES}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    res = measure()
    if args.json:
        print(json.dumps(res, indent=1))
        return
    names = list(next(iter(res.values())))
    print(f"{'µs per call':<18}" + "".join(f"{n:>12}" for n in res))
    for name in names:
        print(f"{name:<18}" + "".join(f"{res[n][name]:>12.1f}" for n in res))


if __name__ == "__main__":
    main()
