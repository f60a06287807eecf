"""Typed references: node parameters that name a role, a signal or a phase of the scenario.

A node declares what its text parameters refer to in their types, and the tree loader checks every
reference against the scenario's :class:`~swarmbt.bt.node.WorldInfo` in one place, so no node's
``setup`` repeats the check and every misspelt name gets the same message and did-you-mean::

    class Params(NodeParams):
        signal: GradientRef = Field(description="a gradient declared under signals:")
        roles: list[RoleRef] | None = Field(default=None, description="...")

The aliases are ``typing.Annotated[str, Reference(...)]``: to pydantic and mypy they are plain
``str``. A reference may sit anywhere in a parameter's type (inside a list, a union with None, a
nested model); :func:`reference_errors` finds it by walking the type beside the value. The JSON
Schema of a ``Params`` model marks each one with ``"x-swarmbt-ref"`` (``role``, ``phase``,
``signal:gradient``, ``signal:flood``, ``signal:any``), as ``swarmbt behaviors --json`` does.
"""

from __future__ import annotations

import types
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any, Literal, Union, get_args, get_origin

from pydantic import BaseModel

from swarmbt.errors import ScenarioError, did_you_mean

if TYPE_CHECKING:
    from pydantic import GetJsonSchemaHandler
    from pydantic.json_schema import JsonSchemaValue
    from pydantic_core import CoreSchema

    from swarmbt.bt.node import WorldInfo

Loc = tuple[str | int, ...]
REF_KEY = "x-swarmbt-ref"
"""The key that marks a reference in a JSON Schema and in a node's description."""


@dataclass(frozen=True)
class Reference:
    """What a text parameter names: a role, a phase, or a signal of one of ``kinds`` (empty: any)."""

    what: Literal["role", "signal", "phase"]
    kinds: tuple[str, ...] = ()

    @property
    def tag(self) -> str:
        """``role``, ``phase`` or ``signal:KIND`` (``signal:any``), as the JSON Schema shows it."""
        if self.what != "signal":
            return self.what
        return f"signal:{'|'.join(self.kinds) or 'any'}"

    def error(self, name: str, world: WorldInfo, loc: Loc) -> ScenarioError | None:
        """Why ``name`` does not refer to what this reference wants in ``world`` (None: it does)."""
        if self.what == "role":
            if name in world.roles:
                return None
            return ScenarioError(
                f"unknown role '{name}' (roles: {', '.join(world.roles)})", loc, hint=did_you_mean(name, world.roles)
            )
        if self.what == "phase":
            if name in world.phases:
                return None
            declared = ", ".join(world.phases) or "none"
            return ScenarioError(
                f"unknown phase '{name}' (phases: {declared})", loc, hint=did_you_mean(name, world.phases)
            )
        return self._signal_error(name, world, loc)

    def _signal_error(self, name: str, world: WorldInfo, loc: Loc) -> ScenarioError | None:
        kind = world.signals.get(name)
        if kind is None:
            declared = ", ".join(sorted(world.signals)) or "none"
            return ScenarioError(
                f"unknown signal '{name}' (declared signals: {declared})", loc, hint=did_you_mean(name, world.signals)
            )
        if not self.kinds or kind in self.kinds:
            return None
        wanted = " or ".join(self.kinds)
        same_kind = sorted(n for n, k in world.signals.items() if k in self.kinds)
        hint = did_you_mean(name, same_kind)
        if hint is None:
            hint = f"declared {wanted} signals: {', '.join(same_kind) or 'none'}"
        return ScenarioError(f"signal '{name}' is a {kind}; this node needs a {wanted}", loc, hint=hint)

    def __get_pydantic_json_schema__(self, schema: CoreSchema, handler: GetJsonSchemaHandler) -> JsonSchemaValue:
        out = handler(schema)
        out[REF_KEY] = self.tag
        return out


RoleRef = Annotated[str, Reference("role")]
"""The name of one of the scenario's roles (``swarm.roles``)."""
PhaseRef = Annotated[str, Reference("phase")]
"""The name of one of the scenario's phases."""
SignalRef = Annotated[str, Reference("signal")]
"""The name of a signal declared under ``signals:``, of either kind."""
GradientRef = Annotated[str, Reference("signal", ("gradient",))]
"""The name of a gradient declared under ``signals:``."""
FloodRef = Annotated[str, Reference("signal", ("flood",))]
"""The name of a flood declared under ``signals:``."""


def reference_errors(params: BaseModel, world: WorldInfo) -> list[ScenarioError]:
    """One error per reference in ``params`` that ``world`` does not declare, in field order, each
    with the key path of the value relative to the parameters (``("roles", 1)``)."""
    errors = []
    for ref, name, loc in references(params):
        error = ref.error(name, world, loc)
        if error is not None:
            errors.append(error)
    return errors


def references(params: BaseModel) -> Iterator[tuple[Reference, str, Loc]]:
    """Every reference in ``params``: what it must name, the name given, and where it stands."""
    for fname, info in type(params).model_fields.items():
        value = getattr(params, fname)
        for meta in info.metadata:
            if isinstance(meta, Reference) and isinstance(value, str):
                yield meta, value, (fname,)
        yield from _walk(info.annotation, value, (fname,))


def field_reference(annotation: Any, metadata: Sequence[Any] = ()) -> Reference | None:
    """The first reference in a parameter's type (its field ``metadata`` first), or None."""
    for meta in metadata:
        if isinstance(meta, Reference):
            return meta
    origin = get_origin(annotation)
    if origin is Annotated:
        base, *extra = get_args(annotation)
        return field_reference(base, extra)
    for arg in get_args(annotation):
        found = field_reference(arg)
        if found is not None:
            return found
    return None


def _walk(tp: Any, value: Any, loc: Loc) -> Iterator[tuple[Reference, str, Loc]]:
    origin = get_origin(tp)
    if origin is Annotated:
        base, *meta = get_args(tp)
        if isinstance(value, str):
            for m in meta:
                if isinstance(m, Reference):
                    yield m, value, loc
        yield from _walk(base, value, loc)
    elif origin is Union or origin is types.UnionType:
        seen: set[tuple[Loc, Reference]] = set()
        for arg in get_args(tp):  # a value fits one branch; guard against overlapping branches
            for found in _walk(arg, value, loc):
                if (found[2], found[0]) not in seen:
                    seen.add((found[2], found[0]))
                    yield found
    elif origin in (list, tuple, set, frozenset, Sequence) and isinstance(value, list | tuple):
        args = get_args(tp)
        variadic = origin is not tuple or (len(args) == 2 and args[1] is Ellipsis)
        for i, item in enumerate(value):
            item_type = args[0] if variadic and args else (args[i] if i < len(args) else Any)
            yield from _walk(item_type, item, (*loc, i))
    elif origin in (dict, Mapping) and isinstance(value, Mapping):
        args = get_args(tp)
        for key, item in value.items():
            yield from _walk(args[1] if len(args) == 2 else Any, item, (*loc, key))
    elif isinstance(tp, type) and issubclass(tp, BaseModel) and isinstance(value, BaseModel):
        for ref, name, inner in references(value):
            yield ref, name, (*loc, *inner)
