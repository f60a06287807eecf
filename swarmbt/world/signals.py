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

Sources (``source:``) are predicates on the robot's own senses and blackboard and on what it heard:
``at_nest``, ``at_food``, ``carrying``, ``puller``, ``is_<role>`` and ``hears_<role>``.

What a robot heard comes as the dense radio's (rows, n) matrices in small worlds and as the list of
links (:class:`~swarmbt.world.radio.SparseRadio`) in large ones; the two paths of :meth:`SignalLayer.update`
compute the same integers (a minimum and an "any" are exact whichever way they are taken).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmbt.bt.context import Blackboard, KeySpec, Radio, Senses
from swarmbt.errors import ScenarioError, did_you_mean
from swarmbt.scenario.model import Scenario
from swarmbt.world.radio import SparseRadio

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


@dataclass(frozen=True)
class Flood:
    name: str
    relay: tuple[int, ...] | None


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
        if isinstance(radio, SparseRadio):
            return radio.neighbourhood.of().count_role(code) > 0
        worlds, n = radio.messages["role"].shape
        sent = radio.messages["role"] == code
        return (radio.heard.reshape(worlds, n, n) & sent[:, None, :]).any(axis=2).reshape(-1)

    def update(self, bb: Blackboard, senses: Senses, radio: Radio, active: NDArray[np.bool_]) -> None:
        """Recompute every signal of the active rows from what they heard this step."""
        if isinstance(radio, SparseRadio):
            self._update_pairs(bb, senses, radio, active)
            return
        worlds, n = radio.messages["role"].shape
        heard3 = radio.heard.reshape(worlds, n, n)
        # heard_by[w, j, i]: robot i heard robot j. With the senders on the middle axis, the
        # reductions over senders below run across contiguous rows of receivers, which NumPy
        # vectorises; one transposing copy, shared by every signal, is cheaper than reducing
        # each along the short last axis
        heard_by = np.ascontiguousarray(np.asarray(heard3, dtype=np.bool_).transpose(0, 2, 1))
        heard01 = heard_by.view(np.uint8)
        for g in self.gradients:
            # Any heard value of max_hops or more gives max_hops + 1 or more, which falls to 0, just
            # as hearing nothing does; so values are clipped to ``cap`` = max_hops, which also
            # stands for "nothing heard". The least heard value is then cap minus the largest
            # heard (cap - value): a multiply by the 0/1 heard matrix and a maximum, in the
            # smallest integer type that holds max_hops. This is the one (worlds, n, n) pass per
            # gradient, several times cheaper than a masked ``where`` and a minimum in int32.
            cap = g.max_hops
            small = np.uint8 if cap <= np.iinfo(np.uint8).max else np.int16
            sent = radio.messages[g.name]
            below: NDArray[Any] = np.where((sent > 0) & (sent < cap), cap - sent, 0).astype(small)[:, :, None]
            least = cap - (heard01 * below).max(axis=1).reshape(-1).astype(np.int32)
            value = np.where(least < cap, least + 1, 0).astype(np.int32)
            self._store(bb, g, value, senses, radio, active)
        for f in self.floods:
            got = (heard_by & radio.messages[f.name][:, :, None]).any(axis=1).reshape(-1)
            col = bb[f.name]
            np.copyto(col, col | got, where=active)

    def _update_pairs(self, bb: Blackboard, senses: Senses, radio: SparseRadio, active: NDArray[np.bool_]) -> None:
        """:meth:`update` over the links heard: the least relayed value below ``max_hops`` per
        robot, and whether it heard a flood, in time proportional to the links."""
        heard = radio.neighbourhood.of()
        for g in self.gradients:
            cap = g.max_hops
            sent = heard.values(g.name)
            least = heard.minimum(sent, (sent > 0) & (sent < cap), empty=np.int32(cap)).astype(np.int32)
            value = np.where(least < cap, least + 1, 0).astype(np.int32)
            self._store(bb, g, value, senses, radio, active)
        for f in self.floods:
            got = heard.any(heard.values(f.name))
            col = bb[f.name]
            np.copyto(col, col | got, where=active)

    def _store(
        self, bb: Blackboard, g: Gradient, value: NDArray[np.int32], senses: Senses, radio: Radio,
        active: NDArray[np.bool_],
    ) -> None:
        """Write gradient ``g``'s new ``value`` (sources set to 1) and its counters, active rows only."""
        source = np.zeros(bb.rows, dtype=bool)
        for name in g.sources:
            source |= self._predicate(name, bb, senses, radio)
        if g.sources_relay_only:
            source &= self._is_relay(bb["role"], g.relay)
        value[source] = 1  # max_hops >= 1, so a source never falls to 0
        col = bb[g.name]
        np.copyto(col, value, where=active)
        zero = col == 0
        zf, nzf = bb[f"{g.name}.zero_for"], bb[f"{g.name}.nonzero_for"]
        np.copyto(zf, np.where(zero, zf + 1, 0), where=active)
        np.copyto(nzf, np.where(zero, 0, nzf + 1), where=active)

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
