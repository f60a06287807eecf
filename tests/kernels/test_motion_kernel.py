"""The motion kernels: the compiled unicycle and speed caps give their NumPy references' bits on
random commands (zero, tiny, huge, NaN, turns that fit and turns that do not), headings near ±π,
near pairs in any order (several per robot), walls and no wall; empty and one-robot worlds too."""

from __future__ import annotations

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt import pmath
from swarmbt.kernels import motion

CMD = st.one_of(st.floats(-0.2, 0.2), st.sampled_from([0.0, -0.0, 1e-13, -1e-13, 1e300, np.nan, np.inf]))
HEADING = st.one_of(st.floats(-np.pi, np.pi), st.sampled_from([np.pi, -np.pi, np.nextafter(np.pi, 0)]))


def _bits(a: np.ndarray) -> np.ndarray:
    return np.asarray(a, dtype=np.float64).view(np.uint64)


@settings(max_examples=150)
@given(st.integers(0, 20), st.sampled_from([0.0, 0.05, 0.3, np.pi / 4, 3.0]), st.floats(0.0, 0.2), st.data())
def test_unicycle_twin_is_the_reference(m: int, max_turn: float, max_speed: float, data: st.DataObject) -> None:
    cmd_x = data.draw(hnp.arrays(np.float64, m, elements=CMD))
    cmd_y = data.draw(hnp.arrays(np.float64, m, elements=CMD))
    heading = data.draw(hnp.arrays(np.float64, m, elements=HEADING))
    sin_t, cos_t = (float(v) for v in pmath.sincos(max_turn))
    want = motion.unicycle_reference(cmd_x, cmd_y, heading, max_speed, max_turn, sin_t, cos_t)
    got = motion._unicycle_compiled(cmd_x, cmd_y, heading, max_speed, max_turn, sin_t, cos_t)
    for a, b in zip(got, want, strict=True):
        np.testing.assert_array_equal(_bits(a), _bits(b))


@settings(max_examples=150)
@given(st.integers(0, 12), st.integers(0, 30), st.sampled_from([np.inf, 1.0, 5.0]), st.data())
@example(1, 0, 5.0, None)
def test_speed_caps_twin_is_the_reference(m: int, pairs: int, wall: float, data: st.DataObject | None) -> None:
    if data is None:  # one robot on the centre, nobody near: the wall's direction is undefined
        cos_h, sin_h, x, y = np.ones(1), np.zeros(1), np.zeros(1), np.zeros(1)
        receivers, dist, dx, dy = np.zeros(0, np.intp), np.zeros(0), np.zeros(0), np.zeros(0)
    else:
        angle = data.draw(hnp.arrays(np.float64, m, elements=HEADING))
        sin_h, cos_h = pmath.sincos(angle)
        x = data.draw(hnp.arrays(np.float64, m, elements=st.floats(-6.0, 6.0)))
        y = data.draw(hnp.arrays(np.float64, m, elements=st.floats(-6.0, 6.0)))
        pairs = pairs if m else 0
        receivers = np.sort(data.draw(hnp.arrays(np.intp, pairs, elements=st.integers(0, max(m - 1, 0)))))
        dx = data.draw(hnp.arrays(np.float64, pairs, elements=st.floats(-0.2, 0.2)))
        dy = data.draw(hnp.arrays(np.float64, pairs, elements=st.floats(-0.2, 0.2)))
        dist = np.sqrt(dx * dx + dy * dy)
    want = motion.speed_caps_reference(cos_h, sin_h, x, y, receivers, dist, dx, dy, 0.035, wall)
    got = motion._speed_caps_compiled(cos_h, sin_h, x, y, receivers, dist, dx, dy, 0.035, wall)
    np.testing.assert_array_equal(_bits(got), _bits(want))


def test_a_robot_closing_on_another_may_close_half_the_gap_and_the_wall_caps_the_rest() -> None:
    # robot 0 heads +x toward robot 1, 0.17 m ahead (gap 0.1 m between bodies of radius 0.035)
    cos_h, sin_h = np.array([1.0, 1.0]), np.array([0.0, 0.0])
    x, y = np.array([0.0, 0.17]), np.array([0.0, 0.0])
    receivers, dx, dy = np.array([0, 1], np.intp), np.array([0.17, -0.17]), np.zeros(2)
    cap = motion.speed_caps(cos_h, sin_h, x, y, receivers, np.abs(dx), dx, dy, 0.035, 0.5)
    assert cap[0] == (0.17 - 0.07) / 2.0
    assert cap[1] == 0.5 - 0.035 - 0.17  # robot 1 closes on the wall, not on robot 0 behind it
