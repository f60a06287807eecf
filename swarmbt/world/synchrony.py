"""How long the radio took to carry each colony switch: ``contact_latency`` and ``never_contacted``.

A metric of the global view (docs/synchrony.md): nothing here is read by a robot, and it changes no
trajectory. It measures the mechanism a switch spreads by, where the ``spread`` (first to last robot
switching) only measures its outcome.

**Definition.** Take one occurrence of a colony switch ``from`` → ``to``
(:class:`swarmbt.world.metrics.SwitchStats`; the entries of ``switches[]``), opened at step
``first``. At each step ``t`` the *radio graph* is the step's links as heard: directed sender →
receiver, after range, occlusion, message loss and faults (a silent or dead robot has no link).
Robot ``i`` *has contact* at ``t`` when that graph holds a path, over any number of hops, from a
robot that took the switch in this occurrence at a step **before** ``t`` to ``i``. Before, not at:
the messages heard at step ``t`` were composed at the end of step ``t - 1``, so a robot that
switches at ``t`` (the switch stage comes after the hear stage) cannot yet have told anyone; with
"at or before" a robot switching alone would count as its own neighbours' contact. ``c_i`` is the
first step at which ``i`` had contact while it was still in ``from`` and had not taken the switch
(up to and including the step ``s_i`` it switched). Then

* a robot that took the switch with contact has latency ``s_i - c_i`` (0: it switched at its first
  contact);
* a robot that took it at ``first`` (the first switchers: no robot had switched before them, so no
  contact was possible) has latency 0;
* a robot that took it later without ever having had contact switched on its own evidence, and one
  still in ``from`` at the occurrence's last step (its end: a robot switching back ``to`` →
  ``from``, or the end of the run) that never had contact was left where no path reached it: both
  are counted in ``never_contacted``, not in the latencies.

``contact_latency`` is ``{median, p95, max}`` of the latencies (:func:`summary`: median as
:func:`swarmbt.experiments.stats.median`, p95 the nearest rank). Dead robots (``faults``) are left
out: a robot dead at a step is not waiting for contact at it, so one that died waiting counts in
neither figure; one that switched and then died keeps its latency.

**Cost.** The reachability of a step is one breadth-first search over the batch's links from a
virtual source joined to every switched robot (:func:`reached_from`, SciPy's
``breadth_first_order``), over the links of the worlds that need it only. A world needs it only
while an occurrence is in progress: some robot switched and some other, alive and in ``from``, has
had no contact yet; a run without a switch costs one test a step. :func:`reached_reference` is the
same reachability in plain Python, for the tests.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmbt.world.neighbours import Neighbours

Links = Callable[[], Neighbours]
"""A call giving the step's heard links, asked only on a step that needs them."""


@dataclass(frozen=True)
class ContactFigures:
    """One occurrence's figures: the latencies of the robots that switched with contact or first,
    and how many robots never had a path from a switched one."""

    latencies: tuple[int, ...]
    never_contacted: int

    def to_json(self) -> dict[str, Any]:
        return {"contact_latency": summary(self.latencies), "never_contacted": self.never_contacted}


def summary(values: Iterable[int]) -> dict[str, Any]:
    """``{median, p95, max}`` of ``values`` (``None`` each for none): the median and nearest-rank
    percentile of :mod:`swarmbt.experiments.stats`, computed here so that a run does not import
    the experiments package (a test checks they agree)."""
    ordered = sorted(values)
    if not ordered:
        return {"median": None, "p95": None, "max": None}
    mid = len(ordered) // 2
    middle = float(ordered[mid]) if len(ordered) % 2 else (ordered[mid - 1] + ordered[mid]) / 2
    rank = max(1, math.ceil(95 * len(ordered) / 100))
    return {"median": middle, "p95": ordered[min(rank, len(ordered)) - 1], "max": ordered[-1]}


def figures_of(first: int, switched_at: NDArray[np.int64], contact_at: NDArray[np.int64],
               waiting: NDArray[np.bool_]) -> ContactFigures:
    """The figures of one occurrence of one world opened at ``first``: per robot, the step it took
    the switch (-1: did not), its first contact (-1: none) and whether it was still waiting, in
    ``from`` without contact, at the occurrence's last step."""
    latencies: list[int] = []
    never = int(np.count_nonzero(waiting & (switched_at < 0)))
    for r in np.flatnonzero(switched_at >= 0).tolist():
        s, c = int(switched_at[r]), int(contact_at[r])
        if c >= 0:
            latencies.append(s - c)
        elif s == first:
            latencies.append(0)
        else:
            never += 1
    return ContactFigures(tuple(latencies), never)


