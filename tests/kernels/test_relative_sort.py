"""The relative-neighbourhood twin sorts a receiver's blockers by insertion while they are few and
with argsort beyond that: both give the reference's links, crowds and awkward ranges included."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt.kernels import relative as rel

from .test_relative_kernel import assert_twins_agree, radio_like

AWKWARD = st.sampled_from([0.0, -0.0, 0.25, 0.5, 0.5, 1.0, np.inf, np.nan])


def test_the_argsort_path_on_crowds() -> None:
    # 60 robots in a small patch: each hears more blockers than the insertion sort takes
    rng = np.random.default_rng(7)
    arrays = radio_like(rng, 2, 60, 0.3)
    counts = np.diff(arrays[0])
    assert counts.max() > rel._INSERTION_SORT
    assert_twins_agree(*arrays)


@settings(max_examples=25, deadline=None)
@given(st.integers(rel._INSERTION_SORT - 2, rel._INSERTION_SORT + 6).flatmap(
    lambda c: st.tuples(st.just(c), *(hnp.arrays(np.float64, c, elements=AWKWARD) for _ in range(3)),
                        hnp.arrays(np.bool_, c), hnp.arrays(np.bool_, c))))
def test_ties_and_nan_ranges_either_side_of_the_switch(case: tuple) -> None:
    count, ranges, x, y, links, blockers = case
    assert_twins_agree(np.array([0, count], dtype=np.intp), ranges, x, y, links, blockers)
