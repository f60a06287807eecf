"""The heard-rows kernels: both versions agree bit for bit on random batches (message values of a
gradient, a role, a flood; rows in any order, repeated or none), and with the view of the rows'
pairs (``Heard``) they stand in for."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt.kernels import heard_rows
from swarmbt.neighbourhood import Neighbourhood

DTYPES = st.sampled_from([np.int32, np.int8, np.bool_])


@st.composite
def batches(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    counts = draw(st.lists(st.integers(0, 6), min_size=1, max_size=9))
    indptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
    dtype = draw(DTYPES)
    elements = st.booleans() if dtype is np.bool_ else st.integers(-2, 6)
    values = draw(hnp.arrays(dtype, int(indptr[-1]), elements=elements))
    rows = np.array(draw(st.lists(st.integers(0, len(counts) - 1), max_size=12)), dtype=np.intp)
    return indptr, values, rows


@settings(max_examples=80, deadline=None)
@given(batches(), st.integers(-1, 5))
def test_the_twins_are_the_references(batch: tuple[np.ndarray, np.ndarray, np.ndarray], bound: int) -> None:
    a = heard_rows.any_heard_reference(*batch, bound), heard_rows._any_heard_compiled(*batch, bound)
    c = heard_rows.count_heard_reference(*batch, bound), heard_rows._count_heard_compiled(*batch, bound)
    for ref, twin in (a, c):
        assert ref.dtype == twin.dtype and ref.tobytes() == twin.tobytes()


def test_the_same_answers_as_the_view_of_the_rows() -> None:
    rng = np.random.default_rng(3)
    heard = rng.random((12, 4)) < 0.6
    heard[np.arange(12), np.arange(12) % 4] = False  # nobody hears itself
    hops = rng.integers(0, 4, (3, 4)).astype(np.int32)
    pair = np.ones((12, 4))
    hood = Neighbourhood.from_matrices(heard, pair, pair, pair, pair, {"g": hops, "role": hops.astype(np.int8)})
    rows = np.array([0, 3, 4, 9, 11])
    view = hood.of(rows)
    indptr = hood.links.indptr
    got = heard_rows.any_heard(indptr, hood.sent("g"), rows, 2)
    values = view.values("g")
    assert got.tolist() == view.any((values != 0) & (values <= 2)).tolist()
    assert heard_rows.count_heard(indptr, hood.sent("role"), rows, 1).tolist() == view.count_role(1).tolist()
