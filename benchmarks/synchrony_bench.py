"""What the contact-latency bookkeeping (:mod:`swarmbt.world.synchrony`) costs a step.

    python benchmarks/synchrony_bench.py

Times, in one process and side by side, on the same links (robots uniform over a disc sized so
that each hears about ``k`` others, radius 1.5 m, 10 % of messages lost):

* ``idle``: :meth:`ContactTracker.observe` with no occurrence open (every step before a switch);
* ``in progress``: an occurrence open with half the robots switched and the rest waiting, so every
  step runs the search (:func:`reached_from`);
* ``done``: everyone reached, so the step is only the test for robots still waiting;
* ``links``: finding the pairs in range (:func:`find_neighbours`), the part of every step the search
  is to be compared with.

Figures are the best of several repeats, in milliseconds. Never run by the tests; the machine must
be idle for them to mean anything as absolute figures, but the columns compare with each other.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from swarmbt.world.neighbours import Neighbours, find_neighbours
from swarmbt.world.synchrony import ContactTracker, reached_from

RADIUS = 1.5


def best_ms(fn: Callable[[], object], repeats: int = 7) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return 1000 * min(times)


def layout(worlds: int, n: int, hears: float, rng: np.random.Generator) -> np.ndarray:
    """``worlds`` × ``n`` robots uniform over a disc in which each hears about ``hears`` others."""
    radius = RADIUS * np.sqrt(n / hears)
    r = radius * np.sqrt(rng.uniform(size=(worlds, n)))
    a = rng.uniform(0, 2 * np.pi, size=(worlds, n))
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=2)


def tracker(worlds: int, n: int, switched: int) -> ContactTracker:
    """One occurrence open in every world, its first ``switched`` robots switched at step 1."""
    t = ContactTracker(worlds, n)
    for w in range(worlds):
        t.opened(w, 0, 0, 1)
        for r in range(switched):
            t.joined(w, 0, r, 1)
    return t


def row(label: str, worlds: int, n: int, hears: float, rng: np.random.Generator) -> None:
    pos = layout(worlds, n, hears, rng)
    links: Neighbours = find_neighbours(pos, RADIUS)
    links = links.where(rng.uniform(size=len(links)) >= 0.1)
    phase = np.zeros(worlds * n, dtype=np.int16)
    phase.reshape(worlds, n)[:, : n // 2] = 1
    alive = np.ones(worlds * n, dtype=bool)
    stepped = np.ones(worlds, dtype=bool)

    def observe(t: ContactTracker) -> None:
        t.contact_at[:] = -1  # every run searches afresh
        t.observe(2, lambda: links, phase, alive, stepped)

    idle = ContactTracker(worlds, n)
    busy = tracker(worlds, n, n // 2)
    done = tracker(worlds, n, n // 2)
    done.contact_at[:] = 2
    src = np.zeros(worlds * n, dtype=bool)
    src.reshape(worlds, n)[:, : n // 2] = True
    figures = [
        best_ms(lambda: idle.observe(2, lambda: links, phase, alive, stepped)),
        best_ms(lambda: observe(busy)),
        best_ms(lambda: done.observe(2, lambda: links, phase, alive, stepped)),
        best_ms(lambda: reached_from(links, src)),
        best_ms(lambda: find_neighbours(pos, RADIUS), repeats=3),
    ]
    cells = " ".join(f"{f:>12.3f}" for f in figures)
    print(f"{label:<22} {len(links):>9} {cells}")


def main() -> None:
    rng = np.random.default_rng(0)
    heads = ("idle", "in progress", "done", "search only", "links")
    print(f"{'layout':<22} {'links':>9} " + " ".join(f"{h:>12}" for h in heads) + "   (ms)")
    row("1 x 1000, hears 10", 1, 1000, 10, rng)
    row("1 x 1000, hears 30", 1, 1000, 30, rng)
    row("256 x 20, hears 10", 256, 20, 10, rng)


if __name__ == "__main__":
    main()
