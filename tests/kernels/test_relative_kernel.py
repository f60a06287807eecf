"""The relative-neighbourhood kernel: the compiled twin is the reference (the definition over every
(link, blocker) pair of a receiver), bit for bit, on the radio's kind of input and on awkward ones:
ties on a grid, blockers exactly on the boundary of a link's reach, zero, NaN, infinite and negative
ranges, offsets that disagree with the ranges, scales far from metres, empty and one-robot inputs.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt.kernels import relative as rel


def _pairs(ranges: np.ndarray, rel_x: np.ndarray, rel_y: np.ndarray, links: np.ndarray, blockers: np.ndarray,
           heard: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
    """(rows, n) matrices as per-pair arrays, row by row (the cells ``heard``; all when None)."""
    heard = np.ones(ranges.shape, dtype=bool) if heard is None else heard
    indptr = np.concatenate([[0], np.cumsum(heard.sum(axis=1))]).astype(np.intp)
    return (indptr, *(a[heard] for a in (ranges, rel_x, rel_y, links, blockers)))


def assert_twins_agree(*arrays: np.ndarray) -> np.ndarray:
    want = rel.relative_neighbourhood_reference(*arrays)
    got = rel._relative_neighbourhood_compiled(*arrays)
    assert got.dtype == want.dtype == np.bool_ and got.shape == want.shape
    bad = np.flatnonzero(got != want)
    assert len(bad) == 0, f"the twin differs from the reference at pairs {bad[:5].tolist()}"
    return want


def radio_like(rng: np.random.Generator, worlds: int, n: int, spread: float) -> tuple[np.ndarray, ...]:
    xy = rng.uniform(-spread, spread, (worlds, n, 2))
    heading = rng.uniform(-np.pi, np.pi, (worlds, n))
    dx = xy[:, None, :, 0] - xy[:, :, None, 0]
    dy = xy[:, None, :, 1] - xy[:, :, None, 1]
    c, s = np.cos(heading)[:, :, None], np.sin(heading)[:, :, None]
    rel_x, rel_y = (c * dx + s * dy).reshape(-1, n), (c * dy - s * dx).reshape(-1, n)
    ranges = np.sqrt(dx * dx + dy * dy).reshape(-1, n)
    heard = (ranges > 0) & (ranges < 1.0)
    links = heard & (rng.random(heard.shape) < 0.8)
    blockers = heard & (rng.random(heard.shape) < 0.9)
    return _pairs(ranges, rel_x, rel_y, links, blockers, heard)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), worlds=st.integers(1, 6), n=st.integers(1, 30),
       spread=st.sampled_from([0.05, 0.4, 1.0, 3.0]))
def test_radio_like_inputs(seed: int, worlds: int, n: int, spread: float) -> None:
    assert_twins_agree(*radio_like(np.random.default_rng(seed), worlds, n, spread))


awkward = st.sampled_from([0.0, -0.0, 0.25, 0.5, 0.5, 1.0, -0.5, 1e-200, 1e200, np.inf, np.nan])


@settings(max_examples=100, deadline=None)
@given(st.lists(st.integers(0, 7), max_size=6).flatmap(
    lambda c: st.tuples(st.just(c), *(hnp.arrays(np.float64, sum(c), elements=awkward) for _ in range(3)),
                        hnp.arrays(np.bool_, sum(c)), hnp.arrays(np.bool_, sum(c)))))
def test_awkward_values(case: tuple) -> None:
    counts, ranges, x, y, links, blockers = case
    indptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
    keep = assert_twins_agree(indptr, ranges, x, y, links, blockers)
    assert not (keep & ~links).any()  # only links are kept


def test_the_definition_on_a_small_case() -> None:
    # a robot hears j straight ahead at 1 m and k half way to it: k blocks j; m to the side stays
    x = np.array([1.0, 0.5, 0.0])
    y = np.array([0.0, 0.0, 0.9])
    r = np.hypot(x, y)
    every = np.ones(3, dtype=bool)
    keep = rel.relative_neighbourhood(np.array([0, 3]), r, x, y, every, every)
    assert keep.tolist() == [False, True, True]
    not_blocking = np.array([True, False, True])
    assert rel.relative_neighbourhood(np.array([0, 3]), r, x, y, every, not_blocking).tolist() == [True, True, True]


@pytest.mark.parametrize("pitch", [0.1, 0.3, 1.0 / 3.0, 2.0**-3])
def test_ties_on_a_grid(pitch: float) -> None:
    g = np.arange(5) * pitch
    xy = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    dx = xy[None, :, 0] - xy[:, None, 0]
    dy = xy[None, :, 1] - xy[:, None, 1]
    ranges = np.sqrt(dx * dx + dy * dy)
    links = ranges > 0
    assert_twins_agree(*_pairs(ranges, dx, dy, links, links.copy()))


def test_links_on_the_boundary_of_a_blockers_reach() -> None:
    # k at exactly (or a few ulps off) distance r_j from j, nearer than j
    rng = np.random.default_rng(2)
    rows, n = 300, 6
    r_j = rng.uniform(0.2, 1.0, rows)
    theta = rng.uniform(-np.pi, np.pi, rows)
    xj, yj = r_j * np.cos(theta), r_j * np.sin(theta)
    phi = theta + np.pi + rng.uniform(-0.9, 0.9, rows)
    nudge = rng.integers(-3, 4, (rows, 2))
    xk, yk = xj + r_j * np.cos(phi), yj + r_j * np.sin(phi)
    xk, yk = xk + nudge[:, 0] * np.spacing(xk), yk + nudge[:, 1] * np.spacing(yk)
    rel_x, rel_y = rng.uniform(-1, 1, (rows, n)), rng.uniform(-1, 1, (rows, n))
    rel_x[:, 0], rel_y[:, 0], rel_x[:, 1], rel_y[:, 1] = xj, yj, xk, yk
    ranges = np.hypot(rel_x, rel_y)
    every = np.ones((rows, n), dtype=bool)
    keep = assert_twins_agree(*_pairs(ranges, rel_x, rel_y, every, every.copy()))
    assert 0 < keep.reshape(rows, n)[:, 0].sum() < rows  # both sides of the boundary occur


@pytest.mark.parametrize("scale", [1e-170, 1e-12, 1e12, 1e170])
def test_scales_far_from_metres(scale: float) -> None:
    indptr, ranges, x, y, links, blockers = radio_like(np.random.default_rng(8), 4, 16, 0.5)
    want = rel.relative_neighbourhood_reference(indptr, ranges, x, y, links, blockers)
    scaled = assert_twins_agree(indptr, ranges * scale, x * scale, y * scale, links, blockers)
    assert np.array_equal(scaled, want)  # a power-of-ten scale moves no link here


def test_rows_alone_and_together() -> None:
    indptr, ranges, x, y, links, blockers = radio_like(np.random.default_rng(9), 10, 20, 0.6)
    together = rel.relative_neighbourhood(indptr, ranges, x, y, links, blockers)
    for r in range(len(indptr) - 1):
        lo, hi = indptr[r], indptr[r + 1]
        alone = rel.relative_neighbourhood(np.array([0, hi - lo]), *(a[lo:hi] for a in (ranges, x, y, links, blockers)))
        assert np.array_equal(alone, together[lo:hi])


def test_empty_inputs() -> None:
    z, f = np.zeros(0), np.zeros(0, dtype=bool)
    for indptr in (np.array([0]), np.array([0, 0, 0])):
        assert rel.relative_neighbourhood(indptr, z, z, z, f, f).shape == (0,)
