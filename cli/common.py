"""Steps several commands share: loading a scenario for the CLI."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path

from swarmbt.errors import ScenarioWarning
from swarmbt.scenario.loader import LoadedScenario, load_scenario

from . import output


def load(path: Path, overrides: Sequence[str] | None, *, show_warnings: bool = True) -> LoadedScenario:
    """Load ``path`` with ``--set`` overrides; print its warnings once, as ``warning:`` lines on stderr.

    Python's own warning output is silenced here because the loader also issues each warning as a
    :class:`ScenarioWarning` for library users, and the CLI should not print it twice.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ScenarioWarning)
        loaded = load_scenario(path, list(overrides or ()))
    if show_warnings:
        output.warnings(loaded.warnings)
    return loaded
