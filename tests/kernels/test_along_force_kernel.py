"""The move-along-force kernel: its compiled twin gives its reference's bits on random robots
(forces of either sign and none, deadbands, pullers and crowds at the nest, coins either side of
the chance), and the reference holds robots at the nest as ``move_along_force`` always has."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt.kernels import along_force

FORCES = st.floats(-50.0, 50.0, allow_nan=False) | st.sampled_from([0.0, -0.0])


@st.composite
def robots(draw: st.DrawFn) -> tuple[np.ndarray, ...]:
    m = draw(st.integers(0, 12))
    fx, fy = (draw(hnp.arrays(np.float64, m, elements=FORCES)) for _ in range(2))
    at_nest, puller = (draw(hnp.arrays(np.bool_, m)) for _ in range(2))
    crowd = draw(hnp.arrays(np.int64, m, elements=st.integers(-1, 4)))
    coin = draw(hnp.arrays(np.float64, m, elements=st.floats(0.0, 1.0, exclude_max=True)))
    return fx, fy, at_nest, puller, crowd, coin


@settings(max_examples=80, deadline=None)
@given(robots(), st.floats(0.01, 2.0), st.sampled_from([0.0, 0.5, 3.0]), st.booleans(), st.integers(0, 3),
       st.floats(0.01, 1.0), st.booleans())
def test_the_twin_is_the_reference(bots: tuple[np.ndarray, ...], gain: float, deadband: float, hold: bool,
                                   nest_crowd: int, chance: float, use_coin: bool) -> None:
    options = (gain, deadband, hold, nest_crowd, chance, use_coin)
    ref = along_force.along_force_reference(*bots, *options)
    twin = along_force._along_force_compiled(*bots, *options)
    assert [np.ascontiguousarray(r).tobytes() for r in ref] == [t.tobytes() for t in twin]


def test_who_holds_at_the_nest() -> None:
    # at the nest: a puller (moves), a robot hearing one other (holds), one of a group of three
    # whose coin says stay (holds) and one whose coin says go (moves); one robot away (moves)
    ones = np.ones(5)
    at_nest = np.array([True, True, True, True, False])
    puller = np.array([True, False, False, False, False])
    crowd = np.array([1, 1, 2, 2, 0])
    coin = np.array([0.0, 0.0, 0.9, 0.1, 0.0])
    vx, vy = along_force.along_force(ones, -ones, at_nest, puller, crowd, coin, 0.5, 0.0, True, 1, 0.5, True)
    assert vx.tolist() == [0.5, 0.0, 0.0, 0.5, 0.5] and vy.tolist() == [-0.5, 0.0, 0.0, -0.5, -0.5]
