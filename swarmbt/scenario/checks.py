"""Cross-reference checks that run once a scenario's format is valid.

The pydantic model checks each value on its own; these checks relate values to each other:
``phases.initial`` and every switch ``to`` name a phase, every switch condition names a declared
signal of the right kind, gradient sources and relays name predicates and roles that exist, signal
names do not shadow a built-in blackboard key, faults name roles and robots that exist, the world's
shapes fit together (:mod:`swarmbt.scenario.world_checks`), and every
phase's tree resolves -- inline ``trees:`` first, then the shipped library
``swarmbt/trees/<name>.yaml`` -- and parses, with each behaviour node checked against the
scenario's signals, roles and phases. Inline trees that nothing uses are parsed too, so their
mistakes are not hidden. Independent mistakes are collected and reported together; phases that
no switch rule can reach and unused trees are warnings, not errors (a scenario under construction often has them).

A phase may set parameters its tree declares (``tree: {name: sweeper, with: {spring_a: 3.0}}``);
they are checked against the declarations of the tree and its subtrees when the tree parses, and
reported at the ``with:`` key that set them. When a phase's tree fails to load because a *library*
tree needs a signal or role the scenario does not declare, the error is given at the phase's
``tree:`` and says what to declare: the user did not write the library file, so a message inside it
would not tell them what to change.

Errors here carry key paths only; :func:`swarmbt.scenario.loader.locate` turns them into file,
line and column, including lines of library tree files.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from swarmbt.bt.node import WorldInfo
from swarmbt.errors import KeyPath, ScenarioError, ScenarioWarning, did_you_mean
from swarmbt.scenario.explain import combine
from swarmbt.scenario.food_checks import food_problems
from swarmbt.scenario.model import Condition, PhaseSpec, Scenario, tree_key
from swarmbt.scenario.world_checks import world_errors
from swarmbt.scenario.yamlsafe import PositionMap, load_yaml_file
from swarmbt.world.signals import source_predicates

if TYPE_CHECKING:
    from swarmbt.bt.spec import LeafSpec, ParamValue, TreeSpec

LIBRARY_DIR = Path(__file__).resolve().parent.parent / "trees"
"""The shipped tree library: one tree per ``<name>.yaml``, whose top level is the tree's root node or
a definition declaring parameters (``description``, ``params``, ``root``; see :mod:`swarmbt.bt.spec`)."""

# The built-in blackboard keys (docs/architecture.md): a signal of the same name would overwrite one.
RESERVED_KEYS = frozenset(
    {
        "role",
        "puller",
        "phase",
        "phase_since",
        "carrying",
        "delivered",
        "cmd_x",
        "cmd_y",
        "force_x",
        "force_y",
    }
)


class TreeLibrary:
    """Finds named trees: the scenario's inline ``trees:`` first, then the library folder.

    Used as the ``resolve`` callback of :func:`swarmbt.bt.spec.parse_tree`. Library files are read
    once and their positions are added to ``positions`` under ``("trees", name)``, so an error deep
    in a library tree is reported at its own file and line.
    """

    def __init__(
        self, inline: Mapping[str, Any], positions: PositionMap, directory: Path | None = LIBRARY_DIR
    ) -> None:
        self.inline = dict(inline)
        self.positions = positions
        self.directory = directory
        self._library: dict[str, Any] = {}
        self.resolved: set[str] = set()

    def used_library(self) -> dict[str, Any]:
        """Library trees that were resolved (inline trees of the same name take precedence)."""
        return {k: v for k, v in self._library.items() if k in self.resolved and k not in self.inline}

    def library_names(self) -> list[str]:
        if self.directory is None or not self.directory.is_dir():
            return []
        return sorted(p.stem for p in self.directory.glob("*.yaml"))

    def names(self) -> list[str]:
        """Every tree name this scenario can use."""
        return sorted(set(self.inline) | set(self.library_names()))

    def __call__(self, name: str, path_of_reference: KeyPath) -> tuple[Any, KeyPath]:
        key_path: KeyPath = ("trees", name)
        self.resolved.add(name)
        if name in self.inline:
            return self.inline[name], key_path
        if name in self._library:
            return self._library[name], key_path
        if self.directory is not None and name in self.library_names():
            data, positions = load_yaml_file(self.directory / f"{name}.yaml")
            self.positions.update(positions.rebased(key_path))
            self._library[name] = data
            return data, key_path
        known = self.names()
        listed = ", ".join(known) if known else "none"
        raise ScenarioError(
            f"unknown tree '{name}' (not under trees: and not in the tree library; known trees: {listed})",
            tuple(path_of_reference),
            hint=did_you_mean(name, known),
        )


@dataclass(frozen=True)
class CheckResult:
    """What the checks produce besides errors: parsed trees by name, and warnings."""

    trees: dict[str, TreeSpec]
    warnings: tuple[str, ...]
    library_trees: dict[str, Any] = field(default_factory=dict)
    """The library trees this scenario used, as read: part of its content hash."""
    settings: dict[str, dict[str, ParamValue]] = field(default_factory=dict)
    """Per phase, the tree parameters it sets, in their declared types and without those equal
    to the default (what :func:`swarmbt.scenario.model.tree_key` is computed from)."""


def _condition_errors(
    cond: Condition, path: KeyPath, kinds: Mapping[str, str], errors: list[ScenarioError]
) -> None:
    if cond.signal is not None:
        kind = kinds.get(cond.signal)
        if kind is None:
            errors.append(
                ScenarioError(
                    f"unknown signal '{cond.signal}'" + _declared(kinds, "gradient"),
                    (*path, "signal"),
                    hint=did_you_mean(cond.signal, [k for k, v in kinds.items() if v == "gradient"]),
                )
            )
        elif kind != "gradient":
            errors.append(
                ScenarioError(
                    f"'{cond.signal}' is a flood; a flood condition is written {{flood: {cond.signal}}}",
                    (*path, "signal"),
                )
            )
    if cond.flood is not None:
        kind = kinds.get(cond.flood)
        if kind is None:
            errors.append(
                ScenarioError(
                    f"unknown flood '{cond.flood}'" + _declared(kinds, "flood"),
                    (*path, "flood"),
                    hint=did_you_mean(cond.flood, [k for k, v in kinds.items() if v == "flood"]),
                )
            )
        elif kind != "flood":
            errors.append(
                ScenarioError(
                    f"'{cond.flood}' is a gradient; test it with {{signal: {cond.flood}, zero_for: K}} "
                    "(or nonzero_for, above, below)",
                    (*path, "flood"),
                )
            )
    for key, parts in (("all", cond.all_), ("any", cond.any_)):
        for i, part in enumerate(parts or ()):
            _condition_errors(part, (*path, key, i), kinds, errors)
    if cond.not_ is not None:
        _condition_errors(cond.not_, (*path, "not"), kinds, errors)


def _declared(kinds: Mapping[str, str], kind: str) -> str:
    names = sorted(k for k, v in kinds.items() if v == kind)
    return f"; declared {kind}s: {', '.join(names)}" if names else f"; no {kind} is declared under signals:"


def _signal_errors(model: Scenario) -> list[ScenarioError]:
    errors: list[ScenarioError] = []
    roles = model.swarm.roles
    sources = source_predicates(roles)
    relays = [*roles, "all"]
    for name, spec in model.signals.items():
        base: KeyPath = ("signals", name)
        if name in RESERVED_KEYS:
            errors.append(
                ScenarioError(
                    f"signal name '{name}' is a built-in blackboard key; choose another name", base
                )
            )
        relay: str | list[str]
        if spec.gradient is not None:
            g = spec.gradient
            gbase: KeyPath = (*base, "gradient")
            listed = [g.source] if isinstance(g.source, str) else list(g.source)
            if not listed:
                errors.append(ScenarioError("a gradient needs at least one source", (*gbase, "source")))
            for i, src in enumerate(listed):
                if src not in sources:
                    where = (*gbase, "source") if isinstance(g.source, str) else (*gbase, "source", i)
                    errors.append(
                        ScenarioError(
                            f"unknown gradient source '{src}'; sources are {', '.join(sources)}",
                            where,
                            hint=did_you_mean(src, sources),
                        )
                    )
            relay, rbase = g.relay, (*gbase, "relay")
        else:
            assert spec.flood is not None
            relay, rbase = spec.flood.relay, (*base, "flood", "relay")
        names = [relay] if isinstance(relay, str) else list(relay)
        for i, r in enumerate(names):
            if r not in relays:
                where = rbase if isinstance(relay, str) else (*rbase, i)
                errors.append(
                    ScenarioError(
                        f"relay '{r}' is not a role (roles: {', '.join(roles)}; or 'all')",
                        where,
                        hint=did_you_mean(r, relays),
                    )
                )
    return errors


def _fault_errors(model: Scenario) -> list[ScenarioError]:
    """Each fault's keys apply to its mode, its ``role`` is one of ``swarm.roles`` and its ``robots`` exist."""
    errors: list[ScenarioError] = []
    roles = model.swarm.roles
    n = model.swarm.robots
    for i, fault in enumerate(model.faults):
        for key, why in fault.misplaced():
            errors.append(ScenarioError(f"'{key}' does not apply here: {why}", ("faults", i, key)))
        if fault.role is not None and fault.role not in roles:
            errors.append(
                ScenarioError(
                    f"role '{fault.role}' is not a role (roles: {', '.join(roles)})",
                    ("faults", i, "role"),
                    hint=did_you_mean(fault.role, roles),
                )
            )
        for k, robot in enumerate(fault.robots or ()):
            if robot >= n:
                errors.append(
                    ScenarioError(
                        f"robot {robot} does not exist: robots are numbered 0 to {n - 1} (swarm.robots is {n})",
                        ("faults", i, "robots", k),
                    )
                )
    return errors


