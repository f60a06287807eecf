"""Turn a pydantic ``ValidationError`` into a :class:`ScenarioError` a person can act on.

Pydantic reports errors against its own schema: locations carry union-branch tags
(``('source', 'list[constrained-str]', 0)``), a value that fits no branch of a union produces one
error per branch, and messages speak of "valid dictionary or instance of PhasesSpec". This module
maps each error back onto the document (key path, file, line, column), keeps only the union
branch the value was evidently meant for, and rewrites the message in terms of the file
("expected a whole number, got the text '20'"). It is used for scenario files and, through
:func:`explain_validation_error`, for any other pydantic-validated file (sweep files).
"""

from __future__ import annotations

import re
import types
import typing
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel, ValidationError

from swarmbt.errors import MAX_REPORTED as MAX_REPORTED  # re-exported: these were defined here
from swarmbt.errors import KeyPath, Location, ScenarioError, did_you_mean
from swarmbt.errors import ScenarioErrors as ScenarioErrors
from swarmbt.errors import combine as combine
from swarmbt.scenario.yamlsafe import PositionMap, describe_kind

# -- walking the data and the model alongside a pydantic location ----------------------------------

_TYPE_WORDS = {
    "string_type": "text",
    "int_type": "a whole number",
    "int_parsing": "a whole number",
    "float_type": "a number",
    "float_parsing": "a number",
    "bool_type": "true or false",
    "bool_parsing": "true or false",
    "dict_type": "a mapping",
    "model_type": "a mapping",
    "model_attributes_type": "a mapping",
    "list_type": "a list",
    "tuple_type": "a list",
    "set_type": "a list",
    "none_required": "null",
}
_TYPE_ERRORS = set(_TYPE_WORDS) | {"literal_error", "is_instance_of", "int_from_float"}


def _clean_loc(loc: tuple[Any, ...], data: Any, error_type: str) -> tuple[KeyPath, list[int]]:
    """The document key path of ``loc`` and the positions in ``loc`` that were union tags."""
    path: list[str | int] = []
    tags: list[int] = []
    current: Any = data
    for i, piece in enumerate(loc):
        last = i == len(loc) - 1
        in_dict = isinstance(current, dict) and isinstance(piece, str) and piece in current
        in_list = isinstance(current, list) and isinstance(piece, int) and 0 <= piece < len(current)
        if in_dict or in_list:
            path.append(piece)
            current = current[piece]
        elif last and error_type == "missing" and isinstance(piece, str):
            path.append(piece)
            current = None
        else:
            tags.append(i)
    return tuple(path), tags


def _unwrap_models(annotation: Any) -> list[type[BaseModel]]:
    """Every pydantic model class reachable in ``annotation`` (through Optional, unions, Annotated)."""
    out: list[type[BaseModel]] = []
    stack = [annotation]
    while stack:
        a = stack.pop()
        if isinstance(a, type) and issubclass(a, BaseModel):
            out.append(a)
            continue
        origin = typing.get_origin(a)
        if origin is typing.Annotated:
            stack.append(typing.get_args(a)[0])
        elif origin in (typing.Union, types.UnionType):
            stack.extend(typing.get_args(a))
    return out


def _container_item(annotation: Any) -> Any:
    """The item type of ``list[X]``/``tuple[X, ...]``/``dict[K, X]`` inside ``annotation``, if any."""
    stack = [annotation]
    while stack:
        a = stack.pop()
        origin = typing.get_origin(a)
        if origin is typing.Annotated:
            stack.append(typing.get_args(a)[0])
        elif origin in (typing.Union, types.UnionType):
            stack.extend(typing.get_args(a))
        elif origin in (list, tuple, set, frozenset, Sequence):
            return typing.get_args(a)[0]
        elif origin is dict:
            return typing.get_args(a)[1]
    return None


def _field_types(model: type[BaseModel], key: str) -> Any:
    for name, f in model.model_fields.items():
        if key in (name, f.alias):
            return f.annotation
    if model.model_config.get("extra") == "allow":
        try:
            hints = typing.get_type_hints(model)
        except Exception:  # pragma: no cover - unresolvable forward references
            return None
        extra = hints.get("__pydantic_extra__")
        if extra is not None:
            return _container_item(extra)
    return None


