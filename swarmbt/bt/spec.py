"""YAML trees -> :data:`TreeSpec`: the checked, executor-independent description of a tree.

A tree is written by hand, so the syntax is short: every node is a one-key mapping
``{<type>: <value>}`` (plus an optional ``label: "text"`` that names it for display), or a bare
string for a leaf without parameters::

    selector:
      - sequence: [carrying, at_nest, drop_food]
      - eternal_guard:
          condition: {hears_role: {role: beacon, at_least: 2}}
          child: {timeout: {steps: 30, child: wander}}
      - subtree: explore
        label: "last resort"

The types are the composites (``sequence``, ``selector``, ``parallel``), the py_trees decorators
(``inverter``, ``success_is_failure``, ``failure_is_success``, ``failure_is_running``,
``running_is_failure``, ``running_is_success``, ``success_is_running``, ``oneshot``, ``repeat``,
``retry``, ``timeout``, ``eternal_guard``), named subtrees (``subtree: <name>``) and leaves: a
registered node name or a ``package.module:Class`` reference, with a mapping of parameters, a bare
scalar for the node's ``primary`` parameter, or nothing.

Everything is checked here, when the scenario loads, rather than when a robot first ticks the
branch: unknown names (with a did-you-mean), parameters (through the node's pydantic ``Params``),
policies, indices, counts, subtree cycles, every typed reference of a node's parameters
(:mod:`swarmbt.bt.refs`: each wrong role, signal or phase of a leaf reported at once), and the
node's own :meth:`Node.setup` against the scenario. Every :class:`~swarmbt.errors.ScenarioError`
raised here carries the key path of the offending value so that the loader can point at its file,
line and column.

**Tree parameters** (in the spirit of BehaviorTree.CPP's ports). The top of a named tree is either
its root node, or a *definition* that declares typed parameters with defaults::

    description: one line for ``swarmbt trees``
    params:
      leave_chance: {type: float, default: 0.2, description: "chance a step that a crowded beacon leaves"}
    root:
      sequence: [{hears_role: {role: beacon, at_least: 5}}, {chance: $leave_chance}, {set_role: walker}]

A parameter value written ``$NAME`` (the whole scalar) anywhere inside a leaf's parameters or a
decorator's or composite's options is replaced by the parameter's value before that node is
checked, so a value set from outside is validated exactly like one written in place. A tree exposes
its own parameters and those of every subtree it uses; one name means one parameter across that
composition (declared twice, it must be declared alike). Values are set by a phase
(``tree: {name: sweeper, with: {spring_a: 3.0}}``, see :func:`parse_named_tree`) or by a subtree
reference (``subtree: {name: sweep, with: {spring_a: $my_a}}``, where ``$my_a`` is a parameter of
the referring tree); a value set at a reference holds for the whole subtree beneath it. Errors in a
value set from outside are reported at the place that set it, not deep in the tree that uses it.

Specs are frozen dataclasses: the executors compile them, ``swarmbt tree`` renders them, and
nothing mutates them after parsing.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field, replace
from typing import Any, Literal

from pydantic import ValidationError

from swarmbt.bt.node import REGISTRY, Node, NodeParams, Registry, WorldInfo
from swarmbt.bt.refs import REF_KEY, reference_errors, references
from swarmbt.errors import ScenarioError, ScenarioErrors, combine, did_you_mean, format_key_path

KeyPath = tuple[str | int, ...]

COMPOSITES: tuple[str, ...] = ("sequence", "selector", "parallel")
SIMPLE_DECORATORS: tuple[str, ...] = (
    "inverter",
    "success_is_failure",
    "failure_is_success",
    "failure_is_running",
    "running_is_failure",
    "running_is_success",
    "success_is_running",
)
PARAM_DECORATORS: tuple[str, ...] = ("oneshot", "repeat", "retry", "timeout", "eternal_guard")
DECORATORS: tuple[str, ...] = SIMPLE_DECORATORS + PARAM_DECORATORS
KEYWORDS: tuple[str, ...] = (*COMPOSITES, *DECORATORS, "subtree", "label")

PARALLEL_POLICIES: tuple[str, ...] = ("success_on_all", "success_on_one", "success_on_selected")
ONESHOT_POLICIES: tuple[str, ...] = ("on_success", "on_completion")

# The keys each long form accepts, and which of them are required.
_LONG_FORMS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "sequence": (("memory", "children"), ("children",)),
    "selector": (("memory", "children"), ("children",)),
    "parallel": (("policy", "synchronise", "selected", "children"), ("children",)),
    "oneshot": (("policy", "child"), ("child",)),
    "repeat": (("times", "child"), ("times", "child")),
    "retry": (("times", "child"), ("times", "child")),
    "timeout": (("steps", "child"), ("steps", "child")),
    "eternal_guard": (("condition", "child"), ("condition", "child")),
}


# The keys of a tree definition (the top of a named tree that declares parameters) and of one
# parameter's declaration; the types a parameter may have.
TREE_KEYS: tuple[str, ...] = ("description", "params", "root")
PARAM_KEYS: tuple[str, ...] = ("type", "default", "description")
PARAM_TYPES: tuple[str, ...] = ("float", "int", "bool", "str")
REFERENCE = re.compile(r"\$([A-Za-z_][A-Za-z0-9_]*)")
"""``$NAME``: a parameter reference, when it is the whole of a string value."""
_PARAM_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")

ParamValue = bool | int | float | str


class FrozenParams(Mapping[str, Any]):
    """An immutable, hashable mapping: the settings of a decorator (so that specs stay hashable)."""

    __slots__ = ("_items",)

    def __init__(self, items: Mapping[str, Any] | None = None) -> None:
        self._items: dict[str, Any] = dict(items or {})

    def __getitem__(self, key: str) -> Any:
        return self._items[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __hash__(self) -> int:
        return hash(tuple(sorted(self._items.items())))

    def __repr__(self) -> str:
        return f"FrozenParams({self._items!r})"


@dataclass(frozen=True)
class LeafSpec:
    """A behaviour node with validated parameters; instantiated once per place in each runner."""

    node: type[Node]
    params: NodeParams
    label: str
    path: KeyPath


@dataclass(frozen=True)
class CompositeSpec:
    """``sequence``, ``selector`` or ``parallel`` over ``children`` (never empty)."""

    kind: Literal["sequence", "selector", "parallel"]
    children: tuple[TreeSpec, ...]
    label: str
    path: KeyPath
    memory: bool = False
    policy: str = "success_on_all"
    synchronise: bool = True
    selected: tuple[int, ...] = ()


@dataclass(frozen=True)
class DecoratorSpec:
    """A decorator over ``child``; ``params`` holds ``times``/``steps``/``policy`` where the kind has
    one, and ``condition`` the guard subtree of an ``eternal_guard``."""

    kind: str
    child: TreeSpec
    label: str
    path: KeyPath
    params: Mapping[str, Any]
    condition: TreeSpec | None = None


TreeSpec = LeafSpec | CompositeSpec | DecoratorSpec


@dataclass(frozen=True)
class TreeParam:
    """A parameter declared under a tree's ``params:``: its type, its default and what it means.

    ``tree`` is the tree that declares it and ``path`` the key path of its declaration; ``ref`` what
    a text parameter names when some node takes it as a typed reference (``signal:gradient``).
    """

    name: str
    type: str
    default: ParamValue
    description: str
    tree: str
    path: KeyPath
    ref: str | None = None

    def describe(self) -> dict[str, Any]:
        """``{"type", "default", "description"}``, as ``swarmbt trees --json`` prints it, with
        ``"x-swarmbt-ref"`` for a parameter a node takes as a reference."""
        out: dict[str, Any] = {"type": self.type, "default": self.default, "description": self.description}
        if self.ref is not None:
            out[REF_KEY] = self.ref
        return out


@dataclass(frozen=True)
class TreeDefinition:
    """The top of a named tree: its description, its declared parameters and its root node.

    A tree written as a bare root node (the original form, still the common one) has no
    description and no parameters; ``root_path`` is then the tree's own key path.
    """

    name: str
    description: str
    params: Mapping[str, TreeParam]
    root: Any
    root_path: KeyPath


@dataclass(frozen=True)
class ParsedTree:
    """A named tree parsed with the parameter values a phase gave it.

    ``params`` holds every parameter the tree exposes (its own, then its subtrees', in the order
    they were met); ``settings`` the values the phase set, converted to their declared types, with
    those equal to the default left out -- so ``{spring_a: 2.5}`` where 2.5 is the default, and no
    setting at all, describe the same tree.
    """

    spec: TreeSpec
    description: str
    params: Mapping[str, TreeParam]
    settings: Mapping[str, ParamValue]


@dataclass(frozen=True)
class _Bound:
    """A parameter value set from outside a tree, and the key path where it was set."""

    value: Any
    path: KeyPath


@dataclass
class _Scope:
    """The tree being parsed and the parameter values set for it (from a phase or a reference)."""

    definition: TreeDefinition
    bound: dict[str, _Bound] = field(default_factory=dict)

Resolver = Callable[[str, KeyPath], tuple[Any, KeyPath]]


# -- walking specs ---------------------------------------------------------------------------------


def children_of(spec: TreeSpec) -> tuple[TreeSpec, ...]:
    """The structural children of a node, in tick order.

    An ``eternal_guard`` has two: its condition (position 0, ticked first every time) and its child
    (position 1). Positions, random streams and the pre-order used by ``node_statuses`` all follow
    this order.
    """
    if isinstance(spec, CompositeSpec):
        return spec.children
    if isinstance(spec, DecoratorSpec):
        if spec.condition is not None:
            return (spec.condition, spec.child)
        return (spec.child,)
    return ()


def iter_nodes(spec: TreeSpec, position: str = "") -> Iterator[tuple[str, TreeSpec]]:
    """Every node in pre-order with its structural position (``""`` for the root, then ``"0.2.1"``)."""
    yield position, spec
    for i, child in enumerate(children_of(spec)):
        yield from iter_nodes(child, f"{position}.{i}" if position else str(i))


def iter_leaves(spec: TreeSpec) -> Iterator[LeafSpec]:
    """Every leaf in pre-order (guard conditions included)."""
    for _pos, node in iter_nodes(spec):
        if isinstance(node, LeafSpec):
            yield node


def count_nodes(spec: TreeSpec) -> int:
    """Number of nodes, guard conditions included."""
    return sum(1 for _ in iter_nodes(spec))


# -- parsing ---------------------------------------------------------------------------------------


def parse_tree(
    data: Any,
    path: KeyPath,
    *,
    resolve: Resolver,
    world: WorldInfo | None,
    registry: Registry = REGISTRY,
) -> TreeSpec:
    """Parse and check one tree.

    ``path`` is the key path of ``data`` in the scenario document; ``resolve(name, path)`` returns
    ``(data, key_path)`` of a named subtree or raises ``ScenarioError``. ``data`` may be a root node
    or a tree definition (``{description, params, root}``), whose parameters then take their
    defaults. With ``world`` None the reference checks and the nodes' own ``setup`` are skipped: what
    ``swarmbt trees`` does to describe a tree without a scenario. Raises ``ScenarioError`` with the
    key path of the first offending value.
    """
    return parse_named_tree("", data, path, resolve=resolve, world=world, registry=registry).spec


def parse_named_tree(
    name: str,
    data: Any,
    path: KeyPath,
    *,
    resolve: Resolver,
    world: WorldInfo | None,
    registry: Registry = REGISTRY,
    settings: Mapping[str, Any] | None = None,
    settings_path: KeyPath = (),
) -> ParsedTree:
    """Parse the tree called ``name`` with parameter values ``settings`` (a phase's ``with:``).

    ``settings_path`` is the key path of the ``with:`` mapping, so that an unknown parameter, a
    value of the wrong type, or a value a node refuses is reported where the user wrote it.
    """
    parser = _Parser(resolve, world, registry)
    bound = {key: _Bound(value, (*settings_path, key)) for key, value in (settings or {}).items()}
    try:
        spec, definition = parser.tree(name, data, tuple(path), (), bound, settings_path)
    except ScenarioError as exc:
        raise parser.moved(exc) from None
    kept: dict[str, ParamValue] = {}
    for key, value in (settings or {}).items():
        param = parser.declared[key]
        converted = param_value(param, value, (*settings_path, key))
        if converted != param.default:
            kept[key] = converted
    return ParsedTree(spec, definition.description, dict(parser.declared), kept)


def is_definition(data: Any) -> bool:
    """Whether the top of a named tree is a definition (``root:`` and friends), not a root node."""
    return isinstance(data, Mapping) and any(key in data for key in TREE_KEYS)


def read_definition(name: str, data: Any, path: KeyPath) -> TreeDefinition:
    """The description, declared parameters and root node at the top of the tree ``name``.

    Checks the declarations (names, types, defaults of the declared type); the root node itself is
    checked when it is parsed.
    """
    if not is_definition(data):
        return TreeDefinition(name, "", {}, data, path)
    assert isinstance(data, Mapping)
    for key in data:
        if key not in TREE_KEYS:
            raise ScenarioError(
                f"a tree that declares parameters has the keys {', '.join(TREE_KEYS)}, not {key!r}; "
                "its nodes go under 'root:'",
                (*path, str(key)),
                hint=did_you_mean(str(key), TREE_KEYS),
            )
    if "root" not in data:
        raise ScenarioError("a tree with a description or params puts its nodes under 'root:'", path)
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ScenarioError(f"description is text, not {_kind_of(description)}", (*path, "description"))
    raw = data.get("params") or {}
    if not isinstance(raw, Mapping):
        raise ScenarioError(
            f"params maps each parameter name to {{type, default, description}}, not {_kind_of(raw)}",
            (*path, "params"),
        )
    params = {}
    for pname, decl in raw.items():
        params[str(pname)] = _declaration(name, pname, decl, (*path, "params", str(pname)))
    return TreeDefinition(name, " ".join(description.split()), params, data["root"], (*path, "root"))


def _declaration(tree: str, name: Any, decl: Any, path: KeyPath) -> TreeParam:
    if not isinstance(name, str) or not _PARAM_NAME.fullmatch(name):
        raise ScenarioError(
            f"parameter names are letters, digits and '_', starting with a letter or '_', not {name!r}", path
        )
    if not isinstance(decl, Mapping):
        raise ScenarioError(
            f"declare parameter '{name}' as {{type: float, default: 1.0, description: ...}}, "
            f"not {_kind_of(decl)}",
            path,
        )
    for key in decl:
        if key not in PARAM_KEYS:
            raise ScenarioError(
                f"a parameter declaration has the keys {', '.join(PARAM_KEYS)}, not {key!r}",
                (*path, str(key)),
                hint=did_you_mean(str(key), PARAM_KEYS),
            )
    for key in ("type", "default"):
        if key not in decl:
            raise ScenarioError(f"parameter '{name}' needs '{key}'", path)
    kind = decl["type"]
    if kind not in PARAM_TYPES:
        raise ScenarioError(
            f"unknown parameter type {kind!r}; one of {', '.join(PARAM_TYPES)}",
            (*path, "type"),
            hint=did_you_mean(str(kind), PARAM_TYPES),
        )
    description = decl.get("description", "")
    if not isinstance(description, str):
        raise ScenarioError(f"description is text, not {_kind_of(description)}", (*path, "description"))
    param = TreeParam(name, kind, "", " ".join(description.split()), tree, path)
    default = param_value(param, decl["default"], (*path, "default"), what="its default")
    return replace(param, default=default)


def param_value(param: TreeParam, value: Any, path: KeyPath, *, what: str = "") -> ParamValue:
    """``value`` as parameter ``param``'s type (an integer is accepted for a float), or an error at
    ``path``. Strict like every other key: ``"3"`` is not a number and ``true`` is not an integer."""
    ok: bool
    if param.type == "float":
        ok = isinstance(value, int | float) and not isinstance(value, bool)
        if ok and not math.isfinite(value):
            raise ScenarioError(f"parameter '{param.name}' must be a finite number, got {value!r}", path)
    elif param.type == "int":
        ok = isinstance(value, int) and not isinstance(value, bool)
        if isinstance(value, float) and math.isfinite(value) and value.is_integer():
            raise ScenarioError(
                f"parameter '{param.name}' is a whole number: write {int(value)}, not {value!r}", path
            )
    elif param.type == "bool":
        ok = isinstance(value, bool)
    else:
        ok = isinstance(value, str)
    if not ok:
        owner = f" of tree '{param.tree}'" if param.tree else ""
        shown = _kind_of(value)
        if isinstance(value, str | int | float) and not isinstance(value, bool):
            shown += f" {value!r}"
        subject = f"; {what} is {shown}" if what else f", not {shown}"
        raise ScenarioError(
            f"parameter '{param.name}'{owner} takes {_TYPE_WORDS[param.type]} ({param.type}){subject}", path
        )
    return float(value) if param.type == "float" else value


_TYPE_WORDS = {"float": "a number", "int": "a whole number", "bool": "true or false", "str": "text"}


class _Parser:
    def __init__(self, resolve: Resolver, world: WorldInfo | None, registry: Registry) -> None:
        self.resolve = resolve
        self.world = world
        self.registry = registry
        self.scope: _Scope | None = None
        # every parameter met so far (first declaration of each name), and the names exposed by
        # each tree being parsed (innermost last), to check the values set at each entry
        self.declared: dict[str, TreeParam] = {}
        self._exposed: list[set[str]] = []
        # where a $NAME was replaced by a value set from outside: the parameter and where it was set
        self.sites: dict[KeyPath, tuple[TreeParam, KeyPath]] = {}
        # where every $NAME was replaced, set from outside or not: to learn what a text parameter names
        self.uses: dict[KeyPath, TreeParam] = {}

    # trees and their parameters -------------------------------------------------------------------

    def tree(
        self,
        name: str,
        data: Any,
        path: KeyPath,
        chain: tuple[str, ...],
        bound: Mapping[str, _Bound],
        settings_path: KeyPath,
    ) -> tuple[TreeSpec, TreeDefinition]:
        """Parse the named tree ``data`` with the values ``bound`` set for it (and those its parent
        had, which reach every subtree); check each value against the declaration that claims it."""
        definition = read_definition(name, data, path)
        outer = self.scope
        values = dict(outer.bound) if outer is not None else {}
        values.update(bound)
        for pname, param in definition.params.items():
            self.declare(param)
            if pname in values:
                given = values[pname]
                values[pname] = _Bound(param_value(param, given.value, given.path), given.path)
        self.scope = _Scope(definition, values)
        self._exposed.append(set())
        try:
            spec = self.node(definition.root, definition.root_path, chain)
        finally:
            self.scope = outer
            exposed = self._exposed.pop() | set(definition.params)
        if self._exposed:
            self._exposed[-1] |= exposed
        for key in bound:
            if key not in exposed:
                listed = ", ".join(sorted(exposed)) or "none"
                raise ScenarioError(
                    f"tree '{name}' has no parameter '{key}' (its parameters: {listed})",
                    (*settings_path, key),
                    hint=did_you_mean(str(key), exposed),
                )
        return spec, definition

    def declare(self, param: TreeParam) -> None:
        known = self.declared.get(param.name)
        if known is None:
            self.declared[param.name] = param
        elif (known.type, known.default) != (param.type, param.default):
            raise ScenarioError(
                f"parameter '{param.name}' is declared by tree '{known.tree}' as {known.type} "
                f"(default {known.default!r}) and here as {param.type} (default {param.default!r}): one "
                "name is one parameter across a tree and its subtrees, so declare it alike or rename it",
                param.path,
            )

    def substitute(self, value: Any, path: KeyPath) -> Any:
        """``value`` with every ``$NAME`` string in it replaced by that parameter's value."""
        if isinstance(value, str) and value.startswith("$"):
            return self.lookup(value, path).value
        if isinstance(value, Mapping):
            return {k: self.substitute(v, (*path, k)) for k, v in value.items()}
        if isinstance(value, list):
            return [self.substitute(v, (*path, i)) for i, v in enumerate(value)]
        return value

    def lookup(self, text: str, path: KeyPath) -> _Bound:
        """The value of the reference ``text`` in the tree being parsed (recorded for errors)."""
        match = REFERENCE.fullmatch(text)
        if match is None:
            raise ScenarioError(
                f"{text!r} is not a parameter reference: '$' then a declared parameter's name, as the "
                "whole value",
                path,
            )
        pname = match.group(1)
        definition = self.scope.definition if self.scope is not None else None
        declared = definition.params if definition is not None else {}
        if pname not in declared:
            tree = f"tree '{definition.name}'" if definition is not None and definition.name else "this tree"
            listed = ", ".join(declared) or "none"
            raise ScenarioError(
                f"{text} names no parameter of {tree} (its parameters: {listed}); declare it under "
                "params: beside the tree's root",
                path,
                hint=did_you_mean(pname, declared),
            )
        param = declared[pname]
        self.uses[path] = param
        assert self.scope is not None
        given = self.scope.bound.get(pname)
        if given is None:
            self.sites.pop(path, None)
            return _Bound(param.default, param.path)
        self.sites[path] = (param, given.path)
        return given

    def moved(self, exc: ScenarioError) -> ScenarioError:
        """``exc`` moved to where the user set the value it complains about, if it is one (each of
        several errors on its own)."""
        if isinstance(exc, ScenarioErrors):
            return combine([self.moved(e) for e in exc.errors])
        error_path = tuple(exc.path)
        for n in range(len(error_path), 0, -1):
            site = self.sites.get(error_path[:n])
            if site is not None:
                param, set_at = site
                return ScenarioError(
                    f"parameter '{param.name}' of tree '{param.tree}' is used at "
                    f"{format_key_path(error_path[:n])}, where {exc.message}",
                    set_at,
                    hint=exc.hint,
                )
        return exc

    # one node ------------------------------------------------------------------------------------

    def node(self, data: Any, path: KeyPath, chain: tuple[str, ...]) -> TreeSpec:
        if isinstance(data, str):
            return self.bare(data, path)
        if not isinstance(data, Mapping):
            raise ScenarioError(
                f"a tree node is a mapping like {{sequence: [...]}} or a node name, not {_kind_of(data)}",
                path,
            )
        if not data:
            raise ScenarioError("an empty mapping is not a tree node", path)
        for key in data:
            if not isinstance(key, str):
                raise ScenarioError(f"tree node keys are names, not {_kind_of(key)} {key!r}", path)
        label = ""
        if "label" in data:
            raw = data["label"]
            if not isinstance(raw, str) or not raw.strip():
                raise ScenarioError("label must be a non-empty string", (*path, "label"))
            label = raw
        kinds = [k for k in data if k != "label"]
        if not kinds:
            raise ScenarioError("a tree node needs a type key besides 'label'", path)
        if len(kinds) > 1:
            listed = ", ".join(f"'{k}'" for k in kinds)
            raise ScenarioError(
                f"a tree node has exactly one type key (and an optional 'label'), found {listed}; "
                "put several nodes in a sequence or selector",
                (*path, kinds[1]),
            )
        kind = kinds[0]
        value = data[kind]
        vpath = (*path, kind)
        spec: TreeSpec
        if kind in COMPOSITES:
            spec = self.composite(kind, value, path, vpath, label, chain)
        elif kind in SIMPLE_DECORATORS:
            child = self.node(value, vpath, chain)
            spec = DecoratorSpec(kind, child, label, path, FrozenParams())
        elif kind in PARAM_DECORATORS:
            spec = self.decorator(kind, value, path, vpath, label, chain)
        elif kind == "subtree":
            spec = self.subtree(value, vpath, chain)
            if label:
                spec = replace(spec, label=label)
        else:
            spec = self.leaf(kind, value, path, vpath, label)
        return spec

    def bare(self, name: str, path: KeyPath) -> TreeSpec:
        if name in COMPOSITES:
            raise ScenarioError(f"'{name}' needs children: {{{name}: [...]}}", path)
        if name in DECORATORS:
            raise ScenarioError(f"'{name}' decorates a child: {{{name}: ...}}", path)
        if name in ("subtree", "label"):
            raise ScenarioError(f"'{name}' needs a value: {{{name}: ...}}", path)
        return self.leaf(name, None, path, path, "", bare=True)

    # composites ----------------------------------------------------------------------------------

    def composite(
        self, kind: str, value: Any, path: KeyPath, vpath: KeyPath, label: str, chain: tuple[str, ...]
    ) -> CompositeSpec:
        if isinstance(value, list):
            options: Mapping[str, Any] = {"children": value}
            cpath = vpath
        elif isinstance(value, Mapping):
            options = self.options(kind, value, vpath)
            cpath = (*vpath, "children")
        else:
            raise ScenarioError(
                f"{kind} takes a list of children, or a mapping with 'children', not {_kind_of(value)}",
                vpath,
            )
        raw_children = options["children"]
        if not isinstance(raw_children, list):
            raise ScenarioError(f"{kind} children must be a list, not {_kind_of(raw_children)}", cpath)
        if not raw_children:
            raise ScenarioError(f"{kind} needs at least one child", cpath)
        children = self.children(raw_children, cpath, chain)
        memory = False
        if "memory" in options:
            memory = _bool(options["memory"], (*vpath, "memory"))
        if kind != "parallel":
            return CompositeSpec(kind, children, label, path, memory=memory)  # type: ignore[arg-type]

        policy = options.get("policy", "success_on_all")
        if policy not in PARALLEL_POLICIES:
            raise ScenarioError(
                f"unknown parallel policy {policy!r}; one of {', '.join(PARALLEL_POLICIES)}",
                (*vpath, "policy"),
                hint=did_you_mean(str(policy), PARALLEL_POLICIES),
            )
        if policy == "success_on_one":
            # py_trees' SuccessOnOne never synchronises: every child is ticked every time.
            synchronise = False
            if "synchronise" in options and _bool(options["synchronise"], (*vpath, "synchronise")):
                raise ScenarioError(
                    "success_on_one never synchronises (py_trees ticks every child each time); "
                    "drop 'synchronise'",
                    (*vpath, "synchronise"),
                )
        else:
            synchronise = True
            if "synchronise" in options:
                synchronise = _bool(options["synchronise"], (*vpath, "synchronise"))
        selected: tuple[int, ...] = ()
        if policy == "success_on_selected":
            if "selected" not in options:
                raise ScenarioError(
                    "success_on_selected needs 'selected': the indices of the children that must succeed",
                    vpath,
                )
            selected = self.selected(options["selected"], len(children), (*vpath, "selected"))
        elif "selected" in options:
            raise ScenarioError(
                f"'selected' only applies to policy success_on_selected (this parallel is {policy})",
                (*vpath, "selected"),
            )
        return CompositeSpec(
            "parallel",
            children,
            label,
            path,
            policy=policy,
            synchronise=synchronise,
            selected=selected,
        )

    def children(self, raw: list[Any], path: KeyPath, chain: tuple[str, ...]) -> tuple[TreeSpec, ...]:
        """Every child parsed; the errors of all of them reported together, so a tree with a bad
        parameter in three nodes is fixed in one pass, not three."""
        out: list[TreeSpec] = []
        errors: list[ScenarioError] = []
        for i, child in enumerate(raw):
            try:
                out.append(self.node(child, (*path, i), chain))
            except ScenarioError as exc:
                errors.append(exc)
        if errors:
            raise combine(errors)
        return tuple(out)

    @staticmethod
    def selected(value: Any, n: int, path: KeyPath) -> tuple[int, ...]:
        if not isinstance(value, list) or not value:
            raise ScenarioError("'selected' is a non-empty list of child indices", path)
        out: list[int] = []
        for i, v in enumerate(value):
            if not isinstance(v, int) or isinstance(v, bool):
                raise ScenarioError(f"a child index is an integer, not {_kind_of(v)}", (*path, i))
            if not 0 <= v < n:
                raise ScenarioError(
                    f"child index {v} is out of range: this parallel has {n} children (0..{n - 1})",
                    (*path, i),
                )
            if v in out:
                raise ScenarioError(f"child index {v} is selected twice", (*path, i))
            out.append(v)
        return tuple(out)

    # decorators ----------------------------------------------------------------------------------

    def decorator(
        self, kind: str, value: Any, path: KeyPath, vpath: KeyPath, label: str, chain: tuple[str, ...]
    ) -> DecoratorSpec:
        if not isinstance(value, Mapping):
            keys = ", ".join(_LONG_FORMS[kind][0])
            raise ScenarioError(f"{kind} takes a mapping with {keys}, not {_kind_of(value)}", vpath)
        options = self.options(kind, value, vpath)
        params: dict[str, Any] = {}
        condition: TreeSpec | None = None
        if kind == "oneshot":
            policy = options.get("policy", "on_success")
            if policy not in ONESHOT_POLICIES:
                raise ScenarioError(
                    f"unknown oneshot policy {policy!r}; one of {', '.join(ONESHOT_POLICIES)}",
                    (*vpath, "policy"),
                    hint=did_you_mean(str(policy), ONESHOT_POLICIES),
                )
            params["policy"] = policy
        elif kind in ("repeat", "retry", "timeout"):
            key = "steps" if kind == "timeout" else "times"
            params[key] = _count(options[key], (*vpath, key))
        elif kind == "eternal_guard":
            condition = self.node(options["condition"], (*vpath, "condition"), chain)
        child = self.node(options["child"], (*vpath, "child"), chain)
        return DecoratorSpec(kind, child, label, path, FrozenParams(params), condition)

    @staticmethod
    def long_form(kind: str, value: Mapping[str, Any], vpath: KeyPath) -> Mapping[str, Any]:
        allowed, required = _LONG_FORMS[kind]
        for key in value:
            if key not in allowed:
                raise ScenarioError(
                    f"{kind} has no option {key!r}; its options are {', '.join(allowed)}",
                    (*vpath, key),
                    hint=did_you_mean(str(key), allowed),
                )
        for key in required:
            if key not in value:
                raise ScenarioError(f"{kind} needs '{key}'", vpath)
        return value

    def options(self, kind: str, value: Mapping[str, Any], vpath: KeyPath) -> Mapping[str, Any]:
        """The long form's options, checked, with ``$NAME`` replaced in all but the child nodes."""
        checked = self.long_form(kind, value, vpath)
        nodes = ("children", "child", "condition")
        return {k: v if k in nodes else self.substitute(v, (*vpath, k)) for k, v in checked.items()}

    # subtrees ------------------------------------------------------------------------------------

    def subtree(self, value: Any, vpath: KeyPath, chain: tuple[str, ...]) -> TreeSpec:
        """``subtree: NAME`` or ``subtree: {name: NAME, with: {PARAM: VALUE}}``; a ``$PARAM`` value
        in ``with`` is this tree's parameter, passed down."""
        settings: Mapping[str, Any] = {}
        settings_path: KeyPath = (*vpath, "with")
        name = value
        if isinstance(value, Mapping):
            for key in value:
                if key not in ("name", "with"):
                    raise ScenarioError(
                        f"a subtree reference has the keys name and with, not {key!r}",
                        (*vpath, str(key)),
                        hint=did_you_mean(str(key), ("name", "with")),
                    )
            if "name" not in value:
                raise ScenarioError("a subtree reference needs 'name'", vpath)
            name = value["name"]
            raw = value.get("with") or {}
            if not isinstance(raw, Mapping):
                raise ScenarioError(
                    f"with maps parameter names to values, not {_kind_of(raw)}", settings_path
                )
            settings = raw
            vpath = (*vpath, "name")
        if not isinstance(name, str) or not name:
            raise ScenarioError(f"subtree takes a tree name, not {_kind_of(name)}", vpath)
        if name in chain:
            cycle = " -> ".join((*chain[chain.index(name) :], name))
            raise ScenarioError(f"subtree cycle: {cycle}", vpath)
        bound: dict[str, _Bound] = {}
        for key, given in settings.items():
            kpath = (*settings_path, key)
            if not isinstance(key, str):
                raise ScenarioError(f"parameter names are strings, not {_kind_of(key)} {key!r}", settings_path)
            if isinstance(given, str) and given.startswith("$"):
                bound[key] = self.lookup(given, kpath)
            else:
                bound[key] = _Bound(given, kpath)
        data, tpath = self.resolve(name, vpath)
        spec, _definition = self.tree(name, data, tuple(tpath), (*chain, name), bound, settings_path)
        return spec

    # leaves --------------------------------------------------------------------------------------

    def leaf(
        self, name: str, value: Any, path: KeyPath, vpath: KeyPath, label: str, *, bare: bool = False
    ) -> LeafSpec:
        if ":" in name or name in self.registry:
            cls = self.registry.get(name, vpath)
        else:
            raise ScenarioError(
                f"unknown tree node '{name}': not a composite, decorator, subtree or behaviour node",
                vpath,
                hint=did_you_mean(name, [*self.registry.names(), *KEYWORDS]),
            )
        shorthand = False
        value = self.substitute(value, vpath)
        if value is None:
            raw: dict[str, Any] = {}
        elif isinstance(value, Mapping):
            raw = dict(value)
        elif cls.primary is not None:
            raw = {cls.primary: value}
            shorthand = True
        else:
            names = ", ".join(cls.Params.model_fields) or "none"
            raise ScenarioError(
                f"node '{name}' takes its parameters as a mapping (it has no primary parameter; "
                f"parameters: {names}), not {_kind_of(value)}",
                vpath,
            )

        def where(loc: tuple[str | int, ...]) -> KeyPath:
            if bare:
                return vpath
            if shorthand and loc and loc[0] == cls.primary:
                return (*vpath, *loc[1:])
            return (*vpath, *loc)

        params = self.params(cls, name, raw, where)
        self.note_references(params, where)
        if self.world is None:
            return LeafSpec(cls, params, label, path)
        wrong = reference_errors(params, self.world)
        if wrong:
            raise combine([ScenarioError(e.message, where(tuple(e.path)), e.location, e.hint) for e in wrong])
        try:
            cls(params).setup(self.world)
        except ScenarioError as exc:
            # The node names the parameter relative to its params; anchor it in the document.
            raise ScenarioError(exc.message, where(tuple(exc.path)), exc.location, exc.hint) from None
        return LeafSpec(cls, params, label, path)

    def note_references(self, params: NodeParams, where: Callable[[tuple[str | int, ...]], KeyPath]) -> None:
        """Record on each tree parameter that fills a typed reference what it must name (the first
        such use wins), so ``swarmbt trees --json`` can say so."""
        for ref, _name, loc in references(params):
            param = self.uses.get(where(loc))
            if param is None:
                continue
            known = self.declared.get(param.name)
            if known is not None and known.ref is None:
                self.declared[param.name] = replace(known, ref=ref.tag)

    @staticmethod
    def params(
        cls: type[Node],
        name: str,
        raw: dict[str, Any],
        where: Callable[[tuple[str | int, ...]], KeyPath],
    ) -> NodeParams:
        for key in raw:
            if not isinstance(key, str):
                raise ScenarioError(f"parameter names are strings, not {_kind_of(key)} {key!r}", where(()))
        try:
            text = json.dumps(raw, allow_nan=True)
        except (TypeError, ValueError) as exc:
            raise ScenarioError(f"parameters of '{name}' must be plain values: {exc}", where(())) from None
        try:
            # JSON-mode validation: YAML gives lists where a node declares tuples, and strict
            # JSON validation accepts arrays for both while still refusing "3" for a number.
            return cls.Params.model_validate_json(text)
        except ValidationError as exc:
            raise _param_error(cls, name, raw, exc, where) from None


def _param_error(
    cls: type[Node],
    name: str,
    raw: Mapping[str, Any],
    exc: ValidationError,
    where: Callable[[tuple[str | int, ...]], KeyPath],
) -> ScenarioError:
    errors = exc.errors(include_url=False)
    rank = {"extra_forbidden": 0, "missing": 1}
    errors.sort(key=lambda e: rank.get(str(e["type"]), 2))
    err = errors[0]
    loc = tuple(err["loc"])
    more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
    fields = list(cls.Params.model_fields)
    if err["type"] == "extra_forbidden":
        known = ", ".join(fields) or "none"
        return ScenarioError(
            f"node '{name}' has no parameter '{loc[0]}' (its parameters: {known}){more}",
            where(loc),
            hint=did_you_mean(str(loc[0]), fields),
        )
    if err["type"] == "missing":
        if len(loc) == 1:
            return ScenarioError(f"node '{name}' needs parameter '{loc[0]}'{more}", where(()))
        return ScenarioError(f"node '{name}': {'.'.join(map(str, loc))} is required{more}", where(loc[:-1]))
    value = err.get("input")
    shown = f" (got {value!r})" if not isinstance(value, Mapping | list) else ""
    pname = ".".join(str(p) for p in loc) or "parameters"
    return ScenarioError(f"node '{name}' parameter {pname}: {err['msg']}{shown}{more}", where(loc))


def _bool(value: Any, path: KeyPath) -> bool:
    if not isinstance(value, bool):
        raise ScenarioError(f"expected true or false, not {_kind_of(value)} {value!r}", path)
    return value


def _count(value: Any, path: KeyPath) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        if isinstance(value, float) and math.isfinite(value) and value.is_integer():
            raise ScenarioError(f"expected a whole number, not {value!r} (write {int(value)})", path)
        raise ScenarioError(f"expected a whole number >= 1, not {_kind_of(value)} {value!r}", path)
    if value < 1:
        raise ScenarioError(f"must be at least 1, got {value}", path)
    return value


def _kind_of(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list | tuple):
        return "a list"
    if isinstance(value, Mapping):
        return "a mapping"
    return type(value).__name__
