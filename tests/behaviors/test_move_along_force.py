"""move_along_force: motion proportional to the virtual force; robots at the nest stay put."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_command_is_gain_times_force() -> None:
    h = NodeHarness("move_along_force", {"gain": 0.05}, robots=2)
    h.set("force_x", [2.0, -0.2])
    h.set("force_y", [-1.0, 0.4])
    assert h.tick().tolist() == [st.RUNNING, st.RUNNING]
    assert h.bb["cmd_x"].tolist() == pytest.approx([0.1, -0.01])
    assert h.bb["cmd_y"].tolist() == pytest.approx([-0.05, 0.02])


def test_robots_touching_the_nest_never_move() -> None:
    # the paper: "two robots directly next to the nest never move regardless of the virtual forces"
    h = NodeHarness("move_along_force", robots=3)
    h.sense(at_nest=[True, False, True])
    h.set("force_x", 5.0)
    assert h.tick().tolist() == [st.RUNNING] * 3
    assert h.bb["cmd_x"].tolist() == [0.0, pytest.approx(0.25), 0.0]


def test_pullers_are_never_held() -> None:
    h = NodeHarness("move_along_force", robots=2, pullers=[0])
    h.sense(at_nest=True)
    h.set("force_x", 1.0)
    h.tick()
    assert h.bb["cmd_x"].tolist() == [pytest.approx(0.05), 0.0]


def test_a_crowd_at_the_nest_moves_until_only_the_anchors_hold() -> None:
    signals = {"nest_gradient": "gradient"}
    h = NodeHarness("move_along_force", {"nest_signal": "nest_gradient"}, robots=5, signals=signals)
    h.place([(0.0, 0.0), (0.08, 0.0), (-0.08, 0.0), (0.0, 0.08), (0.6, 0.0)])
    h.sense(at_nest=[True, True, True, True, False])
    h.broadcast("nest_gradient", [1, 1, 1, 1, 2])  # robots touching the nest are its gradient's sources
    h.set("force_x", 1.0)
    h.tick()
    assert h.bb["cmd_x"].tolist() == pytest.approx([0.05] * 5)  # each hears 2 or 3 others at the nest
    h.broadcast("nest_gradient", [1, 1, 0, 0, 2])  # two left: robots 0 and 1 are the anchors
    h.set("force_x", 1.0)
    h.tick()
    assert h.bb["cmd_x"].tolist() == pytest.approx([0.0, 0.0, 0.05, 0.05, 0.05])


def _three_at_the_nest(params: dict[str, object], worlds: int) -> NodeHarness:
    signals = {"nest_gradient": "gradient"}
    h = NodeHarness("move_along_force", params, robots=5, worlds=worlds, signals=signals)
    for w in range(worlds):
        h.place([(0.0, 0.0), (0.08, 0.0), (-0.08, 0.0), (0.0, 0.08), (0.6, 0.0)], world=w)
    # robots 1, 2 and 3 touch the nest (robot 0 stands off it): each hears two others there
    h.sense(at_nest=[False, True, True, True, False] * worlds)
    h.broadcast("nest_gradient", [2, 1, 1, 1, 2] * worlds)
    h.set("force_x", 1.0)
    return h


def test_a_group_one_too_large_leaves_the_nest_by_coin_flips() -> None:
    worlds = 200
    h = _three_at_the_nest({"nest_signal": "nest_gradient", "nest_leave_chance": 0.5}, worlds)
    h.tick()
    moving = (h.bb["cmd_x"].reshape(worlds, 5) > 0)
    assert moving[:, [0, 4]].all()  # robots off the nest are never held
    share = moving[:, 1:4].mean()
    assert 0.4 < share < 0.6  # each of the three moves on with chance 0.5, on its own coin
    everyone_left = moving[:, 1:4].all(axis=1).mean()
    assert everyone_left < 0.25  # about 1 in 8, against every world without the coin
    assert_rows_independent(h)
    plain = _three_at_the_nest({"nest_signal": "nest_gradient"}, 2)
    plain.tick()
    assert plain.bb["cmd_x"].tolist() == pytest.approx([0.05] * 10)  # without it all three leave at once


def test_the_coin_flips_differ_from_step_to_step() -> None:
    h = _three_at_the_nest({"nest_signal": "nest_gradient", "nest_leave_chance": 0.5}, 8)
    h.tick()
    first = h.bb["cmd_x"].copy()
    h.set("force_x", 1.0)
    h.tick()
    assert not np.array_equal(first, h.bb["cmd_x"])


def test_a_larger_crowd_spreads_whatever_the_leave_chance() -> None:
    signals = {"nest_gradient": "gradient"}
    params = {"nest_signal": "nest_gradient", "nest_leave_chance": 0.1}
    h = NodeHarness("move_along_force", params, robots=4, signals=signals)
    h.place([(0.0, 0.0), (0.08, 0.0), (-0.08, 0.0), (0.0, 0.08)])
    h.sense(at_nest=True)
    h.broadcast("nest_gradient", [1, 1, 1, 1])  # each hears three others at the nest
    h.set("force_x", 1.0)
    h.tick()
    assert h.bb["cmd_x"].tolist() == pytest.approx([0.05] * 4)


def test_nest_crowd_sets_how_many_anchors_may_hear_each_other() -> None:
    signals = {"nest_gradient": "gradient"}
    h = NodeHarness("move_along_force", {"nest_signal": "nest_gradient", "nest_crowd": 3}, robots=4,
                    signals=signals)
    h.place([(0.0, 0.0), (0.08, 0.0), (-0.08, 0.0), (0.0, 0.08)])
    h.sense(at_nest=True)
    h.broadcast("nest_gradient", [1, 1, 1, 1])
    h.set("force_y", 1.0)
    h.tick()
    assert h.bb["cmd_y"].tolist() == [0.0] * 4


def test_nest_signal_must_be_a_gradient() -> None:
    with pytest.raises(ScenarioError, match="unknown signal"):
        NodeHarness("move_along_force", {"nest_signal": "nest"}, signals={"nest_gradient": "gradient"})


def test_hold_at_nest_can_be_turned_off() -> None:
    h = NodeHarness("move_along_force", {"hold_at_nest": False, "gain": 1.0}, robots=1)
    h.sense(at_nest=True)
    h.set("force_y", 0.01)
    h.tick()
    assert h.bb["cmd_y"][0] == pytest.approx(0.01)


def test_deadband_stops_weak_forces() -> None:
    h = NodeHarness("move_along_force", {"deadband": 0.5, "gain": 0.1}, robots=3)
    h.set("force_x", [0.3, 0.3, 0.6])
    h.set("force_y", [0.3, 0.4, 0.0])  # |F| = 0.42, 0.5, 0.6
    h.tick()
    assert h.bb["cmd_x"].tolist() == pytest.approx([0.0, 0.03, 0.06])
    assert h.bb["cmd_y"].tolist() == pytest.approx([0.0, 0.04, 0.0])


def test_no_force_no_motion() -> None:
    h = NodeHarness("move_along_force", robots=1)
    h.tick()
    assert (h.bb["cmd_x"][0], h.bb["cmd_y"][0]) == (0.0, 0.0)


def test_rows_independent() -> None:
    rng = np.random.default_rng(2)
    h = NodeHarness("move_along_force", {"deadband": 0.2}, robots=4, worlds=2)
    h.sense(at_nest=[True, False, False, False, False, True, False, False])
    h.set("force_x", rng.normal(size=8))
    h.set("force_y", rng.normal(size=8))
    assert_rows_independent(h, steps=1)
