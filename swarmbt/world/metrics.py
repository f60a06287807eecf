"""Per-world measurements from the global view: when food was found, how much came home, and when
each robot switched phase. Nothing recorded here is ever fed back to a robot."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmbt.world.neighbours import Neighbours
from swarmbt.world.synchrony import ContactFigures, ContactTracker


@dataclass
class PhaseStats:
    """When robots entered one phase: the first and last robot's step, and how many robots did."""

    first: int | None
    last: int | None
    robots: int

    @property
    def spread(self) -> int | None:
        return None if self.first is None or self.last is None else self.last - self.first

    def to_json(self) -> dict[str, Any]:
        return {"first": self.first, "last": self.last, "spread": self.spread, "robots": self.robots}


@dataclass
class SwitchStats:
    """One colony-level switch of one world, ``from`` → ``to``: when the first and the last robot
    took it, how many robots did (each counted once), how many were still in ``from`` at the end of
    the run (left behind), and into how many parts the radio network fell at the step the first
    robot switched (1: everyone could hear everyone through relays; more: the colony was split,
    and a signal could not have reached every robot).

    ``occurrence`` numbers the occurrences of one ``from`` → ``to`` pair from 0. An occurrence is a
    maximal run of ``from`` → ``to`` switches in which no robot switched back ``to`` → ``from``: the
    first ``from`` → ``to`` switch of the run opens it, every later one joins it (robots that follow
    a few steps late belong to the same colony switch), and it ends when a robot switches back. The
    next ``from`` → ``to`` switch after that opens occurrence 1, and so on. ``first``, ``last``,
    ``robots`` and ``components`` are the occurrence's own; ``left_behind`` is, for every
    occurrence alike, the robots in ``from`` at the end of the run."""

    source: str
    target: str
    first: int
    last: int
    robots: int
    left_behind: int
    components: int
    occurrence: int = 0
    contact: ContactFigures | None = None
    """How long the radio took to carry the switch (``contact_latency``, ``never_contacted``:
    :mod:`swarmbt.world.synchrony`)."""

    @property
    def spread(self) -> int:
        return self.last - self.first

    def to_json(self) -> dict[str, Any]:
        return {"from": self.source, "to": self.target, "first": self.first, "last": self.last,
                "spread": self.spread, "robots": self.robots, "left_behind": self.left_behind,
                "components": self.components, "occurrence": self.occurrence,
                **(self.contact.to_json() if self.contact is not None else {})}