def _item_models(model: type[BaseModel], path: KeyPath) -> list[type[BaseModel]]:
    """Models that describe the value at ``path``, following dict values and list items."""
    candidates: list[Any] = [model]
    for piece in path:
        nxt: list[Any] = []
        for c in candidates:
            if isinstance(c, type) and issubclass(c, BaseModel):
                if not isinstance(piece, str):
                    continue
                annotation = _field_types(c, piece)
                if annotation is not None:
                    nxt.append(annotation)
            else:
                item = _container_item(c)
                if item is not None:
                    nxt.append(item)
        expanded: list[Any] = []
        for a in nxt:
            models = _unwrap_models(a)
            expanded.extend(models if models else [a])
        candidates = expanded
    return [c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)]


def allowed_keys(model: type[BaseModel], path: KeyPath) -> list[str]:
    """Keys allowed in the mapping at ``path`` of a document validated by ``model``."""
    names: list[str] = []
    for m in _item_models(model, path):
        names.extend(f.alias or n for n, f in m.model_fields.items())
    return names


# -- messages ---------------------------------------------------------------------------------------


def _limit(ctx: dict[str, Any], key: str) -> str:
    value = ctx.get(key)
    return repr(value) if isinstance(value, str) else str(value)


def _message(err: dict[str, Any]) -> str:
    kind = err["type"]
    value = err.get("input")
    ctx = err.get("ctx") or {}
    got = describe_kind(value)
    if kind in _TYPE_WORDS:
        return f"expected {_TYPE_WORDS[kind]}, got {got}"
    if kind == "literal_error":
        return f"expected {ctx.get('expected', 'one of the allowed values')}, got {got}"
    if kind == "greater_than":
        return f"must be greater than {_limit(ctx, 'gt')}, got {value!r}"
    if kind == "greater_than_equal":
        return f"must be at least {_limit(ctx, 'ge')}, got {value!r}"
    if kind == "less_than":
        return f"must be less than {_limit(ctx, 'lt')}, got {value!r}"
    if kind == "less_than_equal":
        return f"must be at most {_limit(ctx, 'le')}, got {value!r}"
    if kind == "finite_number":
        return f"must be a finite number, got {value!r}"
    if kind == "string_pattern_mismatch":
        return (
            f"{value!r} is not a valid name: use letters, digits, '_' and '-', starting with a letter or '_'"
        )
    if kind == "string_too_short":
        if ctx.get("min_length") == 1:
            return "must not be empty"
        return f"must have at least {ctx.get('min_length')} characters"
    if kind == "string_too_long":
        return f"must have at most {ctx.get('max_length')} characters"
    if kind == "too_short":
        return f"needs at least {ctx.get('min_length')} items, got {ctx.get('actual_length')}"
    if kind == "too_long":
        return f"allows at most {ctx.get('max_length')} items, got {ctx.get('actual_length')}"
    if kind in ("value_error", "assertion_error"):
        msg = str(err.get("msg", ""))
        for prefix in ("Value error, ", "Assertion failed, "):
            if msg.startswith(prefix):
                msg = msg[len(prefix) :]
        return msg
    if kind == "extra_forbidden":
        return "unknown key"
    return str(err.get("msg", kind))


def _literal_choices(err: dict[str, Any]) -> list[str]:
    """The allowed texts of a literal error (pydantic lists them quoted: ``'a', 'b' or 'c'``)."""
    return re.findall(r"'([^']*)'", str((err.get("ctx") or {}).get("expected", "")))


def _type_word(err: dict[str, Any]) -> str:
    if err["type"] == "literal_error":
        return str((err.get("ctx") or {}).get("expected", "an allowed value"))
    return _TYPE_WORDS.get(err["type"], "a valid value")


@dataclass
class _Item:
    err: dict[str, Any]
    loc: tuple[Any, ...]
    path: KeyPath
    tags: list[int]
    order: int = 0


