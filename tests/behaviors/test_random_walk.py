"""random_walk: straight runs, random turns, turning away from obstacles (no compass needed)."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness, assert_rows_independent
from swarmbt.world.motion import unicycle

MAX_SPEED = 0.05
MAX_TURN = np.pi / 4


def command_angle(h: NodeHarness) -> np.ndarray:
    return np.arctan2(h.bb["cmd_y"], h.bb["cmd_x"])


def test_goes_straight_at_the_requested_speed() -> None:
    h = NodeHarness("random_walk", {"turn_chance": 0.0, "speed": 0.5}, robots=2)
    assert h.tick().tolist() == [st.RUNNING, st.RUNNING]
    assert h.bb["cmd_x"].tolist() == pytest.approx([0.5 * MAX_SPEED] * 2)
    assert h.bb["cmd_y"].tolist() == [0.0, 0.0]


def test_a_big_turn_is_spread_over_steps_of_at_most_max_turn() -> None:
    h = NodeHarness("random_walk", {"turn_chance": 0.0}, robots=1)
    h.set("random_walk.turn", 2.0)
    angles, left = [], []
    for _ in range(4):
        h.tick()
        angles.append(command_angle(h)[0])
        left.append(h.bb["random_walk.turn"][0])
    assert angles == pytest.approx([MAX_TURN, MAX_TURN, 2.0 - 2 * MAX_TURN, 0.0])
    assert left == pytest.approx([2.0 - MAX_TURN, 2.0 - 2 * MAX_TURN, 0.0, 0.0])
    assert np.hypot(h.bb["cmd_x"][0], h.bb["cmd_y"][0]) == pytest.approx(MAX_SPEED)


def test_new_turns_are_uniform_within_max_angle() -> None:
    h = NodeHarness("random_walk", {"turn_chance": 1.0, "max_angle": 0.5}, robots=500)
    h.tick()
    angles = command_angle(h)
    assert np.all(np.abs(angles) <= 0.5)
    assert 0.2 < (angles > 0).mean() < 0.8
    assert abs(angles.mean()) < 0.05
    assert np.allclose(h.bb["random_walk.turn"], 0.0)  # each turn fits in one step


def test_turn_chance_sets_how_often_the_heading_changes() -> None:
    h = NodeHarness("random_walk", {"turn_chance": 0.1, "max_angle": 0.5}, robots=300, worlds=2)
    h.tick()
    turned = command_angle(h) != 0.0
    assert 0.06 < turned.mean() < 0.14


def test_obstacle_ahead_turns_on_the_spot_then_drives_away() -> None:
    h = NodeHarness("random_walk", {"turn_chance": 0.0}, robots=1)
    heading = np.zeros(1)
    h.sense(obstacle_ahead=True)
    turns = []
    for _ in range(3):
        h.tick()
        assert h.bb["cmd_x"][0] < 0  # asks for straight behind: the world turns on the spot
        # the world's motion model: turn toward the command by at most max_turn, then drive
        new_heading, speed = unicycle(h.bb["cmd_x"], h.bb["cmd_y"], heading, max_speed=MAX_SPEED,
                                      max_turn=MAX_TURN)
        assert speed[0] == 0.0
        turns.append(new_heading[0] - heading[0])
        heading = new_heading
    assert len({np.sign(t) for t in turns}) == 1  # keeps turning the same way while blocked
    assert abs(turns[0]) == pytest.approx(MAX_TURN)
    h.sense(obstacle_ahead=False)
    h.tick()
    assert h.bb["cmd_x"][0] > 0  # free again: drives on, finishing its turn at most max_turn a step


def test_blocked_turn_is_at_least_a_quarter_turn_and_sides_are_random() -> None:
    h = NodeHarness("random_walk", {"turn_chance": 0.0}, robots=400)
    h.sense(obstacle_ahead=True)
    h.tick()
    left = h.bb["random_walk.turn"]
    total = np.abs(left) + MAX_TURN  # what the robot had decided before this step's turn
    assert np.all(total >= np.pi / 2 - 1e-12)
    assert np.all(total <= np.pi + 1e-12)
    assert 0.4 < (left > 0).mean() < 0.6


def test_blocked_robot_continues_the_turn_it_had_started() -> None:
    h = NodeHarness("random_walk", {"turn_chance": 0.0}, robots=2)
    h.set("random_walk.turn", [-0.3, 0.3])
    h.sense(obstacle_ahead=True)
    h.tick()
    assert np.sign(h.bb["cmd_y"]).tolist() == [-1.0, 1.0]
    assert np.sign(h.bb["random_walk.turn"]).tolist() == [-1.0, 1.0]


def test_rows_independent() -> None:
    h = NodeHarness("random_walk", {"turn_chance": 0.3}, robots=6, worlds=2)
    h.sense(obstacle_ahead=[True, False, False, True, False, False] * 2)
    h.set("random_walk.turn", np.linspace(-2, 2, 12))
    assert_rows_independent(h, steps=5)
