"""Gradient-propagated blackboard keys: hop-count gradients and floods.

**Gradient** (the paper's ``nestGradient``, ``foodGradient`` and ``walkerGradient``): a robot
that is a source holds 1; any other robot holds 1 + the least non-zero value it heard from relays,
or 0 ("unknown") when it heard none. Zero never enters the minimum. Only relays broadcast their
value (non-relays broadcast 0), but every robot computes its own, so a walker knows how far it is
from the nest without being a beacon.

Each step's value is recomputed from the neighbours' *current* messages, never from the robot's
own previous value, and any value above ``max_hops`` becomes 0. So when a source disappears the
least value in the swarm grows by at least one hop per step and the whole field falls to 0 within
``max_hops`` + (hop diameter) steps -- no count-to-infinity. (A ``min(own, heard + 1)`` update that
remembers its own value can only ever fall, and would never notice that the last walker is gone.)

**Flood**: a one-shot command. It is raised by a node (``emit_flood``) and every robot that hears it
from a relay raises it too, so it spreads one hop per step and latches.

**Flood that can be lowered** (some tree of the scenario uses ``lower_flood`` on it, which declares
the keys below): each robot holds a *version* of the flood, and the newest version wins.

* state: the raised bit ``<flood>`` (what ``{flood: F}`` reads), ``<flood>.epoch`` in
  0..:data:`EPOCHS` - 1 and ``<flood>.age`` in 0..:data:`MAX_AGE`, all three broadcast (10 bits:
  1 + 3 + 6); and ``<flood>.heals`` in 0..:data:`WINDOW`, which stays on the robot. The *count*
  ``c = 2 * epoch + raised`` runs modulo ``M = 2 * EPOCHS`` = 16: a raise turns ``(e, lowered)``
  into ``(e, raised)``, a lower turns ``(e, raised)`` into ``(e + 1, lowered)``, and either sets
  the age to 0. Raising a raised flood or lowering a lowered one changes nothing.
* each step a robot takes, from its own state and each relay's message, the age plus one (held at
  ``MAX_AGE``): the age of that version now. If the least such age is below ``MAX_AGE`` (a version
  made in the last ``MAX_AGE`` steps is about) it takes the youngest version; of several equally
  young, a lowered one before a raised one, then the larger epoch. Otherwise (every version heard
  is old) it takes the heard version *newest within the window*: count ahead of its own by
  ``d = (c' - c) mod M`` in 1..:data:`WINDOW` = 7, the largest such ``d`` -- but at most
  ``WINDOW`` times until it next holds a young version (``<flood>.heals`` counts them down).

Ages are a bounded clock every holder of a version advances in step, so among young versions the
youngest is the latest raise or lower, at every robot alike; the window carries a version to robots
that come back after ``MAX_AGE`` steps. docs/trees.md states the property and its limits.

Sources (``source:``) are predicates on the robot's own senses and blackboard and on what it heard:
``at_nest``, ``at_food``, ``carrying``, ``puller``, ``is_<role>`` and ``hears_<role>``.

What a robot heard comes as the radio's list of links (``radio.neighbourhood``), whatever the size
of its world; every update is a reduction over a robot's own links, in time proportional to them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from swarmbt.bt.context import Blackboard, KeySpec, Radio, Senses
from swarmbt.errors import ScenarioError, did_you_mean
from swarmbt.kernels.relay import flood_step, gradient_step
from swarmbt.neighbourhood import Heard

if TYPE_CHECKING:
    from swarmbt.scenario.model import Scenario

BASE_PREDICATES = ("at_nest", "at_food", "carrying", "puller")


def source_predicates(roles: tuple[str, ...]) -> list[str]:
    """Every name a gradient ``source`` may use, for this set of roles."""
    return [*BASE_PREDICATES, *(f"is_{r}" for r in roles), *(f"hears_{r}" for r in roles)]


def _relay_codes(relay: str | list[str], roles: tuple[str, ...], path: tuple[str | int, ...]) -> list[int] | None:
    names = [relay] if isinstance(relay, str) else list(relay)
    if "all" in names:
        return None
    codes = []
    for k, name in enumerate(names):
        if name not in roles:
            where = path if isinstance(relay, str) else (*path, k)
            raise ScenarioError(f"relay '{name}' is not a role", where, hint=did_you_mean(name, [*roles, "all"]))
        codes.append(roles.index(name))
    return codes


@dataclass(frozen=True)
class Gradient:
    name: str
    sources: tuple[str, ...]
    relay: tuple[int, ...] | None
    max_hops: int
    sources_relay_only: bool


# the lowerable flood's counters: their layout is the node API's (lower_flood declares them);
# flood_version_keys is re-exported for code that took it from here
from swarmbt.bt.flood_keys import COUNTS, EPOCHS, MAX_AGE, WINDOW, flood_version_keys  # noqa: E402,F401


@dataclass(frozen=True)
class Flood:
    name: str
    relay: tuple[int, ...] | None
    versioned: bool = False


class SignalLayer:
    """Compiles a scenario's ``signals:`` and updates them for a whole batch each step."""

    def __init__(self, scenario: Scenario) -> None:
        roles = scenario.swarm.roles
        allowed = source_predicates(roles)
        self.roles = roles
        self.gradients: list[Gradient] = []
        self.floods: list[Flood] = []
        for name, spec in scenario.signals.items():
            base = ("signals", name, spec.kind)
            if spec.gradient is not None:
                g = spec.gradient
                sources = [g.source] if isinstance(g.source, str) else list(g.source)
                for k, src in enumerate(sources):
                    if src not in allowed:
                        where = (*base, "source") if isinstance(g.source, str) else (*base, "source", k)
                        raise ScenarioError(
                            f"unknown gradient source '{src}'", where, hint=did_you_mean(src, allowed)
                        )
                codes = _relay_codes(g.relay, roles, (*base, "relay"))
                self.gradients.append(
                    Gradient(name, tuple(sources), None if codes is None else tuple(codes), g.max_hops,
                             g.sources_relay_only)
                )
            else:
                assert spec.flood is not None
                codes = _relay_codes(spec.flood.relay, roles, (*base, "relay"))
                self.floods.append(Flood(name, None if codes is None else tuple(codes)))

    def use_versions(self, bb: Blackboard) -> None:
        """Turn on the lowerable protocol for each flood whose version keys ``bb`` declares
        (:func:`flood_version_keys`, declared by the ``lower_flood`` nodes of the trees)."""
        self.floods = [
            Flood(f.name, f.relay, f"{f.name}.age" in bb.specs) for f in self.floods
        ]

    def kinds(self) -> dict[str, str]:
        return {g.name: "gradient" for g in self.gradients} | {f.name: "flood" for f in self.floods}

    def keys(self) -> dict[str, KeySpec]:
        """Blackboard keys of every signal (value and zero/non-zero counters, or the flood bit)."""
        return signal_keys(self.kinds())

    def relays(self, role: NDArray[np.int8], signal: Gradient | Flood) -> NDArray[np.bool_]:
        """(rows,) the robots that relay ``signal`` given their roles."""
        return self._is_relay(role, signal.relay)

    def _is_relay(self, role: NDArray[np.int8], relay: tuple[int, ...] | None) -> NDArray[np.bool_]:
        if relay is None:
            return np.ones(role.shape, dtype=bool)
        mask = role == relay[0]
        for code in relay[1:]:
            mask |= role == code
        return mask

    def _predicate(self, name: str, bb: Blackboard, senses: Senses, radio: Radio) -> NDArray[np.bool_]:
        if name == "at_nest":
            return senses.at_nest
        if name == "at_food":
            return senses.at_food
        if name == "carrying":
            return bb["carrying"].astype(bool)
        if name == "puller":
            return bb["puller"].astype(bool)
        kind, _, role = name.partition("_")
        code = self.roles.index(role)
        if kind == "is":
            return bb["role"] == code
        return radio.neighbourhood.of().count_role(code) > 0

    def update(self, bb: Blackboard, senses: Senses, radio: Radio, active: NDArray[np.bool_]) -> None:
        """Recompute every signal of the active rows from what they heard this step, over the links
        heard: the least relayed value below ``max_hops`` per robot, and whether it heard a flood
        (one compiled step each, :mod:`swarmbt.kernels.relay`)."""
        hood = radio.neighbourhood
        links = hood.links
        for g in self.gradients:
            gradient_step(links.indptr, links.senders, hood.messages[g.name], g.max_hops,
                          self._sources(bb, g, senses, radio), active, bb[g.name], bb[f"{g.name}.zero_for"],
                          bb[f"{g.name}.nonzero_for"])
        for f in self.floods:
            if f.versioned:
                self._update_version(bb, f, hood.of(), active)
                continue
            flood_step(links.indptr, links.senders, hood.messages[f.name], active, bb[f.name])

    def _update_version(self, bb: Blackboard, f: Flood, heard: Heard, active: NDArray[np.bool_]) -> None:
        """One step of a flood that can be lowered (module docstring), for every row at once from
        the pairs heard; rows not ``active`` keep their state. Keys holding values out of range
        (an arbitrary start) are read modulo ``EPOCHS`` and clipped to 0..``MAX_AGE``."""
        raised, epoch, age, heals = (bb[f.name], bb[f"{f.name}.epoch"], bb[f"{f.name}.age"],
                                     bb[f"{f.name}.heals"])
        own_c = 2 * (epoch.astype(np.int64) % EPOCHS) + raised
        own_a = np.minimum(np.clip(age.astype(np.int64), 0, MAX_AGE) + 1, MAX_AGE)
        sent_c = 2 * (heard.values(f"{f.name}.epoch").astype(np.int64) % EPOCHS) + heard.values(f.name)
        sent_a = np.minimum(np.clip(heard.values(f"{f.name}.age").astype(np.int64), 0, MAX_AGE) + 1, MAX_AGE)
        relayed = np.ones(len(heard), dtype=bool) if f.relay is None else heard.from_role(*f.relay)
        # the youngest age about: own, or a relay's
        youngest = np.minimum(own_a, heard.minimum(sent_a, relayed, empty=MAX_AGE))
        # of the versions that young, the one with the largest rank: lowered before raised, then epoch
        rank_own = np.where(own_a == youngest, _rank(own_c), -1)
        tied = relayed & (sent_a == youngest.take(heard.receiver))
        rank_heard = -heard.minimum(-_rank(sent_c), tied, empty=1)
        best = np.maximum(rank_own, rank_heard)
        young_c = _count_of_rank(best)
        # all old: the heard count furthest ahead within the window, while heals last
        ahead = (sent_c - own_c.take(heard.receiver)) % COUNTS
        newer = relayed & (ahead >= 1) & (ahead <= WINDOW)
        step = -heard.minimum(-ahead, newer, empty=0)
        left = np.clip(heals.astype(np.int64), 0, WINDOW)
        heal = (youngest >= MAX_AGE) & (step > 0) & (left > 0)
        old_c = np.where(heal, (own_c + step) % COUNTS, own_c)
        young = youngest < MAX_AGE
        new_c = np.where(young, young_c, old_c)
        np.copyto(raised, (new_c % 2).astype(bool), where=active)
        np.copyto(epoch, (new_c // 2).astype(epoch.dtype), where=active)
        np.copyto(age, youngest.astype(age.dtype), where=active)
        np.copyto(heals, np.where(young, WINDOW, left - heal).astype(heals.dtype), where=active)

    def _sources(self, bb: Blackboard, g: Gradient, senses: Senses, radio: Radio) -> NDArray[np.bool_]:
        """(rows,) the robots that are a source of gradient ``g`` this step (their value is 1)."""
        source = np.zeros(bb.rows, dtype=bool)
        for name in g.sources:
            source |= self._predicate(name, bb, senses, radio)
        if g.sources_relay_only:
            source &= self._is_relay(bb["role"], g.relay)
        return source

    def compose(self, bb: Blackboard, messages: dict[str, np.ndarray], worlds: int, n: int) -> None:
        """Write each robot's outgoing message: role bits, and signal values where it relays."""
        role = bb["role"]
        messages["role"] = role.reshape(worlds, n).copy()
        messages["puller"] = bb["puller"].reshape(worlds, n).copy()
        for g in self.gradients:
            relay = self._is_relay(role, g.relay)
            messages[g.name] = np.where(relay, bb[g.name], 0).astype(np.int32).reshape(worlds, n)
        for f in self.floods:
            relay = self._is_relay(role, f.relay)
            messages[f.name] = (relay & bb[f.name]).reshape(worlds, n)
            if f.versioned:  # receivers listen to relays only (by their role), so no mask is needed
                for key in (f"{f.name}.epoch", f"{f.name}.age"):
                    messages[key] = bb[key].reshape(worlds, n).copy()


def _rank(count: NDArray[np.int64]) -> NDArray[np.int64]:
    """The tie order of equally young versions: any lowered one above any raised one, then the
    larger epoch (``count`` = 2 * epoch + raised). A function of the version alone, so every robot
    that sees the same two versions picks the same one."""
    return (1 - count % 2) * EPOCHS + count // 2


def _count_of_rank(rank: NDArray[np.int64]) -> NDArray[np.int64]:
    """The count whose :func:`_rank` is ``rank``."""
    lowered = rank >= EPOCHS
    return np.where(lowered, 2 * (rank - EPOCHS), 2 * rank + 1)


def signal_keys(kinds: Mapping[str, str]) -> dict[str, KeySpec]:
    """The blackboard keys the world keeps for each signal, from its name and kind.

    A gradient keeps its hop count and two counters (steps in a row at 0 and not at 0, which the
    ``zero_for``/``nonzero_for`` switch conditions read); a flood keeps one bit. The simulation and
    the node test harness both declare their signal keys here, so the two cannot drift apart.
    """
    out: dict[str, KeySpec] = {}
    for name, kind in kinds.items():
        if kind == "gradient":
            out[name] = KeySpec(np.int32, 0, f"hop count of gradient '{name}' (0 = unknown)", True)
            out[f"{name}.zero_for"] = KeySpec(np.int32, 0, f"consecutive steps '{name}' has been 0")
            out[f"{name}.nonzero_for"] = KeySpec(np.int32, 0, f"consecutive steps '{name}' has been non-zero")
        elif kind == "flood":
            out[name] = KeySpec(np.bool_, False, f"flood '{name}' received or raised", True)
        else:
            raise ScenarioError(
                f"signal '{name}' has unknown kind '{kind}' (gradient or flood)", ("signals", name)
            )
    return out
