"""Time the ways of finding the pairs within range: a NumPy cell grid and a k-d tree.

    python benchmarks/neighbours_bench.py          # a table on stdout
    python benchmarks/neighbours_bench.py --json

Each figure is the whole build of :class:`swarmbt.world.neighbours.Neighbours` -- candidates, the
exact distance test, both directions of every pair sorted into rows, offsets and distances -- so
the columns are the same result reached two ways (the script checks that they are). The k-d tree
is ``find_neighbours(method="kdtree")``: ``scipy.spatial.cKDTree(points).query_pairs``, its pairs
then decided by the same exact test; a batch of worlds goes into one tree, each world lifted to its
own height in a third coordinate so that worlds never meet.

Layouts, radius 1 m (the paper's radio range):

* ``spread k``: robots uniform over a disc sized so that each hears about ``k`` others (the swarm
  once it has spread out: a beacon field, a line, walkers);
* ``start s``: the start cluster, a hexagonal lattice at ``s`` metres (0.09 m is the shipped
  spacing: everyone hears everyone up to about a hundred robots, some 450 others beyond);
* ``100 x 20``: a batch of 100 worlds of 20 robots, spread or at the start.

A second table times the reductions a node makes once it has what it heard: counting senders of a
role, ``follow_gradient``'s choice of target (least non-zero value, nearest, its bearing), the
nearest sender, the spring sum -- as plain NumPy expressions on (rows, n) matrices (the radio's
``to_dense`` view; what the built-in nodes computed before they read the pairs), and through
:mod:`swarmbt.neighbourhood` over the pairs, for every row of the batch.

Figures are the best of several repeats, in milliseconds of CPU time; ``—`` where the matrices
would not fit in memory (three (n, n) float64 arrays are 2.4 GB at 10,000 robots). Never run by the
tests.
"""

from __future__ import annotations

import argparse
import functools
import json
import time
from collections.abc import Callable

import numpy as np

from swarmbt import pmath, rng
from swarmbt.bt.context import Radio
from swarmbt.neighbourhood import Neighbourhood
from swarmbt.world.layout import hex_cluster
from swarmbt.world.neighbours import Neighbours, find_neighbours

RADIUS = 1.0
DENSE_MAX = 2000  # robots per world beyond which the (rows, n) matrices are not tried


def spread(worlds: int, n: int, hears: float, seed: int = 0) -> np.ndarray:
    """(worlds, n, 2) uniform over a disc in which each robot hears about ``hears`` others."""
    disc = RADIUS * np.sqrt(n / hears)  # n / disc² = hears / RADIUS²: the density that gives it
    robots = np.arange(worlds * n)
    stream = rng.stream_id("bench/neighbours")
    r = disc * np.sqrt(rng.uniform(seed, 0, stream, robots, 0))
    sin, cos = pmath.sincos(2.0 * np.pi * rng.uniform(seed, 0, stream, robots, 1))
    return np.stack([r * cos, r * sin], axis=1).reshape(worlds, n, 2)


def start(worlds: int, n: int, spacing: float) -> np.ndarray:
    """(worlds, n, 2) the start cluster (unrotated) in every world."""
    return np.broadcast_to(hex_cluster(n, spacing), (worlds, n, 2)).copy()


METHODS: dict[str, Callable[[np.ndarray, float], Neighbours]] = {
    "grid": lambda pos, r: find_neighbours(pos, r, method="grid"),
    "kdtree": lambda pos, r: find_neighbours(pos, r, method="kdtree"),
}


def _best(call: Callable[[], object], budget: float) -> float:
    """Best time of repeated calls, in ms of this process's CPU time (the machine is shared, and
    wall-clock time counts whatever else it runs): at least three calls, more within ``budget``
    seconds."""
    times: list[float] = []
    began = time.perf_counter()
    while len(times) < 3 or (time.perf_counter() - began < budget and len(times) < 50):
        t0 = time.process_time()
        call()
        times.append(time.process_time() - t0)
    return min(times) * 1e3


