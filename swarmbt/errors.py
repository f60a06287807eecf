"""Exceptions raised by the swarmbt library.

The library never prints: it raises a :class:`SwarmBTError` subclass and the CLI turns it into a
short message and an exit code. :class:`ScenarioError` carries everything a user needs to find the
mistake in their file: the file, the line and column, the key path, and a did-you-mean.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

KeyPath = tuple[str | int, ...]


def format_key_path(path: Sequence[str | int]) -> str:
    """Render ``("phases", "gradient", "switch", 0, "to")`` as ``phases.gradient.switch[0].to``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def did_you_mean(word: str, choices: Iterable[str]) -> str | None:
    """The closest of ``choices`` to ``word``, or ``None`` when nothing is close."""
    matches = difflib.get_close_matches(str(word), sorted(set(choices)), n=1, cutoff=0.6)
    return matches[0] if matches else None


class SwarmBTError(Exception):
    """Base class of every error swarmbt raises on purpose."""


@dataclass
class Location:
    """Where in a file a value came from (1-based line and column)."""

    file: str | None = None
    line: int | None = None
    column: int | None = None

    def render(self) -> str:
        if self.file is None:
            return ""
        out = self.file
        if self.line is not None:
            out += f":{self.line}"
            if self.column is not None:
                out += f":{self.column}"
        return out


@dataclass
class ScenarioError(SwarmBTError):
    """A scenario, tree or sweep file is malformed or names something that does not exist.

    Validators raise it with a key path only; the loader fills in ``location`` from the key path,
    because only the loader knows which line of which file a key came from.
    """

    message: str
    path: KeyPath = ()
    location: Location = field(default_factory=Location)
    hint: str | None = None

    def __post_init__(self) -> None:
        super().__init__(self.message)

    def __str__(self) -> str:
        parts = []
        where = self.location.render()
        if where:
            parts.append(where)
        if self.path:
            parts.append(format_key_path(self.path))
        head = ": ".join(parts)
        text = f"{head}: {self.message}" if head else self.message
        if self.hint:
            text += f" (did you mean '{self.hint}'?)" if " " not in self.hint else f" ({self.hint})"
        return text

    def to_json(self) -> dict[str, Any]:
        """The error as a record (``validate --json``): file, line, column, key path, message, hint."""
        return {"file": self.location.file, "line": self.location.line, "column": self.location.column,
                "path": format_key_path(self.path) if self.path else None, "message": self.message,
                "hint": self.hint}

    def at(self, *prefix: str | int) -> ScenarioError:
        """The same error with ``prefix`` prepended to its key path (used by nested validators)."""
        return ScenarioError(self.message, tuple(prefix) + tuple(self.path), self.location, self.hint)


MAX_REPORTED = 10
"""At most this many errors are listed for one file; the rest are counted."""


@dataclass
class ScenarioErrors(ScenarioError):
    """Several independent errors in one file, reported together so they can be fixed in one pass.

    ``message``, ``path`` and ``location`` are the first error's, so code that looks at a single
    error still works; ``str()`` lists every error on its own line.
    """

    errors: tuple[ScenarioError, ...] = ()
    omitted: int = 0

    def __str__(self) -> str:
        lines = [str(e) for e in self.errors]
        if self.omitted:
            lines.append(f"... and {self.omitted} more errors")
        return "\n".join(lines)


def combine(errors: Sequence[ScenarioError]) -> ScenarioError:
    """One error as itself; several as a :class:`ScenarioErrors` (the first ``MAX_REPORTED``), each
    error once however often it was found."""
    if not errors:
        raise ValueError("combine() needs at least one error")
    flat: list[ScenarioError] = []
    seen: set[tuple[Any, ...]] = set()
    for e in errors:
        for one in e.errors if isinstance(e, ScenarioErrors) else [e]:
            key = (one.path, one.message, one.hint, str(one.location.render()))
            if key not in seen:  # a tree parsed for two phases reports its mistake once
                seen.add(key)
                flat.append(one)
    if len(flat) == 1:
        return flat[0]
    shown = tuple(flat[:MAX_REPORTED])
    first = shown[0]
    return ScenarioErrors(
        first.message, first.path, first.location, first.hint, errors=shown, omitted=len(flat) - len(shown)
    )


class ScenarioWarning(UserWarning):
    """Something in a scenario is legal but probably not what was meant (an unreachable phase)."""


class RegistryError(SwarmBTError):
    """A behaviour node is registered twice, or a node class is malformed."""


class ResultsError(SwarmBTError):
    """A results database is missing, locked or of an unknown layout."""


class MissingExtraError(SwarmBTError):
    """An optional dependency is needed: the message says which ``pip install swarmbt[...]``."""
