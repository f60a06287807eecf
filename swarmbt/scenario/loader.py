"""Load a scenario: YAML with positions, ``extends``, ``--set`` overrides, validation, checks.

The pipeline, in order:

1. read the file safely with positions (:mod:`swarmbt.scenario.yamlsafe`);
2. follow ``extends:`` (a path relative to the extending file, or the name of a shipped scenario or
   include such as ``paper`` when no such file exists: :mod:`swarmbt.scenario.shipped`) through any chain of bases,
   refusing cycles, and deep-merge: mappings merge key by key, everything else (lists, scalars)
   is replaced, and the extending file wins. Each value keeps the position of the file it came
   from, so an error in an inherited value points into the base file;
3. apply ``--set dotted.key=value`` overrides (:mod:`swarmbt.scenario.overrides`);
4. validate against :class:`~swarmbt.scenario.model.Scenario`, turning pydantic's errors into
   located :class:`~swarmbt.errors.ScenarioError` (:mod:`swarmbt.scenario.explain`);
5. run the cross-reference checks and parse every phase's tree (:mod:`swarmbt.scenario.checks`).

Whatever goes wrong, the caller gets a :class:`ScenarioError` naming the file, line, column and
key path -- never a ``KeyError`` from deep inside. ``load_scenario`` is what the CLI, sweeps and
tests call.
"""

from __future__ import annotations

import copy
import hashlib
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import ValidationError

from swarmbt.errors import KeyPath, Location, ScenarioError
from swarmbt.scenario import shipped
from swarmbt.scenario.checks import LIBRARY_DIR, check_scenario
from swarmbt.scenario.explain import ScenarioErrors, combine, explain_validation_error
from swarmbt.scenario.model import Scenario
from swarmbt.scenario.overrides import apply_overrides, parse_override
from swarmbt.scenario.yamlsafe import PositionMap, describe_kind, load_yaml_file, parse_yaml, read_text

if TYPE_CHECKING:
    from swarmbt.bt.spec import TreeSpec

__all__ = [
    "LoadedScenario",
    "PositionMap",
    "content_hash",
    "load_document",
    "load_scenario",
    "load_scenario_text",
    "load_yaml_file",
    "locate",
    "merge_documents",
]

MAX_EXTENDS = 32
"""Longest chain of ``extends`` followed before giving up."""


@dataclass(frozen=True)
class LoadedScenario:
    """A validated, checked scenario and everything derived from its file.

    ``data`` is the merged document after ``extends`` and overrides -- exactly what was validated;
    ``trees`` maps each tree name a phase uses to its parsed spec; ``content_hash`` identifies the
    scenario's content (``extends`` excluded, so a scenario and its flattened copy hash the same);
    ``positions`` lets later stages (the simulation, sweeps) still locate a key path.
    """

    model: Scenario
    path: Path | None
    data: dict[str, Any]
    trees: dict[str, TreeSpec]
    content_hash: str
    warnings: tuple[str, ...] = ()
    positions: PositionMap = field(default_factory=PositionMap, compare=False, repr=False)
    overrides: dict[str, Any] = field(default_factory=dict, compare=False)
    """The ``--set`` values applied, dotted key → parsed value, in the order given (``{}`` for none)."""

    def identity(self) -> dict[str, Any]:
        """What ran, for a saved result to say: ``scenario_path`` (null for text), ``scenario_hash``
        (the results database's definition: :func:`content_hash`) and ``overrides``."""
        return {"scenario_path": None if self.path is None else str(self.path),
                "scenario_hash": self.content_hash, "overrides": dict(self.overrides)}


