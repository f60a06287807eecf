"""phase_is: the robot's colony-level phase, resolved by name when the scenario loads."""

from __future__ import annotations

import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent

PHASES = ("gradient", "sweeper", "random_walk")


def test_matches_the_phase_code() -> None:
    h = NodeHarness("phase_is", "sweeper", robots=4, phases=PHASES)
    h.set("phase", [0, 1, 2, 1])
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS, st.FAILURE, st.SUCCESS]


def test_first_phase_is_code_zero() -> None:
    h = NodeHarness("phase_is", {"phase": "gradient"}, robots=2, phases=PHASES)
    assert h.tick().tolist() == [st.SUCCESS, st.SUCCESS]


def test_unknown_phase_rejected_with_suggestion() -> None:
    with pytest.raises(ScenarioError) as err:
        NodeHarness("phase_is", "sweep", phases=PHASES)
    assert err.value.hint == "sweeper"


def test_no_phases_declared() -> None:
    with pytest.raises(ScenarioError, match="phases: none"):
        NodeHarness("phase_is", "gradient")


def test_rows_independent() -> None:
    h = NodeHarness("phase_is", "random_walk", robots=3, worlds=2, phases=PHASES)
    h.set("phase", [2, 0, 2, 1, 2, 0])
    assert_rows_independent(h)