class Metrics:
    """Accumulates measurements for every world of a batch, step by step."""

    def __init__(self, worlds: int, n: int, phases: tuple[str, ...], initial: int) -> None:
        self.n = n
        self.phases = phases
        self.time_found = np.full(worlds, -1, dtype=np.int64)
        self.found_phase = np.full(worlds, -1, dtype=np.int64)
        p = len(phases)
        self.first = np.full((worlds, p), -1, dtype=np.int64)
        self.last = np.full((worlds, p), -1, dtype=np.int64)
        self.entered = np.zeros((worlds, p, n), dtype=bool)
        self.first[:, initial] = 0
        self.last[:, initial] = 0
        self.entered[:, initial, :] = True
        # every (from, to) switch: first and last step a robot took it, and which robots did
        self.switch_first = np.full((worlds, p, p), -1, dtype=np.int64)
        self.switch_last = np.full((worlds, p, p), -1, dtype=np.int64)
        self.switched = np.zeros((worlds, p, p, n), dtype=bool)
        self.switch_components = np.zeros((worlds, p, p), dtype=np.int64)
        # every occurrence of a switch (SwitchStats.occurrence): per world, [from, to, first, last,
        # robots taking it, components] of each, and the one of each (from, to) pair still open
        self.occurrences: list[list[list[Any]]] = [[] for _ in range(worlds)]
        self._open: list[dict[tuple[int, int], int]] = [{} for _ in range(worlds)]
        self.changes = np.zeros((worlds, n), dtype=np.int64)
        """Phase switches each robot made."""
        self.contacts = ContactTracker(worlds, n)
        """Each occurrence's contact latency (:mod:`swarmbt.world.synchrony`); the simulation
        calls its ``observe`` every step."""

    def observe_food(
        self, step: int, at_food: NDArray[np.bool_], phase: NDArray[np.int16], active: NDArray[np.bool_]
    ) -> None:
        """Record the first step any robot of a world touches the food, and that robot's phase."""
        touching = at_food.reshape(-1, self.n)
        new = active & (self.time_found < 0) & touching.any(axis=1)
        for w in np.flatnonzero(new):
            self.time_found[w] = step
            first_robot = int(np.flatnonzero(touching[w])[0])
            self.found_phase[w] = int(phase[w * self.n + first_robot])

    def observe_switch(
        self,
        step: int,
        rows: NDArray[np.intp],
        old_phase: NDArray[np.int16],
        new_phase: NDArray[np.int16],
        heard: Neighbours,
    ) -> None:
        """Record robots ``rows`` leaving phases ``old_phase`` for ``new_phase`` at ``step``;
        ``heard`` is who heard whom this step (the radio's links), for the network's parts."""
        worlds, robots = np.divmod(rows, self.n)
        for w, r, o, p in zip(worlds.tolist(), robots.tolist(), old_phase.tolist(), new_phase.tolist(), strict=True):
            if self.first[w, p] < 0:
                self.first[w, p] = step
            self.last[w, p] = step
            self.entered[w, p, r] = True
            if self.switch_first[w, o, p] < 0:
                self.switch_first[w, o, p] = step
                self.switch_components[w, o, p] = radio_components(_world_links(heard, w, self.n))
            self.switch_last[w, o, p] = step
            self.switched[w, o, p, r] = True
            self.changes[w, r] += 1
            self._occurrence(w, r, o, p, step, heard)

    def _occurrence(self, w: int, r: int, o: int, p: int, step: int, heard: Neighbours) -> None:
        """Robot ``r`` of world ``w`` switched ``o`` → ``p``: join the pair's open occurrence or
        open a new one, and close the reverse pair's."""
        open_ = self._open[w]
        closed = open_.pop((p, o), None)
        if closed is not None:
            self.contacts.closed(w, closed)
        k = open_.get((o, p))
        if k is None:
            comps = (int(self.switch_components[w, o, p]) if self.switch_last[w, o, p] == step
                     and self.switch_first[w, o, p] == step else radio_components(_world_links(heard, w, self.n)))
            self.occurrences[w].append([o, p, step, step, {r}, comps])
            open_[(o, p)] = len(self.occurrences[w]) - 1
            self.contacts.opened(w, open_[(o, p)], o, step)
        else:
            occ = self.occurrences[w][k]
            occ[3] = step
            occ[4].add(r)
        self.contacts.joined(w, open_[(o, p)], r, step)

    def switch_stats(self, w: int, final_phase: NDArray[np.int16]) -> list[SwitchStats]:
        """World ``w``'s colony switches that happened, one per occurrence (:class:`SwitchStats`),
        in the order they first happened;
        ``final_phase`` is its robots' phases at the end of the run."""
        occs = self.occurrences[w]
        seen: dict[tuple[int, int], int] = {}
        index = []
        for o, p, *_ in occs:
            index.append(seen.get((o, p), 0))
            seen[(o, p)] = index[-1] + 1
        order = sorted(range(len(occs)), key=lambda k: (occs[k][2], occs[k][0], occs[k][1], index[k]))
        return [
            SwitchStats(
                self.phases[occs[k][0]], self.phases[occs[k][1]], int(occs[k][2]), int(occs[k][3]),
                len(occs[k][4]), int(np.count_nonzero(final_phase == occs[k][0])), int(occs[k][5]),
                index[k], self.contacts.figures(w, k),
            )
            for k in order
        ]

    def phase_changes(self, w: int) -> dict[str, Any]:
        """How many times world ``w``'s robots switched phase: the most any robot did, and the mean
        over its robots."""
        changes = self.changes[w]
        return {"max": int(changes.max()) if len(changes) else 0,
                "mean": float(changes.mean()) if len(changes) else 0.0}

    def phase_stats(self, w: int) -> dict[str, PhaseStats]:
        out = {}
        for p, name in enumerate(self.phases):
            first = int(self.first[w, p])
            last = int(self.last[w, p])
            out[name] = PhaseStats(
                first if first >= 0 else None, last if last >= 0 else None, int(self.entered[w, p].sum())
            )
        return out


def _world_links(heard: Neighbours, w: int, n: int) -> Any:
    """World ``w``'s links in ``heard``, as an n × n SciPy sparse matrix."""
    from scipy.sparse import csr_matrix

    lo, hi = heard.indptr[w * n], heard.indptr[(w + 1) * n]
    indptr = heard.indptr[w * n : (w + 1) * n + 1] - lo
    ones = np.ones(int(hi - lo), dtype=np.bool_)
    return csr_matrix((ones, heard.senders[lo:hi] - w * n, indptr), shape=(n, n))


def radio_components(heard: NDArray[np.bool_] | Any) -> int:
    """Parts of one world's radio network: robots joined when either heard the other (n × n,
    dense or a SciPy sparse matrix).

    Called only when a colony switch first happens, so SciPy's graph module is imported then, not
    with the simulation (it would add a third of a second to every command's start).
    """
    if heard.shape[0] == 0:
        return 0
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    graph = heard if hasattr(heard, "tocsr") else csr_matrix(heard)
    count, _ = connected_components(graph, directed=True, connection="weak")
    return int(count)