def _phase_errors(model: Scenario) -> list[ScenarioError]:
    errors: list[ScenarioError] = []
    phases = model.phases.phases
    names = list(phases)
    kinds = {name: spec.kind for name, spec in model.signals.items()}
    if model.phases.initial not in phases:
        errors.append(
            ScenarioError(
                f"initial phase '{model.phases.initial}' is not a phase (phases: {', '.join(names)})",
                ("phases", "initial"),
                hint=did_you_mean(model.phases.initial, names),
            )
        )
    for pname, phase in phases.items():
        for i, rule in enumerate(phase.switch):
            rpath: KeyPath = ("phases", pname, "switch", i)
            if rule.to not in phases:
                errors.append(
                    ScenarioError(
                        f"switch to unknown phase '{rule.to}' (phases: {', '.join(names)})",
                        (*rpath, "to"),
                        hint=did_you_mean(rule.to, names),
                    )
                )
            _condition_errors(rule.when, (*rpath, "when"), kinds, errors)
    return errors


def unreachable_phases(model: Scenario) -> list[str]:
    """Phases no chain of switch rules leads to from the initial phase, in declaration order."""
    phases = model.phases.phases
    if model.phases.initial not in phases:
        return []
    seen = {model.phases.initial}
    todo = [model.phases.initial]
    while todo:
        for rule in phases[todo.pop()].switch:
            if rule.to in phases and rule.to not in seen:
                seen.add(rule.to)
                todo.append(rule.to)
    return [p for p in phases if p not in seen]


