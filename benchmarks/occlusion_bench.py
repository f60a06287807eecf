"""Time the ways of finding which radio links a wall blocks: the grid index, a k-d tree, the plain
all-pairs test, and pymunk's own segment queries.

    python benchmarks/occlusion_bench.py          # a table on stdout
    python benchmarks/occlusion_bench.py --json

The layout is ``swarmbt bench``'s ``occlusion_ratio_1x1000``: one world of the shipped gradient
scenario at 1,000 robots (the 1.5 m range), a few steps in, among 100 walls 1 m long
(:func:`swarmbt.bench.walls`), the robots scattered among them; the links are every
ordered pair in range. Each figure answers "which of these links are blocked":

* ``grid`` -- :class:`swarmbt.world.occlusion.Occlusion` (what the simulation runs);
* ``k-d tree`` -- ``scipy.spatial.cKDTree`` over points along the walls (a point every quarter
  metre), queried with each link's midpoint for the points within half the link's greatest length
  plus a piece and the wall's half-thickness; the candidates then go through the same exact test;
* ``all pairs`` -- :func:`swarmbt.world.occlusion.blocked_plain`, every link against every wall;
* ``pymunk`` -- one static ``pymunk.Space`` holding the walls as ``Segment`` shapes of the walls'
  radius, one ``space.segment_query_first`` per link (a Python call each).

The first three give the same bits (checked); pymunk's answer is its own (its contact rule at
touching ends differs), and the count of links it blocks is printed beside the others. Figures are
the best of several repeats, in milliseconds of CPU time. Never run by the tests.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pymunk
from scipy.spatial import cKDTree

from swarmbt import bench
from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import Simulation
from swarmbt.world.neighbours import Neighbours, find_neighbours
from swarmbt.world.occlusion import Occluders, Occlusion, _ends, _hits_capsules, blocked_plain

PIECE = 0.25  # metres of wall per k-d tree point


def layout(robots: int, segments: int) -> tuple[Neighbours, np.ndarray, np.ndarray, Occlusion, float]:
    """The bench's world a few steps in: its links in range, positions, occlusion and range."""
    folder = bench.scenarios_dir()
    comm_range = load_scenario(folder / "gradient.yaml", []).model.swarm.comm_range
    walls = bench.walls(robots, 0.3 * comm_range, segments)
    reach = bench.walls_reach(robots, 0.3 * comm_range)
    placed = [f"world.obstacles={json.dumps(walls)}",  # as bench.occlusion_step places them
              f"swarm.start={json.dumps({'scatter': {'at': [0.0, 0.0], 'radius': reach}})}",
              f"world.food={json.dumps({'distance': 1.2 * reach, 'bearing': 0.0})}"]
    loaded = load_scenario(folder / "gradient.yaml", [*bench.scaled(robots, comm_range), "swarm.occlusion=true",
                                                      *placed])
    sim = Simulation(loaded.model, loaded.trees, [0], steps=10**9)
    for _ in range(5):
        sim.step()
    assert sim.occlusion is not None
    links = find_neighbours(sim.pos, comm_range, method="grid")
    x, y = sim.pos[0, :, 0].copy(), sim.pos[0, :, 1].copy()
    return links, x, y, sim.occlusion, comm_range


