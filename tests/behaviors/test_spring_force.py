"""spring_force: the sweeper's virtual spring F = a·r/r_c − b·r̂ per heard neighbour (paper §3.2.1)."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent

PAPERISH = {"a": 1.0, "b": 0.5}  # rest length (b/a)·r_c = 0.5 m with r_c = 1 m

ONE_METRE = {"comm_range": 1.0}
"""The radio range the distances below are chosen for."""


def pair(distance: float, bearing: float = 0.0, params: object = PAPERISH) -> NodeHarness:
    h = NodeHarness("spring_force", params, robots=2, hardware=ONE_METRE)
    h.place([(0.0, 0.0, 0.0), (distance * np.cos(bearing), distance * np.sin(bearing), 0.0)])
    return h


@pytest.mark.parametrize(
    ("distance", "expected_fx"),
    [(0.2, 0.2 - 0.5), (0.5, 0.0), (0.8, 0.8 - 0.5), (1.0, 0.5)],
)
def test_one_neighbour_ahead_magnitude_and_sign(distance: float, expected_fx: float) -> None:
    h = pair(distance)
    assert h.tick(rows=[0]).tolist() == [st.SUCCESS]
    assert h.bb["force_x"][0] == pytest.approx(expected_fx, abs=1e-12)
    assert h.bb["force_y"][0] == pytest.approx(0.0, abs=1e-12)


def test_close_neighbour_pushes_far_neighbour_pulls() -> None:
    h = pair(0.25, bearing=np.pi / 2)  # to the left, inside the rest length: pushed to the right
    h.tick()
    assert h.bb["force_x"][0] == pytest.approx(0.0, abs=1e-12)
    assert h.bb["force_y"][0] == pytest.approx(0.25 - 0.5)
    # robot 1 sees robot 0 on its right (heading 0): pushed to its left, away from robot 0
    assert h.bb["force_y"][1] == pytest.approx(-(0.25 - 0.5))


def test_expressed_in_the_robots_own_frame() -> None:
    h = NodeHarness("spring_force", PAPERISH, robots=2, hardware=ONE_METRE)
    h.place([(0.0, 0.0, np.pi / 2), (0.0, 0.8, 0.0)])  # robot 0 faces north, neighbour 0.8 m north
    h.tick(rows=[0])
    assert h.bb["force_x"][0] == pytest.approx(0.3)
    assert h.bb["force_y"][0] == pytest.approx(0.0, abs=1e-12)


def test_matches_the_formula_for_hand_placed_neighbours() -> None:
    rng = np.random.default_rng(5)
    xy = rng.uniform(-0.7, 0.7, (6, 2))
    heading = rng.uniform(-np.pi, np.pi, 6)
    a, b, rc = 0.8, 0.3, 1.0
    h = NodeHarness("spring_force", {"a": a, "b": b}, robots=6, hardware=ONE_METRE)
    h.place(np.column_stack([xy, heading]))
    h.tick()
    for i in range(6):
        total = np.zeros(2)
        for j in range(6):
            r = xy[j] - xy[i]
            d = np.hypot(*r)
            if j != i and d <= rc:
                total += a * r / rc - b * r / d
        c, s = np.cos(heading[i]), np.sin(heading[i])
        own = np.array([c * total[0] + s * total[1], -s * total[0] + c * total[1]])
        assert (h.bb["force_x"][i], h.bb["force_y"][i]) == pytest.approx(tuple(own), abs=1e-12)


def test_symmetric_neighbours_cancel_and_unheard_ones_do_not_count() -> None:
    h = NodeHarness("spring_force", PAPERISH, robots=4, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.3, 0, 0), (-0.3, 0, 0), (0, 1.5, 0)])  # robot 3 is out of range
    h.tick(rows=[0])
    assert (h.bb["force_x"][0], h.bb["force_y"][0]) == pytest.approx((0.0, 0.0), abs=1e-12)
    h.unlink(0, 2)  # robot 2's message is lost: only robot 1 pushes
    h.tick(rows=[0])
    assert h.bb["force_x"][0] == pytest.approx(0.3 - 0.5)


def test_roles_restrict_which_senders_count() -> None:
    h = NodeHarness("spring_force", {**PAPERISH, "roles": ["beacon"]}, robots=3, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.2, 0, 0), (0, 0.8, 0)])
    h.set("role", [0, 0, 1])  # only robot 2 (to the left, 0.8 m) is a beacon
    h.tick(rows=[0])
    assert (h.bb["force_x"][0], h.bb["force_y"][0]) == pytest.approx((0.0, 0.3), abs=1e-12)


def test_adds_to_the_force_already_accumulated() -> None:
    h = pair(0.8)
    h.set("force_x", [1.0, 0.0])
    h.set("force_y", [-2.0, 0.0])
    h.tick(rows=[0])
    assert (h.bb["force_x"][0], h.bb["force_y"][0]) == pytest.approx((1.3, -2.0))


def test_forces_start_from_zero_each_step() -> None:
    h = pair(0.8)
    h.tick()
    h.tick()
    assert h.bb["force_x"][0] == pytest.approx(0.3)


def test_unknown_role_in_list_rejected_at_its_index() -> None:
    with pytest.raises(ScenarioError) as err:
        NodeHarness("spring_force", {"roles": ["walker", "becon"]})
    assert err.value.path == ("spring_force", "roles", 1)


def test_rows_independent() -> None:
    rng = np.random.default_rng(9)
    h = NodeHarness("spring_force", {"a": 1.2, "b": 0.4}, robots=7, worlds=2, hardware=ONE_METRE)
    h.place(np.column_stack([rng.uniform(-0.6, 0.6, (14, 2)), rng.uniform(-3, 3, 14)]))
    h.unlink(3, 5)
    assert_rows_independent(h)
