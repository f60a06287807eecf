"""``--when``: which trace records to keep, in a small language of conditions on one robot.

A condition is about the robot a record is of, at that record's step::

    role changed                      the robot's role differs from the step before
    phase changed                     so does its phase (any blackboard key: carrying changed)
    role is beacon                    the robot holds this role (phase is sweeper: this phase)
    carrying is true                  any blackboard key equals a value (a number, true or false)
    node pick_up_food is SUCCESS      a node of the tree it ticked had this status
    node 'carry food home' is RUNNING names with spaces are quoted, as in a shell
    node emit_flood is SUCCESS        a node type names every node of that type
    node 'hears_role(role=beacon)' is FAILURE   a type with some of its parameters

Conditions combine with ``not``, ``and`` and ``or`` (``and`` binds tighter; no parentheses, to keep
it small). A node is named by its name as ``swarmbt tree`` draws it, by its path in the trace
(``sequence/selector/pick_up_food``), by its node type alone, or by its type with some of its
parameters (:func:`node_matches`); a name several nodes share matches any of them. Whatever is
wrong -- an unknown key, role, phase, node or status, a missing word -- is one
:class:`WhenError` (bad input: exit code 2), raised before the simulation runs.
"""

from __future__ import annotations

import shlex
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from swarmbt.errors import Location, ScenarioError, did_you_mean

STATUSES = ("SUCCESS", "FAILURE", "RUNNING", "INVALID")

Record = Mapping[str, Any]
Test = Callable[[Record, Mapping[str, Any]], bool]
"""``test(record, previous_blackboard)``: whether a record is kept."""

GRAMMAR = ("KEY changed | KEY is VALUE | node NAME is STATUS, combined with not, and, or "
           "(e.g. \"role changed or node pick_up_food is SUCCESS\")")


class WhenError(ScenarioError):
    """A ``--when`` condition that cannot be read or names something the scenario does not have."""


def _error(message: str, hint: str | None = None) -> WhenError:
    return WhenError(message, location=Location("--when"), hint=hint)


@dataclass(frozen=True)
class Vocabulary:
    """What a condition may name: blackboard keys, roles, phases and node names or paths."""

    keys: Sequence[str]
    roles: Sequence[str]
    phases: Sequence[str]
    nodes: Sequence[str]


def parse_when(text: str, words: Vocabulary) -> Test:
    """The test that ``text`` describes (see the module docstring), checked against ``words``."""
    try:
        tokens = shlex.split(text)
    except ValueError as exc:
        raise _error(f"cannot read '{text}': {exc}") from None
    if not tokens:
        raise _error(f"is empty; write a condition: {GRAMMAR}")
    parser = _Parser(tokens, words)
    test = parser.disjunction()
    if parser.pos < len(tokens):
        raise _error(f"unexpected '{tokens[parser.pos]}' after a complete condition; join conditions with "
                     "'and' or 'or'")
    return test