def _select_union_branches(items: list[_Item]) -> list[_Item]:
    """Keep, for each union, the branch the value was meant for; merge pure type mismatches.

    A branch "matched" when its errors are not just a type mismatch at the union itself (a list
    given to ``str | list[str]`` matches the list branch, so an error inside the list is the one to
    show). When no branch matched, one error says every type that would have been accepted.
    """
    out: list[_Item] = []
    sites: dict[tuple[Any, ...], list[_Item]] = {}
    order: list[tuple[Any, ...]] = []
    for item in items:
        if not item.tags:
            out.append(item)
            continue
        site = item.loc[: item.tags[0]]
        if site not in sites:
            sites[site] = []
            order.append(site)
        sites[site].append(item)
    for site in order:
        group = sites[site]
        depth = len(site)
        branches: dict[Any, list[_Item]] = {}
        for item in group:
            branches.setdefault(item.loc[depth], []).append(item)

        def at_root(it: _Item, depth: int = depth) -> bool:
            return len(it.loc) == depth + 1 and it.err["type"] in _TYPE_ERRORS

        matched = [b for b in branches.values() if not all(at_root(it) for it in b)]
        if matched:
            chosen = matched[0]
            stripped = [
                _Item(it.err, (*it.loc[:depth], *it.loc[depth + 1 :]), it.path, [t - 1 for t in it.tags[1:]],
                      it.order)
                for it in chosen
            ]
            out.extend(_select_union_branches(stripped))
        else:
            words: list[str] = []
            for b in branches.values():
                for it in b:
                    w = _type_word(it.err)
                    if w not in words:
                        words.append(w)
            first = group[0]
            merged = dict(first.err)
            merged["type"] = "union_type"
            expected = " or ".join(words) if len(words) <= 2 else ", ".join(words[:-1]) + " or " + words[-1]
            merged["msg"] = f"expected {expected}, got {describe_kind(first.err.get('input'))}"
            out.append(_Item(merged, site, first.path, [], first.order))
    out.sort(key=lambda it: it.order)
    return out


def explain_validation_error(
    exc: ValidationError,
    data: Any,
    positions: PositionMap,
    model: type[BaseModel],
) -> ScenarioError:
    """One :class:`ScenarioError` (or :class:`ScenarioErrors`) for a pydantic error on ``data``."""
    items: list[_Item] = []
    for order, details in enumerate(exc.errors(include_url=False)):
        raw: dict[str, Any] = dict(details)
        loc = tuple(raw.get("loc", ()))
        path, tags = _clean_loc(loc, data, raw["type"])
        items.append(_Item(raw, loc, path, tags, order))
    errors: list[ScenarioError] = []
    seen: set[tuple[KeyPath, str]] = set()
    for item in _select_union_branches(items):
        err = item.err
        kind = err["type"]
        hint: str | None = None
        path = item.path
        if kind == "union_type":
            message = str(err["msg"])
            location = positions.find(path)
        elif kind == "missing":
            message = f"missing required key '{path[-1]}'" if path else "missing required key"
            path = path[:-1]
            location = positions.find(path)
        elif kind == "extra_forbidden":
            key = str(path[-1]) if path else "?"
            message = f"unknown key '{key}'"
            choices = allowed_keys(model, path[:-1])
            hint = did_you_mean(key, choices)
            if hint is None and choices:
                message += f"; allowed here: {', '.join(sorted(choices))}"
            location = positions.find(path, key=True)
        else:
            message = _message(err)
            if kind == "literal_error" and isinstance(err.get("input"), str):
                hint = did_you_mean(err["input"], _literal_choices(err))
            location = positions.find(path)
            if location is None or not (location.file or "").startswith("--set "):
                location = positions.overridden_under(path) or location
        if (path, message) in seen:
            continue
        seen.add((path, message))
        errors.append(ScenarioError(message, path, location or Location(), hint))
    if not errors:  # pragma: no cover - pydantic always reports at least one error
        return ScenarioError(str(exc), (), positions.find(()) or Location())
    return combine(errors)
