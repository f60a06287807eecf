"""follow_gradient: head for the nearest neighbour with the least non-zero value; pass it when close."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent
from swarmbt.world.motion import unicycle

SIGNALS = {"food_gradient": "gradient", "nest_gradient": "gradient", "give_up": "flood"}
MAX_SPEED = 0.05
BODY = 0.035


def harness(robots: int, params: object = "food_gradient") -> NodeHarness:
    return NodeHarness("follow_gradient", params, robots=robots, signals=SIGNALS)


def angle(h: NodeHarness, row: int = 0) -> float:
    return float(np.arctan2(h.bb["cmd_y"][row], h.bb["cmd_x"][row]))


def test_steers_toward_the_least_nonzero_value() -> None:
    h = harness(3)
    h.place([(0, 0, 0), (0.5, 0, 0), (0, 0.5, 0)])
    h.broadcast("food_gradient", [0, 3, 2])  # robot 2, to the left, is one hop closer to the food
    assert h.tick(rows=[0]).tolist() == [st.RUNNING]
    assert (h.bb["cmd_x"][0], h.bb["cmd_y"][0]) == pytest.approx((0.0, MAX_SPEED), abs=1e-12)


def test_zero_means_unknown_and_is_never_the_least() -> None:
    h = harness(3)
    h.place([(0, 0, 0), (0.5, 0, 0), (0, 0.5, 0)])
    h.broadcast("food_gradient", [0, 4, 0])
    h.tick(rows=[0])
    assert angle(h) == pytest.approx(0.0, abs=1e-12)


def test_hears_nothing_useful_fails_without_moving() -> None:
    h = harness(3)
    h.place([(0, 0, 0), (0.5, 0, 0), (3.0, 0, 0)])
    h.broadcast("food_gradient", [0, 0, 1])  # the only source is out of range
    assert h.tick(rows=[0]).tolist() == [st.FAILURE]
    assert (h.bb["cmd_x"][0], h.bb["cmd_y"][0]) == (0.0, 0.0)


def test_lost_message_is_not_followed() -> None:
    h = harness(3)
    h.place([(0, 0, 0), (0.5, 0, 0), (0, -0.5, 0)])
    h.broadcast("food_gradient", [0, 2, 5])
    h.unlink(0, 1)
    h.tick(rows=[0])
    assert angle(h) == pytest.approx(-np.pi / 2)


def test_among_equal_values_the_nearest_wins() -> None:
    h = harness(4)
    h.place([(0, 0, np.pi), (0.6, 0, 0), (0, -0.3, 0), (-0.2, 0.0, 0)])
    h.broadcast("food_gradient", [0, 2, 2, 5])
    h.tick(rows=[0])
    # robot 0 faces west (heading π): robot 2, 0.3 m south, is to its left
    assert angle(h) == pytest.approx(np.pi / 2)


def test_far_target_is_approached_head_on() -> None:
    h = harness(2, {"signal": "food_gradient", "speed": 0.4})
    h.link(0, 1, range=0.2, bearing=0.3)
    h.broadcast("food_gradient", [0, 1])
    h.tick(rows=[0])
    assert angle(h) == pytest.approx(0.3)
    assert np.hypot(h.bb["cmd_x"][0], h.bb["cmd_y"][0]) == pytest.approx(0.4 * MAX_SPEED)


@pytest.mark.parametrize(
    ("distance", "bearing", "expected"),
    [
        (6.0 * BODY, 0.2, 0.2),  # at the pass distance: still straight at it
        (4.0 * BODY, 0.2, 0.2 - np.pi / 4),  # half way to contact, target on the left: veer right 45°
        (5.0 * BODY, -0.1, -0.1 + np.pi / 8),  # a quarter of the way, target on the right: veer left
    ],
)
def test_veers_to_pass_a_close_target(distance: float, bearing: float, expected: float) -> None:
    h = harness(2, {"signal": "food_gradient", "pass_distance": 6.0})
    h.link(0, 1, range=distance, bearing=bearing)
    h.broadcast("food_gradient", [0, 3])
    assert h.tick(rows=[0]).tolist() == [st.RUNNING]
    assert angle(h) == pytest.approx(expected)


def test_pass_distance_zero_never_veers() -> None:
    h = harness(2, {"signal": "food_gradient", "pass_distance": 0.0})
    h.link(0, 1, range=4.0 * BODY, bearing=0.4)
    h.broadcast("food_gradient", [0, 3])
    h.tick(rows=[0])
    assert angle(h) == pytest.approx(0.4)


def test_slides_along_a_touching_target() -> None:
    h = harness(2)
    h.link(0, 1, range=2.5 * BODY, bearing=1.7)  # touching, on the left and a little behind
    h.broadcast("food_gradient", [0, 3])
    h.tick(rows=[0])
    assert angle(h) == pytest.approx(1.7 - np.pi / 2)  # along its side, never toward it
    assert h.bb["follow_gradient.spin"][0] == 0


def test_turns_on_the_spot_when_every_way_within_reach_closes_on_a_body() -> None:
    # touching target just left of straight ahead: every direction the world can turn to this step
    # (at most max_turn) closes on it, so the robot turns on the spot, to pass it on the right
    h = harness(2)
    h.link(0, 1, range=2.2 * BODY, bearing=0.1)
    h.broadcast("food_gradient", [0, 3])
    h.tick(rows=[0])
    heading, speed = unicycle(h.bb["cmd_x"][:1], h.bb["cmd_y"][:1], np.zeros(1), max_speed=MAX_SPEED,
                              max_turn=np.pi / 4)
    assert speed[0] == 0.0  # it does not push
    assert heading[0] == pytest.approx(-np.pi / 4)
    assert h.bb["follow_gradient.spin"][0] == -1
    # turned a quarter of a half turn, the target now lies further left: it drives off along it
    h.link(0, 1, range=2.2 * BODY, bearing=0.1 + np.pi / 4)
    h.tick(rows=[0])
    want = angle(h)
    assert np.hypot(h.bb["cmd_x"][0], h.bb["cmd_y"][0]) == pytest.approx(MAX_SPEED)
    assert -np.pi / 4 <= want <= np.pi / 4
    assert np.cos(want - (0.1 + np.pi / 4)) <= 1e-9  # not closing on the target
    assert h.bb["follow_gradient.spin"][0] == 0


def test_keeps_turning_the_same_way_while_it_cannot_drive() -> None:
    h = harness(2)
    h.set("follow_gradient.spin", 1)  # it had started turning left
    h.link(0, 1, range=2.2 * BODY, bearing=0.1)  # the target would otherwise send it right
    h.broadcast("food_gradient", [0, 3])
    h.tick(rows=[0])
    assert h.bb["cmd_x"][0] < 0 and h.bb["cmd_y"][0] > 0  # straight behind, on the left
    assert h.bb["follow_gradient.spin"][0] == 1


def test_steps_past_a_robot_in_the_way() -> None:
    h = harness(3)
    h.link(0, 1, range=0.6, bearing=0.0)  # the target, well ahead
    h.link(0, 2, range=2.4 * BODY, bearing=1.2)  # another walker touching on the left
    h.broadcast("food_gradient", [0, 2, 0])
    h.tick(rows=[0])
    want = angle(h)
    assert -np.pi / 4 <= want < 1.2 - np.pi / 2 + 1e-12  # slightly right of the target, clear of the walker
    assert np.cos(want - 1.2) <= 1e-9


def test_a_wall_ahead_makes_it_turn_away() -> None:
    h = harness(2)
    h.link(0, 1, range=0.6, bearing=0.0)
    h.broadcast("food_gradient", [0, 2])
    h.sense(obstacle_ahead=True)
    h.tick(rows=[0])
    assert h.bb["cmd_x"][0] < 0  # straight ahead is blocked: turn on the spot


def test_a_source_has_arrived_and_stands_still() -> None:
    h = harness(2)
    h.place([(0, 0, 0), (0.5, 0, 0)])
    h.set("food_gradient", [1, 2])
    h.set("cmd_x", [0.03, 0.0])
    h.broadcast("food_gradient", [1, 1])
    assert h.tick().tolist() == [st.SUCCESS, st.RUNNING]
    assert (h.bb["cmd_x"][0], h.bb["cmd_y"][0]) == (0.0, 0.0)
    assert angle(h, 1) == pytest.approx(np.pi)  # robot 1 heads back toward robot 0


def test_own_value_above_one_does_not_matter() -> None:
    h = harness(2)
    h.place([(0, 0, 0), (0, 0.5, 0)])
    h.set("food_gradient", [9, 0])
    h.broadcast("food_gradient", [0, 4])
    h.tick(rows=[0])
    assert angle(h) == pytest.approx(np.pi / 2)


def test_other_gradients_are_ignored() -> None:
    h = harness(3, "nest_gradient")
    h.place([(0, 0, 0), (0.5, 0, 0), (0, 0.5, 0)])
    h.broadcast("food_gradient", [0, 1, 0])
    h.broadcast("nest_gradient", [0, 0, 6])
    h.tick(rows=[0])
    assert angle(h) == pytest.approx(np.pi / 2)


def test_needs_a_gradient() -> None:
    with pytest.raises(ScenarioError, match="is a flood"):
        harness(1, "give_up")
    with pytest.raises(ScenarioError) as err:
        harness(1, "food_gradeint")
    assert err.value.hint == "food_gradient"


def test_rows_independent() -> None:
    rng = np.random.default_rng(4)
    h = NodeHarness("follow_gradient", "food_gradient", robots=8, worlds=2, signals=SIGNALS)
    h.place(np.column_stack([rng.uniform(-0.5, 0.5, (16, 2)), rng.uniform(-3, 3, 16)]))
    h.broadcast("food_gradient", rng.integers(0, 4, 16))
    h.set("food_gradient", [1, 0, 0, 2, 0, 0, 0, 0, 0, 1, 0, 0, 3, 0, 0, 0])
    h.link(5, 6, range=0.08, bearing=0.1)  # touching: steered clear
    h.link(9, 2, range=0.09, bearing=-2.0)
    h.sense(obstacle_ahead=[False, True, False, False] * 4)
    h.set("follow_gradient.spin", [0, 1, 0, -1] * 4)
    busy = (h.heard & (h.range < 3 * BODY)).any(axis=1) | h.senses.obstacle_ahead
    assert 4 <= busy.sum() < 16
    assert_rows_independent(h)