def _guarded(cond: Condition) -> bool:
    """Whether ``cond`` can hold only after the robot has spent at least a step in its phase: it is
    ``{in_phase_for: K}`` with K ≥ 1, an ``all`` with a guarded member, or an ``any`` whose members
    are all guarded. (A ``not`` never guards: ``{not: {in_phase_for: K}}`` holds on entry.)"""
    if cond.in_phase_for is not None:
        return cond.in_phase_for >= 1
    if cond.all_ is not None:
        return any(_guarded(c) for c in cond.all_)
    if cond.any_ is not None:
        return bool(cond.any_) and all(_guarded(c) for c in cond.any_)
    return False


def _literals(cond: Condition) -> list[tuple[Any, bool]]:
    """The plain tests ``cond`` requires (its top-level conjunction), each as (test, polarity)."""
    if cond.all_ is not None:
        return [lit for c in cond.all_ for lit in _literals(c)]
    if cond.not_ is not None and cond.not_.all_ is None and cond.not_.any_ is None:
        return [(lit, not pol) for lit, pol in _literals(cond.not_)]
    if cond.any_ is not None or cond.not_ is not None:
        return []
    return [(cond, True)]


def _exclusive(a: Condition, b: Condition) -> bool:
    """Whether ``a`` and ``b`` plainly cannot hold together: one requires a test the other requires
    false (``{flood: F}`` and ``{not: {flood: F}}``), a gradient 0 for some steps and non-zero for
    some, or above V and below W ≤ V + 1 (values are whole hop counts)."""
    for la, pa in _literals(a):
        for lb, pb in _literals(b):
            if la == lb and pa != pb:
                return True
            if not (pa and pb) or la.signal is None or la.signal != lb.signal:
                continue
            if (la.zero_for is not None and lb.nonzero_for is not None) or (
                la.nonzero_for is not None and lb.zero_for is not None
            ):
                return True
            for hi, lo in ((la, lb), (lb, la)):
                if hi.above is not None and lo.below is not None and lo.below <= hi.above + 1:
                    return True
    return False


