"""line_spring: the sweeper's spring a·r/r_c − b·r̂ from nearest or relative-neighbourhood links."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness, assert_rows_independent

LAW = {"a": 1.0, "b": 0.5}

ONE_METRE = {"comm_range": 1.0}
"""The radio range the distances below are chosen for."""


def force(h: NodeHarness, row: int) -> tuple[float, float]:
    return float(h.bb["force_x"][row]), float(h.bb["force_y"][row])


def test_without_restrictions_it_is_the_papers_sum_over_every_neighbour() -> None:
    rng = np.random.default_rng(3)
    xy = rng.uniform(-0.6, 0.6, (6, 2))
    heading = rng.uniform(-np.pi, np.pi, 6)
    line = NodeHarness("line_spring", LAW, robots=6, hardware=ONE_METRE)
    paper = NodeHarness("spring_force", LAW, robots=6, hardware=ONE_METRE)
    for h in (line, paper):
        h.place(np.column_stack([xy, heading]))
        assert h.tick().tolist() == [st.SUCCESS] * 6
    assert np.array_equal(line.bb["force_x"], paper.bb["force_x"])
    assert np.array_equal(line.bb["force_y"], paper.bb["force_y"])


def test_relative_neighbourhood_drops_a_neighbour_behind_a_nearer_one() -> None:
    # Robots in a row at x = 0, 0.3, 0.7: robot 1 is nearer than robot 2 both to robot 0 and to
    # robot 2, so robot 0 feels only robot 1 (pushed back, 0.3 - 0.5) and not robot 2.
    h = NodeHarness("line_spring", {**LAW, "relative": True}, robots=3, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.3, 0, 0), (0.7, 0, 0)])
    h.tick()
    assert force(h, 0) == pytest.approx((0.3 - 0.5, 0.0), abs=1e-12)
    # the middle robot keeps both of its neighbours: 0.3 m behind and 0.4 m ahead
    assert force(h, 1) == pytest.approx((-(0.3 - 0.5) + (0.4 - 0.5), 0.0), abs=1e-12)
    # robot 2 hears robot 0 at 0.7 m but robot 1 blocks it
    assert force(h, 2) == pytest.approx((-(0.4 - 0.5), 0.0), abs=1e-12)


def test_a_neighbour_off_to_the_side_is_not_blocked() -> None:
    # Robot 2 is as far from robot 0 as robot 1, at right angles: neither is nearer to the other
    # than to robot 0, so robot 0 keeps both links.
    h = NodeHarness("line_spring", {**LAW, "relative": True}, robots=3, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.8, 0, 0), (0, 0.8, 0)])
    h.tick(rows=[0])
    assert force(h, 0) == pytest.approx((0.3, 0.3), abs=1e-12)


def test_only_heard_robots_block() -> None:
    h = NodeHarness("line_spring", {**LAW, "relative": True}, robots=3, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.3, 0, 0), (0.7, 0, 0)])
    h.unlink(0, 1)  # robot 0 no longer hears the robot between: robot 2 pulls it at 0.7 m
    h.tick(rows=[0])
    assert force(h, 0) == pytest.approx((0.7 - 0.5, 0.0), abs=1e-12)


def test_nearest_counts_the_k_nearest_and_every_tie() -> None:
    h = NodeHarness("line_spring", {**LAW, "nearest": 1}, robots=4, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.8, 0, 0), (0, 0.6, 0), (0, -0.9, 0)])
    h.tick(rows=[0])
    assert force(h, 0) == pytest.approx((0.0, 0.6 - 0.5), abs=1e-12)
    tie = NodeHarness("line_spring", {**LAW, "nearest": 1}, robots=3, hardware=ONE_METRE)
    tie.place([(0, 0, 0), (0.8, 0, 0), (0, 0.8, 0)])
    tie.tick(rows=[0])
    assert force(tie, 0) == pytest.approx((0.3, 0.3), abs=1e-12)


def test_pullers_apart_leaves_the_other_puller_out_of_a_pullers_sum_only() -> None:
    # Robots 0 and 1 are the pullers, 0.2 m apart; robot 2 is 0.8 m ahead of robot 0.
    h = NodeHarness("line_spring", {**LAW, "pullers_apart": True}, robots=3, pullers=[0, 1], hardware=ONE_METRE)
    h.place([(0, 0, 0), (0, 0.2, 0), (0.8, 0, 0)])
    h.tick()
    assert force(h, 0) == pytest.approx((0.3, 0.0), abs=1e-12)
    # robot 2 is no puller: it feels both pullers
    both = NodeHarness("spring_force", LAW, robots=3, pullers=[0, 1], hardware=ONE_METRE)
    both.place([(0, 0, 0), (0, 0.2, 0), (0.8, 0, 0)])
    both.tick()
    assert force(h, 2) == pytest.approx(force(both, 2), abs=1e-12)


def test_pullers_apart_goes_by_the_broadcast_flag() -> None:
    h = NodeHarness("line_spring", {**LAW, "pullers_apart": True}, robots=3, pullers=[0, 1], hardware=ONE_METRE)
    h.place([(0, 0, 0), (0, 0.2, 0), (0.8, 0, 0)])
    h.broadcast("puller", [False, False, False])  # robot 1 does not say it is a puller
    h.tick(rows=[0])
    assert force(h, 0) == pytest.approx((0.3, 0.2 - 0.5), abs=1e-12)


def test_adds_to_the_force_already_accumulated() -> None:
    h = NodeHarness("line_spring", {**LAW, "relative": True}, robots=2, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.8, 0, 0)])
    h.set("force_x", [1.0, 0.0])
    h.tick(rows=[0])
    assert force(h, 0) == pytest.approx((1.3, 0.0), abs=1e-12)


def test_rows_independent() -> None:
    rng = np.random.default_rng(11)
    params = {"a": 2.0, "b": 0.25, "relative": True, "pullers_apart": True, "nearest": 3}
    h = NodeHarness("line_spring", params, robots=8, worlds=2, pullers=[0, 1], hardware=ONE_METRE)
    h.place(np.column_stack([rng.uniform(-0.6, 0.6, (16, 2)), rng.uniform(-3, 3, 16)]))
    h.unlink(4, 6)
    assert_rows_independent(h)


def test_a_puller_never_blocks_a_link() -> None:
    # Robot 0 (a puller) is at the tip, puller 1 just behind it, robot 2 behind both. Robot 2 keeps
    # its link to the tip although puller 1 lies between, and the tip, which ignores puller 1, is
    # tied to robot 2: the link is felt both ways.
    h = NodeHarness("line_spring", {**LAW, "relative": True, "pullers_apart": True}, robots=3, pullers=[0, 1],
                    hardware=ONE_METRE)
    h.place([(0.6, 0, 0), (0.3, 0, 0), (0, 0, 0)])
    h.tick()
    assert force(h, 0) == pytest.approx((-(0.6 - 0.5), 0.0), abs=1e-12)
    assert force(h, 2) == pytest.approx(((0.3 - 0.5) + (0.6 - 0.5), 0.0), abs=1e-12)
    plain = NodeHarness("line_spring", {**LAW, "relative": True}, robots=3, pullers=[0, 1], hardware=ONE_METRE)
    plain.place([(0.6, 0, 0), (0.3, 0, 0), (0, 0, 0)])
    plain.tick()
    assert force(plain, 2) == pytest.approx((0.3 - 0.5, 0.0), abs=1e-12)  # the tip is blocked


def test_nearly_all_rows_ticked_computes_every_row_and_keeps_those_asked_for() -> None:
    # 16 worlds of 12: enough rows for the batch paths (float32 search, lane sums). Ticking all
    # but a few rows takes the path that computes every row and keeps the ones asked for; the
    # rows left out must keep their forces untouched.
    rng = np.random.default_rng(11)
    params = {"a": 2.5, "b": 0.25, "relative": True, "pullers_apart": True}
    h = NodeHarness("line_spring", params, robots=12, worlds=16, pullers=[0, 1], hardware=ONE_METRE)
    h.place(np.column_stack([rng.uniform(-0.5, 0.5, (192, 2)), rng.uniform(-3, 3, 192)]))
    left_out = [3, 17, 40, 41, 190]
    rows = np.setdiff1d(np.arange(192), left_out)
    assert_rows_independent(h, rows=rows)
    h.tick(rows)
    assert not h.bb["force_x"][left_out].any() and not h.bb["force_y"][left_out].any()
    assert h.bb["force_x"][rows].any()
