"""The line-tracking kernel: its compiled twin gives its reference's bits on random inputs (rows
asked in any order or none, robots hearing nobody or without a compass, readings forgotten or
jumping), and its reference is what ``track_line`` computed in NumPy before it had a kernel (a
recorded case)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt.kernels import line_track

ANGLES = st.floats(-10.0, 10.0, allow_nan=False)
OFFSETS = st.floats(-5.0, 5.0, allow_nan=False) | st.sampled_from([0.0, -0.0])


def _bits(a: np.ndarray) -> bytes:
    return np.ascontiguousarray(a).tobytes()


@st.composite
def views(draw: st.DrawFn) -> tuple[np.ndarray, ...]:
    counts = draw(st.lists(st.integers(0, 5), min_size=1, max_size=8))
    pairs = sum(counts)
    indptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
    values = draw(hnp.arrays(np.int32, pairs, elements=st.integers(-1, 6)))
    rel_x = draw(hnp.arrays(np.float64, pairs, elements=OFFSETS))
    rel_y = draw(hnp.arrays(np.float64, pairs, elements=OFFSETS))
    rows = np.array(draw(st.lists(st.integers(0, len(counts) - 1), max_size=8)), dtype=np.intp)
    m = len(rows)
    own = draw(hnp.arrays(np.int32, m, elements=st.integers(0, 6)))
    compass = draw(hnp.arrays(np.float64, m, elements=ANGLES | st.just(np.nan)))
    last = draw(hnp.arrays(np.float64, m, elements=st.floats(-np.pi, np.pi) | st.just(np.nan)))
    angle = draw(hnp.arrays(np.float64, m, elements=ANGLES))
    return indptr, values, rel_x, rel_y, rows, own, compass, last, angle


@settings(max_examples=80, deadline=None)
@given(views(), st.floats(1e-3, np.pi))
def test_the_twin_is_the_reference(view: tuple[np.ndarray, ...], max_jump: float) -> None:
    ref = line_track.track_line_reference(*view, max_jump)
    twin = line_track._track_line_compiled(*view, max_jump)
    assert [r.dtype for r in ref] == [t.dtype for t in twin]
    assert [_bits(r) for r in ref] == [_bits(t) for t in twin]


def test_a_recorded_case() -> None:
    # robot 0 hears two robots behind it (values 1 and 2 below its 3) and one ahead; robot 1 has
    # no compass; robot 2 hears nobody behind; robot 3 jumps by more than max_jump
    indptr = np.array([0, 3, 4, 5, 6])
    values = np.array([1, 2, 4, 1, 5, 2])
    own = np.array([3, 2, 3, 3])
    rel_x = np.array([-1.0, -0.5, 2.0, -1.0, -1.0, 1.0])
    rel_y = np.array([-0.5, 0.5, 9.0, 0.0, 0.0, 0.0])
    compass = np.array([0.25, np.nan, 0.0, 0.0])
    last = np.array([0.5, 1.0, 2.0, 0.0])
    angle = np.array([1.0, 1.0, 1.0, 1.0])
    rows = np.arange(4)
    ok, last_next, angle_next = line_track.track_line(indptr, values, rel_x, rel_y, rows, own, compass, last, angle,
                                                      0.5)
    assert ok.tolist() == [True, False, False, True]
    direction = 0.25 + np.arctan2(0.0, 1.5)  # from the centroid behind, (-0.75, 0), to the robot
    assert last_next[0] == direction and angle_next[0] == 1.0 + (direction - 0.5)
    assert np.isnan(last_next[1]) and np.isnan(last_next[2]) and angle_next[1] == angle_next[2] == 1.0
    assert np.isclose(last_next[3], -np.pi) or np.isclose(last_next[3], np.pi)
    assert angle_next[3] == 1.0  # a change of nearly π is a new reference, not a turn
