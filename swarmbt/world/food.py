"""The food sources of a batch of worlds: where each one is, whether it is there, how many units it
has left, and where every unit taken from it went (world bookkeeping, never read by a robot).

A robot senses only ``at_food`` (it touches a source that is there) and holds at most one unit
(``carrying``). Everything else lives here, outside the blackboard, so the state digests of
scenarios with one endless source are what they were before sources could run out:

* a source **is there** from its ``appears`` step on, for as long as it has units left (an
  endless source always has);
* a robot that picks up during the decide stage (its ``carrying`` turned true) takes a unit from
  the source it touches; touching several, from the one listed first;
* **contention**: when more robots of one world reach for a finite source in one step than it has
  units left, the robots with the lowest indices within the world get them, and the others find
  their hands empty at the end of the decide stage (``carrying`` is set back to false). The rule
  depends only on robot indices, never on the order the trees ticked, so both executors and every
  batch give the same result;
* a unit remembers its source until it is dropped at the nest, where it counts as returned from
  that source.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from swarmbt.scenario.model import Scenario



def plain_food(scenario: Scenario) -> bool:
    """Whether the scenario has today's food: one endless source there from the start. Such a
    scenario runs none of the bookkeeping below (its only source never runs out)."""
    sources = scenario.world.sources
    return len(sources) == 1 and not sources[0].finite and sources[0].appears == 0


class FoodSources:
    """Every source of every world of a batch (``worlds`` worlds of ``n`` robots)."""

    def __init__(self, scenario: Scenario, positions: NDArray[np.float64], n: int) -> None:
        """``positions`` is (worlds, sources, 2): each source's centre in each world."""
        specs = scenario.world.sources
        self.positions = positions
        self.worlds = positions.shape[0]
        self.n = n
        self.count = len(specs)
        self.reach = np.array([f.radius + scenario.swarm.body_radius for f in specs])
        self.appears = np.array([f.appears for f in specs], dtype=np.int64)
        self.finite = np.array([f.finite for f in specs], dtype=bool)
        units = np.array([f.units if f.units is not None else 0 for f in specs], dtype=np.int64)
        self.units_left = np.tile(units, (self.worlds, 1))
        """(worlds, sources): units each finite source has left (0 for an endless one)."""
        self.found = np.full((self.worlds, self.count), -1, dtype=np.int64)
        """(worlds, sources): the first step a robot touched the source while it was there (-1: never)."""
        self.returned = np.zeros((self.worlds, self.count), dtype=np.int64)
        """(worlds, sources): units from the source dropped at the nest."""
        self.carried_from = np.full(self.worlds * n, -1, dtype=np.int64)
        """Per robot row: the source of the unit it holds (-1: none)."""
        self.touch: NDArray[np.bool_] = np.zeros((self.worlds, n, self.count), dtype=bool)
        """(worlds, n, sources): who touched which source (that was there) at this step's sense stage."""

    def present(self, step: int, worlds: NDArray[np.intp] | None = None) -> NDArray[np.bool_]:
        """(worlds, sources): which sources are there at ``step`` (of ``worlds``, default every world)."""
        left = self.units_left if worlds is None else self.units_left[worlds]
        return (self.appears[None, :] <= step) & (~self.finite[None, :] | (left > 0))

    def touching(self, pos: NDArray[np.float64], step: int, worlds: NDArray[np.intp]) -> NDArray[np.bool_]:
        """(len(worlds), n, sources): robots at ``pos`` (of ``worlds``) touching a source that is there.

        The distance test is the one the senses use for a single source, term for term.
        """
        centre = self.positions[worlds]
        fx = pos[:, :, None, 0] - centre[:, None, :, 0]
        fy = pos[:, :, None, 1] - centre[:, None, :, 1]
        near = np.sqrt(fx * fx + fy * fy) <= self.reach[None, None, :]
        return near & self.present(step, worlds)[:, None, :]

    def observe(self, step: int, touch: NDArray[np.bool_], active: NDArray[np.bool_]) -> None:
        """Keep this step's full-batch ``touch`` (after faults) and note first finds of active worlds."""
        self.touch = touch
        seen = touch.any(axis=1) & active[:, None] & (self.found < 0)
        self.found[seen] = step

    def settle(
        self, carrying: NDArray[np.bool_], before: NDArray[np.bool_], delivered: NDArray[np.int32],
        delivered_before: NDArray[np.int32],
    ) -> None:
        """After the decide stage: hand out units to the robots that picked up (the contention rule
        above), take back the ones there were none left for, and count units dropped at the nest."""
        dropped = delivered != delivered_before
        rows = np.flatnonzero(dropped)
        if len(rows):
            src = self.carried_from[rows]
            known = src >= 0
            np.add.at(self.returned, (rows[known] // self.n, src[known]),
                      (delivered[rows[known]] - delivered_before[rows[known]]).astype(np.int64))
            self.carried_from[rows] = -1
        self.carried_from[before & ~carrying] = -1
        # a robot that dropped a unit and took another in one tick holds a new unit
        picked = np.flatnonzero(carrying & (~before | dropped))
        if len(picked) == 0:
            return
        w, i = np.divmod(picked, self.n)
        touch = self.touch[w, i]  # (picked, sources)
        src = np.where(touch.any(axis=1), np.argmax(touch, axis=1), -1)
        finite = np.flatnonzero((src >= 0) & self.finite[np.maximum(src, 0)])
        if len(finite):
            # picked rows are in increasing order, so within one (world, source) the lowest robot
            # index comes first, and a stable sort by (world, source) keeps that order
            group = w[finite] * self.count + src[finite]
            order = finite[np.argsort(group, kind="stable")]
            g = w[order] * self.count + src[order]
            starts = np.flatnonzero(np.r_[True, g[1:] != g[:-1]])
            rank = np.arange(len(g)) - np.repeat(starts, np.diff(np.r_[starts, len(g)]))
            granted = rank < self.units_left[w[order], src[order]]
            np.subtract.at(self.units_left, (w[order][granted], src[order][granted]), 1)
            denied = order[~granted]
            carrying[picked[denied]] = False
            src[denied] = -1
        self.carried_from[picked] = src

    def gone(self) -> NDArray[np.bool_]:
        """Per world: every finite source is empty and no unit taken from one is still carried."""
        empty = np.all(~self.finite[None, :] | (self.units_left == 0), axis=1)
        held = self.carried_from.reshape(self.worlds, self.n)
        carried = (held >= 0) & self.finite[np.maximum(held, 0)]
        return empty & ~carried.any(axis=1)

    def results(self, w: int) -> list[dict[str, int | None]]:
        """World ``w``'s ``food`` entries of ``run --json``: one per source, in the scenario's order."""
        return [
            {
                "source": s,
                "found": int(self.found[w, s]) if self.found[w, s] >= 0 else None,
                "returned": int(self.returned[w, s]),
                "units_left": int(self.units_left[w, s]) if self.finite[s] else None,
            }
            for s in range(self.count)
        ]
