"""reset_clock: put the sweep clock back to north with no turns counted."""

from __future__ import annotations

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_zeroes_the_clock_of_ticked_robots_only() -> None:
    h = NodeHarness("reset_clock", robots=3)
    h.set("clock_angle", [12.5, 3.0, 7.0])
    assert h.tick(rows=[0, 2]).tolist() == [st.SUCCESS, st.SUCCESS]
    assert h.bb["clock_angle"].tolist() == [0.0, 3.0, 0.0]


def test_declares_the_same_clock_key_as_clock_force() -> None:
    h = NodeHarness("reset_clock")
    clock = NodeHarness("clock_force", signals={"nest_gradient": "gradient"}).bb.specs["clock_angle"]
    assert h.bb.specs["clock_angle"] == clock


def test_rows_independent() -> None:
    h = NodeHarness("reset_clock", robots=2, worlds=2)
    h.set("clock_angle", [1.0, 2.0, 3.0, 4.0])
    assert_rows_independent(h, rows=[1, 2])
