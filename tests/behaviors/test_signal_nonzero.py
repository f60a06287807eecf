"""signal_nonzero: the robot's own gradient value is known, or its flood is raised."""

from __future__ import annotations

import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent

SIGNALS = {"nest_gradient": "gradient", "give_up": "flood"}


def test_gradient_value_known() -> None:
    h = NodeHarness("signal_nonzero", "nest_gradient", robots=4, signals=SIGNALS)
    h.set("nest_gradient", [0, 1, 7, 0])
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS, st.SUCCESS, st.FAILURE]


def test_flood_raised() -> None:
    h = NodeHarness("signal_nonzero", {"signal": "give_up"}, robots=2, signals=SIGNALS)
    assert h.tick().tolist() == [st.FAILURE, st.FAILURE]
    h.set("give_up", [False, True])
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS]


def test_hearing_a_value_is_not_holding_one() -> None:
    h = NodeHarness("signal_nonzero", "nest_gradient", robots=2, signals=SIGNALS)
    h.place([(0, 0, 0), (0.3, 0, 0)])
    h.broadcast("nest_gradient", [0, 3])
    assert h.tick().tolist() == [st.FAILURE, st.FAILURE]


def test_undeclared_signal_rejected_with_suggestion() -> None:
    with pytest.raises(ScenarioError) as err:
        NodeHarness("signal_nonzero", "nest_gradiant", signals=SIGNALS)
    assert err.value.path == ("signal_nonzero",)
    assert err.value.hint == "nest_gradient"


def test_rows_independent() -> None:
    h = NodeHarness("signal_nonzero", "nest_gradient", robots=3, worlds=2, signals=SIGNALS)
    h.set("nest_gradient", [0, 2, 0, 1, 0, 9])
    assert_rows_independent(h)
