"""Safe YAML with positions: plain data plus a map from key path to (file, line, column).

Scenario, tree and sweep files are read here and nowhere else. PyYAML composes the text into nodes,
and this module turns the nodes into plain ``dict``/``list``/``str``/``int``/``float``/``bool``/
``None`` data itself, recording where every value came from, so that an error found much later
(a pydantic range check, an unknown behaviour node deep in a tree) can still name the line.

Why not ``yaml.safe_load``: it forgets positions, silently keeps the last of two duplicate keys,
expands aliases without limit (the "billion laughs" document) and follows YAML 1.1, where ``no``
is ``False``, ``1:30`` is ``90`` and ``1e3`` is text. Here the scalars follow the YAML 1.2 core
schema instead (only ``true``/``false`` are booleans; ``1e3`` is a number; ``010`` is ten; dates
stay text), with ``_`` allowed between digits (``40_000``). Every tag that would construct something
other than plain data (``!!python/object``, ``!!binary``, ``!!set``, local ``!tags``) is refused.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from yaml.composer import Composer
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode
from yaml.parser import Parser
from yaml.reader import Reader
from yaml.resolver import BaseResolver
from yaml.scanner import Scanner

from swarmbt.errors import KeyPath, Location, ScenarioError, did_you_mean

MAX_FILE_BYTES = 4 * 1024 * 1024
"""Larger files are refused before parsing: no scenario is anywhere near this size."""
MAX_ALIASES = 1_000
"""Alias references allowed in one document; real files use a handful."""
MAX_NODES = 200_000
"""Values allowed after aliases are expanded: this is what stops an alias bomb, fast."""
MAX_DEPTH = 100
"""Nesting depth allowed (PyYAML composes recursively; deeper documents would overflow the stack)."""
MAX_DIGITS = 60
"""Longest integer literal accepted; longer ones are certainly a mistake."""

_TAG = "tag:yaml.org,2002:"
STR, INT, FLOAT, BOOL, NULL = _TAG + "str", _TAG + "int", _TAG + "float", _TAG + "bool", _TAG + "null"
SEQ, MAP, MERGE = _TAG + "seq", _TAG + "map", _TAG + "merge"

_INT_RE = re.compile(r"^(?:[-+]?[0-9][0-9_]*|0o[0-7_]+|0x[0-9a-fA-F_]+)$")
_FLOAT_RE = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*\.[0-9_]*|\.[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)?
        |[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
    re.X,
)
_BOOL_RE = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")
_NULL_RE = re.compile(r"^(?:~|null|Null|NULL|)$")
_MERGE_RE = re.compile(r"^<<$")


class _CoreResolver(BaseResolver):
    """Implicit scalar types of the YAML 1.2 core schema (plus ``_`` digit separators and ``<<``)."""

    yaml_implicit_resolvers: dict[Any, list[tuple[str, re.Pattern[str]]]] = {}  # noqa: RUF012 -- our own table, filled below


_CoreResolver.add_implicit_resolver(BOOL, _BOOL_RE, list("tTfF"))
_CoreResolver.add_implicit_resolver(INT, _INT_RE, list("-+0123456789"))
_CoreResolver.add_implicit_resolver(FLOAT, _FLOAT_RE, list("-+0123456789."))
_CoreResolver.add_implicit_resolver(NULL, _NULL_RE, ["~", "n", "N", ""])
_CoreResolver.add_implicit_resolver(MERGE, _MERGE_RE, ["<"])


class _Too(Exception):
    """Raised inside the composer to stop early; carries the ScenarioError to raise."""

    def __init__(self, error: ScenarioError) -> None:
        super().__init__(error.message)
        self.error = error


class _Composer(Reader, Scanner, Parser, Composer, _CoreResolver):
    """PyYAML's reader, scanner, parser and composer, with alias and depth limits. No constructor:
    nodes are turned into data by :func:`_Builder`, which records positions as it goes."""

    def __init__(self, text: str, filename: str) -> None:
        Reader.__init__(self, text)
        Scanner.__init__(self)
        Parser.__init__(self)
        Composer.__init__(self)
        _CoreResolver.__init__(self)
        self.name = filename
        self._filename = filename
        self._aliases = 0
        self._depth = 0

    def compose_node(self, parent: Node | None, index: Any) -> Node:
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                event = self.peek_event()
                raise _Too(
                    ScenarioError(
                        f"more than {MAX_ALIASES} alias references (*name): refusing a document that "
                        "may expand without bound",
                        location=_loc(self._filename, event.start_mark),
                    )
                )
            return super().compose_node(parent, index)  # type: ignore[return-value, unused-ignore]
        self._depth += 1
        if self._depth > MAX_DEPTH:
            event = self.peek_event()
            raise _Too(
                ScenarioError(
                    f"values nested more than {MAX_DEPTH} levels deep",
                    location=_loc(self._filename, event.start_mark),
                )
            )
        try:
            return super().compose_node(parent, index)  # type: ignore[return-value, unused-ignore]
        finally:
            self._depth -= 1


def _loc(filename: str, mark: Any) -> Location:
    if mark is None:
        return Location(filename)
    return Location(filename, mark.line + 1, mark.column + 1)


@dataclass
class PositionMap:
    """Where each value of a document came from, by key path.

    ``values[path]`` is the best place to point at for ``path``: the value itself when it is a
    scalar (``robots: -1`` points at ``-1``), the key when it is a mapping or a list (an error about
    ``phases.gradient`` points at ``gradient:``, not at its first child). ``keys[path]`` is where
    the key of a mapping entry is written (used for "unknown key" errors). Lookups fall back to the
    longest known prefix, so a path that does not exist (a missing key) points at its parent.
    """

    values: dict[KeyPath, Location] = field(default_factory=dict)
    keys: dict[KeyPath, Location] = field(default_factory=dict)

    def find(self, path: KeyPath, *, key: bool = False) -> Location | None:
        """The location of ``path`` (its key when ``key``), or of its longest known prefix."""
        path = tuple(path)
        for end in range(len(path), -1, -1):
            prefix = path[:end]
            if key and end == len(path) and prefix in self.keys:
                return self.keys[prefix]
            if prefix in self.values:
                return self.values[prefix]
        return None

    def overridden_under(self, path: KeyPath) -> Location | None:
        """Where a ``--set`` override set a value at or under ``path`` (the last one), if one did.

        An error about a whole mapping (``swarm: pullers (30) cannot exceed robots (20)``) is
        better blamed on the override that changed one of its values than on the file the
        mapping was written in.
        """
        n = len(path)
        found = None
        for p, loc in self.values.items():
            if p[:n] == tuple(path) and loc.file is not None and loc.file.startswith("--set "):
                found = loc
        return found

    def copy(self) -> PositionMap:
        return PositionMap(dict(self.values), dict(self.keys))

    def drop_under(self, path: KeyPath) -> None:
        """Forget ``path`` and everything below it (its value is being replaced)."""
        n = len(path)
        for table in (self.values, self.keys):
            for p in [p for p in table if p[:n] == path]:
                del table[p]

    def rebased(self, prefix: KeyPath) -> PositionMap:
        """The same positions with ``prefix`` prepended to every path."""
        return PositionMap(
            {prefix + p: loc for p, loc in self.values.items()},
            {prefix + p: loc for p, loc in self.keys.items()},
        )

    def update(self, other: PositionMap) -> None:
        self.values.update(other.values)
        self.keys.update(other.keys)

    def set_all(self, path: KeyPath, location: Location) -> None:
        """Point ``path`` (and, through prefix lookup, everything under it) at ``location``."""
        self.drop_under(path)
        self.values[path] = location
        self.keys[path] = location

    def paths(self) -> Iterator[KeyPath]:
        return iter(self.values)


_ALLOWED_SCALAR = {STR, INT, FLOAT, BOOL, NULL}


def _tag_text(tag: str) -> str:
    return "!!" + tag[len(_TAG) :] if tag.startswith(_TAG) else tag


class _Builder:
    """Turns composed nodes into plain data, recording positions and enforcing the node limit."""

    def __init__(self, filename: str) -> None:
        self.filename = filename
        self.positions = PositionMap()
        self.nodes = 0
        self.block_scalar_lines: list[tuple[int, int]] = []

    def error(self, message: str, node: Node | None, hint: str | None = None) -> ScenarioError:
        mark = node.start_mark if node else None
        return ScenarioError(message, location=_loc(self.filename, mark), hint=hint)

    def build(self, node: Node, path: KeyPath, key_mark: Any, active: frozenset[int]) -> Any:
        self.nodes += 1
        if self.nodes > MAX_NODES:
            raise self.error(
                f"the document expands to more than {MAX_NODES} values (an alias bomb?)", node
            )
        where = key_mark if (key_mark is not None and not isinstance(node, ScalarNode)) else node.start_mark
        self.positions.values.setdefault(path, _loc(self.filename, where))
        if key_mark is not None:
            self.positions.keys.setdefault(path, _loc(self.filename, key_mark))
        if isinstance(node, ScalarNode):
            return self.scalar(node)
        if id(node) in active:
            raise self.error("an alias refers to a value that contains it (a recursive structure)", node)
        inner = active | {id(node)}
        if isinstance(node, SequenceNode):
            if node.tag != SEQ:
                raise self.refused(node)
            return [self.build(item, (*path, i), None, inner) for i, item in enumerate(node.value)]
        if isinstance(node, MappingNode):
            if node.tag != MAP:
                raise self.refused(node)
            return self.mapping(node, path, inner)
        raise self.error(f"unsupported YAML node {type(node).__name__}", node)  # pragma: no cover

    def refused(self, node: Node) -> ScenarioError:
        return self.error(
            f"tag '{_tag_text(node.tag)}' is not allowed: scenario files hold plain data only "
            "(mappings, lists, text, numbers, true/false, null)",
            node,
        )

    def mapping(self, node: MappingNode, path: KeyPath, active: frozenset[int]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        seen: dict[str, Any] = {}
        merged: list[tuple[str, Node, Any]] = []
        explicit: list[tuple[str, Node, Any]] = []
        for key_node, value_node in node.value:
            if isinstance(key_node, ScalarNode) and key_node.tag == MERGE:
                merged.extend(self.merge_sources(value_node, active))
                continue
            if not isinstance(key_node, ScalarNode):
                raise self.error("mapping keys must be plain text, not a list or a mapping", key_node)
            if key_node.tag not in _ALLOWED_SCALAR:
                raise self.refused(key_node)
            key = str(key_node.value)
            if key in seen:
                first = seen[key]
                raise self.error(
                    f"duplicate key '{key}' (first defined at line {first.line + 1}, column "
                    f"{first.column + 1}); a mapping may name each key once",
                    key_node,
                )
            seen[key] = key_node.start_mark
            explicit.append((key, value_node, key_node.start_mark))
        explicit_keys = {k for k, _, _ in explicit}
        # Merged keys (``<<: *base``) come first and lose to explicit keys; among several merged
        # mappings the first one listed wins, as the YAML merge-key specification says.
        done: set[str] = set()
        for key, value_node, mark in merged:
            if key in explicit_keys or key in done:
                continue
            done.add(key)
            out[key] = self.build(value_node, (*path, key), mark, active)
        for key, value_node, mark in explicit:
            out[key] = self.build(value_node, (*path, key), mark, active)
        return out

    def merge_sources(self, value: Node, active: frozenset[int]) -> list[tuple[str, Node, Any]]:
        sources = value.value if isinstance(value, SequenceNode) else [value]
        entries: list[tuple[str, Node, Any]] = []
        for source in sources:
            if not isinstance(source, MappingNode) or source.tag != MAP:
                raise self.error("a merge key '<<' takes a mapping or a list of mappings", source)
            if id(source) in active:
                raise self.error("an alias refers to a value that contains it (a recursive structure)",
                                 source)
            for key_node, value_node in source.value:
                if isinstance(key_node, ScalarNode) and key_node.tag == MERGE:
                    for sub in self.merge_sources(value_node, active | {id(source)}):
                        entries.append(sub)
                    continue
                if not isinstance(key_node, ScalarNode):
                    raise self.error("mapping keys must be plain text, not a list or a mapping", key_node)
                entries.append((str(key_node.value), value_node, key_node.start_mark))
        return entries

    def scalar(self, node: ScalarNode) -> Any:
        if node.style in ("|", ">"):
            self.block_scalar_lines.append((node.start_mark.line, node.end_mark.line))
        tag, text = node.tag, node.value
        if tag == STR:
            return text
        if tag == NULL:
            if _NULL_RE.match(text):
                return None
            raise self.error(f"'{text}' is not null", node)
        if tag == BOOL:
            if _BOOL_RE.match(text):
                return text.lower() == "true"
            raise self.error(f"'{text}' is not true or false", node)
        if tag == INT:
            return self.integer(node)
        if tag == FLOAT:
            return self.floating(node)
        raise self.refused(node)

    def integer(self, node: ScalarNode) -> int:
        text = node.value.replace("_", "")
        if len(text) > MAX_DIGITS:
            raise self.error(f"integer with more than {MAX_DIGITS} digits", node)
        try:
            if text[:2] in ("0o", "0x"):
                return int(text[2:], 8 if text[1] == "o" else 16)
            return int(text, 10)
        except ValueError:
            raise self.error(f"'{node.value}' is not an integer", node) from None

    def floating(self, node: ScalarNode) -> float:
        text = node.value.replace("_", "")
        lowered = text.lower()
        if lowered in (".inf", "+.inf"):
            return math.inf
        if lowered == "-.inf":
            return -math.inf
        if lowered == ".nan":
            return math.nan
        if len(text) > 400:
            raise self.error("number literal is too long", node)
        try:
            return float(text)
        except ValueError:
            raise self.error(f"'{node.value}' is not a number", node) from None


def describe_kind(value: Any) -> str:
    """``a mapping``, ``a list``, ``the text 'x'``, ``the number 2.5`` ... for messages."""
    if value is None:
        return "null (nothing)"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, int):
        return f"the integer {value}"
    if isinstance(value, float):
        return f"the number {value!r}"
    if isinstance(value, str):
        shown = value if len(value) <= 40 else value[:37] + "..."
        return f"the text {shown!r}"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return type(value).__name__


def _tab_lines(text: str) -> Iterator[tuple[int, int]]:
    """(line, column), 1-based, of every tab in the indentation of a non-blank line."""
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.lstrip(" \t")
        if not stripped or stripped.startswith("#"):
            continue
        indent = line[: len(line) - len(stripped)]
        if "\t" in indent:
            yield lineno, indent.index("\t") + 1


def _tab_error(filename: str, line: int, column: int) -> ScenarioError:
    return ScenarioError(
        "a tab is used for indentation; YAML indents with spaces only",
        location=Location(filename, line, column),
    )


def _syntax_error(exc: yaml.YAMLError, filename: str, text: str) -> ScenarioError:
    if isinstance(exc, yaml.reader.ReaderError):
        line = text.count("\n", 0, exc.position) + 1
        column = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        char = exc.character if isinstance(exc.character, int) else 0
        return ScenarioError(
            f"character U+{char:04X} is not allowed in a YAML file", location=Location(filename, line, column)
        )
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "invalid YAML"
        if problem == "but found another document":
            problem = "a file holds one YAML document, but another one ('---') starts here"
        elif exc.context and exc.problem and exc.context_mark is not None:
            problem = f"{exc.context} (line {exc.context_mark.line + 1}): {problem}"
        if mark is not None:
            # PyYAML reports a tab in the indentation as a confusing token error, on that line or
            # the next: a tab-indented line there (or a message about a tab) is the real culprit.
            error_line = mark.line + 1
            for line, column in _tab_lines(text):
                if line in (error_line, error_line - 1) or ("'\\t'" in problem and line <= error_line):
                    return _tab_error(filename, line, column)
        return ScenarioError(f"YAML syntax error: {problem}", location=_loc(filename, mark))
    return ScenarioError(f"YAML error: {exc}", location=Location(filename))  # pragma: no cover


def parse_yaml(
    text: str, filename: str = "<string>", *, require_mapping: bool = True
) -> tuple[Any, PositionMap]:
    """Parse one YAML document into plain data and its :class:`PositionMap`.

    Raises :class:`ScenarioError` (with file, line and column) for syntax errors, tabs used as
    indentation, duplicate keys, refused tags, alias bombs, an empty document and, when
    ``require_mapping``, a top level that is not a mapping.
    """
    if text.startswith("\ufeff"):
        text = text[1:]
    composer: _Composer | None = None
    try:
        composer = _Composer(text, filename)
        node = composer.get_single_node()
    except _Too as too:
        raise too.error from None
    except yaml.YAMLError as exc:
        raise _syntax_error(exc, filename, text) from None
    finally:
        if composer is not None:
            composer.dispose()
    if node is None:
        raise ScenarioError(
            "the file is empty (no YAML document)", location=Location(filename, 1, 1)
        )
    builder = _Builder(filename)
    data = builder.build(node, (), None, frozenset())
    for line, column in _tab_lines(text):
        if not any(start < line - 1 <= end for start, end in builder.block_scalar_lines):
            raise _tab_error(filename, line, column)
    if require_mapping and not isinstance(data, dict):
        raise ScenarioError(
            f"the top level must be a mapping of keys (like 'name: ...'), found {describe_kind(data)}",
            location=_loc(filename, node.start_mark),
        )
    return data, builder.positions


def read_text(path: str | Path) -> str:
    """The UTF-8 text of ``path``, or a :class:`ScenarioError` saying exactly what is wrong."""
    p = Path(path)
    name = str(path)
    if p.is_dir():
        raise ScenarioError("is a directory, not a YAML file", location=Location(name))
    if not p.exists():
        siblings: dict[str, str] = {}
        if p.parent.is_dir():
            siblings = {c.stem: c.name for c in p.parent.iterdir() if c.suffix in (".yaml", ".yml")}
        # compare the names without their suffix: every candidate shares ".yaml", which would make
        # any name look close to any other
        close = did_you_mean(p.stem, siblings)
        hint = siblings[close] if close is not None else None
        if hint is None and len(p.parts) == 1:  # a bare name: perhaps a shipped scenario's
            from swarmbt.scenario import shipped

            hint = did_you_mean(p.stem, shipped.names())
        raise ScenarioError("no such file, nor a shipped scenario of that name", location=Location(name), hint=hint)
    try:
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise ScenarioError(
                f"file is {size} bytes; scenario files are limited to {MAX_FILE_BYTES}",
                location=Location(name),
            )
        raw = p.read_bytes()
    except OSError as exc:
        raise ScenarioError(f"cannot read: {exc.strerror or exc}", location=Location(name)) from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        column = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise ScenarioError(
            f"byte 0x{raw[exc.start]:02x} is not valid UTF-8; save the file as UTF-8",
            location=Location(name, line, column),
        ) from None


def load_yaml_file(path: str | Path, *, require_mapping: bool = True) -> tuple[Any, PositionMap]:
    """Read and parse a YAML file (scenario, tree, sweep): plain data and its positions."""
    return parse_yaml(read_text(path), str(path), require_mapping=require_mapping)