def reached_from(links: Neighbours, sources: NDArray[np.bool_], worlds: NDArray[np.bool_] | None = None
                 ) -> NDArray[np.bool_]:
    """(rows,): the robots a path of heard links (sender → receiver) reaches from any robot flagged
    in ``sources`` (rows,), sources included. Only the links of the flagged ``worlds`` (default:
    all) are searched; rows of other worlds come back False."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import breadth_first_order

    rows = links.rows
    out = np.zeros(rows, dtype=np.bool_)
    senders, receivers = links.senders, links.receivers
    if worlds is not None and not worlds.all():
        sources = sources & np.repeat(worlds, links.n)
        keep = np.repeat(worlds, np.diff(links.indptr[:: links.n]))
        senders, receivers = senders[keep], receivers[keep]
    start = np.flatnonzero(sources)
    if not len(start):
        return out
    virtual = rows  # one node joined to every source: one search finds the union of theirs
    tails = np.concatenate([senders, np.full(len(start), virtual, dtype=senders.dtype)])
    heads = np.concatenate([receivers, start.astype(receivers.dtype)])
    graph = csr_matrix((np.ones(len(tails), dtype=np.int8), (tails, heads)), shape=(rows + 1, rows + 1))
    order = breadth_first_order(graph, virtual, directed=True, return_predecessors=False)
    out[order[order < rows]] = True
    return out


def reached_reference(links: Neighbours, sources: Iterable[int]) -> set[int]:
    """:func:`reached_from` in plain Python (a queue and a set), for the tests: the rows reached."""
    out_edges: dict[int, list[int]] = {}
    for s, r in zip(links.senders.tolist(), links.receivers.tolist(), strict=True):
        out_edges.setdefault(s, []).append(r)
    seen = set(sources)
    queue = deque(seen)
    while queue:
        for r in out_edges.get(queue.popleft(), ()):
            if r not in seen:
                seen.add(r)
                queue.append(r)
    return seen


class ContactTracker:
    """The per-step bookkeeping of ``contact_latency`` for every world of a batch.

    :class:`~swarmbt.world.metrics.Metrics` tells it when an occurrence opens, when a robot joins
    it and when it closes (one rule for what an occurrence is, in one place); the simulation calls
    :meth:`observe` once a step, after the switch stage, with the step's links. Open occurrences
    live in *slots*: (slots, worlds, n) arrays, so a step handles every world at once; a world
    with two occurrences open at the same time uses two slots.
    """

    def __init__(self, worlds: int, n: int) -> None:
        self.worlds = worlds
        self.n = n
        self.source = np.full((0, worlds), -1, dtype=np.int64)
        """(slots, worlds): the ``from`` phase of the occurrence in the slot, -1 for a free slot."""
        self.first = np.zeros((0, worlds), dtype=np.int64)
        self.switched_at = np.zeros((0, worlds, n), dtype=np.int64)
        self.contact_at = np.zeros((0, worlds, n), dtype=np.int64)
        self.waiting = np.zeros((0, worlds, n), dtype=np.bool_)
        self._slot: dict[tuple[int, int], int] = {}  # (world, occurrence index) -> slot
        self._closed: dict[tuple[int, int], ContactFigures] = {}

    def opened(self, w: int, k: int, source: int, step: int) -> None:
        """Occurrence ``k`` of world ``w`` (its index in the world's list) opened at ``step``."""
        free = np.flatnonzero(self.source[:, w] < 0)
        if len(free):
            slot = int(free[0])
        else:
            slot = len(self.source)
            self.source = np.concatenate([self.source, np.full((1, self.worlds), -1, dtype=np.int64)])
            self.first = np.concatenate([self.first, np.zeros((1, self.worlds), dtype=np.int64)])
            shape = (1, self.worlds, self.n)
            self.switched_at = np.concatenate([self.switched_at, np.zeros(shape, dtype=np.int64)])
            self.contact_at = np.concatenate([self.contact_at, np.zeros(shape, dtype=np.int64)])
            self.waiting = np.concatenate([self.waiting, np.zeros(shape, dtype=np.bool_)])
        self.source[slot, w] = source
        self.first[slot, w] = step
        self.switched_at[slot, w] = -1
        self.contact_at[slot, w] = -1
        self.waiting[slot, w] = False
        self._slot[(w, k)] = slot

    def joined(self, w: int, k: int, robot: int, step: int) -> None:
        """``robot`` of world ``w`` took occurrence ``k``'s switch at ``step`` (its first time counts)."""
        slot = self._slot[(w, k)]
        if self.switched_at[slot, w, robot] < 0:
            self.switched_at[slot, w, robot] = step

    def closed(self, w: int, k: int) -> None:
        """Occurrence ``k`` of world ``w`` ended (a robot switched back): its figures are final."""
        slot = self._slot.pop((w, k))
        self._closed[(w, k)] = self._figures(slot, w)
        self.source[slot, w] = -1

    def figures(self, w: int, k: int) -> ContactFigures:
        """Occurrence ``k`` of world ``w``: final once closed, as things stand while it is open."""
        if (w, k) in self._closed:
            return self._closed[(w, k)]
        return self._figures(self._slot[(w, k)], w)

    def _figures(self, slot: int, w: int) -> ContactFigures:
        return figures_of(int(self.first[slot, w]), self.switched_at[slot, w], self.contact_at[slot, w],
                          self.waiting[slot, w])

    def observe(self, step: int, links: Links, phase: NDArray[np.int16], alive: NDArray[np.bool_],
                stepped: NDArray[np.bool_]) -> None:
        """Step ``step``'s contacts, after its switch stage: ``phase`` (rows,) every robot's phase
        now, ``alive`` (rows,) the robots that worked this step (not dead, world running),
        ``stepped`` (worlds,) the worlds that took the step; ``links()`` the step's heard links."""
        if not len(self.source):
            return
        phases = phase.reshape(self.worlds, self.n)
        working = alive.reshape(self.worlds, self.n)
        heard: Neighbours | None = None
        for slot in range(len(self.source)):
            source = self.source[slot]
            in_use = (source >= 0) & stepped
            if not in_use.any():
                continue
            switched = self.switched_at[slot]
            # still in `from` and not switched, or switched at this very step (from `from`)
            candidate = ((phases == source[:, None]) & (switched < 0)) | (switched == step)
            candidate &= working & (self.contact_at[slot] < 0) & in_use[:, None]
            reached = np.zeros_like(candidate)
            need = candidate.any(axis=1)
            if need.any():
                senders = (switched >= 0) & (switched < step) & need[:, None]
                if senders.any():
                    if heard is None:
                        heard = links()
                    reached = reached_from(heard, senders.reshape(-1), need).reshape(self.worlds, self.n)
                    self.contact_at[slot][candidate & reached] = step
            self.waiting[slot][in_use] = (candidate & ~reached & (switched < 0))[in_use]
