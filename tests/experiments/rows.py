"""Hand-made rows of the results database, for tests that need runs with known numbers."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from swarmbt.experiments.store import ResultsStore, RunRow

DEFAULTS: dict[str, Any] = {
    "sweep": "known",
    "scenario": "gradient",
    "scenario_file": "gradient.yaml",
    "scenario_hash": "h" * 64,
    "grid": {},
    "food_distance": 1.0,
    "seed": 0,
    "steps": 400,
    "found": False,
    "time_found": None,
    "returned": 0,
    "return_rate": None,
    "found_in_phase": None,
    "phases": {},
    "steps_run": 400,
    "swarmbt_version": "0.1.0",
    "created": "2026-01-01T00:00:00+00:00",
}


def run_row(**fields: Any) -> RunRow:
    """A :class:`RunRow` with the given fields and plain defaults for the rest; the state digest
    is the seed's, so rows of different seeds differ."""
    values = {**DEFAULTS, **fields}
    values.setdefault("state_digest", f"{int(values['seed']):064x}")
    return RunRow(**values)


def database_of(path: Path, rows: Sequence[RunRow]) -> Path:
    """A new results database at ``path`` holding ``rows``."""
    with ResultsStore.open(path, create=True) as store:
        store.insert(rows)
    return path
