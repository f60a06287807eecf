"""set_role: a robot takes on a role; neighbours hear it from the next step."""

from __future__ import annotations

import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_sets_role_and_succeeds() -> None:
    h = NodeHarness("set_role", "beacon", robots=3)
    assert h.bb["role"].tolist() == [0, 0, 0]
    assert h.tick(rows=[0, 2]).tolist() == [st.SUCCESS, st.SUCCESS]
    assert h.bb["role"].tolist() == [1, 0, 1]


def test_new_role_is_in_the_next_message() -> None:
    h = NodeHarness("set_role", "beacon", robots=2)
    before = h.messages()["role"]
    h.tick(rows=[1])
    assert before.tolist() == [[0, 0]]
    assert h.messages()["role"].tolist() == [[0, 1]]


def test_setting_the_same_role_again_is_harmless() -> None:
    h = NodeHarness("set_role", "walker", robots=2)
    h.set("role", [1, 0])
    assert h.tick().tolist() == [st.SUCCESS, st.SUCCESS]
    assert h.bb["role"].tolist() == [0, 0]


def test_unknown_role_rejected() -> None:
    with pytest.raises(ScenarioError) as err:
        NodeHarness("set_role", "bacon")
    assert err.value.hint == "beacon"


def test_rows_independent() -> None:
    h = NodeHarness("set_role", "beacon", robots=3, worlds=2)
    h.set("role", [0, 1, 0, 1, 1, 0])
    assert_rows_independent(h, rows=[0, 2, 3, 5])
