"""at_nest: touching the nest (a proximity sensor)."""

from __future__ import annotations

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_reads_the_sensor() -> None:
    h = NodeHarness("at_nest", robots=3)
    assert h.tick().tolist() == [st.FAILURE] * 3
    h.sense(at_nest=[False, True, True])
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS, st.SUCCESS]
    h.sense(at_nest=False, rows=[1])
    assert h.tick().tolist() == [st.FAILURE, st.FAILURE, st.SUCCESS]


def test_other_sensors_do_not_matter() -> None:
    h = NodeHarness("at_nest", robots=1)
    h.sense(**{k: True for k in ("at_nest", "at_food", "obstacle_ahead") if k != "at_nest"})
    assert h.tick().tolist() == [st.FAILURE]


def test_rows_independent() -> None:
    h = NodeHarness("at_nest", robots=3, worlds=2)
    h.sense(at_nest=[True, False, True, False, False, True])
    assert_rows_independent(h)
