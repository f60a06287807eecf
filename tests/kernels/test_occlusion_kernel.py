"""The occlusion kernel: the compiled twin gives the reference's flags on random scenes (capsules of
zero and subnormal length, discs, robots beside the grid, on occluders' lines and ends, at
non-finite positions, links of one robot to itself, no links at all), and on the links of a world
both give what the plain all-pairs test gives."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt.kernels import occlusion as kernel
from swarmbt.world.neighbours import from_candidates
from swarmbt.world.occlusion import Occluders, Occlusion, blocked_plain

COORD = st.floats(-3.0, 3.0)
OFFSET = st.sampled_from([0.0, -0.0, 5e-324, 2.2e-309, 1e-160, 0.4, -1.3, 2.5])
"""How far a capsule's B lies from its A along each axis: nothing, subnormal, tiny or ordinary."""
FAR = st.sampled_from([8.0, -8.0, 3.5, np.nan, np.inf, -np.inf])
"""Robot coordinates beside every scene's grid, or not finite."""


def _scene(data: st.DataObject) -> tuple[Occluders, np.ndarray, np.ndarray]:
    """Random capsules and discs, and robots among them (some on a capsule's line or end, some far
    off the grid or at non-finite positions)."""
    c = data.draw(st.integers(0, 6))
    d = data.draw(st.integers(0, 3))
    ax = data.draw(hnp.arrays(np.float64, c, elements=COORD))
    ay = data.draw(hnp.arrays(np.float64, c, elements=COORD))
    bx = ax + data.draw(hnp.arrays(np.float64, c, elements=OFFSET))
    by = ay + data.draw(hnp.arrays(np.float64, c, elements=OFFSET))
    half = data.draw(hnp.arrays(np.float64, c, elements=st.sampled_from([0.0, 0.0, 0.01, 0.1, 0.5])))
    cx = data.draw(hnp.arrays(np.float64, d, elements=COORD))
    cy = data.draw(hnp.arrays(np.float64, d, elements=COORD))
    r = data.draw(hnp.arrays(np.float64, d, elements=st.sampled_from([0.01, 0.3, 1.0])))
    n = data.draw(st.integers(1, 10))
    x = data.draw(hnp.arrays(np.float64, n, elements=st.one_of(COORD, FAR)))
    y = data.draw(hnp.arrays(np.float64, n, elements=st.one_of(COORD, FAR)))
    for k in range(min(c, n, 2)):  # on the line through a capsule (its ends, its middle, beyond)
        t = data.draw(st.sampled_from([0.0, 0.5, 1.0, 2.0]))
        nudge = data.draw(st.sampled_from([0.0, 1e-12, -1e-9]))
        x[k], y[k] = ax[k] + t * (bx[k] - ax[k]) + nudge, ay[k] + t * (by[k] - ay[k])
    return Occluders(ax, ay, bx, by, half, cx, cy, r), x, y


@settings(max_examples=150, deadline=None)
@given(st.data())
def test_the_twin_is_the_reference(data: st.DataObject) -> None:
    occ, x, y = _scene(data)
    occlusion = Occlusion(occ, data.draw(st.sampled_from([0.3, 1.0, 4.0])))
    links = data.draw(st.integers(0, 30))  # any rows, either order, a robot with itself too
    receivers = data.draw(hnp.arrays(np.intp, links, elements=st.integers(0, len(x) - 1)))
    senders = data.draw(hnp.arrays(np.intp, links, elements=st.integers(0, len(x) - 1)))
    margin = data.draw(st.sampled_from([0.0, 1e-5, 0.05, 2.0]))
    args = (receivers, senders, x, y, margin, *occlusion.index)
    with np.errstate(invalid="ignore", over="ignore"):
        want = kernel.occluded_links_reference(*args)
        got = kernel._occluded_links_compiled(*args)
    assert got.dtype == want.dtype == np.bool_
    assert got.tolist() == want.tolist()


