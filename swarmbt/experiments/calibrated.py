"""The defaults chosen with an outcome in view, and whether a boundary came from runs that used them.

The paper gives no radio range and no sweeper constants, so some of the model's defaults had to be
chosen; most for a reason in the robots' bodies or the radio (docs/calibration.md), but two with
the very boundary they later produce in view. A boundary measured at such a default reproduces a
choice, not a finding, and the report says so.

**The rule.** A region boundary is ``calibrated`` when every run it comes from used a default that
was chosen with that boundary in view, at the chosen value; otherwise it is ``measured``. Only what
the docs say was chosen for an outcome is listed here (:data:`CALIBRATED`):

* ``swarm.comm_range`` 1.5 m, the shortest range at which the gradient finds food at 1.5 m in more
  than half its worlds, chosen so that the *gradient's* boundary falls in the paper's r2;
* ``spring_a`` 3.75 (2.5 per metre at the 1.5 m range), the stiffness restated per metre when the
  range grew, so that the *sweeper's* boundary (r3) stayed where it was and an r4 beyond it survived.

**Which runs.** A boundary belongs to an algorithm by its scenario file: ``gradient.yaml`` (also
``literal/gradient.yaml``) is the gradient, ``sweeper.yaml`` the sweeper; variants that a sweep names
apart (``per_scenario: {name: ...}``) keep their file. A run's value of a key is its grid's when the
sweep set it; else the scenario document's, when the run's scenario file can still be read and sets
it; else the shipped default, which is the chosen value.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path
from typing import Any

from .regions import Boundary

__all__ = [
    "CALIBRATED",
    "CALIBRATED_BASIS",
    "MEASURED_BASIS",
    "CalibratedDefault",
    "basis_of",
    "calibrated_by",
    "labelled",
]

MEASURED_BASIS = "measured"
CALIBRATED_BASIS = "calibrated"


@dataclass(frozen=True)
class CalibratedDefault:
    """A default chosen with one algorithm's boundary in view (``key`` as for ``swarmbt run --set``)."""

    key: str
    value: float
    algorithm: str
    """The scenario file stem whose boundary it was chosen for (``gradient``, ``sweeper``)."""
    outcome: str
    doc: str


CALIBRATED: tuple[CalibratedDefault, ...] = (
    CalibratedDefault(
        key="swarm.comm_range",
        value=1.5,
        algorithm="gradient",
        outcome="the gradient's boundary in the paper's r2: the shortest range at which it finds food at 1.5 m "
        "in more than half its worlds",
        doc="docs/calibration.md#the-world-and-the-robots-scenariosincludepaperyaml",
    ),
    CalibratedDefault(
        key="phases.sweeper.tree.with.spring_a",
        value=3.75,
        algorithm="sweeper",
        outcome="the sweeper's boundary (r3) kept at the 1.5 m range, and an r4 beyond it: the stiffness restated "
        "as 2.5 per metre times the range",
        doc="docs/history.md#2026-12-17-the-radio-range-moves-the-gradients-reach",
    ),
)
"""Every default chosen with a boundary in view; docs/calibration.md and docs/calibration-sweeper.md tag
the same rows ``[outcome: ...]``, with the other defaults chosen for an outcome."""


def _lookup(doc: Any, key: str) -> Any:
    """The value at dotted ``key`` in a scenario document (``None`` where it does not say)."""
    node = doc
    for part in key.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            return None
    return node


@lru_cache(maxsize=64)
def _document(path: str) -> dict[str, Any] | None:
    """The scenario document of ``path`` with its ``extends`` merged in, or ``None`` if it cannot be read."""
    from swarmbt.errors import SwarmBTError
    from swarmbt.scenario.loader import load_document

    if not Path(path).is_file():
        return None
    try:
        data, _ = load_document(path)
    except (SwarmBTError, OSError, ValueError):
        return None
    return data


def _value(row: Any, entry: CalibratedDefault) -> Any:
    grid: dict[str, Any] = row.grid
    if entry.key in grid:
        return grid[entry.key]
    doc = _document(str(row.scenario_file))
    found = _lookup(doc, entry.key) if doc is not None else None
    return entry.value if found is None else found


def _same(value: Any, chosen: float) -> bool:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    return math.isclose(float(value), chosen, rel_tol=0.0, abs_tol=1e-12)


def calibrated_by(rows: Iterable[Any]) -> tuple[CalibratedDefault, ...]:
    """The chosen defaults every one of ``rows`` (runs of one boundary) used for its own algorithm."""
    members = list(rows)
    if not members:
        return ()
    out = []
    for entry in CALIBRATED:
        if all(Path(str(r.scenario_file)).stem == entry.algorithm and _same(_value(r, entry), entry.value)
               for r in members):
            out.append(entry)
    return tuple(out)


def basis_of(rows: Iterable[Any]) -> tuple[str, tuple[str, ...]]:
    """``("calibrated", keys)`` if the boundary of ``rows`` rests on a chosen default, else ``("measured", ())``."""
    keys = tuple(e.key for e in calibrated_by(rows))
    return (CALIBRATED_BASIS if keys else MEASURED_BASIS), keys


def labelled(bound: Boundary, rows: Iterable[Any]) -> Boundary:
    """``bound`` with its :func:`basis_of` the ``rows`` it was found from."""
    basis, keys = basis_of(rows)
    return replace(bound, basis=basis, calibrated_by=keys)
