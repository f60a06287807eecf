"""hears_signal: some heard neighbour broadcasts a non-zero value (e.g. a sweeper hearing food)."""

from __future__ import annotations

import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent

SIGNALS = {"food_gradient": "gradient", "give_up": "flood"}

ONE_METRE = {"comm_range": 1.0}
"""The radio range the distances below are chosen for."""


def test_hears_a_nonzero_gradient_value() -> None:
    h = NodeHarness("hears_signal", "food_gradient", robots=3, signals=SIGNALS, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.5, 0, 0), (1.4, 0, 0)])  # robot 2 is out of range of robot 0 only
    h.broadcast("food_gradient", [0, 0, 4])
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS, st.FAILURE]
    h.broadcast("food_gradient", [0, 3, 0])
    assert h.tick().tolist() == [st.SUCCESS, st.FAILURE, st.SUCCESS]


def test_at_most_counts_only_values_up_to_it() -> None:
    h = NodeHarness("hears_signal", {"signal": "food_gradient", "at_most": 1}, robots=3, signals=SIGNALS,
                    hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.5, 0, 0), (1.4, 0, 0)])  # robots 0 and 2 are out of each other's range
    h.broadcast("food_gradient", [0, 2, 1])  # robot 2 is a source; robot 1 only knows of one
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS, st.FAILURE]
    h.broadcast("food_gradient", [1, 0, 0])
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS, st.FAILURE]


def test_own_value_does_not_count() -> None:
    h = NodeHarness("hears_signal", "food_gradient", robots=2, signals=SIGNALS, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.5, 0, 0)])
    h.set("food_gradient", [1, 0])
    h.broadcast("food_gradient", [1, 0])
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS]


def test_lost_message_is_not_heard() -> None:
    h = NodeHarness("hears_signal", "food_gradient", robots=2, signals=SIGNALS, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.5, 0, 0)])
    h.broadcast("food_gradient", [0, 2])
    h.unlink(0, 1)
    assert h.tick(rows=[0]).tolist() == [st.FAILURE]


def test_flood_heard_from_a_neighbour() -> None:
    h = NodeHarness("hears_signal", "give_up", robots=3, signals=SIGNALS, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.6, 0, 0), (1.2, 0, 0)])
    h.set("give_up", [True, False, False])  # broadcast from the blackboard
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS, st.FAILURE]


def test_unknown_signal_rejected() -> None:
    with pytest.raises(ScenarioError):
        NodeHarness("hears_signal", "food", signals=SIGNALS)


def test_rows_independent() -> None:
    h = NodeHarness("hears_signal", "food_gradient", robots=4, worlds=2, signals=SIGNALS, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.5, 0, 0), (1.0, 0, 0), (1.5, 0, 0)] * 2)
    h.broadcast("food_gradient", [0, 0, 0, 2, 5, 0, 0, 0])
    assert_rows_independent(h)