def _same(a: Neighbours, b: Neighbours) -> bool:
    return all(np.array_equal(getattr(a, k), getattr(b, k)) for k in ("indptr", "senders")) and all(
        np.array_equal(getattr(a, k).view(np.int64), getattr(b, k).view(np.int64)) for k in ("dx", "dy", "dist")
    )


def cases(quick: bool) -> list[tuple[str, np.ndarray]]:
    big = () if quick else (10000,)
    out = [(f"1 x {n}, spread {k}", spread(1, n, k)) for k in (5, 30) for n in (100, 1000, *big)]
    out += [(f"1 x {n}, spread 15", spread(1, n, 15)) for n in (20, 50, 100, 200, 300, 500, 1000, *big)]
    out += [(f"1 x {n}, start 0.09", start(1, n, 0.09)) for n in (20, 50, 100, 200, 300, 500, 1000, *big)]
    out += [(f"1 x {n}, start 0.3", start(1, n, 0.3)) for n in big]
    out += [
        (f"100 x 20, {what}", pos)
        for what, pos in (
            ("spread 5", spread(100, 20, 5)),
            ("spread 15", spread(100, 20, 15)),
            ("start 0.09", start(100, 20, 0.09)),
        )
    ]
    return out


def measure(quick: bool = False) -> list[dict[str, object]]:
    budget = 0.3 if quick else 1.5
    rows = []
    for name, pos in cases(quick):
        worlds, n, _ = pos.shape
        built = {m: f(pos, RADIUS) for m, f in METHODS.items()}
        reference = next(iter(built.values()))
        if not all(_same(reference, other) for other in built.values()):
            raise AssertionError(f"{name}: the methods disagree")
        row: dict[str, object] = {"case": name, "pairs_per_robot": len(reference) / (worlds * n)}
        for method, build in METHODS.items():
            row[method] = _best(functools.partial(build, pos, RADIUS), budget) if method in built else None
        rows.append(row)
    return rows


# -- the reductions a node makes, on (rows, n) matrices and on the pairs ---------------------------------


