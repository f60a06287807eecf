"""Scenarios that ship with swarmbt, found by name from any folder.

``swarmbt run adaptive`` runs the packaged ``adaptive.yaml`` and a user's file may say ``extends:
paper`` to build on the packaged ``include/paper.yaml``, wherever swarmbt is installed (a checkout,
an editable install or a wheel): the files are package data of ``swarmbt.scenarios``. A name is
only tried when no file of that name exists, so a path that exists always wins over a shipped name.

Names are file stems: ``adaptive`` (a top-level scenario), ``search_then_recruit`` (one of the
gallery) and ``paper`` (an include, a fragment to extend, not run). Sweep files ship beside the
scenarios and are found the same way by ``swarmbt sweep``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path

import yaml

__all__ = ["Shipped", "find", "names", "shipped", "shipped_dir"]


@dataclass(frozen=True)
class Shipped:
    """One shipped file: its name, its path, what it is and what it says it does."""

    name: str
    path: Path
    kind: str  # "scenario", "include" or "sweep"
    description: str


def shipped_dir() -> Path:
    """The folder the shipped scenarios are installed in (``scenarios/`` of a checkout)."""
    return Path(str(resources.files("swarmbt.scenarios")))


def _kind(relative: Path, data: object) -> str:
    if relative.parts[0] == "include":
        return "include"
    if isinstance(data, dict) and "scenarios" in data and "phases" not in data:
        return "sweep"
    return "scenario"


@cache
def shipped() -> tuple[Shipped, ...]:
    """Every shipped file, scenarios first, then sweeps and includes, each group by name."""
    root = shipped_dir()
    found = []
    for path in sorted(root.rglob("*.yaml")):
        relative = path.relative_to(root)
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
        except (OSError, yaml.YAMLError):  # pragma: no cover - the shipped files are tested to load
            continue
        description = str(data.get("description", "")) if isinstance(data, dict) else ""
        found.append(Shipped(path.stem, path, _kind(relative, data), " ".join(description.split())))
    order = {"scenario": 0, "sweep": 1, "include": 2}
    # a name two files share (literal/sweeper beside sweeper) finds the one nearer the top first
    return tuple(sorted(found, key=lambda s: (order[s.kind], s.name, len(s.path.relative_to(root).parts))))


def find(name: str, kinds: tuple[str, ...] = ("scenario", "include", "sweep")) -> Path | None:
    """The shipped file called ``name`` (a stem, with or without ``.yaml``), or ``None``."""
    stem = name[: -len(".yaml")] if name.endswith(".yaml") else name
    if not stem or "/" in stem or "\\" in stem:
        return None
    for item in shipped():
        if item.name == stem and item.kind in kinds:
            return item.path
    return None


def names(kinds: tuple[str, ...] = ("scenario", "include", "sweep")) -> list[str]:
    """Every shipped name of these kinds (for a did-you-mean)."""
    return [item.name for item in shipped() if item.kind in kinds]