def kd_tree(occ: Occluders, comm_range: float) -> Callable[[Neighbours, np.ndarray, np.ndarray], np.ndarray]:
    """The k-d tree version: a tree of points along the walls, built once; a query per step."""
    length = np.hypot(occ.bx - occ.ax, occ.by - occ.ay)
    pieces = np.maximum(1, np.ceil(length / PIECE)).astype(np.intp)
    wall = np.repeat(np.arange(occ.capsules), pieces)
    t = (np.arange(len(wall)) - np.repeat(np.cumsum(pieces) - pieces, pieces) + 0.5) / pieces.take(wall)
    points = np.stack([occ.ax.take(wall) + t * (occ.bx - occ.ax).take(wall),
                       occ.ay.take(wall) + t * (occ.by - occ.ay).take(wall)], axis=1)
    tree = cKDTree(points)
    reach = comm_range / 2 + PIECE / 2 + float(occ.half.max()) + 1e-6 * (1 + occ.extent())

    def blocked(links: Neighbours, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        px, py, qx, qy = _ends(links, x, y)
        found = tree.query_ball_point(np.stack([(px + qx) / 2, (py + qy) / 2], axis=1), reach)
        counts = np.fromiter((len(f) for f in found), dtype=np.intp, count=len(found))
        link = np.repeat(np.arange(len(links)), counts)
        item = wall.take(np.concatenate([np.asarray(f, dtype=np.intp) for f in found if f] or [np.zeros(0, np.intp)]))
        pair = np.unique(link.astype(np.int64) * occ.capsules + item)
        link, item = np.divmod(pair, occ.capsules)
        hit = _hits_capsules(px.take(link), py.take(link), qx.take(link), qy.take(link), occ.ax.take(item),
                             occ.ay.take(item), occ.bx.take(item), occ.by.take(item), occ.half.take(item))
        out = np.zeros(len(links), dtype=np.bool_)
        out[link[hit]] = True
        return out

    return blocked


def pymunk_queries(occ: Occluders) -> Callable[[Neighbours, np.ndarray, np.ndarray], np.ndarray]:
    """One static space of the walls; ``segment_query_first`` per link."""
    space = pymunk.Space()
    for k in range(occ.capsules):
        space.add(pymunk.Segment(space.static_body, (float(occ.ax[k]), float(occ.ay[k])),
                                 (float(occ.bx[k]), float(occ.by[k])), float(occ.half[k])))
    everything = pymunk.ShapeFilter()

    def blocked(links: Neighbours, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        px, py, qx, qy = (v.tolist() for v in _ends(links, x, y))
        query = space.segment_query_first
        return np.fromiter((query((a, b), (c, d), 0.0, everything) is not None
                            for a, b, c, d in zip(px, py, qx, qy, strict=True)), dtype=np.bool_, count=len(px))

    return blocked


def best_ms(f: Callable[[], Any], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.process_time()
        f()
        times.append(time.process_time() - t0)
    return 1e3 * min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--robots", type=int, default=1000)
    parser.add_argument("--segments", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=10)
    args = parser.parse_args()
    links, x, y, occlusion, comm_range = layout(args.robots, args.segments)
    occ = occlusion.occ
    ways: dict[str, Callable[[Neighbours, np.ndarray, np.ndarray], np.ndarray]] = {
        "grid": occlusion.blocked,
        "k-d tree": kd_tree(occ, comm_range),
        "all pairs": lambda links, x, y: blocked_plain(links, x, y, occ),
        "pymunk": pymunk_queries(occ),
    }
    answers = {name: way(links, x, y) for name, way in ways.items()}
    for name in ("k-d tree", "all pairs"):
        if not np.array_equal(answers[name], answers["grid"]):
            raise SystemExit(f"{name} disagrees with the grid")
    slow = {"all pairs": max(1, args.repeats // 5), "pymunk": max(1, args.repeats // 5)}
    figures = {name: {"ms": best_ms(lambda way=way: way(links, x, y), slow.get(name, args.repeats)),
                      "blocked": int(answers[name].sum())} for name, way in ways.items()}
    doc = {"robots": args.robots, "segments": args.segments, "links": len(links), "figures": figures}
    if args.json:
        print(json.dumps(doc, indent=2))
        return
    print(f"{args.robots} robots, {args.segments} walls, {len(links):,} links in range")
    grid = figures["grid"]["ms"]
    for name, f in figures.items():
        print(f"{name:>10}  {f['ms']:9.2f} ms  {f['ms'] / grid:7.1f} × grid   {f['blocked']:,} blocked")


if __name__ == "__main__":
    main()