def _reductions(pos: np.ndarray) -> dict[str, tuple[Callable[[], object], Callable[[], object] | None]]:
    """Each reduction twice: as a NumPy expression on (rows, n) matrices (``None`` where the
    arrays would not fit), and through :mod:`swarmbt.neighbourhood`."""
    worlds, n, _ = pos.shape
    heading = 2.0 * np.pi * rng.uniform(1, 0, rng.stream_id("bench/heading"), np.arange(worlds * n))
    sin, cos = pmath.sincos(heading.reshape(worlds, n))
    messages: dict[str, np.ndarray] = {
        "gradient": (np.arange(worlds * n) % 5).astype(np.int32).reshape(worlds, n),
        "role": (np.arange(worlds * n) % 3).astype(np.int8).reshape(worlds, n),
    }
    links = find_neighbours(pos, RADIUS)
    whole = Neighbourhood(links, messages, cos.reshape(-1), sin.reshape(-1)).of()
    # the per-pair arrays as the radio would hold them; the reductions start afresh at every call
    # (a neighbourhood keeps a step's reductions, which would make every call after the first free)
    relative, bearing = (whole.rel_x, whole.rel_y), whole.bearing

    def fresh() -> Neighbourhood:
        return Neighbourhood(links, messages, relative=relative, bearing=bearing)

    a_rc, b = np.float64(1.0), np.float64(0.5)

    def sparse_count() -> object:
        return fresh().of().count_role(1)

    def sparse_least() -> object:
        heard = fresh().of()
        _, pair = heard.least_nonzero("gradient")
        return heard.pick(pair, heard.bearing)

    def sparse_nearest() -> object:
        return fresh().of().nearest()

    def sparse_spring() -> object:
        heard = fresh().of()
        links = heard.where(heard.range > 0)
        k = a_rc - b / links.range
        return links.sum(np.stack([k * links.rel_x, k * links.rel_y]))

    out: dict[str, tuple[Callable[[], object], Callable[[], object] | None]] = {
        "count_role": (sparse_count, None),
        "least_nonzero + bearing": (sparse_least, None),
        "nearest": (sparse_nearest, None),
        "spring sum (x and y)": (sparse_spring, None),
    }
    if n > DENSE_MAX:
        return out
    radio = Radio(Neighbourhood(links, messages, cos.reshape(-1), sin.reshape(-1)), np.repeat(np.arange(worlds), n))
    heard, ranges, bearings = (radio.to_dense(name) for name in ("heard", "range", "bearing"))
    rel_x, rel_y = radio.to_dense("rel_x"), radio.to_dense("rel_y")
    world_of = np.repeat(np.arange(worlds), n)

    def dense_count() -> object:  # hears_role / move_along_force: neighbours & sent == code
        return (heard & (messages["role"].take(world_of, axis=0) == 1)).sum(axis=1)

    def dense_least() -> object:  # follow_gradient's choice of target
        values = messages["gradient"].take(world_of, axis=0)
        vals = np.where(heard & (values > 0), values, np.int64(np.iinfo(np.int64).max))
        nearest = np.where(vals == vals.min(axis=1, keepdims=True), ranges, np.inf).argmin(axis=1)
        return bearings[np.arange(len(nearest)), nearest]

    def dense_nearest() -> object:
        return np.where(heard, ranges, np.inf).argmin(axis=1)

    def dense_spring() -> object:  # spring_force
        mask = heard & (ranges > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            k = a_rc - b / ranges
            return pmath.row_sums(np.where(mask, k * rel_x, 0.0)), pmath.row_sums(np.where(mask, k * rel_y, 0.0))

    return {
        "count_role": (sparse_count, dense_count),
        "least_nonzero + bearing": (sparse_least, dense_least),
        "nearest": (sparse_nearest, dense_nearest),
        "spring sum (x and y)": (sparse_spring, dense_spring),
    }


def measure_reductions(quick: bool = False) -> list[dict[str, object]]:
    budget = 0.3 if quick else 1.0
    layouts = [
        ("100 x 20, spread 5", spread(100, 20, 5)),
        ("1 x 300, spread 15", spread(1, 300, 15)),
        ("1 x 1000, spread 15", spread(1, 1000, 15)),
        ("1 x 1000, start 0.09", start(1, 1000, 0.09)),
    ]
    if not quick:
        layouts.append(("1 x 10000, spread 15", spread(1, 10000, 15)))
    rows: list[dict[str, object]] = []
    for name, pos in layouts:
        for what, (sparse, dense) in _reductions(pos).items():
            rows.append(
                {
                    "case": name,
                    "reduction": what,
                    "dense": None if dense is None else _best(dense, budget),
                    "pairs": _best(sparse, budget),
                }
            )
    return rows


def _cell(v: object) -> str:
    return "—" if v is None else f"{v:.3g}" if isinstance(v, float) else str(v)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--quick", action="store_true", help="smaller sizes, fewer repeats")
    args = parser.parse_args()
    rows = measure(args.quick)
    reductions = measure_reductions(args.quick)
    if args.json:
        print(json.dumps({"build": rows, "reductions": reductions}, indent=1))
        return
    _table(
        ["case", "pairs/robot", "grid ms", "kdtree ms"],
        [[r["case"], f"{r['pairs_per_robot']:.1f}", *(_cell(r[m]) for m in METHODS)] for r in rows],
    )
    print()
    _table(
        ["case", "reduction", "matrices ms", "pairs ms"],
        [[r["case"], r["reduction"], _cell(r["dense"]), _cell(r["pairs"])] for r in reductions],
    )


def _table(head: list[str], rows: list[list[object]]) -> None:
    print("| " + " | ".join(head) + " |")
    print("|" + "|".join("---" for _ in head) + "|")
    for cells in rows:
        print("| " + " | ".join(str(c) for c in cells) + " |")


if __name__ == "__main__":
    main()
