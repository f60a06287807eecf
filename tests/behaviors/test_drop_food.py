"""drop_food: deliver the carried unit at the nest and count it."""

from __future__ import annotations

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_drops_only_at_nest_while_carrying() -> None:
    h = NodeHarness("drop_food", robots=4)
    h.sense(at_nest=[True, True, False, False])
    h.set("carrying", [True, False, True, False])
    assert h.tick().tolist() == [st.SUCCESS, st.FAILURE, st.FAILURE, st.FAILURE]
    assert h.bb["carrying"].tolist() == [False, False, True, False]
    assert h.bb["delivered"].tolist() == [1, 0, 0, 0]


def test_deliveries_accumulate_one_per_unit() -> None:
    h = NodeHarness("drop_food", robots=1)
    h.sense(at_nest=True)
    for trip in range(1, 4):
        h.set("carrying", True)
        assert h.tick().tolist() == [st.SUCCESS]
        assert h.tick().tolist() == [st.FAILURE]  # nothing left to drop
        assert h.bb["delivered"].tolist() == [trip]


def test_food_source_is_not_the_nest() -> None:
    h = NodeHarness("drop_food", robots=1)
    h.sense(at_food=True)
    h.set("carrying", True)
    assert h.tick().tolist() == [st.FAILURE]
    assert h.row(0)["carrying"] is True


def test_rows_independent() -> None:
    h = NodeHarness("drop_food", robots=3, worlds=2)
    h.sense(at_nest=[True, True, False, True, False, True])
    h.set("carrying", [True, False, True, True, True, True])
    h.set("delivered", [0, 3, 1, 0, 2, 5])
    assert_rows_independent(h)
