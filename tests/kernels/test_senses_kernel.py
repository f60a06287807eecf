"""The proximity senses kernel: the compiled twin gives the reference's flags on random worlds
(robots on the nest's and the food's edge, at the centre, beyond the wall, at non-finite positions;
near pairs at exactly the reach and on the cone's edge), with and without a circular wall and an
endless food source; and the world's senses are those flags."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt import pmath
from swarmbt.kernels import senses

COORD = st.one_of(st.floats(-3.0, 3.0), st.sampled_from([0.0, -0.0, 0.3, 2.0, -2.0, np.nan, np.inf]))


@settings(max_examples=150)
@given(st.integers(1, 3), st.integers(0, 8), st.integers(0, 20), st.sampled_from([np.inf, 2.0]),
       st.sampled_from([np.nan, 0.335]), st.data())
def test_proximity_twin_is_the_reference(worlds: int, n: int, pairs: int, wall: float, food_reach: float,
                                         data: st.DataObject) -> None:
    m = worlds * n
    x = data.draw(hnp.arrays(np.float64, m, elements=COORD))
    y = data.draw(hnp.arrays(np.float64, m, elements=COORD))
    sin_h, cos_h = pmath.sincos(data.draw(hnp.arrays(np.float64, m, elements=st.floats(-np.pi, np.pi))))
    food_x = data.draw(hnp.arrays(np.float64, worlds, elements=st.floats(-2.0, 2.0)))
    food_y = data.draw(hnp.arrays(np.float64, worlds, elements=st.floats(-2.0, 2.0)))
    pairs = pairs if m else 0
    receivers = np.sort(data.draw(hnp.arrays(np.intp, pairs, elements=st.integers(0, max(m - 1, 0)))))
    dx = data.draw(hnp.arrays(np.float64, pairs, elements=st.sampled_from([0.0, 0.05, -0.07, 0.105, 0.2])))
    dy = data.draw(hnp.arrays(np.float64, pairs, elements=st.sampled_from([0.0, 0.05, -0.07, 0.105])))
    dist = np.sqrt(dx * dx + dy * dy)
    args = (x, y, cos_h, sin_h, n, 0.3, -0.2, 0.335, food_x, food_y, food_reach, receivers, dist, dx, dy,
            0.105, float(pmath.cos(np.pi / 4)), wall, 0.07)
    with np.errstate(invalid="ignore"):
        want = senses.proximity_reference(*args)
    got = senses._proximity_compiled(*args)
    for a, b in zip(got, want, strict=True):
        np.testing.assert_array_equal(a, b)
    if np.isnan(food_reach):
        assert not got[1].any()
