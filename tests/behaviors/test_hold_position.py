"""hold_position: zero motion for this step."""

from __future__ import annotations

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_overrides_an_earlier_command_and_succeeds() -> None:
    h = NodeHarness("hold_position", robots=3)
    h.set("cmd_x", [0.05, 0.02, -0.01])
    h.set("cmd_y", [0.0, 0.03, 0.01])
    assert h.tick(rows=[0, 1]).tolist() == [st.SUCCESS, st.SUCCESS]
    assert h.bb["cmd_x"].tolist() == [0.0, 0.0, -0.01]
    assert h.bb["cmd_y"].tolist() == [0.0, 0.0, 0.01]


def test_leaves_forces_alone() -> None:
    h = NodeHarness("hold_position", robots=1)
    h.set("force_x", 0.7)
    h.tick()
    assert h.bb["force_x"][0] == 0.7


def test_rows_independent() -> None:
    h = NodeHarness("hold_position", robots=3, worlds=2)
    h.set("cmd_x", [0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    assert_rows_independent(h, steps=1, rows=[0, 3, 4])