def ping_pong(model: Scenario) -> list[str]:
    """Warnings for each pair of rules A → B and B → A that can both hold at once with nothing to
    stop a robot alternating between A and B (docs/scenario-format.md#switch-rules-that-ping-pong)."""
    rules = [
        (name, k, rule) for name, phase in model.phases.phases.items() for k, rule in enumerate(phase.switch)
    ]
    out = []
    for a, i, there in rules:
        for b, j, back in rules:
            if not (there.to == b and back.to == a and (a, i) < (b, j)):
                continue
            if _guarded(there.when) or _guarded(back.when) or _exclusive(there.when, back.when):
                continue
            out.append(
                f"phases.{a}.switch.{i}: rules {a} → {b} (phases.{a}.switch.{i}) and {b} → {a} "
                f"(phases.{b}.switch.{j}) can both hold at once, and nothing stops a robot switching "
                f"back and forth between them; guard either with in_phase_for, e.g. "
                f"when: {{all: [..., {{in_phase_for: 50}}]}}"
            )
    return out


def world_info(model: Scenario) -> WorldInfo:
    """What behaviour nodes are checked against when their trees parse."""
    return WorldInfo(
        signals={name: spec.kind for name, spec in model.signals.items()},
        roles=model.swarm.roles,
        robots=model.swarm.robots,
        pullers=model.swarm.pullers,
        phases=tuple(model.phases.phases),
    )


def _phase_tree_path(phase: PhaseSpec, pname: str) -> KeyPath:
    """Where a phase names its tree: ``phases.P.tree``, or ``phases.P.tree.name`` in the long form."""
    base: KeyPath = ("phases", pname, "tree")
    return base if isinstance(phase.tree_ref, str) else (*base, "name")


def _parse_trees(
    model: Scenario, library: TreeLibrary, errors: list[ScenarioError], notes: list[str]
) -> tuple[dict[str, TreeSpec], dict[str, dict[str, ParamValue]]]:
    """Parse every phase's tree with the parameters the phase sets; then every inline tree nothing
    used, so a typo in a tree that is not wired up yet is still reported (its spec is not kept; it
    earns a warning). Returns the trees by key (:func:`tree_key`) and each phase's settings."""
    from swarmbt.bt.spec import parse_named_tree

    world = world_info(model)
    trees: dict[str, TreeSpec] = {}
    settings: dict[str, dict[str, ParamValue]] = {}
    failed: set[str] = set()
    for pname, phase in model.phases.phases.items():
        key = phase.tree
        if key in failed:
            continue
        try:
            data, key_path = library(phase.tree_name, _phase_tree_path(phase, pname))
            parsed = parse_named_tree(
                phase.tree_name,
                data,
                key_path,
                resolve=library,
                world=world,
                settings=phase.tree_with,
                settings_path=("phases", pname, "tree", "with"),
            )
        except ScenarioError as exc:
            failed.add(key)
            errors.extend(_explain_tree_error(exc, pname, phase, library, world))
            continue
        settings[pname] = dict(parsed.settings)
        trees.setdefault(tree_key(phase.tree_name, dict(parsed.settings)), parsed.spec)
    for name in sorted(set(library.inline) - library.resolved):
        notes.append(f"trees.{name}: tree '{name}' is not used by any phase or subtree")
        try:
            parse_named_tree(name, library.inline[name], ("trees", name), resolve=library, world=world)
        except ScenarioError as exc:
            errors.append(exc)
    return trees, settings


