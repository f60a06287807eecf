"""The reduction kernels: each compiled twin is its plain reference, bit for bit, and the reference
is the order :mod:`swarmbt.kernels.reductions` defines (a left fold in pair order from +0.0).

Inputs are random segmentations -- receivers that heard nobody, one robot, none at all -- with
terms of awkward kinds: ±0.0, NaN, ±inf, values near overflow, ties in value and range.
"""

from __future__ import annotations

import itertools
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt.kernels import reductions as red

ROOT = Path(__file__).resolve().parents[2]

counts_st = st.lists(st.integers(0, 6), min_size=0, max_size=12)
awkward = st.one_of(
    st.sampled_from([0.0, -0.0, 1.0, -1.0, 0.5, 1e300, -1e300, 1e-310, np.inf, -np.inf, np.nan]),
    st.floats(allow_nan=True, allow_infinity=True, width=64),
)


def _indptr(counts: list[int]) -> np.ndarray:
    return np.concatenate([[0], np.cumsum(counts, dtype=np.intp)]).astype(np.intp)


def _bits(a: np.ndarray) -> np.ndarray:
    """The bits of ``a``, every NaN as one pattern: which NaN's payload an addition of two NaNs keeps
    is the compiler's and the CPU's choice (IEEE 754 leaves it open, and no result reads it), while
    every other bit, the sign of a zero included, must match."""
    a = np.ascontiguousarray(a)
    if a.dtype != np.float64:
        return a
    return np.where(np.isnan(a), np.float64(np.nan), a).view(np.int64)


@st.composite
def segments(draw: st.DrawFn, elements: st.SearchStrategy = awkward, k: int = 1) -> tuple[np.ndarray, np.ndarray]:
    counts = draw(counts_st)
    indptr = _indptr(counts)
    terms = draw(hnp.arrays(np.float64, (k, int(indptr[-1])), elements=elements))
    return indptr, terms


@settings(max_examples=100, deadline=None)
@given(segments(k=2))
def test_sums_twin_is_the_reference_and_the_fold(case: tuple[np.ndarray, np.ndarray]) -> None:
    indptr, terms = case
    want = red.segment_sums_reference(terms, indptr)
    got = red._segment_sums_compiled(terms, indptr)
    assert got.shape == want.shape == (2, len(indptr) - 1)
    np.testing.assert_array_equal(_bits(got), _bits(want))
    for i in range(2):
        for r in range(len(indptr) - 1):
            acc = 0.0
            for t in terms[i, indptr[r] : indptr[r + 1]].tolist():
                acc += t
            if acc != acc:  # NaN: Python's addition need not keep the operand's payload
                assert np.isnan(want[i, r])
            else:
                assert _bits(np.array([acc]))[0] == _bits(want[i, r : r + 1])[0]


def test_sums_of_nothing_and_of_negative_zeros_are_positive_zero() -> None:
    indptr = _indptr([0, 3, 1])
    terms = np.array([[-0.0, -0.0, -0.0, -0.0]])
    for f in (red.segment_sums_reference, red._segment_sums_compiled, red.segment_sums):
        out = f(terms, indptr)
        assert _bits(out).tolist() == [[0, 0, 0]]
    assert red.segment_sums(np.zeros((2, 0)), _indptr([])).shape == (2, 0)


def test_the_order_is_sequential_not_pairwise() -> None:
    # 1e16 + 1 + 1 ... one by one loses every 1 (ulp 2); summed pairwise the ones would count
    terms = np.array([[1e16] + [1.0] * 15])
    assert red.segment_sums(terms, _indptr([16]))[0, 0] == 1e16
    assert red.segment_sums(terms[:, ::-1].copy(), _indptr([16]))[0, 0] == 1e16 + 16


@settings(max_examples=100, deadline=None)
@given(counts_st.flatmap(lambda c: st.tuples(st.just(c), hnp.arrays(np.bool_, sum(c)))))
def test_counts_and_any_twins_are_the_references(case: tuple[list[int], np.ndarray]) -> None:
    counts, flags = case
    indptr = _indptr(counts)
    want = red.segment_counts_reference(flags, indptr)
    np.testing.assert_array_equal(red._segment_counts_compiled(flags, indptr), want)
    np.testing.assert_array_equal(want, [int(flags[a:b].sum()) for a, b in itertools.pairwise(indptr)])
    np.testing.assert_array_equal(red._segment_any_compiled(flags, indptr), want > 0)
    np.testing.assert_array_equal(red.segment_any_reference(flags, indptr), want > 0)


@settings(max_examples=100, deadline=None)
@given(segments())
def test_float_minimum_twin_is_the_reference(case: tuple[np.ndarray, np.ndarray]) -> None:
    indptr, terms = case
    values = terms[0]
    want = red.segment_min_reference(values, indptr, np.inf)
    np.testing.assert_array_equal(_bits(red._segment_min_compiled(values, indptr, np.inf)), _bits(want))
    for r in range(len(indptr) - 1):
        seg = values[indptr[r] : indptr[r + 1]]
        if len(seg) == 0:
            assert want[r] == np.inf
        elif np.isnan(seg).any():
            assert np.isnan(want[r])
        else:
            assert want[r] == seg.min()