def content_hash(data: dict[str, Any], library_trees: dict[str, Any] | None = None) -> str:
    """SHA-256 of the canonical JSON of ``data`` without ``extends`` (sorted keys, no spaces),
    together with the library trees it uses, so that editing a shipped tree changes the hash of
    every scenario that runs it (a results database keyed on the hash then reruns those)."""
    body = {k: v for k, v in data.items() if k != "extends"}
    if library_trees:
        body = {"scenario": body, "library_trees": library_trees}
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def locate(error: ScenarioError, positions: PositionMap) -> ScenarioError:
    """Fill in ``error.location`` (file, line, column) from its key path, where it has none.

    Errors that already carry a file (YAML errors, errors from a library tree) are left alone;
    combined errors are located one by one. Returns the same error object.
    """
    if isinstance(error, ScenarioErrors):
        located = tuple(locate(e, positions) for e in error.errors)
        error.errors = located
        if located:
            error.location = located[0].location
        return error
    if error.location.file is None:
        found = positions.find(tuple(error.path))
        if found is not None:
            error.location = Location(found.file, found.line, found.column)
    return error


# -- extends ----------------------------------------------------------------------------------------


ATOMIC: tuple[tuple[str | None, ...], ...] = (("trees", None),)
"""Paths (``None`` matches any key) whose values are replaced whole by ``extends``, never merged.

A tree is one unit: its node mappings hold exactly one type key, so merging a child's
``{sequence: [...]}`` into a base's ``{selector: [...]}`` would make a node with two types.
"""


def _atomic(path: KeyPath) -> bool:
    return any(
        len(pattern) == len(path) and all(p is None or p == q for p, q in zip(pattern, path, strict=True))
        for pattern in ATOMIC
    )


def merge_documents(
    base: dict[str, Any], base_positions: PositionMap, child: dict[str, Any], child_positions: PositionMap
) -> tuple[dict[str, Any], PositionMap]:
    """Deep-merge ``child`` over ``base``: mappings merge recursively, anything else is replaced.

    The exceptions are the :data:`ATOMIC` paths (each named tree), which are replaced whole.
    Positions follow the values: a value inherited from ``base`` keeps its base position, a value
    the child supplies has the child's. Neither input is modified.
    """
    replaced: set[KeyPath] = set()

    def merge(b: dict[str, Any], c: dict[str, Any], path: KeyPath) -> dict[str, Any]:
        out = {k: copy.deepcopy(v) for k, v in b.items()}
        for key, value in c.items():
            here = (*path, key)
            if isinstance(value, dict) and isinstance(out.get(key), dict) and not _atomic(here):
                out[key] = merge(out[key], value, here)
            else:
                if key in out:
                    replaced.add(here)
                out[key] = copy.deepcopy(value)
        return out

    merged = merge(base, child, ())
    positions = PositionMap()
    for table_name in ("values", "keys"):
        source: dict[KeyPath, Location] = getattr(base_positions, table_name)
        target: dict[KeyPath, Location] = getattr(positions, table_name)
        for p, loc in source.items():
            if not any(p[:n] in replaced for n in range(1, len(p) + 1)):
                target[p] = loc
        target.update(getattr(child_positions, table_name))
    return merged, positions


def _extends_target(data: dict[str, Any], positions: PositionMap, filename: str) -> str | None:
    target = data.get("extends")
    if target is None:
        return None
    if not isinstance(target, str) or not target.strip():
        raise locate(
            ScenarioError(f"expected the path of a base file, got {describe_kind(target)}", ("extends",)),
            positions,
        )
    return target


def load_document(
    path: str | Path | None = None,
    *,
    text: str | None = None,
    filename: str | None = None,
    base_dir: Path | None = None,
    _chain: tuple[Path, ...] = (),
) -> tuple[dict[str, Any], PositionMap]:
    """The document of ``path`` (or of ``text``) with its ``extends`` chain merged in, and positions."""
    if text is None:
        if path is None:
            raise ValueError("load_document needs a path or text")
        path = existing_or_shipped(path)
        name = str(path)
        data, positions = load_yaml_file(path)
        here = Path(path).resolve()
        directory = here.parent
        chain = (*_chain, here)
    else:
        name = filename or "<string>"
        data, positions = parse_yaml(text, name)
        directory = base_dir if base_dir is not None else Path.cwd()
        chain = _chain
    target = _extends_target(data, positions, name)
    if target is None:
        return data, positions
    base_path = (directory / target).resolve()
    if not base_path.is_file() and (packaged := shipped.find(target)) is not None:
        base_path = packaged.resolve()  # a shipped name: only when no such file exists
    where: KeyPath = ("extends",)
    if base_path in chain:
        cycle = [*chain[chain.index(base_path) :], base_path]
        shown = " -> ".join(_short(p) for p in cycle)
        raise locate(ScenarioError(f"cycle of base files: {shown}", where), positions)
    if len(chain) >= MAX_EXTENDS:
        raise locate(ScenarioError(f"extends chain is longer than {MAX_EXTENDS} files", where), positions)
    if not base_path.is_file():
        try:
            read_text(base_path)
        except ScenarioError as exc:
            problem = exc.message
            hint = exc.hint
        else:  # pragma: no cover - is_file() was false but the file reads: a race
            problem, hint = "cannot be read", None
        raise locate(
            ScenarioError(f"base file '{target}' ({base_path}): {problem}", where, hint=hint), positions
        )
    base, base_positions = load_document(_display_path(base_path), _chain=chain)
    return merge_documents(base, base_positions, data, positions)


