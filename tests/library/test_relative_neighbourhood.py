"""The relative-neighbourhood test of ``line_spring``: every path gives the float64 definition.

``relative_links`` picks a path by size and scale -- every pair at once, a float32 search, every pair
by blocks of rows -- and each must return exactly what the definition (``_every_pair_hypot``) returns, row by
row, or the two executors (one row at a time, or all rows at once) would build different lines.
``relative_pairs``, the search over a list of pairs that large worlds use, is held to the same
definition on the same inputs, each (row, sender) cell one pair.
The configurations here are the radio's own kind (offsets of robots in each receiver's frame) and
the awkward kinds: ties, links right on the boundary of a blocker's reach, zero ranges, offsets
that disagree with the ranges, scales float32 cannot hold, negative ranges.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from swarmbt import pmath
from swarmbt.behaviors import _relative as rel
from swarmbt.neighbourhood import Neighbourhood
from swarmbt.world.neighbours import find_neighbours

Arrays = tuple[NDArray[np.bool_], NDArray[np.bool_], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]


def radio_like(rng: np.random.Generator, worlds: int, n: int, spread: float, link_p: float = 0.8) -> Arrays:
    """What a radio hands ``line_spring``: for every robot of ``worlds`` worlds of ``n``, the range
    and the offset (in its own frame) of every robot of its world, and random link and blocker
    sets (never itself, zero ranges excluded as ``line_spring`` does)."""
    xy = rng.uniform(-spread, spread, (worlds, n, 2))
    heading = rng.uniform(-np.pi, np.pi, (worlds, n))
    dx = xy[:, None, :, 0] - xy[:, :, None, 0]
    dy = xy[:, None, :, 1] - xy[:, :, None, 1]
    c, s = np.cos(heading)[:, :, None], np.sin(heading)[:, :, None]
    rel_x = (c * dx + s * dy).reshape(worlds * n, n)
    rel_y = (c * dy - s * dx).reshape(worlds * n, n)
    ranges = np.sqrt(dx * dx + dy * dy).reshape(worlds * n, n)
    mask = (rng.random((worlds * n, n)) < link_p) & (ranges > 0)
    blockers = mask & (rng.random(mask.shape) < 0.9)
    return mask, blockers, ranges, rel_x, rel_y


def every_path(arrays: Arrays) -> dict[str, NDArray[np.bool_]]:
    """The result of each path that accepts these inputs (the float32 search may decline)."""
    out = {
        "relative_links": rel.relative_links(*arrays),
        "all_pairs": rel._all_pairs(*arrays),
        "by_blocks": rel._every_pair_by_blocks(*arrays),
    }
    f32 = rel._search_float32(*arrays)
    if f32 is not None:
        out["float32"] = f32
    mask, blockers, ranges, rel_x, rel_y = arrays
    rows, n = mask.shape
    receiver = np.repeat(np.arange(rows), n)
    flat = (a.reshape(-1) for a in (ranges, rel_x, rel_y, mask, blockers))
    out["pairs"] = rel.relative_pairs(receiver, *flat).reshape(rows, n)
    return out


def assert_definition(arrays: Arrays) -> None:
    want = rel._every_pair_hypot(*arrays)
    for name, got in every_path(arrays).items():
        assert got.dtype == np.bool_ and got.shape == want.shape, name
        bad = np.argwhere(got != want)
        assert len(bad) == 0, f"{name} differs from the definition at (row, sender) {bad[:5].tolist()}"


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    worlds=st.integers(3, 12),
    n=st.integers(8, 33),
    spread=st.sampled_from([0.05, 0.4, 1.0, 3.0]),
    link_p=st.floats(0.2, 1.0),
)
def test_radio_like_inputs_give_the_definition_on_every_path(
    seed: int, worlds: int, n: int, spread: float, link_p: float
) -> None:
    arrays = radio_like(np.random.default_rng(seed), worlds, n, spread, link_p)
    assert_definition(arrays)
    assert rel._search_float32(*arrays) is not None  # the radio's inputs never need float64


def test_the_batched_executors_size_takes_the_float32_search() -> None:
    arrays = radio_like(np.random.default_rng(5), 100, 20, 0.5)
    assert arrays[0].size * 20 > rel._ALL_PAIRS
    assert_definition(arrays)


def test_rows_give_the_same_links_alone_and_together() -> None:
    # the py_trees executor ticks one robot at a time (every-pair path); the batched one all rows
    mask, blockers, ranges, rel_x, rel_y = radio_like(np.random.default_rng(9), 60, 20, 0.6)
    together = rel.relative_links(mask, blockers, ranges, rel_x, rel_y)
    for row in range(0, len(mask), 7):
        alone = rel.relative_links(*(a[row : row + 1] for a in (mask, blockers, ranges, rel_x, rel_y)))
        assert np.array_equal(alone[0], together[row])


def grid(worlds: int, side: int, pitch: float) -> Arrays:
    """Robots on a square grid, every receiver facing +x: ranges and bearings tie everywhere."""
    g = np.arange(side) * pitch
    xy = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    n = len(xy)
    dx = np.broadcast_to(xy[None, :, 0] - xy[:, None, 0], (worlds, n, n))
    dy = np.broadcast_to(xy[None, :, 1] - xy[:, None, 1], (worlds, n, n))
    ranges = np.sqrt(dx * dx + dy * dy).reshape(worlds * n, n)
    mask = ranges > 0
    return mask, mask.copy(), ranges, dx.reshape(worlds * n, n).copy(), dy.reshape(worlds * n, n).copy()


@pytest.mark.parametrize("pitch", [0.1, 0.3, 1.0 / 3.0, 2.0**-3])
def test_ties_on_a_grid(pitch: float) -> None:
    assert_definition(grid(12, 5, pitch))


def test_links_on_the_boundary_of_a_blockers_reach() -> None:
    # k at exactly (or a few ulps off) distance r_j from j, nearer than j: equilateral-ish triangles
    rng = np.random.default_rng(2)
    rows, n = 400, 12
    r_j = rng.uniform(0.2, 1.0, rows)
    theta = rng.uniform(-np.pi, np.pi, rows)
    xj, yj = r_j * np.cos(theta), r_j * np.sin(theta)
    # k on the circle of radius r_j round j, at the angle that puts it nearer the robot than j
    phi = theta + np.pi + rng.uniform(-0.9, 0.9, rows)
    xk, yk = xj + r_j * np.cos(phi), yj + r_j * np.sin(phi)
    nudge = rng.integers(-3, 4, (rows, 2))
    xk = xk + nudge[:, 0] * np.spacing(xk)
    yk = yk + nudge[:, 1] * np.spacing(yk)
    rel_x = rng.uniform(-1, 1, (rows, n))
    rel_y = rng.uniform(-1, 1, (rows, n))
    rel_x[:, 0], rel_y[:, 0], rel_x[:, 1], rel_y[:, 1] = xj, yj, xk, yk
    ranges = np.hypot(rel_x, rel_y)
    mask = np.ones((rows, n), dtype=bool)
    arrays = (mask, mask.copy(), ranges, rel_x, rel_y)
    assert_definition(arrays)
    assert rel._search_float32(*arrays) is not None


def test_zero_ranges_and_unheard_cells() -> None:
    mask, blockers, ranges, rel_x, rel_y = radio_like(np.random.default_rng(4), 30, 16, 0.5)
    zero = np.random.default_rng(5).random(mask.shape) < 0.05
    ranges[zero] = 0.0
    rel_x[zero] = 0.0
    rel_y[zero] = 0.0
    mask |= zero  # links at zero range: never blocked (nothing is nearer than zero)
    assert_definition((mask, blockers | zero, ranges, rel_x, rel_y))


@pytest.mark.parametrize("factor", [0.7, 1.3])
def test_offsets_that_disagree_with_the_ranges(factor: float) -> None:
    mask, blockers, ranges, rel_x, rel_y = radio_like(np.random.default_rng(6), 30, 16, 0.5)
    off = np.random.default_rng(7).random(mask.shape) < 0.1
    arrays = (mask, blockers, np.where(off, ranges * factor, ranges), rel_x, rel_y)
    assert_definition(arrays)
    # offsets longer than their range leave float32's error unbounded: it declines
    assert (rel._search_float32(*arrays) is None) == (factor < 1)


@pytest.mark.parametrize("scale", [1e-25, 1e-12, 1e12, 1e25, 1e200])
def test_scales_far_from_metres(scale: float) -> None:
    mask, blockers, ranges, rel_x, rel_y = radio_like(np.random.default_rng(8), 30, 16, 0.5)
    arrays = (mask, blockers, ranges * scale, rel_x * scale, rel_y * scale)
    assert_definition(arrays)
    assert (rel._search_float32(*arrays) is None) == (scale < 1e-15 or scale > 1e14)


def test_negative_ranges_decline_float32() -> None:
    mask, blockers, ranges, rel_x, rel_y = radio_like(np.random.default_rng(10), 30, 16, 0.5)
    ranges = ranges.copy()
    ranges[3, 4] = -ranges[3, 4]
    blockers[3, 4] = True
    arrays = (mask, blockers, ranges, rel_x, rel_y)
    assert rel._search_float32(*arrays) is None
    assert_definition(arrays)


@pytest.mark.slow
def test_many_senders_still_pack_into_the_key() -> None:
    # one crowded world: 300 senders need 9 index bits in the float32 key
    assert_definition(radio_like(np.random.default_rng(11), 1, 300, 2.0, 0.5))


def test_empty_inputs() -> None:
    for shape in ((0, 5), (5, 0), (0, 0)):
        empty = np.zeros(shape, dtype=bool)
        z = np.zeros(shape)
        assert rel.relative_links(empty, empty, z, z, z).shape == shape


# -- the layouts of relative_heard: pairs of a neighbourhood, laid out each way -------------------------


def _hood(seed: int, worlds: int, n: int, spread: float) -> Neighbourhood:
    """A sparse radio's neighbourhood: robots spread at random, a quarter on a 0.25 m lattice (equal
    ranges), the last three on the first three (range 0), a few clumped (rows of unequal length)."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform(-spread, spread, (worlds, n, 2))
    pos[:, : n // 4] = np.round(pos[:, : n // 4] * 4.0) / 4.0
    pos[:, n // 4 : n // 4 + n // 10] = rng.uniform(-0.1, 0.1, (worlds, n // 10, 2))
    pos[:, -3:] = pos[:, :3]
    sin, cos = pmath.sincos(rng.uniform(-np.pi, np.pi, (worlds, n)))
    messages = {"role": np.zeros((worlds, n), dtype=np.int8)}
    return Neighbourhood(find_neighbours(pos, 1.0, method="grid"), messages, cos.reshape(-1), sin.reshape(-1))


LAYOUTS = ("padded", "senders", "pairs")


@pytest.mark.parametrize(("worlds", "n", "spread"), [(1, 8, 0.5), (3, 40, 1.0), (2, 300, 3.0), (1, 1200, 4.0)])
def test_every_layout_of_the_pairs_gives_the_search_over_the_pairs(worlds: int, n: int, spread: float) -> None:
    # relative_pairs is held to the definition above; the matrix layouts must give its answer
    hood = _hood(worlds * n, worlds, n, spread)
    rows = worlds * n
    rng = np.random.default_rng(n)
    for idx in (None, np.sort(rng.choice(rows, rows // 3, replace=False)), np.array([rows - 1]),
                rng.integers(0, rows, rows // 2 + 2)):
        heard = hood.of(idx)
        links = (heard.range > 0) & (rng.random(len(heard)) < 0.9)
        blockers = links & (rng.random(len(heard)) < 0.8)
        want = rel.relative_heard(heard, links, blockers, layout="pairs")
        assert np.array_equal(want, rel.relative_pairs(heard.receiver, heard.range, heard.rel_x, heard.rel_y,
                                                       links, blockers))
        for layout in (*LAYOUTS, "auto"):
            got = rel.relative_heard(heard, links, blockers, layout=layout)
            assert got.dtype == np.bool_ and np.array_equal(got, want), layout


def test_the_padded_rows_are_taken_where_robots_hear_alike_many() -> None:
    # a start cluster: 1,200 robots on a 0.3 m lattice, a little jittered
    rng = np.random.default_rng(3)
    g = np.arange(40) * 0.3
    pos = np.stack(np.meshgrid(g, g[:30]), axis=-1).reshape(1, 1200, 2) + rng.uniform(-0.02, 0.02, (1, 1200, 2))
    sin, cos = pmath.sincos(rng.uniform(-np.pi, np.pi, 1200))
    hood = Neighbourhood(find_neighbours(pos, 1.0), {}, cos, sin)
    heard = hood.of()
    assert heard.hood.matrices is None
    assert len(heard.rows) * rel._width(heard) <= rel._PADDED * len(heard)
    calls: list[tuple[int, int]] = []
    real = rel.relative_links

    def spy(*arrays: NDArray[np.generic]) -> NDArray[np.bool_]:
        calls.append(arrays[0].shape)
        return real(*arrays)  # type: ignore[arg-type]

    try:
        rel.relative_links = spy  # type: ignore[assignment]
        rel.relative_heard(heard, heard.range > 0, heard.range > 0)
    finally:
        rel.relative_links = real  # type: ignore[assignment]
    assert calls == [(1200, rel._width(heard))]


def test_a_radio_that_holds_matrices_is_read_in_place_on_every_layout() -> None:
    mask, blockers, ranges, rel_x, rel_y = radio_like(np.random.default_rng(12), 4, 20, 0.5)
    bearing = np.arctan2(rel_y, rel_x)
    hood = Neighbourhood.from_matrices(mask, ranges, rel_x, rel_y, bearing, {})
    heard = hood.of()
    want = rel._every_pair_hypot(mask, blockers, ranges, rel_x, rel_y)
    cell = heard.receiver * 20 + heard.sender_id
    keep = blockers.reshape(-1).take(cell)
    for layout in ("radio", *LAYOUTS, "auto"):
        got = rel.relative_heard(heard, np.ones(len(heard), dtype=bool), keep, layout=layout)
        assert np.array_equal(got, want.reshape(-1).take(cell)), layout


def test_an_unknown_layout_is_refused() -> None:
    heard = _hood(1, 1, 30, 1.0).of()
    with pytest.raises(ValueError, match="layout"):
        rel.relative_heard(heard, heard.range > 0, heard.range > 0, layout="diagonal")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="matrices"):
        rel.relative_heard(heard, heard.range > 0, heard.range > 0, layout="radio")
