"""Fault injection: which robots and links fail, and when, in every world of a batch.

A scenario's ``faults:`` list (:class:`~swarmbt.scenario.model.FaultSpec`) is compiled once per
batch into :class:`Faults`; at the start of every step :meth:`Faults.step` says what holds at that
step as a :class:`FaultState`, and the simulation applies it from outside the robots:

* ``complete`` -- the robot's tree no longer ticks, it does not switch phase, its signals are not
  recomputed, it neither sends nor hears, senses nothing and does not move (its body stays where it
  is, an obstacle to the others);
* ``motor`` -- it keeps sensing, deciding and talking, but its wheels do not turn;
* ``radio`` -- it moves and decides, but its messages reach nobody and it hears nobody;
* ``sensors`` -- its proximity senses (at nest, at food, obstacle ahead) read False;
* ``message_loss`` -- every link loses its message with probability ``p`` on top of
  ``swarm.message_loss`` (one draw per link, the radio's own: :mod:`swarmbt.world.radio`);
* ``noise`` -- the range and bearing of every message heard carry Gaussian errors.

No node, signal or switch rule reads fault state: a robot learns of a fault only through what it
senses and hears (docs/architecture.md), which is what makes this a test of the algorithms' robustness.

Every draw is a function of (world seed, step, stream, robot), the streams keyed by the fault's
position in the list (``faults/<i>/choose``, ``faults/<i>/hazard``): the same scenario and seed
strike the same robots at the same steps whichever batch the world runs in and whichever executor
ticks its trees. A fraction strikes ``round(fraction × count)`` robots, halves rounded up: the
``count`` robots ranked by a hash of (seed, robot), lowest first.

Nothing here runs for a scenario without faults: the simulation holds no :class:`Faults` then, so
faults cost nothing and change nothing when absent.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from swarmbt import rng
from swarmbt.fault_modes import ROBOT_FAULTS

if TYPE_CHECKING:
    from swarmbt.scenario.model import FaultSpec, Scenario

Mask = NDArray[np.bool_]


def struck_count(fraction: float, count: int) -> int:
    """``round(fraction × count)`` with halves rounded up (Python's ``round`` would round 0.5 to 0)."""
    return math.floor(fraction * count + 0.5)


@dataclass(frozen=True)
class FaultState:
    """What holds at one step, one flag per row of the batch (``None``: no robot).

    ``dead`` robots failed completely. The other masks already include them: ``stuck`` robots do
    not move, ``silent`` ones neither send nor hear, ``blind`` ones sense nothing. ``loss`` is the
    extra message-loss probability of the step's ``message_loss`` faults combined (``None``: none
    holds), ``noise`` the (range, bearing) standard deviations of its ``noise`` faults (``None``).
    """

    dead: Mask | None
    stuck: Mask | None
    silent: Mask | None
    blind: Mask | None
    loss: float | None
    noise: tuple[float, float] | None

    def message_loss(self, base: float) -> float:
        """The chance a message is lost this step: ``base`` (``swarm.message_loss``) and the
        faults' ``loss`` as independent losses; ``base`` itself, to the bit, when none holds."""
        if self.loss is None:
            return base
        return 1.0 - (1.0 - base) * (1.0 - self.loss)


class _Entry:
    """One robot fault of the list, with the robots it has chosen or struck so far."""

    def __init__(self, index: int, spec: FaultSpec, scenario: Scenario, seeds: NDArray[np.uint64]) -> None:
        self.spec = spec
        self.mode = spec.mode
        n = scenario.swarm.robots
        self.n = n
        self.role = None if spec.role is None else scenario.swarm.roles.index(spec.role)
        self.hazard_stream = rng.stream_id(f"faults/{index}/hazard")
        robots = np.arange(n, dtype=np.uint64)
        self.keys = rng.hash_u64(seeds[:, None], 0, rng.stream_id(f"faults/{index}/choose"), robots[None, :])
        worlds = len(seeds)
        # robots chosen once and for all: named, or a fraction of every robot; a fraction of a
        # role (not under a hazard) is chosen at the step the fault strikes, among that role
        self.chosen: Mask | None = None
        if spec.robots is not None:
            named = np.zeros(n, dtype=bool)
            named[list(spec.robots)] = True
            self.chosen = np.tile(named, worlds)
        elif self.role is None or spec.hazard is not None:
            self.chosen = self._choose(np.ones((worlds, n), dtype=bool), spec.fraction)
        self.struck = np.zeros(worlds * n, dtype=bool)  # hazard: robots struck so far

    def _choose(self, eligible: NDArray[np.bool_], fraction: float | None) -> Mask:
        """(rows,) the ``fraction`` of each world's ``eligible`` robots ranked lowest by hash."""
        if fraction is None or fraction >= 1.0:
            return eligible.reshape(-1).copy()
        count = eligible.sum(axis=1)
        k = np.asarray([struck_count(fraction, int(c)) for c in count], dtype=np.int64)
        order = np.lexsort((self.keys, ~eligible), axis=-1)
        rank = np.empty_like(order)
        np.put_along_axis(rank, order, np.arange(self.n)[None, :].repeat(len(order), axis=0), axis=-1)
        return (eligible & (rank < k[:, None])).reshape(-1)

    def holding(
        self,
        step: int,
        step_keys: NDArray[np.uint64],
        role: NDArray[np.int8],
        active: Mask,
        local: NDArray[np.intp],
        world_of: NDArray[np.intp],
    ) -> Mask | None:
        """(rows,) the robots this fault holds at ``step``, or ``None`` when it holds none."""
        spec = self.spec
        if spec.hazard is not None:
            if spec.holds(step) and spec.hazard > 0:
                at_risk = active & ~self.struck
                if self.chosen is not None:
                    at_risk &= self.chosen
                if self.role is not None:
                    at_risk &= role == self.role
                rows = np.flatnonzero(at_risk)
                if len(rows):
                    prefix = rng.stream_prefix_u64(step_keys, self.hazard_stream)
                    u = rng.to_unit(rng.finish_u64(prefix[world_of[rows]], local[rows]))
                    self.struck[rows[u < spec.hazard]] = True
            return self.struck if self.struck.any() else None
        if not spec.holds(step):
            return None
        if self.chosen is None:  # a fraction of a role, chosen among those holding it now
            assert self.role is not None
            eligible = (role == self.role) & active
            self.chosen = self._choose(eligible.reshape(-1, self.n), spec.fraction)
        return self.chosen


class Faults:
    """The faults of one batch of worlds: what holds at each step, and which robots were struck."""

    def __init__(
        self, scenario: Scenario, seeds: NDArray[np.uint64], world_of: NDArray[np.intp], local: NDArray[np.intp]
    ) -> None:
        self.seeds = seeds
        self.world_of = world_of
        self.local = local
        self.n = scenario.swarm.robots
        rows = len(seeds) * self.n
        self.entries = [_Entry(i, f, scenario, seeds) for i, f in enumerate(scenario.faults) if f.mode in ROBOT_FAULTS]
        self.link_faults = [f for f in scenario.faults if f.mode not in ROBOT_FAULTS]
        self.first = {mode: np.full(rows, -1, dtype=np.int64) for mode in ROBOT_FAULTS}
        """Per robot mode, (rows,) the first step each robot was struck by it (-1: never)."""
        self.newly_struck = np.zeros(rows, dtype=bool)
        """(rows,) robots struck for the first time by some mode at the last :meth:`step`."""

    def step(self, step: int, role: NDArray[np.int8], active: Mask) -> FaultState | None:
        """What holds at ``step`` (before its sense stage), for the active rows; ``None`` if nothing.

        ``role`` is every robot's role as the step begins (a fault ``role:`` strikes who holds it).
        """
        keys = rng.step_prefix_u64(self.seeds, step)
        masks: dict[str, Mask] = {}
        for entry in self.entries:
            held = entry.holding(step, keys, role, active, self.local, self.world_of)
            if held is None:
                continue
            masks[entry.mode] = masks[entry.mode] | held if entry.mode in masks else held.copy()
        self.newly_struck[:] = False
        for mode, mask in masks.items():
            mask &= active
            first = self.first[mode]
            new = mask & (first < 0)
            first[new] = step
            self.newly_struck |= new
        loss_keep = 1.0
        losses = False
        var_r = var_b = 0.0
        noisy = False
        for f in self.link_faults:
            if not f.holds(step):
                continue
            if f.mode == "message_loss":
                assert f.p is not None
                loss_keep *= 1.0 - f.p
                losses = True
            else:
                var_r += (f.range_sd or 0.0) ** 2
                var_b += (f.bearing_sd or 0.0) ** 2
                noisy = True
        if not masks and not losses and not noisy:
            return None
        dead = masks.get("complete")

        def with_dead(mode: str) -> Mask | None:
            mask = masks.get(mode)
            if dead is None:
                return mask
            return dead if mask is None else mask | dead

        return FaultState(
            dead=dead,
            stuck=with_dead("motor"),
            silent=with_dead("radio"),
            blind=with_dead("sensors"),
            loss=1.0 - loss_keep if losses else None,
            noise=(math.sqrt(var_r), math.sqrt(var_b)) if noisy and (var_r > 0 or var_b > 0) else None,
        )

    def struck(self, w: int) -> list[dict[str, Any]]:
        """World ``w``'s robots struck, one entry per (robot, mode), by step then robot:
        ``{"mode", "robot", "step"}`` (the ``faults`` of ``run --json``)."""
        rows = slice(w * self.n, (w + 1) * self.n)
        out: list[tuple[int, int, int, str]] = []
        for order, mode in enumerate(ROBOT_FAULTS):
            first = self.first[mode][rows]
            for robot in np.flatnonzero(first >= 0):
                out.append((int(first[robot]), int(robot), order, mode))
        out.sort()
        return [{"mode": mode, "robot": robot, "step": step} for step, robot, _, mode in out]


def failed_by_mode(faults: Sequence[dict[str, Any]]) -> dict[str, int]:
    """How many robots each mode struck, from a run's ``faults`` list (modes that struck none left out)."""
    out: dict[str, int] = {}
    for f in faults:
        out[f["mode"]] = out.get(f["mode"], 0) + 1
    return out