def existing_or_shipped(path: str | Path) -> Path:
    """``path`` itself when it exists, else the shipped scenario of that name (``adaptive``), else
    ``path`` (whose reading then fails with a clear message)."""
    given = Path(path)
    if given.exists():
        return given
    packaged = shipped.find(str(path))
    return _display_path(packaged) if packaged is not None else given


def _display_path(p: Path) -> Path:
    """``p`` relative to the working directory when it lies below it (shorter messages)."""
    try:
        return p.relative_to(Path.cwd())
    except ValueError:
        return p


def _short(p: Path) -> str:
    try:
        return str(p.relative_to(Path.cwd()))
    except ValueError:
        return str(p)


# -- validation ----------------------------------------------------------------------------------------


def _validate(data: dict[str, Any], positions: PositionMap) -> Scenario:
    """Validate in pydantic's JSON mode: YAML has lists where the model declares tuples
    (``swarm.roles``), and strict JSON-mode validation accepts arrays for both while still
    refusing ``"20"`` for a number or ``true`` for an integer."""
    try:
        return Scenario.model_validate_json(json.dumps(data, allow_nan=True))
    except ValidationError as exc:
        raise explain_validation_error(exc, data, positions, Scenario) from None


def build_scenario(
    data: dict[str, Any],
    positions: PositionMap,
    *,
    path: Path | None = None,
    overrides: Sequence[str] = (),
    library_dir: Path | None = LIBRARY_DIR,
) -> LoadedScenario:
    """Overrides, validation and checks on an already merged document (sweeps call this per cell)."""
    data = copy.deepcopy(data)
    positions = positions.copy()
    apply_overrides(data, positions, overrides, top_level=_top_level_keys())
    given = {".".join(o.keys): o.value for o in map(parse_override, overrides)}
    try:
        model = _validate(data, positions)
    except ScenarioError as exc:
        raise _with_later_stages(exc, data, positions, library_dir) from None
    try:
        result = check_scenario(model, data, positions, library_dir=library_dir)
    except ScenarioError as exc:
        raise locate(exc, positions) from None
    if _canonical_tree_settings(data, model, result.settings):
        model = _validate(data, positions)
    return LoadedScenario(
        model=model,
        path=path,
        data=data,
        trees=result.trees,
        content_hash=content_hash(data, result.library_trees),
        warnings=result.warnings,
        positions=positions,
        overrides=given,
    )


MAX_REPAIRS = 4
"""Rounds of setting aside bad values before the later checks are given up (:func:`_with_later_stages`)."""


