"""pick_up_food: take a unit at the food when empty-handed."""

from __future__ import annotations

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_picks_up_only_at_food_and_empty_handed() -> None:
    h = NodeHarness("pick_up_food", robots=4)
    h.sense(at_food=[True, True, False, False])
    h.set("carrying", [False, True, False, True])
    assert h.tick().tolist() == [st.SUCCESS, st.FAILURE, st.FAILURE, st.FAILURE]
    assert h.bb["carrying"].tolist() == [True, True, False, True]


def test_second_pick_up_fails_the_source_is_unlimited() -> None:
    h = NodeHarness("pick_up_food", robots=2)
    h.sense(at_food=True)
    assert h.tick().tolist() == [st.SUCCESS, st.SUCCESS]
    assert h.tick().tolist() == [st.FAILURE, st.FAILURE]
    h.set("carrying", False, rows=[0])
    assert h.tick().tolist() == [st.SUCCESS, st.FAILURE]


def test_nest_is_not_food() -> None:
    h = NodeHarness("pick_up_food", robots=1)
    h.sense(at_nest=True)
    assert h.tick().tolist() == [st.FAILURE]
    assert h.bb["carrying"].tolist() == [False]


def test_rows_independent() -> None:
    h = NodeHarness("pick_up_food", robots=3, worlds=2)
    h.sense(at_food=[True, False, True, True, True, False])
    h.set("carrying", [False, False, True, False, True, False])
    assert_rows_independent(h)
