"""The sweeper's two rescues for a line that does not form, each in a situation built by hand.

* ``line_stalled`` (the ``sweep`` tree): a puller whose line has not moved while its clock turned a
  whole turn lets go of the springs and follows the clock force alone until the line moves again --
  caught in a knot of robots round the nest, the clock force is too weak to pull against its links.
* ``lost_puller_walk`` (the ``adaptive_sweeper`` tree): a robot that has heard of no puller for
  ``lost_steps`` steps walks until it hears of one again (or hears of food), instead of standing
  in a line no puller can turn.

Both were found in worlds of a 1 m radio range that no scenario ships (docs/experiments.md), so
rather than a whole world whose seed happens to show them, each test places the robots, sets what
the world would have left on their blackboards, ticks the shipped tree once or twice and checks
which branch ran and what motion it asked for: the rule fires, it does not fire without its
condition, and it does not fire with its switch off (docs/ablation.md). A whole world with each
switch off and on, in both executors, is tests/test_switches_ablation.py.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from swarmbt import pmath
from swarmbt.bt import status as st
from swarmbt.bt.runner import ExecutorKind
from swarmbt.testing import TreeHarness, assert_rows_independent

EXECUTORS: list[ExecutorKind] = ["batched", "py_trees"]
TURN = 2 * np.pi
C = 0.125  # the sweep tree's clock_c
GAIN = 0.5  # its move_gain

# -- line_stalled: a puller caught in a knot round the nest -------------------------------------------

STALLED = "puller whose line stands still: the clock force alone"
PULLERS = [0, 1]
# two pullers beside the nest, their line of three beacons bunched on it (nest hop count 1)
KNOT = [(0.4, 0.1, 0.3), (-0.3, -0.3, 2.0), (0.1, 0.0, 0.0), (-0.1, 0.1, 0.0), (0.0, -0.1, 0.0)]


def knot(executor: ExecutorKind = "batched", clock: float = 1.01 * TURN, **switches: Any) -> TreeHarness:
    """The knot, the pullers' clocks ``clock`` past the mark taken when their line last moved."""
    h = TreeHarness({"subtree": {"name": "sweep", "with": switches}}, executor=executor, robots=5,
                    pullers=PULLERS, signals={"nest_gradient": "gradient"})
    h.place(KNOT)
    h.set_signal("nest_gradient", [2, 2, 1, 1, 1], steps=500)
    h.sense(at_nest=[False, False, True, True, True])
    h.set("clock_angle", clock, rows=PULLERS)  # stall_clock and stall_line, the marks, are 0
    return h


def force(h: TreeHarness) -> np.ndarray:
    """Each robot's summed virtual force this step, in its own frame: (rows, 2)."""
    return np.stack([h.bb["force_x"], h.bb["force_y"]], axis=1)


def towards_the_knot(h: TreeHarness, f: np.ndarray, row: int) -> float:
    """The component of robot ``row``'s force ``f`` (its own frame) toward the beacons' centroid."""
    sin, cos = pmath.sincos(h.poses[row, 2])
    world_x, world_y = f[0] * cos - f[1] * sin, f[0] * sin + f[1] * cos
    to = h.poses[2:, :2].mean(axis=0) - h.poses[row, :2]
    return float((world_x * to[0] + world_y * to[1]) / np.hypot(*to))


@pytest.mark.parametrize("executor", EXECUTORS)
def test_a_stalled_puller_in_a_knot_lets_go_of_the_springs_and_follows_its_clock(executor: ExecutorKind) -> None:
    h = knot(executor)
    h.tick()
    assert h.status_of(STALLED).tolist() == [st.SUCCESS, st.SUCCESS, st.FAILURE, st.FAILURE, st.FAILURE]
    f = force(h)
    # the clock force alone: size c, pointing at the clock's angle (before this step's advance)
    # turned into the puller's frame
    for p in PULLERS:
        assert np.hypot(*f[p]) == pytest.approx(C)
        want = pmath.wrap_angle(np.float64(1.01 * TURN + np.pi / 2 - KNOT[p][2]))
        assert pmath.atan2(f[p, 1], f[p, 0]) == pytest.approx(want)
        assert (h.bb["cmd_x"][p], h.bb["cmd_y"][p]) == pytest.approx((GAIN * f[p, 0], GAIN * f[p, 1]))
    # the springs it let go of pull it back into the knot, many times harder than its clock
    held = knot(executor, line_stalled=False)
    held.tick()
    springs = force(held) - f
    for p in PULLERS:
        assert towards_the_knot(h, springs[p], p) > 4 * C
    # the beacons feel their springs either way
    assert force(held)[2:].tobytes() == f[2:].tobytes()


@pytest.mark.parametrize("executor", EXECUTORS)
def test_with_line_stalled_off_a_stalled_puller_keeps_its_springs(executor: ExecutorKind) -> None:
    h = knot(executor, line_stalled=False)
    h.tick()
    assert (h.status_of(STALLED)[PULLERS] == st.FAILURE).all()
    for p in PULLERS:
        assert np.hypot(*force(h)[p]) > 4 * C
        assert towards_the_knot(h, force(h)[p], p) > 0  # the knot holds it


@pytest.mark.parametrize(
    "situation",
    ["the clock has not turned a whole turn", "the line moved since the mark"],
)
def test_a_puller_whose_line_is_not_stalled_keeps_its_springs(situation: str) -> None:
    def arrange(h: TreeHarness) -> TreeHarness:
        if situation == "the line moved since the mark":
            h.set("stall_line", -0.5, rows=PULLERS)  # line_angle 0 is π/8 or more from it
        return h

    clock = 0.99 * TURN if situation == "the clock has not turned a whole turn" else 1.01 * TURN
    on, off = arrange(knot(clock=clock)), arrange(knot(clock=clock, line_stalled=False))
    on.tick()
    off.tick()
    assert (on.status_of(STALLED)[PULLERS] == st.FAILURE).all()
    assert force(on).tobytes() == force(off).tobytes()  # the rule leaves the sweep as it is


