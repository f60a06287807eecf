"""role_is: a robot's own role, nothing else."""

from __future__ import annotations

import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_matches_own_role_only() -> None:
    h = NodeHarness("role_is", "beacon", robots=3)
    h.set("role", [0, 1, 0])  # walker, beacon, walker
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS, st.FAILURE]


def test_long_form_and_custom_roles() -> None:
    h = NodeHarness("role_is", {"role": "scout"}, robots=3, roles=("walker", "beacon", "scout"))
    h.set("role", [2, 1, 2])
    assert h.tick().tolist() == [st.SUCCESS, st.FAILURE, st.SUCCESS]


def test_neighbours_roles_do_not_matter() -> None:
    h = NodeHarness("role_is", "beacon", robots=2)
    h.place([(0, 0, 0), (0.3, 0, 0)])
    h.set("role", [0, 1])
    h.broadcast("role", [1, 1])  # even a message claiming robot 0 is a beacon changes nothing
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS]


def test_unknown_role_is_a_scenario_error_with_suggestion() -> None:
    with pytest.raises(ScenarioError) as err:
        NodeHarness("role_is", "becon")
    assert err.value.path == ("role_is",)
    assert err.value.hint == "beacon"


def test_rows_independent() -> None:
    h = NodeHarness("role_is", "walker", robots=4, worlds=2)
    h.set("role", [0, 1, 1, 0, 1, 0, 0, 1])
    assert_rows_independent(h)
