"""The neighbour structure holds exactly the pairs of a plain all-pairs computation, with its bits.

Every case compares against :mod:`tests.world.all_pairs` -- every pair ``distance <= radius``,
its ``dx``/``dy``/``dist``, the near pairs, the receiver-frame offsets -- for the grid and the k-d
tree alike, on layouts made to be awkward: pairs at exactly the radius and a last bit either side
of it, coincident robots, a lone robot, worlds where nobody hears anybody, several worlds in one
batch, and 2 to 1,200 robots.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from swarmbt import pmath
from swarmbt.world import neighbours
from swarmbt.world.neighbours import KDTREE_UP_TO, Method, Neighbours, find_neighbours, from_candidates
from tests.world import all_pairs as ref

METHODS: tuple[Method, ...] = ("grid", "kdtree", "auto")
_bits = ref.bits


def _plain_pairs(pos: np.ndarray, radius: float) -> tuple[np.ndarray, ...]:
    """(world, i, j, dx, dy, dist) of every pair at most ``radius`` apart, from every pair."""
    n = pos.shape[1]
    with np.errstate(invalid="ignore"):  # inf - inf at non-finite positions
        x, y = pos[:, :, 0], pos[:, :, 1]
        dx = x[:, None, :] - x[:, :, None]
        dy = y[:, None, :] - y[:, :, None]
        dist = np.sqrt(dx * dx + dy * dy)
        mask = dist <= radius
    mask[:, np.arange(n), np.arange(n)] = False
    ww, i, j = np.nonzero(mask)
    return ww, i, j, dx[ww, i, j], dy[ww, i, j], dist[ww, i, j]


def _assert_is_plain(nb: Neighbours, pos: np.ndarray, radius: float) -> None:
    w, n, _ = pos.shape
    ww, i, j, dx, dy, dist = _plain_pairs(pos, radius)
    assert (nb.worlds, nb.n, nb.radius) == (w, n, radius)
    np.testing.assert_array_equal(nb.receivers, ww * n + i)
    np.testing.assert_array_equal(nb.senders, ww * n + j)
    np.testing.assert_array_equal(_bits(nb.dx), _bits(dx))
    np.testing.assert_array_equal(_bits(nb.dy), _bits(dy))
    np.testing.assert_array_equal(_bits(nb.dist), _bits(dist))
    np.testing.assert_array_equal(nb.indptr, np.searchsorted(ww * n + i, np.arange(w * n + 1)))
    np.testing.assert_array_equal(nb.sender_ids, j)
    np.testing.assert_array_equal(nb.receiver_ids, i)


def _awkward(rng: np.random.Generator, worlds: int, n: int, spread: float) -> np.ndarray:
    """Uniform positions, a quarter snapped to a 0.25 m lattice (pairs at exactly 1 m, along the
    axes and on 3-4-5 diagonals) and a few robots on top of others."""
    pos = rng.uniform(-spread, spread, (worlds, n, 2))
    snap = n // 4
    pos[:, :snap] = np.round(pos[:, :snap] * 4.0) / 4.0
    if n >= 4:
        pos[:, -2:] = pos[:, :2]  # coincident with robots 0 and 1
    return pos


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(
    ("worlds", "n", "spread"),
    [(1, 2, 0.6), (1, 2, 5.0), (4, 20, 2.0), (3, 300, 8.0), (1, 1200, 16.0), (2, 1000, 3.0)],
)
def test_the_pairs_and_their_bits_are_every_pairs_within_range(method: Method, worlds: int, n: int,
                                                               spread: float) -> None:
    pos = _awkward(np.random.default_rng(n + worlds), worlds, n, spread)
    nb = find_neighbours(pos, 1.0, method=method)
    _assert_is_plain(nb, pos, 1.0)
    if n >= 20:
        assert (nb.dist == 1.0).any()  # the snapped robots do put pairs at exactly the range
        assert (nb.dist == 0.0).any()  # and the coincident ones at zero


@pytest.mark.parametrize("method", ("grid", "kdtree"))
def test_a_pair_at_the_radius_counts_and_one_a_bit_beyond_does_not(method: Method) -> None:
    # for many radii r: a pair r apart along x, one sqrt(r² + ε) apart, and 3-4-5 diagonals
    radii = [0.1, 0.3, 0.7, 1.0, 1.1, 2.5, 1e-3, 123.456]
    for r in radii:
        beyond = np.nextafter(r, np.inf)
        pos = np.array([[[0.0, 0.0], [r, 0.0], [0.0, beyond], [0.6 * r, 0.8 * r], [-beyond, 0.0]]])
        nb = find_neighbours(pos, r, method=method)
        _assert_is_plain(nb, pos, r)
        heard_by_0 = nb.senders[nb.indptr[0] : nb.indptr[1]].tolist()
        assert 1 in heard_by_0 and 2 not in heard_by_0 and 4 not in heard_by_0


def test_the_squared_test_agrees_with_the_distances_where_it_is_close() -> None:
    # 4000 worlds of two robots whose distance is within a few ulps of the radius (the x offset
    # rounds it): where sqrt and the square disagree, the structure must side with the distance
    # (distance <= radius)
    rng = np.random.default_rng(5)
    angle = rng.uniform(0, 2 * np.pi, 4000)
    sin, cos = pmath.sincos(angle)
    r = 0.37
    pos = np.zeros((len(angle), 2, 2))
    pos[:, 1, 0] = 100.0 * np.arange(len(angle))
    pos[:, 0, 0] = pos[:, 1, 0] + r * cos
    pos[:, 0, 1] = r * sin
    for method in ("grid", "kdtree"):
        nb = find_neighbours(pos, r, method=method)
        _assert_is_plain(nb, pos, r)
    kept = len(find_neighbours(pos, r)) // 2
    assert 0 < kept < len(angle)  # both sides of the boundary occur


@pytest.mark.parametrize("method", METHODS)
def test_edge_cases(method: Method) -> None:
    m = method
    lone = find_neighbours(np.array([[[0.0, 0.0]]]), 1.0, method=m)
    assert len(lone) == 0 and lone.indptr.tolist() == [0, 0]
    # two worlds at the same place never hear each other; the second world's robots are far apart
    pos = np.array([[[0.0, 0.0], [0.5, 0.0], [0.0, 0.5]], [[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]]])
    nb = find_neighbours(pos, 1.0, method=m)
    _assert_is_plain(nb, pos, 1.0)
    assert nb.counts().tolist() == [2, 2, 2, 0, 0, 0]
    # everyone on one spot: all hear all, at zero range; a zero radius keeps exactly those pairs
    same = np.zeros((2, 5, 2))
    for radius in (1.0, 0.0):
        nb = find_neighbours(same, radius, method=m)
        _assert_is_plain(nb, same, radius)
        assert len(nb) == 2 * 5 * 4
    for empty in (np.zeros((2, 0, 2)), np.zeros((0, 4, 2))):
        assert len(find_neighbours(empty, 1.0, method=m)) == 0


@pytest.mark.parametrize("method", METHODS)
def test_robots_at_non_finite_positions_hear_nobody(method: Method) -> None:
    pos = np.array([[[0.0, 0.0], [np.nan, 0.0], [0.3, 0.0], [np.inf, 0.0], [0.0, -np.inf]]])
    nb = find_neighbours(pos, 1.0, method=method)
    _assert_is_plain(nb, pos, 1.0)
    assert nb.counts().tolist() == [1, 0, 1, 0, 0]


def test_far_from_the_origin_and_a_tiny_radius_against_a_wide_spread() -> None:
    rng = np.random.default_rng(11)
    far = _awkward(rng, 2, 300, 3.0) + 987_654.321
    _assert_is_plain(find_neighbours(far, 1.0, method="grid"), far, 1.0)
    wide = rng.uniform(-1e6, 1e6, (1, 300, 2))
    wide[0, 1] = wide[0, 0] + [1e-7, 0.0]  # a pair far closer than the cells can be
    nb = find_neighbours(wide, 1e-6, method="grid")
    _assert_is_plain(nb, wide, 1e-6)
    assert len(nb) == 2


def test_auto_is_the_kdtree_for_small_batches_and_the_grid_beyond(monkeypatch: pytest.MonkeyPatch) -> None:
    used: list[str] = []

    def spy(name: str) -> Callable[[np.ndarray, float], Neighbours]:
        real = getattr(neighbours, name)

        def build(pos: np.ndarray, radius: float) -> Neighbours:
            used.append(name)
            return real(pos, radius)

        return build

    for name in ("_kdtree", "_grid"):
        monkeypatch.setattr(neighbours, name, spy(name))
    rng = np.random.default_rng(2)
    for worlds, n in ((1, KDTREE_UP_TO), (1, KDTREE_UP_TO + 1), (10, 20), (20, 20)):
        pos = _awkward(rng, worlds, n, 4.0)
        _assert_is_plain(find_neighbours(pos, 1.0), pos, 1.0)
    assert used == ["_kdtree", "_grid", "_kdtree", "_grid"]


def test_within_and_near_give_the_plain_answers_for_a_smaller_radius() -> None:
    rng = np.random.default_rng(3)
    pos = _awkward(rng, 3, 300, 6.0)
    nb = find_neighbours(pos, 1.0, method="grid")
    for r in (0.25, 0.5, 1.0):
        _assert_is_plain(nb.within(r), pos, r)  # the radio's comparison
    near_range = 0.25  # the near pairs: strictly closer
    got = nb.within(near_range, strict=True).near()
    for a, b in zip(got, np.nonzero(ref.within(pos, near_range, strict=True).reshape(3, 300, 300)), strict=True):
        np.testing.assert_array_equal(a, b)
    assert (nb.dist == near_range).any()  # the lattice puts pairs on the boundary
    with pytest.raises(ValueError, match="beyond"):
        nb.within(1.5)


def test_relative_offsets_are_the_receiver_frame_offsets_of_every_pair() -> None:
    rng = np.random.default_rng(4)
    pos = _awkward(rng, 2, 300, 5.0)
    heading = rng.uniform(-np.pi, np.pi, (2, 300))
    sin, cos = pmath.sincos(heading)
    nb = find_neighbours(pos, 1.0)
    rel_x, rel_y = nb.relative(cos, sin)
    every = ref.all_pairs(pos, heading)
    w, i, j = nb.near()
    np.testing.assert_array_equal(_bits(rel_x), _bits(every.rel_x[w, i, j]))
    np.testing.assert_array_equal(_bits(rel_y), _bits(every.rel_y[w, i, j]))


def test_the_dense_mask_is_every_pair_in_range_and_where_drops_pairs_in_order() -> None:
    rng = np.random.default_rng(6)
    pos = _awkward(rng, 3, 40, 3.0)
    nb = find_neighbours(pos, 1.0)
    np.testing.assert_array_equal(nb.to_dense(), ref.within(pos, 1.0))
    keep = rng.uniform(size=len(nb)) < 0.5
    few = nb.where(keep)
    np.testing.assert_array_equal(few.senders, nb.senders[keep])
    np.testing.assert_array_equal(few.receivers, nb.receivers[keep])
    np.testing.assert_array_equal(_bits(few.dist), _bits(nb.dist[keep]))
    np.testing.assert_array_equal(few.counts(), np.bincount(nb.receivers[keep], minlength=nb.rows))
    with pytest.raises(ValueError, match="one flag per pair"):
        nb.where(keep[:-1])


def test_any_index_may_propose_candidates_the_exact_test_decides() -> None:
    rng = np.random.default_rng(8)
    pos = _awkward(rng, 2, 60, 2.0)
    x, y = pos[:, :, 0].reshape(-1), pos[:, :, 1].reshape(-1)
    a, b = np.triu_indices(60, k=1)  # every pair of each world: far too many candidates
    a = np.concatenate([a, a + 60])
    b = np.concatenate([b, b + 60])
    _assert_is_plain(from_candidates(2, 60, 1.0, x, y, a, b), pos, 1.0)


def test_bad_arguments_are_refused() -> None:
    with pytest.raises(ValueError, match="worlds, n, 2"):
        find_neighbours(np.zeros((3, 2)), 1.0)
    with pytest.raises(ValueError, match="at least 0"):
        find_neighbours(np.zeros((1, 3, 2)), -1.0)
    with pytest.raises(ValueError, match="at least 0"):
        find_neighbours(np.zeros((1, 3, 2)), np.nan)
    with pytest.raises(ValueError, match="finite"):
        find_neighbours(np.zeros((1, 3, 2)), np.inf)
    with pytest.raises(ValueError, match="unknown method"):
        find_neighbours(np.zeros((1, 3, 2)), 1.0, method="tree")  # type: ignore[arg-type]


@pytest.mark.parametrize(("worlds", "n"), [(1, 300), (4, 60), (2, 1)])
def test_ids_within_the_world_are_the_rows_modulo_n(worlds: int, n: int) -> None:
    nb = find_neighbours(_awkward(np.random.default_rng(worlds * n), worlds, n, 3.0), 1.0, method="grid")
    for links in (nb, nb.placed(np.arange(1, 2 * worlds, 2), 2 * worlds)):
        assert np.array_equal(links.sender_ids, links.senders % n)
        assert np.array_equal(links.receiver_ids, links.receivers % n)
        assert links.sender_ids is not links.senders