def _with_later_stages(
    first: ScenarioError, data: dict[str, Any], positions: PositionMap, library_dir: Path | None
) -> ScenarioError:
    """``first`` (the format's errors) together with what the later checks find, so that one
    ``validate`` reports every mistake it can, each once, rather than one stage at a time.

    The later checks need a valid model, so the values the format refused are set aside: an
    unknown key is dropped, and a bad value that is not a mapping (a number out of range, a word
    where a number belongs) is dropped so that its default stands in. Errors that setting aside
    would hide or invent -- a missing key, a bad mapping -- stop there, and the format's errors are
    reported alone. The set-aside document is only ever used to look for more errors.
    """
    errors = list(_flat(first))
    repaired = copy.deepcopy(data)
    dropped: list[KeyPath] = []
    current = errors
    model: Scenario | None = None
    for _ in range(MAX_REPAIRS):
        if not all(_set_aside(repaired, e, dropped) for e in current):
            return combine(errors)
        try:
            model = _validate(repaired, positions)
            break
        except ScenarioError as again:  # checks that run only once every field is valid
            current = [e for e in _flat(again) if not _under(e.path, dropped)]
            errors += current
    if model is None:
        return combine(errors)
    try:
        check_scenario(model, repaired, positions.copy(), library_dir=library_dir)
    except ScenarioError as exc:
        errors += [e for e in _flat(locate(exc, positions)) if not _under(e.path, dropped)]
    return combine(errors)


def _flat(error: ScenarioError) -> list[ScenarioError]:
    return list(error.errors) if isinstance(error, ScenarioErrors) else [error]


def _under(path: KeyPath, prefixes: Sequence[KeyPath]) -> bool:
    return any(path[: len(p)] == p for p in prefixes)


def _set_aside(doc: dict[str, Any], error: ScenarioError, dropped: list[KeyPath]) -> bool:
    """Drop the value ``error`` is about from ``doc``, when that is safe (see :func:`_with_later_stages`)."""
    path = error.path
    if not path or error.message.startswith("missing required key"):
        return False
    parent: Any = doc
    for key in path[:-1]:
        in_mapping = isinstance(parent, dict) and key in parent
        in_list = isinstance(parent, list) and isinstance(key, int) and 0 <= key < len(parent)
        if not (in_mapping or in_list):
            return False
        parent = parent[key]
    leaf = path[-1]
    if not isinstance(parent, dict) or leaf not in parent:
        return False
    if isinstance(parent[leaf], dict) and not error.message.startswith("unknown key"):
        return False
    del parent[leaf]
    dropped.append(path)
    return True


def _canonical_tree_settings(
    data: dict[str, Any], model: Scenario, settings: dict[str, dict[str, Any]]
) -> bool:
    """Rewrite each phase's ``tree: {name, with}`` in ``data`` to the settings the checks kept (the
    declared types, defaults left out); return whether anything changed.

    So a tree whose parameters are all set to their defaults *is* the plain tree -- same key, same
    random streams, same content hash -- and ``{spring_a: 3}`` is the same tree as ``{spring_a: 3.0}``.
    """
    changed = False
    for pname, phase in model.phases.phases.items():
        kept = settings.get(pname, {})
        if json.dumps(kept, sort_keys=True) == json.dumps(phase.tree_with, sort_keys=True):
            continue
        data["phases"][pname]["tree"] = {"name": phase.tree_name, "with": kept} if kept else phase.tree_name
        changed = True
    return changed


def _top_level_keys() -> list[str]:
    return [f.alias or name for name, f in Scenario.model_fields.items()]


def load_scenario(
    path: str | Path, overrides: Sequence[str] = (), *, library_dir: Path | None = LIBRARY_DIR
) -> LoadedScenario:
    """Load, merge, override, validate and check the scenario file at ``path``.

    ``overrides`` are ``"dotted.key=value"`` strings, values parsed as YAML. Raises
    :class:`ScenarioError` (possibly a :class:`~swarmbt.scenario.explain.ScenarioErrors` listing
    several) with file, line and column.
    """
    path = existing_or_shipped(path)
    data, positions = load_document(path)
    return build_scenario(data, positions, path=path, overrides=overrides, library_dir=library_dir)


def load_scenario_text(
    text: str,
    *,
    filename: str = "<string>",
    base_dir: Path | None = None,
    overrides: Sequence[str] = (),
    library_dir: Path | None = LIBRARY_DIR,
) -> LoadedScenario:
    """Like :func:`load_scenario` for YAML text; ``extends`` is relative to ``base_dir`` (default: cwd)."""
    data, positions = load_document(text=text, filename=filename, base_dir=base_dir)
    return build_scenario(data, positions, path=None, overrides=overrides, library_dir=library_dir)