def test_the_puller_takes_up_its_springs_again_once_the_line_moves() -> None:
    h = knot()
    h.tick()
    assert (h.status_of(STALLED)[PULLERS] == st.SUCCESS).all()
    h.tick()  # the knot has not moved: still stalled
    assert (h.status_of(STALLED)[PULLERS] == st.SUCCESS).all()
    # the whole knot turns 0.5 rad round the nest (more than the π/8 that counts as moving)
    sin, cos = np.sin(0.5), np.cos(0.5)
    h.place([(x * cos - y * sin, x * sin + y * cos, a + 0.5) for x, y, a in KNOT])
    clock = h.bb["clock_angle"][PULLERS].copy()
    h.tick()
    assert (h.status_of(STALLED)[PULLERS] == st.FAILURE).all()
    assert h.bb["line_angle"][PULLERS] == pytest.approx(0.5)
    assert h.bb["stall_clock"][PULLERS].tolist() == clock.tolist()  # a new wait starts now
    assert (np.hypot(force(h)[PULLERS, 0], force(h)[PULLERS, 1]) > 3 * C).all()  # springs and clock


def test_stalled_pullers_tick_alike_all_at_once_and_one_at_a_time() -> None:
    assert_rows_independent(knot(), steps=2)


# -- lost_puller_walk: robots no puller can pull ------------------------------------------------------

WALK = "no puller heard of for a whole shortest turn: walk until one is"
LOST_STEPS = 1000  # the adaptive_sweeper tree's lost_steps
SIGNALS = {
    "food_gradient": "gradient", "nest_gradient": "gradient", "puller_gradient": "gradient",
    "give_up": "flood", "sweeping": "flood",
}


def group(executor: ExecutorKind = "batched", **switches: Any) -> TreeHarness:
    """Four sweepers within radio range of each other, none a puller, and no food heard of.

    Robots 0 and 1 have heard of no puller for ``lost_steps`` steps, robot 2 for one step fewer,
    and robot 3 hears of a puller two hops away.
    """
    h = TreeHarness({"subtree": {"name": "adaptive_sweeper", "with": switches}}, executor=executor,
                    robots=4, signals=SIGNALS)
    h.place([(0.0, 0.0, 0.0), (0.8, 0.0, 1.0), (0.0, 0.8, 2.0), (0.8, 0.8, 3.0)])
    h.set_signal("food_gradient", 0, steps=5000)
    h.set_signal("nest_gradient", [3, 4, 4, 5], steps=5000)
    h.set_signal("puller_gradient", 0, steps=LOST_STEPS, rows=[0, 1])
    h.set_signal("puller_gradient", 0, steps=LOST_STEPS - 1, rows=[2])
    h.set_signal("puller_gradient", 2, rows=[3])
    return h


def walks(h: TreeHarness) -> list[bool]:
    """Per robot: did it random-walk this step (the walk branch running, at full speed, no springs)?"""
    running = h.status_of(WALK) == st.RUNNING
    speed = np.hypot(h.bb["cmd_x"], h.bb["cmd_y"])
    springs = (h.bb["force_x"] != 0) | (h.bb["force_y"] != 0)
    assert (speed[running] == pytest.approx(h.hardware.max_speed)) and not springs[running].any()
    return running.tolist()


def on_springs(h: TreeHarness) -> list[bool]:
    """Per robot: did it stand in the line as a beacon, moving along its springs this step?"""
    beacon = h.hardware.roles.index("beacon")
    moving = (h.bb["cmd_x"] == GAIN * h.bb["force_x"]) & (h.bb["cmd_y"] == GAIN * h.bb["force_y"])
    springs = (h.bb["force_x"] != 0) | (h.bb["force_y"] != 0)
    return ((h.bb["role"] == beacon) & moving & springs).tolist()


@pytest.mark.parametrize("executor", EXECUTORS)
def test_robots_that_have_heard_of_no_puller_for_lost_steps_walk(executor: ExecutorKind) -> None:
    h = group(executor)
    h.tick()
    assert walks(h) == [True, True, False, False]
    assert on_springs(h) == [False, False, True, True]


@pytest.mark.parametrize("executor", EXECUTORS)
def test_with_lost_puller_walk_off_lost_robots_stay_on_the_springs(executor: ExecutorKind) -> None:
    h = group(executor, lost_puller_walk=False)
    h.tick()
    assert walks(h) == [False] * 4
    assert on_springs(h) == [True] * 4


def test_a_lost_robot_that_hears_of_food_forages_instead_of_walking() -> None:
    h = group()
    h.set_signal("food_gradient", 3, rows=[0])
    h.tick()
    assert walks(h) == [False, True, False, False]
    assert h.status_of("food gradient heard: gradient algorithm").tolist()[0] != st.FAILURE


def test_a_walking_robot_rejoins_the_springs_as_soon_as_it_hears_of_a_puller() -> None:
    h = group()
    for _ in range(3):
        h.tick()
        assert walks(h) == [True, True, False, False]
    h.set_signal("puller_gradient", 3, rows=[0])  # news of a puller reaches robot 0
    h.tick()
    assert walks(h) == [False, True, False, False]
    assert on_springs(h)[0]


def test_lost_robots_tick_alike_all_at_once_and_one_at_a_time() -> None:
    assert_rows_independent(group(), steps=3)