def _explain_tree_error(
    exc: ScenarioError, pname: str, phase: PhaseSpec, library: TreeLibrary, world: WorldInfo
) -> list[ScenarioError]:
    """The errors to report for a phase whose tree failed with ``exc``.

    If library trees under this phase need signals or roles the scenario lacks, one error per
    missing declaration at the phase's ``tree:``, saying what to declare -- and ``exc`` too
    unless it lies in a library tree (then it is what those errors explain). Otherwise ``exc``.
    """
    from swarmbt.bt.spec import parse_named_tree
    from swarmbt.scenario.needs import tree_needs

    def in_library(path: KeyPath) -> bool:
        return len(path) > 1 and path[0] == "trees" and path[1] in library.used_library()

    try:
        data, key_path = library(phase.tree_name, _phase_tree_path(phase, pname))
        parsed = parse_named_tree(
            phase.tree_name, data, key_path, resolve=library, world=None, settings=phase.tree_with,
            settings_path=("phases", pname, "tree", "with"),
        )
    except ScenarioError as probe:
        # A mistake that holds in any scenario: report it; a library node's complaint about this
        # scenario's signals waits until the tree parses, when it can be explained at the phase.
        if (tuple(probe.path), probe.message) == (tuple(exc.path), exc.message):
            return [exc]
        return [probe] if in_library(tuple(exc.path)) else [exc, probe]

    def from_library(leaf: LeafSpec) -> bool:
        return in_library(leaf.path)

    needs = tree_needs(parsed.spec, from_library)
    at: KeyPath = ("phases", pname, "tree")
    tree = f"tree '{phase.tree_name}'"
    found: list[ScenarioError] = []
    for signal in sorted(needs.signals):
        kinds = needs.signals[signal]
        leaf = needs.signal_users[signal]
        who = _user(leaf, phase.tree_name)
        declared = world.signals.get(signal)
        example = _declaration_example(signal, kinds[0], world.roles)
        if declared is None:
            found.append(
                ScenarioError(
                    f"{tree} needs the {' or '.join(kinds)} '{signal}' ({who}), which this scenario does "
                    f"not declare: declare it under signals:, e.g. {example}",
                    at,
                )
            )
        elif declared not in kinds:
            found.append(
                ScenarioError(
                    f"{tree} needs '{signal}' to be a {' or '.join(kinds)} ({who}), but signals.{signal} "
                    f"declares a {declared}: declare it as {example}",
                    at,
                )
            )
    for role in sorted(needs.roles):
        if role not in world.roles:
            who = _user(needs.roles[role], phase.tree_name)
            listed = ", ".join([*world.roles, role])
            found.append(
                ScenarioError(
                    f"{tree} needs the role '{role}' ({who}), which swarm.roles does not list: "
                    f"add it, e.g. roles: [{listed}]",
                    at,
                )
            )
    if not found:
        return [exc]
    if not in_library(tuple(exc.path)):
        found.append(exc)
    return found


def _user(leaf: LeafSpec, root: str) -> str:
    """``node 'emit_flood' in library tree 'adaptive_sweeper'``: who needs a signal or role."""
    where = str(leaf.path[1]) if len(leaf.path) > 1 else root
    tree = f"library tree '{where}'" if where == root else f"its subtree '{where}'"
    return f"node '{leaf.node.name or leaf.node.__name__}' in {tree}"


def _declaration_example(signal: str, kind: str, roles: tuple[str, ...]) -> str:
    if kind == "flood":
        return f"{signal}: {{flood: {{}}}}"
    sources = ", ".join(source_predicates(roles))
    return f"{signal}: {{gradient: {{source: SOURCE}}}} with SOURCE one of {sources}"


def check_scenario(
    model: Scenario,
    data: Mapping[str, Any],
    positions: PositionMap,
    *,
    library_dir: Path | None = LIBRARY_DIR,
) -> CheckResult:
    """Run every cross-reference check; raise one (combined) :class:`ScenarioError`, or return the
    parsed trees and the warnings. Warnings are also issued as :class:`ScenarioWarning`.

    ``positions`` gains the positions of any library tree that was read.
    """
    food_errors, food_notes = food_problems(model)
    errors = _signal_errors(model) + _phase_errors(model) + _fault_errors(model) + world_errors(model) + food_errors
    inline = data.get("trees") or {}
    library = TreeLibrary(inline if isinstance(inline, Mapping) else {}, positions, library_dir)
    notes = [
        f"phases.{p}: phase '{p}' is unreachable: no switch rule leads to it from the initial phase "
        f"'{model.phases.initial}'"
        for p in unreachable_phases(model)
    ] + ping_pong(model) + food_notes
    trees, settings = _parse_trees(model, library, errors, notes)
    if errors:
        raise combine(errors)
    for note in notes:
        warnings.warn(note, ScenarioWarning, stacklevel=3)
    return CheckResult(trees, tuple(notes), dict(sorted(library.used_library().items())), settings)
