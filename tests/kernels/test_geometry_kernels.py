"""The geometry kernels: each compiled twin gives its reference's bits, and each reference gives
today's node arithmetic (steer_clear, spring, ClockForce, find_neighbours) on recorded cases.

Sums follow the kernels' order (each receiver's terms folded left from +0.0, senders ascending).
``Heard.sum`` adds in NumPy's pairwise order instead, which is the same fold in worlds of fewer
than 8 robots: the recorded spring cases keep to those.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt.behaviors._util import CONTACT_RADII, spring, steer_clear
from swarmbt.kernels import clock, search, springs, steering
from swarmbt.testing import NodeHarness
from swarmbt.world.neighbours import find_neighbours

SMALL = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


def _same(a: object, b: object) -> bool:
    x, y = np.asarray(a), np.asarray(b)
    if x.shape != y.shape or x.dtype != y.dtype:
        return False
    if x.dtype.kind == "f":
        return bool(np.array_equal(x.view(np.uint64), y.view(np.uint64)))
    return bool(np.array_equal(x, y))


def _all_same(a: tuple[object, ...], b: tuple[object, ...]) -> bool:
    return len(a) == len(b) and all(_same(u, v) for u, v in zip(a, b, strict=True))


@st.composite
def csr(draw: st.DrawFn, max_rows: int = 12, max_per_row: int = 6) -> np.ndarray:
    """An indptr: 0 to ``max_rows`` receivers with 0 to ``max_per_row`` pairs each."""
    counts = draw(st.lists(st.integers(0, max_per_row), max_size=max_rows))
    return np.concatenate([[0], np.cumsum(counts, dtype=np.intp)]).astype(np.intp)


def _floats(draw: st.DrawFn, count: int, elements: st.SearchStrategy[float] = SMALL) -> np.ndarray:
    return draw(hnp.arrays(np.float64, count, elements=elements))


TWINS = settings(max_examples=50)

# -- twins equal their references -------------------------------------------------------------------


@TWINS
@given(csr(), st.data(), st.floats(0, 5), st.floats(0, 5), st.floats(0.1, 10))
def test_spring_twins_are_the_references(indptr: np.ndarray, data: st.DataObject, a: float, b: float,
                                         comm_range: float) -> None:
    p = int(indptr[-1])
    rel_x, rel_y = _floats(data.draw, p), _floats(data.draw, p)
    dist = _floats(data.draw, p, st.floats(0, 1e3))  # a zero range gives inf terms, the same either way
    links = data.draw(hnp.arrays(np.bool_, p))
    args = (rel_x, rel_y, dist, a, b, comm_range)
    with np.errstate(all="ignore"):
        assert _all_same(springs.spring_terms(*args), springs.spring_terms_reference(*args))
        got = springs.spring_sums(indptr, rel_x, rel_y, dist, links, a, b, comm_range)
        assert _all_same(got, springs.spring_sums_reference(indptr, rel_x, rel_y, dist, links, a, b, comm_range))


@TWINS
@given(st.integers(0, 8), st.data(), st.floats(0, 2), st.floats(1, 1e3), st.floats(0, 1e3), st.booleans())
def test_clock_twin_is_the_reference(
    m: int, data: st.DataObject, c: float, base: float, per_hop: float, wait: bool
) -> None:
    theta = _floats(data.draw, m, st.floats(-1e4, 1e4))
    heading = _floats(data.draw, m, st.floats(-10, 10))
    hops = data.draw(hnp.arrays(np.int32, m, elements=st.integers(0, 60)))
    args = (theta, heading, hops, c, base, per_hop, wait)
    assert _all_same(clock.clock_force(*args), clock.clock_force_reference(*args))
    if not wait:  # the paper's clock turns at every hop count
        assert np.all(clock.clock_force_reference(*args)[2][hops == 0] != theta[hops == 0])


@TWINS
@given(csr(max_per_row=4), st.data(), st.floats(0, 3.2))
def test_steering_twin_is_the_reference(indptr: np.ndarray, data: st.DataObject, max_turn: float) -> None:
    m, p = len(indptr) - 1, int(indptr[-1])
    bearing = _floats(data.draw, p, st.floats(-np.pi, np.pi))
    blocked = data.draw(hnp.arrays(np.bool_, m))
    want = _floats(data.draw, m, st.floats(-7, 7))
    side = data.draw(hnp.arrays(np.float64, m, elements=st.sampled_from([-1.0, 1.0])))
    spun = data.draw(hnp.arrays(np.int8, m, elements=st.sampled_from([-1, 0, 1])))
    args = (indptr, bearing, blocked, want, side, spun, max_turn)
    assert _all_same(steering.steer(*args), steering.steer_reference(*args))


@settings(max_examples=60)
@given(st.integers(1, 3), st.integers(0, 30), st.floats(0, 3), st.floats(0.1, 20), st.data())
def test_search_twin_is_the_reference(worlds: int, n: int, radius: float, spread: float, data: st.DataObject) -> None:
    pos = data.draw(hnp.arrays(np.float64, (worlds, n, 2), elements=st.floats(-spread, spread)))
    if n and data.draw(st.booleans()):
        pos[0, 0, data.draw(st.integers(0, 1))] = data.draw(st.sampled_from([np.nan, np.inf, -np.inf]))
    if n > 2:
        pos[-1, 1] = pos[-1, 2]  # two robots at one spot
    assert _all_same(search.neighbour_pairs(pos, radius), search.neighbour_pairs_reference(pos, radius))


@pytest.mark.parametrize("radius", [0.0, 5e-324, 1e-300, 1e-161, 1e-160])
@pytest.mark.parametrize("x", [2.4e-257, 1e-300, 5e-324, 1e-160, 3e-162])
def test_search_finds_pairs_whose_squared_distance_underflows(radius: float, x: float) -> None:
    """Two robots 2.4e-257 apart are within a radius of 0 (their squared distance rounds to 0):
    the grid must still put them in neighbouring cells."""
    pos = np.array([[[0.0, 0.0], [x, 0.0], [0.0, x]]])
    assert _all_same(search.neighbour_pairs(pos, radius), search.neighbour_pairs_reference(pos, radius))


# -- the references are today's arithmetic ------------------------------------------------------------


def _fields(links: object) -> tuple[object, ...]:
    return tuple(getattr(links, k) for k in ("indptr", "receivers", "senders", "dx", "dy", "dist"))


def test_search_gives_find_neighbours_pairs_and_bits() -> None:
    rng = np.random.default_rng(7)
    for worlds, n, radius in ((1, 0, 1.0), (1, 1, 1.0), (2, 60, 0.8), (1, 400, 0.25), (3, 5, 0.0)):
        pos = rng.uniform(0.0, 4.0, (worlds, n, 2))
        if n > 3:
            pos[0, 1] = np.nan
            pos[-1, 2] = pos[-1, 3]
        want = _fields(find_neighbours(pos, radius, method="grid"))
        assert _all_same(search.neighbour_pairs_reference(pos, radius), want)
        assert _all_same(search.neighbour_pairs(pos, radius), want)
        assert _all_same(want, _fields(find_neighbours(pos, radius, method="kdtree")))


def _crowd(seed: int, robots: int = 7) -> NodeHarness:
    """A recorded case: seven robots of one world close enough to touch, random headings."""
    rng = np.random.default_rng(seed)
    h = NodeHarness("spring_force", {}, robots=robots, pullers=[0, 1],
                    signals={"nest_gradient": "gradient"})
    h.place(np.column_stack([rng.uniform(0, 0.25, robots), rng.uniform(0, 0.25, robots),
                             rng.uniform(-np.pi, np.pi, robots)]))
    return h


def test_spring_reference_is_behaviors_spring() -> None:
    for seed in range(4):
        ctx = _crowd(seed).context()
        idx = np.arange(7)
        heard = ctx.heard(idx)
        links = (heard.range > 0) & (heard.sender_id % 3 != 0)
        want = spring(ctx, heard, links, 1.0, 0.5)
        got = springs.spring_sums_reference(heard.indptr, heard.rel_x, heard.rel_y, heard.range, links, 1.0, 0.5,
                                            ctx.hardware.comm_range)
        assert _all_same(got, want) and len(heard) > 7


def test_steering_reference_is_steer_clear() -> None:
    steered = 0
    for seed in range(6):
        h = _crowd(seed)
        rng = np.random.default_rng(100 + seed)
        h.sense(obstacle_ahead=rng.random(7) < 0.4)
        ctx = h.context()
        idx = np.arange(7)
        heard = ctx.heard(idx)
        want = rng.uniform(-np.pi, np.pi, 7)
        side = rng.choice([-1.0, 1.0], 7)
        memory = rng.choice([-1, 0, 1], 7).astype(np.int8)
        spun = memory.copy()
        expected = steer_clear(ctx, heard, want, side, memory)
        touching = heard.closer(CONTACT_RADII * ctx.hardware.body_radius)
        heading, spin = steering.steer_reference(touching.indptr, touching.bearing, ctx.senses.obstacle_ahead,
                                                 want, side, spun, ctx.hardware.max_turn)
        assert _same(heading, expected) and _same(spin, memory)
        steered += len(touching) + int(ctx.senses.obstacle_ahead.sum())
    assert steered > 20  # the cases touch something: the candidates were compared, not skipped


def test_clock_reference_is_clock_force_node() -> None:
    h = NodeHarness("clock_force", {"c": 0.3, "period_base": 8.0, "period_per_hop": 4.0}, robots=3,
                    pullers=[0, 2], signals={"nest_gradient": "gradient"})
    h.place([(0.0, 0.0, 0.7), (0.5, 0.0, 0.0), (0.2, 0.3, -2.5)])
    h.set("nest_gradient", [3, 0, 0])
    pullers = np.array([0, 2])
    for _ in range(5):
        theta = h.bb["clock_angle"][pullers].copy()
        fx, fy, nxt = clock.clock_force_reference(theta, h.senses.compass[pullers], h.bb["nest_gradient"][pullers],
                                                  0.3, 8.0, 4.0)
        h.tick()
        assert _same(h.bb["force_x"][pullers], fx) and _same(h.bb["force_y"][pullers], fy)
        assert _same(h.bb["clock_angle"][pullers], nxt)
