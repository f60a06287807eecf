"""track_line: a puller measures how far the line has turned, from its compass and one bearing."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, TreeHarness, assert_rows_independent

SIGNALS = {"nest_gradient": "gradient"}


def harness(robots: int = 2, pullers: int = 1, worlds: int = 1) -> NodeHarness:
    """Robots 0 … pullers - 1 are the pullers (named, so the tests can place them first)."""
    return NodeHarness("track_line", {}, robots=robots, pullers=list(range(pullers)), worlds=worlds, signals=SIGNALS)


def hops(h: NodeHarness, values: list[int]) -> None:
    """Each robot's nest hop count, held and sent."""
    h.set("nest_gradient", values)
    h.broadcast("nest_gradient", values)


def line_at(h: NodeHarness, angle: float, heading: float = 0.3) -> None:
    """The puller (robot 0) 1 m from the nest at world ``angle``; robot 1 half-way down the line."""
    h.place([
        (np.cos(angle), np.sin(angle), heading),
        (0.5 * np.cos(angle), 0.5 * np.sin(angle), 0.0),
    ])


def test_counts_a_whole_turn_of_the_line() -> None:
    h = harness()
    hops(h, [3, 2])
    for k in range(41):
        line_at(h, 2 * np.pi * k / 40, heading=0.1 * k)  # the puller's own heading does not matter
        assert h.tick(rows=[0]).tolist() == [st.SUCCESS]
    assert h.bb["line_angle"][0] == pytest.approx(2 * np.pi)


def test_turning_back_subtracts() -> None:
    h = harness()
    hops(h, [3, 2])
    for a in (0.0, 0.4, 0.8, 0.5):
        line_at(h, a)
        h.tick(rows=[0])
    assert h.bb["line_angle"][0] == pytest.approx(0.5)


def test_without_the_line_nothing_is_counted_and_the_next_measurement_starts_afresh() -> None:
    h = harness()
    line_at(h, 0.0)
    hops(h, [3, 2])
    h.tick(rows=[0])
    hops(h, [3, 0])  # the neighbour knows no way to the nest
    line_at(h, 1.0)
    assert h.tick(rows=[0]).tolist() == [st.FAILURE]
    assert h.bb["line_angle"][0] == 0.0 and np.isnan(h.bb["line_direction"][0])
    hops(h, [3, 2])
    line_at(h, 1.2)
    h.tick(rows=[0])
    line_at(h, 1.5)
    h.tick(rows=[0])
    assert h.bb["line_angle"][0] == pytest.approx(0.3)  # only the turn measured since the gap


def test_a_jump_is_a_new_reference_not_a_turn() -> None:
    h = harness()
    hops(h, [3, 2])
    for a in (0.0, 0.1, 0.1 + 3.0, 0.1 + 3.05):  # a jump of 3 rad in one step, then 0.05
        line_at(h, a)
        h.tick(rows=[0])
    assert h.bb["line_angle"][0] == pytest.approx(0.15)


def test_only_a_neighbour_nearer_the_nest_marks_the_line() -> None:
    h = harness()
    line_at(h, 0.0)
    hops(h, [3, 3])  # the other puller, same hop count: not down the line
    assert h.tick(rows=[0]).tolist() == [st.FAILURE]
    hops(h, [0, 2])  # the puller itself knows no way to the nest
    assert h.tick(rows=[0]).tolist() == [st.FAILURE]


def test_a_robot_without_a_compass_fails() -> None:
    h = harness(pullers=0)
    line_at(h, 0.0)
    hops(h, [3, 2])
    assert h.tick(rows=[0]).tolist() == [st.FAILURE]


def test_the_way_down_the_line_is_the_centroid_of_the_robots_nearer_the_nest() -> None:
    h = harness(robots=4)
    # robots 1 and 2 (hop 2) lie behind the puller, either side of the x axis; robot 3 (hop 4),
    # farther out and off to the side, is not down the line
    h.place([(1.0, 0.0, 0.0), (0.5, 0.2, 0.0), (0.6, -0.2, 0.0), (1.0, 0.4, 0.0)])
    hops(h, [3, 2, 2, 4])
    h.tick(rows=[0])
    # centroid (0.55, 0): the line runs along +x at the puller
    assert h.bb["line_direction"][0] == pytest.approx(0.0, abs=1e-12)


def test_unknown_signal_is_refused() -> None:
    with pytest.raises(ScenarioError, match="unknown signal"):
        NodeHarness("track_line", {"signal": "nowhere"}, robots=2, pullers=[0], signals=SIGNALS)


def test_rows_independent() -> None:
    h = harness(robots=3, pullers=2, worlds=2)
    h.place([(1, 0, 0), (0.5, 0, 0), (0, 1, 0)], world=0)
    h.place([(0, 1, 1), (0, 0.5, 0), (1, 1, 0)], world=1)
    hops(h, [3, 2, 3, 4, 1, 0])
    h.set("line_direction", [0.1, np.nan, 0.2, 1.0, 1.5, np.nan])
    assert_rows_independent(h)


@pytest.mark.parametrize("executor", ["batched", "py_trees"])
def test_a_tree_may_track_the_line_twice_a_tick_and_counts_each_turn_once(executor: str) -> None:
    # the sweep tree's pullers track their line, and the adaptive sweeper's give-up check does too
    # (its key, line_direction, starts as NaN in both: one declaration, not a conflict)
    tree = {"sequence": [{"track_line": "nest_gradient"}, {"track_line": "nest_gradient"}]}
    h = TreeHarness(tree, executor=executor, robots=2, pullers=[0], signals=SIGNALS)  # type: ignore[arg-type]
    hops(h, [3, 2])
    for k in range(21):
        line_at(h, 2 * np.pi * k / 20)
        h.tick()
    assert h.bb["line_angle"][0] == pytest.approx(2 * np.pi)
