"""line_stalled: a puller's clock has run a whole turn while its line stood still."""

from __future__ import annotations

import numpy as np

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness, assert_rows_independent

TURN = 2 * np.pi


def test_a_whole_turn_of_the_clock_without_the_line_is_a_stall() -> None:
    h = NodeHarness("line_stalled", 1, robots=3)
    h.set("clock_angle", [0.99 * TURN, TURN, 3.0 * TURN])
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS, st.SUCCESS]


def test_a_line_that_turns_with_its_clock_never_stalls() -> None:
    h = NodeHarness("line_stalled", 1, robots=1)
    for k in range(400):  # three turns, the line 0.3 rad behind the clock
        clock = 3 * TURN * k / 400
        h.set("clock_angle", [clock])
        h.set("line_angle", [max(clock - 0.3, 0.0)])
        assert h.tick().tolist() == [st.FAILURE]


def test_the_line_moving_again_ends_the_stall_and_starts_a_new_wait() -> None:
    h = NodeHarness("line_stalled", {"turns": 1, "progress": 0.4}, robots=1)
    h.set("clock_angle", [1.5 * TURN])
    assert h.tick().tolist() == [st.SUCCESS]
    h.set("line_angle", [0.3])  # not yet far enough
    assert h.tick().tolist() == [st.SUCCESS]
    h.set("line_angle", [0.45])
    assert h.tick().tolist() == [st.FAILURE]  # the line moved: marks taken at this clock
    assert h.bb["stall_clock"][0] == 1.5 * TURN and h.bb["stall_line"][0] == 0.45
    h.set("clock_angle", [2.49 * TURN])
    assert h.tick().tolist() == [st.FAILURE]
    h.set("clock_angle", [2.5 * TURN])
    assert h.tick().tolist() == [st.SUCCESS]


def test_turning_back_counts_as_moving() -> None:
    h = NodeHarness("line_stalled", {"progress": 0.4}, robots=1)
    h.set("clock_angle", [1.2 * TURN])
    h.set("line_angle", [-0.5])
    assert h.tick().tolist() == [st.FAILURE]


def test_rows_independent() -> None:
    h = NodeHarness("line_stalled", 1, robots=3, worlds=2)
    h.set("clock_angle", [0.0, 7.0, 6.0, 20.0, 3.0, 6.3])
    h.set("line_angle", [0.0, 0.0, 1.0, 19.0, 0.0, 0.1])
    assert_rows_independent(h)
