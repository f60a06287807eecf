"""The compiled neighbour search against its plain reference on the cases its grid finds hardest:
pairs whose squared offsets underflow to zero (so the exact test keeps them at any radius, 0
included), crowds where each robot has dozens of neighbours gathered from nine cells, and batches
of many small worlds. ``find_neighbours`` uses it at every size, so these are the world's pairs."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.kernels import search
from swarmbt.world.neighbours import find_neighbours


def _bits(a: np.ndarray) -> np.ndarray:
    return a.view(np.uint64) if a.dtype == np.float64 else a


def _assert_same(got: tuple[np.ndarray, ...], want: tuple[np.ndarray, ...]) -> None:
    assert len(got) == len(want)
    for a, b in zip(got, want, strict=True):
        assert a.dtype == b.dtype
        np.testing.assert_array_equal(_bits(a), _bits(b))


@pytest.mark.parametrize("radius", [0.0, 1e-300, 1.0])
def test_pairs_whose_squares_underflow_are_found_by_every_method(radius: float) -> None:
    # dx * dx underflows to 0: the pair is "within" any radius, however small against its distance
    pos = np.array([[[1.39562703e-268, 0.0], [0.0, 0.0], [0.0, 3e-200]]])
    want = search.neighbour_pairs_reference(pos, radius)
    assert len(want[1]) == 6
    _assert_same(search.neighbour_pairs(pos, radius), want)
    for method in ("kernel", "grid", "kdtree"):
        links = find_neighbours(pos, radius, method=method)
        _assert_same((links.indptr, links.receivers, links.senders, links.dx, links.dy, links.dist), want)


@pytest.mark.parametrize(("worlds", "n", "spread", "each"), [(1, 600, 2.0, 80), (1, 900, 12.0, 3), (40, 20, 1.0, 5)])
def test_crowds_and_many_small_worlds_give_the_reference_pairs(worlds: int, n: int, spread: float,
                                                               each: int) -> None:
    rng = np.random.default_rng(n + worlds)
    pos = rng.uniform(-spread, spread, (worlds, n, 2))
    pos[0, 5] = pos[0, 6]  # two robots at one spot
    pos[-1, 7, 0] = np.nan  # and one nowhere
    want = search.neighbour_pairs_reference(pos, 1.0)
    assert len(want[1]) > each * worlds * n  # at least this many neighbours each, on average
    _assert_same(search.neighbour_pairs(pos, 1.0), want)
