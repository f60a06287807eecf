"""Fixtures of the picture tests: a small scenario and a real view of it."""

from __future__ import annotations

from typing import Any

import pytest

from swarmbt.scenario.loader import LoadedScenario, load_scenario
from swarmbt.viz import simulate

from .helpers import SMALL, SPREAD


@pytest.fixture(scope="session")
def small() -> LoadedScenario:
    return load_scenario(SMALL, SPREAD)


@pytest.fixture(scope="session")
def start_view(small: LoadedScenario) -> dict[str, Any]:
    """The real view of the small scenario at step 0 (every blackboard key present)."""
    return simulate.view_of(simulate.start(small, steps=10))
