"""carrying_food: whether the robot holds a food unit."""

from __future__ import annotations

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_reports_carrying() -> None:
    h = NodeHarness("carrying_food", robots=3)
    assert h.tick().tolist() == [st.FAILURE] * 3
    h.set("carrying", [True, False, True])
    assert h.tick().tolist() == [st.SUCCESS, st.FAILURE, st.SUCCESS]


def test_writes_nothing() -> None:
    h = NodeHarness("carrying_food", robots=2)
    h.set("carrying", [True, False])
    h.tick()
    assert h.bb["carrying"].tolist() == [True, False]


def test_rows_independent() -> None:
    h = NodeHarness("carrying_food", robots=3, worlds=2)
    h.set("carrying", [True, False, False, True, True, False])
    assert_rows_independent(h)