@settings(max_examples=100, deadline=None)
@given(counts_st.flatmap(lambda c: st.tuples(st.just(c), hnp.arrays(np.int32, sum(c), elements=st.integers(-3, 3)))))
def test_integer_minimum_twin_is_the_reference(case: tuple[list[int], np.ndarray]) -> None:
    counts, values = case
    indptr = _indptr(counts)
    empty = np.int32(99)
    want = red.segment_min_reference(values, indptr, empty)
    got = red._segment_min_compiled(values, indptr, empty)
    assert got.dtype == want.dtype == np.int32
    np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(want, [values[a:b].min() if b > a else 99 for a, b in itertools.pairwise(indptr)])


ranges_st = st.sampled_from([0.0, 0.25, 0.5, 0.5, 1.0, np.inf, np.nan])


@st.composite
def gradient_cases(draw: st.DrawFn, dtype: type = np.int32) -> tuple[np.ndarray, ...]:
    counts = draw(counts_st)
    pairs = sum(counts)
    values = draw(hnp.arrays(dtype, pairs, elements=st.integers(-1, 3)))
    ranges = draw(hnp.arrays(np.float64, pairs, elements=ranges_st))
    where = draw(hnp.arrays(np.bool_, pairs))
    return values, ranges, where, _indptr(counts)


def _least_by_loop(values: np.ndarray, ranges: np.ndarray, where: np.ndarray, indptr: np.ndarray) -> list[int]:
    """Today's rule written plainly, for rows without NaN ranges: least value > 0, nearest, first."""
    out = []
    for a, b in zip(indptr[:-1].tolist(), indptr[1:].tolist(), strict=True):
        ok = [p for p in range(a, b) if where[p] and values[p] > 0]
        if not ok:
            out.append(red.NONE)
            continue
        least = min(values[p] for p in ok)
        out.append(min((p for p in ok if values[p] == least), key=lambda p: (ranges[p], p)))
    return out


@settings(max_examples=120, deadline=None)
@given(gradient_cases())
def test_least_nonzero_twin_is_the_reference_and_todays_rule(case: tuple[np.ndarray, ...]) -> None:
    values, ranges, where, indptr = case
    want_v, want_p = red.least_nonzero_reference(values, ranges, where, indptr)
    got_v, got_p = red._least_nonzero_compiled(values, ranges, where, indptr)
    assert got_v.dtype == want_v.dtype == values.dtype
    np.testing.assert_array_equal(got_p, want_p)
    np.testing.assert_array_equal(got_v, want_v)
    assert want_v.tolist() == [values[p] if p >= 0 else 0 for p in want_p.tolist()]
    if not np.isnan(ranges).any():
        assert want_p.tolist() == _least_by_loop(values, ranges, where, indptr)


@settings(max_examples=100, deadline=None)
@given(gradient_cases(dtype=np.int64))
def test_least_nonzero_of_flags_and_of_wide_integers(case: tuple[np.ndarray, ...]) -> None:
    values, ranges, where, indptr = case
    flags = values > 0
    value, pair = red.least_nonzero(flags, ranges, where, indptr)
    assert value.dtype == np.bool_
    ref_v, ref_p = red.least_nonzero_reference(flags.view(np.uint8), ranges, where, indptr)
    np.testing.assert_array_equal(pair, ref_p)
    np.testing.assert_array_equal(value, ref_v.astype(bool))
    np.testing.assert_array_equal(red.least_nonzero(values, ranges, None, indptr)[1],
                                  red.least_nonzero_reference(values, ranges, np.ones(len(values), bool), indptr)[1])


def test_empty_batches() -> None:
    indptr = _indptr([])
    empty_f, empty_b = np.zeros(0), np.zeros(0, dtype=bool)
    assert red.segment_sums(np.zeros((1, 0)), indptr).shape == (1, 0)
    assert red.segment_counts(empty_b, indptr).shape == (0,)
    assert red.segment_any(empty_b, indptr).shape == (0,)
    assert red.segment_min(empty_f, indptr, np.inf).shape == (0,)
    value, pair = red.least_nonzero(np.zeros(0, dtype=np.int32), empty_f, None, indptr)
    assert value.shape == pair.shape == (0,)


@pytest.mark.slow
def test_a_paper_scenario_gives_the_same_digest_on_the_reference_kernels() -> None:
    # the sweeper sums springs over every robot's pairs and runs the relative-neighbourhood test
    code = (
        "from swarmbt.scenario.loader import load_scenario\n"
        "from swarmbt.sim import run_seeds\n"
        "from swarmbt.kernels import MODE\n"
        "s = load_scenario('scenarios/sweeper.yaml', ['world.food.distance=2.0'])\n"
        "r = run_seeds(s.model, s.trees, [0, 1], steps=60)\n"
        "print(MODE, *[x.state_digest for x in r])\n"
    )
    out = {}
    for mode in ("compiled", "reference"):
        env = dict(os.environ, SWARMBT_KERNELS=mode)
        done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True,
                              check=True)
        got_mode, *digests = done.stdout.split()
        assert got_mode == mode
        out[mode] = digests
    assert out["compiled"] == out["reference"]
    assert len(set(out["compiled"])) == 2