def _subnormal() -> tuple[Occluders, list[tuple[float, float]]]:
    """A capsule of subnormal length and half-width 0.1, and links passing 0.05 m from it."""
    z = np.zeros(0)
    occ = Occluders(np.zeros(1), np.zeros(1), np.zeros(1), np.array([2.2e-309]), np.array([0.1]), z, z, z)
    return occ, [(1.0, 0.05), (-1.0, 0.05), (0.05, 1.0), (0.05, -1.0), (9.0, 9.0)]


@settings(max_examples=100, deadline=None)
@given(st.data(), st.sampled_from([0.3, 1.0, 4.0]))
def test_both_versions_block_what_the_plain_test_blocks(data: st.DataObject, cell: float) -> None:
    occ, x, y = _scene(data)
    ok = np.isfinite(x) & np.isfinite(y)  # robots at non-finite positions have no links
    x, y = x[ok], y[ok]
    a, b = np.triu_indices(len(x), k=1)
    every = from_candidates(1, len(x), np.inf, x, y, a, b)
    # some links without their reverse (a structure narrowed one way only)
    links = every.where(data.draw(hnp.arrays(np.bool_, len(every), elements=st.booleans())))
    want = blocked_plain(links, x, y, occ)
    occlusion = Occlusion(occ, cell)
    margin = occlusion._margin(x, y)
    pairs = (links.indptr, links.receivers, links.senders, x, y, margin, *occlusion.index)
    assert kernel.occluded_pairs_reference(*pairs).tolist() == want.tolist()
    assert kernel._occluded_pairs_compiled(*pairs).tolist() == want.tolist()
    assert occlusion.blocked(links, x, y).tolist() == want.tolist()
    each = (links.receivers, links.senders, x, y, margin, *occlusion.index)
    assert kernel.occluded_links_reference(*each).tolist() == want.tolist()
    assert kernel._occluded_links_compiled(*each).tolist() == want.tolist()


def test_a_subnormal_capsule_a_lone_robot_and_no_links() -> None:
    occ, robots = _subnormal()
    xy = np.asarray(robots)
    x, y = xy[:, 0].copy(), xy[:, 1].copy()
    occlusion = Occlusion(occ, 1.0)
    receivers, senders = np.array([0, 1, 2, 3, 0, 4], dtype=np.intp), np.array([1, 0, 3, 2, 4, 4], dtype=np.intp)
    for version in (kernel.occluded_links_reference, kernel._occluded_links_compiled):
        got = version(receivers, senders, x, y, 1e-5, *occlusion.index)
        assert got.tolist() == [True, True, True, True, False, False]
        none = np.zeros(0, dtype=np.intp)
        assert version(none, none, x, y, 1e-5, *occlusion.index).tolist() == []
        one = np.zeros(1, dtype=np.intp)  # one robot, its link to itself (a point) within the half-width
        assert version(one, one, x[:1] * 0 + 0.05, y[:1] * 0, 1e-5, *occlusion.index).tolist() == [True]


def test_a_line_grazing_a_capsule_or_a_disc_passes_and_one_a_hair_closer_does_not() -> None:
    z = np.zeros(0)
    capsule = Occluders(np.zeros(1), np.zeros(1), np.ones(1), np.zeros(1), np.array([0.5]), z, z, z)
    disc = Occluders(z, z, z, z, z, np.array([0.5]), np.zeros(1), np.array([0.5]))
    inner = np.nextafter(0.5, 0.0)
    x, y = np.array([0.0, 1.0, 0.0, 1.0]), np.array([0.5, 0.5, inner, inner])
    receivers, senders = np.array([0, 2], dtype=np.intp), np.array([1, 3], dtype=np.intp)
    for occ in (capsule, disc):
        index = Occlusion(occ, 1.0).index
        for version in (kernel.occluded_links_reference, kernel._occluded_links_compiled):
            assert version(receivers, senders, x, y, 1e-6, *index).tolist() == [False, True]
