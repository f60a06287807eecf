"""The signal relay kernels: the compiled twin writes the reference's values, bit for bit, on
random links, messages (hop counts beyond ``max_hops``, zeros, negatives), sources, active rows and
counters at the int32 edges; empty and single-robot worlds included."""

from __future__ import annotations

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt.kernels import relay

I32_EDGE = st.sampled_from([0, 1, 2, 7, 2**31 - 1, -(2**31), -1])


@st.composite
def links(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, int]:
    """(indptr, senders, rows): 0 to 12 rows, each hearing 0 to 6 senders among the rows."""
    rows = draw(st.integers(0, 12))
    if rows == 0:
        return np.zeros(1, dtype=np.intp), np.zeros(0, dtype=np.intp), 0
    counts = draw(st.lists(st.integers(0, 6), min_size=rows, max_size=rows))
    indptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
    senders = np.asarray(draw(st.lists(st.integers(0, rows - 1), min_size=int(indptr[-1]),
                                       max_size=int(indptr[-1]))), dtype=np.intp)
    return indptr, senders, rows


def _ints(draw: st.DrawFn, rows: int, elements: st.SearchStrategy[int]) -> np.ndarray:
    return draw(hnp.arrays(np.int32, rows, elements=elements))


def _flags(draw: st.DrawFn, rows: int) -> np.ndarray:
    return draw(hnp.arrays(np.bool_, rows))


@settings(max_examples=150)
@given(links(), st.integers(1, 40), st.data())
@example((np.zeros(1, dtype=np.intp), np.zeros(0, dtype=np.intp), 0), 5, None)
def test_gradient_twin_is_the_reference(graph: tuple[np.ndarray, np.ndarray, int], cap: int,
                                        data: st.DataObject | None) -> None:
    indptr, senders, rows = graph
    if data is None:  # the explicit empty world
        message = value = zf = nzf = np.zeros(0, dtype=np.int32)
        source = active = np.zeros(0, dtype=bool)
    else:
        message = _ints(data.draw, rows, st.one_of(st.integers(-3, cap + 3), I32_EDGE))
        value = _ints(data.draw, rows, st.integers(0, cap + 1))
        zf, nzf = _ints(data.draw, rows, I32_EDGE), _ints(data.draw, rows, I32_EDGE)
        source, active = _flags(data.draw, rows), _flags(data.draw, rows)
    want = [value.copy(), zf.copy(), nzf.copy()]
    got = [value.copy(), zf.copy(), nzf.copy()]
    relay.gradient_step_reference(indptr, senders, message, cap, source, active, *want)
    relay._gradient_step_compiled(indptr, senders, message, cap, source, active, *got)
    for a, b in zip(got, want, strict=True):
        np.testing.assert_array_equal(a, b)
    for a, b in zip(got, [value, zf, nzf], strict=True):  # rows not active are left as they were
        np.testing.assert_array_equal(a[~active], b[~active])


@settings(max_examples=100)
@given(links(), st.data())
def test_flood_twin_is_the_reference(graph: tuple[np.ndarray, np.ndarray, int], data: st.DataObject) -> None:
    indptr, senders, rows = graph
    message, value, active = (_flags(data.draw, rows) for _ in range(3))
    want, got = value.copy(), value.copy()
    relay.flood_step_reference(indptr, senders, message, active, want)
    relay._flood_step_compiled(indptr, senders, message, active, got)
    np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(got[~active], value[~active])


def test_a_chain_counts_hops_from_its_source_and_a_flood_spreads_one_hop() -> None:
    # robots 0 - 1 - 2 - 3 in a line, robot 0 the source; last step's values 1, 0, 2, 0
    indptr = np.array([0, 1, 3, 5, 6], dtype=np.intp)
    senders = np.array([1, 0, 2, 1, 3, 2], dtype=np.intp)
    message = np.array([1, 0, 2, 0], dtype=np.int32)
    source = np.array([True, False, False, False])
    active = np.ones(4, dtype=bool)
    value, zf, nzf = (np.array(v, np.int32) for v in ([1, 0, 2, 0], [0, 4, 0, 9], [3, 0, 1, 0]))
    relay.gradient_step(indptr, senders, message, 3, source, active, value, zf, nzf)
    assert value.tolist() == [1, 2, 0, 3]  # robot 2 heard only zeros; 3 heard robot 2's 2
    assert zf.tolist() == [0, 0, 1, 0] and nzf.tolist() == [4, 1, 0, 1]
    relay.gradient_step(indptr, senders, value.copy(), 3, source, active, value, zf, nzf)
    assert value.tolist() == [1, 2, 3, 0]  # a 3 is max_hops: robot 3 hears nothing below it
    flood = np.array([True, False, False, False])
    relay.flood_step(indptr, senders, flood.copy(), active, flood)
    assert flood.tolist() == [True, True, False, False]
