"""steps_in_phase_at_least: time since the robot entered its current phase."""

from __future__ import annotations

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_counts_from_phase_since() -> None:
    h = NodeHarness("steps_in_phase_at_least", 10, robots=3, step=100)
    h.set("phase_since", [85, 90, 95])
    assert h.tick().tolist() == [st.SUCCESS, st.SUCCESS, st.FAILURE]  # 15, 10, 5 steps in
    h.set("phase_since", [101, 101, 91])
    assert h.tick().tolist() == [st.FAILURE, st.FAILURE, st.SUCCESS]  # step 101: 0, 0, 10


def test_becomes_true_as_steps_pass() -> None:
    h = NodeHarness("steps_in_phase_at_least", {"steps": 3}, robots=1, step=1)
    h.set("phase_since", 1)
    assert [int(h.tick()[0]) for _ in range(5)] == [st.FAILURE] * 3 + [st.SUCCESS] * 2


def test_zero_is_always_true() -> None:
    h = NodeHarness("steps_in_phase_at_least", 0, robots=1, step=5)
    h.set("phase_since", 5)
    assert h.tick().tolist() == [st.SUCCESS]


def test_rows_independent() -> None:
    h = NodeHarness("steps_in_phase_at_least", 4, robots=3, worlds=2, step=10)
    h.set("phase_since", [0, 7, 8, 9, 10, 3])
    assert_rows_independent(h)
