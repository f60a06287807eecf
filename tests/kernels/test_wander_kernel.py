"""The random walker's kernel: its compiled twin gives its reference's bits on random inputs
(blocked and free robots, turns of zero of either sign, new turns drawn or not, empty batches),
and the reference turns a blocked robot on the spot as ``random_walk`` always has."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt.kernels import wander

UNIT = st.floats(0.0, 1.0, exclude_max=True)
TURNS = st.floats(-7.0, 7.0, allow_nan=False) | st.sampled_from([0.0, -0.0, np.pi / 2, -np.pi / 2])


@st.composite
def walkers(draw: st.DrawFn) -> tuple[np.ndarray, ...]:
    m = draw(st.integers(0, 12))
    turn = draw(hnp.arrays(np.float64, m, elements=TURNS))
    u_new, u_angle, u_side = (draw(hnp.arrays(np.float64, m, elements=UNIT)) for _ in range(3))
    blocked = draw(hnp.arrays(np.bool_, m))
    return turn, u_new, u_angle, blocked, u_side


@settings(max_examples=80, deadline=None)
@given(walkers(), st.floats(0.0, 1.0), st.floats(0.01, np.pi), st.floats(0.01, np.pi), st.floats(0.0, 1.0))
def test_the_twin_is_the_reference(walk: tuple[np.ndarray, ...], chance: float, max_angle: float,
                                   max_turn: float, speed: float) -> None:
    ref = wander.random_walk_reference(*walk, chance, max_angle, max_turn, speed)
    twin = wander._random_walk_compiled(*walk, chance, max_angle, max_turn, speed)
    assert [np.ascontiguousarray(r).tobytes() for r in ref] == [t.tobytes() for t in twin]


def test_a_blocked_robot_turns_on_the_spot() -> None:
    # robot 0 free with a turn of 1 rad (0.5 now, 0.5 left); robot 1 blocked with no turn and a
    # side coin for the left: a quarter turn and a half (u_angle 0.5) to the left, 0.5 rad of it now
    left, vx, vy = wander.random_walk(np.array([1.0, 0.0]), np.array([0.9, 0.9]), np.array([0.5, 0.5]),
                                      np.array([False, True]), np.array([0.9, 0.1]), 0.1, np.pi, 0.5, 0.02)
    assert left[0] == 0.5 and np.isclose(left[1], 0.75 * np.pi - 0.5)
    assert np.isclose(vx[0], 0.02 * np.cos(0.5)) and np.isclose(vx[1], -0.02) and abs(vy[1]) < 1e-15
