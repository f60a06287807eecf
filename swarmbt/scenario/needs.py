"""What a tree needs from a scenario: the signals (of which kind) and the roles its nodes name.

A node says what it needs only by refusing a scenario that lacks it -- :meth:`Node.bind` (its
typed references, then its ``setup``) raises ``ScenarioError`` naming the parameter -- and node
authors should not have to declare it a second time, where it could drift. So the needs are found
by asking the node: each leaf is bound to small made-up worlds whose signals and roles are the
text values of its own (validated) parameters. The first world it accepts says which kind each
signal must be; a name is *needed* when the node refuses that world without it. A leaf that accepts
no such world (it wants something else) contributes nothing rather than something wrong.

Used for two things: ``swarmbt trees`` lists what each library tree needs, and when a phase's
library tree fails to load the checks report the missing signal or role at the user's phase,
saying what to declare, instead of deep inside a library file the user never wrote.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from swarmbt.bt.node import Node, NodeParams, WorldInfo
from swarmbt.bt.spec import LeafSpec, TreeSpec, iter_leaves

SIGNAL_KINDS: tuple[str, ...] = ("gradient", "flood")
MAX_PROBED = 8
"""A leaf with more distinct text parameters than this is probed with all-gradient and all-flood
worlds only (2 worlds, not 2**n)."""

_PROBE_ROBOTS, _PROBE_PULLERS = 20, 2

_CACHE: dict[tuple[type[Node], str], tuple[dict[str, tuple[str, ...]], tuple[str, ...]]] = {}


@dataclass(frozen=True)
class TreeNeeds:
    """The signals (name -> kinds it may be declared as) and roles a tree's leaves need, and for
    each the first leaf (pre-order) that needs it, so a message can say who needs it."""

    signals: dict[str, tuple[str, ...]] = field(default_factory=dict)
    roles: dict[str, LeafSpec] = field(default_factory=dict)
    signal_users: dict[str, LeafSpec] = field(default_factory=dict)

    def describe_signals(self) -> dict[str, str]:
        """``{name: "gradient" | "flood" | "gradient or flood"}``, sorted by name."""
        return {name: " or ".join(self.signals[name]) for name in sorted(self.signals)}


def _strings(value: Any) -> Iterator[str]:
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for v in value.values():
            yield from _strings(v)
    elif isinstance(value, list | tuple):
        for v in value:
            yield from _strings(v)


def leaf_needs(node: type[Node], params: NodeParams) -> tuple[dict[str, tuple[str, ...]], tuple[str, ...]]:
    """The signals (with the kinds accepted) and the roles one leaf needs, found by probing its
    :meth:`Node.setup` (see the module docstring). Cached per node class and parameter values."""
    key = (node, params.model_dump_json())
    if key in _CACHE:
        return _CACHE[key]
    names = sorted(set(_strings(params.model_dump(mode="json"))))

    def accepts(signals: dict[str, str], roles: tuple[str, ...]) -> bool:
        world = WorldInfo(
            signals=signals, roles=roles, robots=_PROBE_ROBOTS, pullers=_PROBE_PULLERS, phases=tuple(names)
        )
        try:
            node(params).bind(world)
        except Exception:  # a node may refuse a made-up world in any way; refusing is all that counts
            return False
        return True

    roles = tuple(names)
    if len(names) <= MAX_PROBED:
        combos: Iterator[tuple[str, ...]] = itertools.product(SIGNAL_KINDS, repeat=len(names))
    else:
        combos = iter([(kind,) * len(names) for kind in SIGNAL_KINDS])
    accepted: dict[str, str] | None = None
    for combo in combos:
        signals = dict(zip(names, combo, strict=True))
        if accepts(signals, roles):
            accepted = signals
            break
    result: tuple[dict[str, tuple[str, ...]], tuple[str, ...]] = ({}, ())
    if accepted is not None:
        needed: dict[str, tuple[str, ...]] = {}
        for name in names:
            if accepts({k: v for k, v in accepted.items() if k != name}, roles):
                continue
            kinds = tuple(
                kind for kind in SIGNAL_KINDS if kind == accepted[name] or accepts({**accepted, name: kind}, roles)
            )
            needed[name] = kinds
        needed_roles = tuple(n for n in names if not accepts(accepted, tuple(r for r in roles if r != n)))
        result = (needed, needed_roles)
    _CACHE[key] = result
    return result


def tree_needs(spec: TreeSpec, include: Callable[[LeafSpec], bool] | None = None) -> TreeNeeds:
    """What the leaves of ``spec`` (those ``include`` accepts, by default all) need together.

    A signal needed by several leaves must be of a kind all of them accept.
    """
    needs = TreeNeeds()
    for leaf in iter_leaves(spec):
        if include is not None and not include(leaf):
            continue
        signals, roles = leaf_needs(leaf.node, leaf.params)
        for name, kinds in signals.items():
            if name in needs.signals:
                both = tuple(k for k in needs.signals[name] if k in kinds)
                needs.signals[name] = both or needs.signals[name]
            else:
                needs.signals[name] = kinds
                needs.signal_users[name] = leaf
        for role in roles:
            needs.roles.setdefault(role, leaf)
    return needs