class _Parser:
    """Recursive descent over the tokens: or of ands of (negated) atoms."""

    def __init__(self, tokens: list[str], words: Vocabulary) -> None:
        self.tokens = tokens
        self.pos = 0
        self.words = words

    def _next(self, wanted: str) -> str:
        if self.pos >= len(self.tokens):
            raise _error(f"ends too early: expected {wanted}; {GRAMMAR}")
        token = self.tokens[self.pos]
        self.pos += 1
        return token

    def _peek(self) -> str | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def disjunction(self) -> Test:
        parts = [self.conjunction()]
        while self._peek() == "or":
            self.pos += 1
            parts.append(self.conjunction())
        return parts[0] if len(parts) == 1 else lambda r, p: any(t(r, p) for t in parts)

    def conjunction(self) -> Test:
        parts = [self.negation()]
        while self._peek() == "and":
            self.pos += 1
            parts.append(self.negation())
        return parts[0] if len(parts) == 1 else lambda r, p: all(t(r, p) for t in parts)

    def negation(self) -> Test:
        if self._peek() == "not":
            self.pos += 1
            inner = self.negation()
            return lambda r, p: not inner(r, p)
        return self.atom()

    def atom(self) -> Test:
        first = self._next("a blackboard key or 'node'")
        if first == "node":
            return self._node(self._next("a node name"))
        key = self._key(first)
        verb = self._next(f"'changed' or 'is' after '{first}'")
        if verb == "changed":
            return lambda r, p: r["blackboard"][key] != p[key]
        if verb == "is":
            return self._equals(key, self._next(f"a value after '{first} is'"))
        raise _error(f"expected 'changed' or 'is' after '{first}', got '{verb}'", did_you_mean(verb, ("changed", "is")))

    def _key(self, word: str) -> str:
        if word not in self.words.keys:
            known = ", ".join(sorted(self.words.keys))
            raise _error(f"'{word}' is not a blackboard key of this scenario (keys: {known})",
                         did_you_mean(word, self.words.keys))
        return word

    def _equals(self, key: str, word: str) -> Test:
        if key in ("role", "phase"):
            names = self.words.roles if key == "role" else self.words.phases
            if word not in names:
                raise _error(f"'{word}' is not a {key} of this scenario ({key}s: {', '.join(names)})",
                             did_you_mean(word, names))
            return lambda r, p: r[key] == word
        value = _value(word)
        return lambda r, p: r["blackboard"][key] == value

    def _node(self, name: str) -> Test:
        if not any(node_matches(name, n, n) for n in self.words.nodes):
            shown = sorted({*self.words.nodes, *(_call(n)[0] for n in self.words.nodes)} - {""})
            raise _error(f"no node of this scenario's trees is named '{name}' (quote a name with spaces)",
                         did_you_mean(name, shown))
        verb = self._next(f"'is' after 'node {name}'")
        if verb != "is":
            raise _error(f"expected 'is' after 'node {name}', got '{verb}'")
        status = self._next("a status").upper()
        if status not in STATUSES:
            raise _error(f"'{status}' is not a status (one of {', '.join(STATUSES)})", did_you_mean(status, STATUSES))

        def test(r: Record, p: Mapping[str, Any]) -> bool:
            return any(n["status"] == status and node_matches(name, n["name"], n["path"]) for n in r["tree"])

        return test


def _call(text: str) -> tuple[str, dict[str, str]]:
    """``emit_flood(signal=found)`` as ``("emit_flood", {"signal": "found"})``; a name without
    parameters as ``(name, {})``; ``("", {})`` for text that is neither (a label with spaces)."""
    kind, paren, rest = text.partition("(")
    if not kind.isidentifier():
        return "", {}
    if not paren:
        return kind, {}
    if not rest.endswith(")"):
        return "", {}
    params: dict[str, str] = {}
    for part in rest[:-1].split(","):
        key, eq, value = part.partition("=")
        if not eq:
            return "", {}
        params[key.strip()] = value.strip()
    return kind, params


def node_matches(pattern: str, name: str, path: str) -> bool:
    """Whether ``--when``'s node ``pattern`` names the node drawn as ``name`` at ``path``.

    A node is named by its whole name (``emit_flood(signal=found)``, or a label such as ``carry
    food home``), by its path, by its node type alone (``emit_flood``: every node of that type), or
    by its type with some of its parameters (``hears_role(role=beacon)`` names
    ``hears_role(role=beacon, at_least=5)`` too).
    """
    if pattern in (name, path):
        return True
    want_kind, want = _call(pattern)
    kind, params = _call(name)
    return bool(want_kind) and want_kind == kind and all(params.get(k) == v for k, v in want.items())


def _value(word: str) -> Any:
    """``true``/``false`` as booleans, numbers as numbers; anything else is not a blackboard value."""
    lowered = word.lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    try:
        return int(word)
    except ValueError:
        pass
    try:
        return float(word)
    except ValueError:
        raise _error(f"'{word}' is not a value a blackboard key holds (a number, true or false)") from None
