"""The neighbourhood API gives what every pair gives, reduction by reduction, bit for bit.

The reference for every case is the plain all-pairs computation of the same step
(:mod:`tests.world.all_pairs`: (rows, n) matrices over every pair) read by plain Python loops over
each robot's heard senders, and the matrix expressions the built-in nodes evaluated before they
read the pairs (the spring sum, the choice ``follow_gradient`` makes). Layouts have ties on purpose:
coincident senders, senders at equal range, equal signal values.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from swarmbt import pmath
from swarmbt.neighbourhood import NONE, Heard, Neighbourhood
from swarmbt.world.neighbours import find_neighbours
from tests.world import all_pairs


def _bits(a: np.ndarray | np.floating) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.int64)


@dataclass
class Plain:
    """Every pair as (rows, n) matrices: who heard whom (in range, self excluded) and each pair's
    range, bearing and offsets in the receiver's frame."""

    heard: np.ndarray
    range: np.ndarray
    bearing: np.ndarray
    rel_x: np.ndarray
    rel_y: np.ndarray
    messages: dict[str, np.ndarray]
    world_of: np.ndarray


@dataclass
class World:
    n: int
    radio: Plain  # the reference
    hood: Neighbourhood

    def heard_by(self, row: int) -> list[int]:
        """The senders (ids within the world) robot ``row`` heard, ascending: the reference answer."""
        return np.flatnonzero(self.radio.heard[row]).tolist()

    def sent(self, key: str, row: int, j: int) -> object:
        return self.radio.messages[key][row // self.n, j]


def _world(seed: int, worlds: int, n: int, spread: float, radius: float = 1.0) -> World:
    rng = np.random.default_rng(seed)
    pos = rng.uniform(-spread, spread, (worlds, n, 2))
    pos[:, : n // 4] = np.round(pos[:, : n // 4] * 4.0) / 4.0  # equal ranges
    if n >= 6:
        pos[:, -3:] = pos[:, :3]  # coincident robots: ties at equal range, and range 0
    heading = rng.uniform(-np.pi, np.pi, (worlds, n))
    heading[:, :2] = [0.0, np.pi / 2]
    messages: dict[str, np.ndarray] = {
        "gradient": rng.integers(0, 4, (worlds, n)).astype(np.int32),  # zeros and many ties
        "role": rng.integers(0, 3, (worlds, n)).astype(np.int8),
        "puller": rng.uniform(size=(worlds, n)) < 0.2,
    }
    sin, cos = pmath.sincos(heading)
    every = all_pairs.all_pairs(pos, heading)
    radio = Plain(all_pairs.within(pos, radius), every.rows("dist"), every.rows("bearing"), every.rows("rel_x"),
                  every.rows("rel_y"), messages, np.repeat(np.arange(worlds), n))
    hood = Neighbourhood(find_neighbours(pos, radius), messages, cos.reshape(-1), sin.reshape(-1))
    return World(n, radio, hood)


CASES = [(1, 2, 0.5), (1, 7, 0.6), (3, 20, 1.5), (2, 129, 3.0), (2, 300, 6.0), (1, 1000, 12.0)]
IDS = [f"{w}x{n}" for w, n, _ in CASES]
# the crowded world takes seconds per test: it is in the slow tier, the smaller ones in the fast one
PARAMS = [
    pytest.param(*case, id=i, marks=[pytest.mark.slow] if case[1] >= 2000 else [])
    for case, i in zip(CASES, IDS, strict=True)
]


def _row_sets(rows: int, rng: np.random.Generator) -> list[np.ndarray | None]:
    """Every way a node may be ticked: all rows, all rows as an index, a few, one, none, shuffled
    with repeats."""
    return [
        None,
        np.arange(rows),
        np.sort(rng.choice(rows, size=max(1, rows // 3), replace=False)),
        np.array([rows - 1]),
        np.zeros(0, dtype=np.intp),
        rng.integers(0, rows, size=rows // 2 + 2),
    ]


@pytest.mark.parametrize(("worlds", "n", "spread"), PARAMS)
def test_per_pair_values_are_every_pairs(worlds: int, n: int, spread: float) -> None:
    world = _world(n, worlds, n, spread)
    rows = worlds * n
    for idx in _row_sets(rows, np.random.default_rng(1)):
        heard = world.hood.of(idx)
        chosen = np.arange(rows) if idx is None else idx
        np.testing.assert_array_equal(heard.rows, chosen)
        expect = [(k, j) for k, r in enumerate(chosen) for j in world.heard_by(int(r))]
        got = list(zip(heard.receiver.tolist(), heard.sender_id.tolist(), strict=True))
        assert got == expect
        r, j = chosen[heard.receiver], heard.sender_id
        np.testing.assert_array_equal(heard.sender, (r // n) * n + j)
        for name in ("range", "rel_x", "rel_y", "bearing"):
            np.testing.assert_array_equal(_bits(getattr(heard, name)), _bits(getattr(world.radio, name)[r, j]))
        for key in ("gradient", "role", "puller"):
            np.testing.assert_array_equal(heard.values(key), world.radio.messages[key][r // n, j])
        assert heard.indptr[-1] == len(heard) == len(expect)


@pytest.mark.parametrize(("worlds", "n", "spread"), PARAMS)
def test_counts_and_any_are_the_loops(worlds: int, n: int, spread: float) -> None:
    world = _world(n + 1, worlds, n, spread)
    for idx in _row_sets(worlds * n, np.random.default_rng(2)):
        heard = world.hood.of(idx)
        chosen = np.arange(worlds * n) if idx is None else idx
        puller = heard.values("puller")
        expect_all = [len(world.heard_by(int(r))) for r in chosen]
        expect_pullers = [sum(bool(world.sent("puller", int(r), j)) for j in world.heard_by(int(r))) for r in chosen]
        expect_roles = [sum(world.sent("role", int(r), j) in (0, 2) for j in world.heard_by(int(r))) for r in chosen]
        assert heard.count().tolist() == expect_all
        assert heard.count(puller).tolist() == expect_pullers
        assert heard.count_role(0, 2).tolist() == expect_roles
        assert heard.any(puller).tolist() == [c > 0 for c in expect_pullers]
        assert heard.any().tolist() == [c > 0 for c in expect_all]


def _least_by_loop(world: World, row: int) -> tuple[int, int | None]:
    """The least value above zero heard, then the nearest sender with it, then the lowest id."""
    best: tuple[float, float, int] | None = None
    for j in world.heard_by(row):
        v = int(world.sent("gradient", row, j))  # type: ignore[call-overload]
        if v > 0:
            key = (v, float(world.radio.range[row, j]), j)
            best = key if best is None or key < best else best
    return (0, None) if best is None else (int(best[0]), best[2])


@pytest.mark.parametrize(("worlds", "n", "spread"), PARAMS)
def test_least_nonzero_is_the_loop_and_follow_gradients_choice(worlds: int, n: int, spread: float) -> None:
    world = _world(n + 2, worlds, n, spread)
    rows = worlds * n
    for idx in _row_sets(rows, np.random.default_rng(3)):
        heard = world.hood.of(idx)
        chosen = np.arange(rows) if idx is None else idx
        value, pair = heard.least_nonzero("gradient")
        assert value.dtype == np.int32
        for k, r in enumerate(chosen.tolist()):
            v, j = _least_by_loop(world, r)
            assert value[k] == v
            assert (pair[k] == NONE) if j is None else (heard.sender_id[pair[k]] == j and heard.receiver[pair[k]] == k)
    # follow_gradient's own expressions, on the rows that hear a value
    heard = world.hood.of()
    value, pair = heard.least_nonzero("gradient")
    mask = world.radio.heard
    values = world.radio.messages["gradient"][np.repeat(np.arange(worlds), n)]
    useful = mask & (values > 0)
    vals = np.where(useful, values, np.int64(np.iinfo(np.int64).max))
    nearest = np.where(vals == vals.min(axis=1, keepdims=True), world.radio.range, np.inf).argmin(axis=1)
    hears = useful.any(axis=1)
    np.testing.assert_array_equal(heard.sender_id[pair[hears]], nearest[hears])
    np.testing.assert_array_equal(heard.pick(pair, heard.bearing)[hears], world.radio.bearing[hears, nearest[hears]])
    assert np.isnan(heard.pick(pair, heard.bearing)[~hears]).all()
    assert (pair[~hears] == NONE).all()
    if n >= 20:
        assert hears.any() and (~hears).any()


def test_least_nonzero_of_a_mask_and_of_a_flag() -> None:
    world = _world(9, 2, 40, 2.0)
    heard = world.hood.of()
    not_role_1 = ~heard.from_role(1)
    value, pair = heard.least_nonzero("gradient", where=not_role_1)
    sub = heard.where(not_role_1)
    v2, p2 = sub.least_nonzero("gradient")
    np.testing.assert_array_equal(value, v2)
    np.testing.assert_array_equal(heard.sender[pair[pair >= 0]], sub.sender[p2[p2 >= 0]])
    flag, which = heard.least_nonzero("puller")  # a flood: True is the least "non-zero"
    assert flag.dtype == np.bool_
    np.testing.assert_array_equal(flag, heard.any(heard.values("puller")))
    assert heard.values("puller")[which[flag]].all()


@pytest.mark.parametrize(("worlds", "n", "spread"), PARAMS)
def test_nearest_is_the_loop_and_an_argmin_over_every_pair(worlds: int, n: int, spread: float) -> None:
    world = _world(n + 3, worlds, n, spread)
    rows = worlds * n
    for idx in _row_sets(rows, np.random.default_rng(4)):
        heard = world.hood.of(idx)
        chosen = np.arange(rows) if idx is None else idx
        pulling = heard.values("puller")
        for where in (None, pulling):
            pair = heard.nearest(where)
            for k, r in enumerate(chosen.tolist()):
                senders = [j for j in world.heard_by(r) if where is None or world.sent("puller", r, j)]
                if not senders:
                    assert pair[k] == NONE
                    continue
                j = min(senders, key=lambda s, r=r: (float(world.radio.range[r, s]), s))  # type: ignore[misc]
                assert heard.sender_id[pair[k]] == j and heard.receiver[pair[k]] == k
    heard = world.hood.of()
    some = heard.any()
    dense = np.where(world.radio.heard, world.radio.range, np.inf).argmin(axis=1)
    np.testing.assert_array_equal(heard.sender_id[heard.nearest()[some]], dense[some])


def _fold(values: list[float]) -> float:
    """The sum order the module documents, written out again: one by one in sender order, from 0.0."""
    total = 0.0
    for v in values:
        total += v
    return total


@pytest.mark.parametrize(("worlds", "n", "spread"), PARAMS)
def test_sums_are_the_folds_in_sender_order_bit_for_bit(worlds: int, n: int, spread: float) -> None:
    world = _world(n + 4, worlds, n, spread)
    radio = world.radio
    rows = worlds * n
    a_rc, b = np.float64(1.0), np.float64(0.5)
    for idx in _row_sets(rows, np.random.default_rng(5)):
        heard = world.hood.of(idx)
        chosen = np.arange(rows) if idx is None else idx
        # the spring of spring_force, against each row of every pair folded in sender order (0.0
        # where unheard, which changes no fold)
        links = heard.where(heard.range > 0)
        k = a_rc - b / links.range
        fx, fy = links.sum(np.stack([k * links.rel_x, k * links.rel_y]))
        mask = radio.heard[chosen] & (radio.range[chosen] > 0)
        with np.errstate(divide="ignore", invalid="ignore"):  # zero ranges, outside the mask
            kd = a_rc - b / radio.range[chosen]
            dx = np.array([_fold(row) for row in np.where(mask, kd * radio.rel_x[chosen], 0.0).tolist()])
            dy = np.array([_fold(row) for row in np.where(mask, kd * radio.rel_y[chosen], 0.0).tolist()])
        np.testing.assert_array_equal(_bits(fx), _bits(dx))
        np.testing.assert_array_equal(_bits(fy), _bits(dy))
        # one quantity, against the loop over every sender of the world, 0.0 where unheard
        terms = heard.rel_x * heard.range - heard.rel_y
        got = heard.sum(terms)
        for kk, r in enumerate(chosen.tolist()):
            row = [0.0] * n
            for j in world.heard_by(r):
                row[j] = float(radio.rel_x[r, j] * radio.range[r, j] - radio.rel_y[r, j])
            assert _bits(np.float64(got[kk])) == _bits(np.float64(_fold(row)))


def test_batching_never_changes_a_sum() -> None:
    world = _world(21, 2, 2000, 12.0)
    heard = world.hood.of()
    terms = heard.rel_x / (heard.range + 1.0)
    whole = heard.sum(terms)
    for r in (0, 1, 1999, 2000, 3999):
        alone = world.hood.of(np.array([r]))
        assert _bits(alone.sum(alone.rel_x / (alone.range + 1.0)))[0] == _bits(whole)[r]


def test_where_narrows_and_keeps_what_was_already_read() -> None:
    world = _world(30, 1, 300, 6.0)
    heard = world.hood.of(np.arange(0, 300, 7))
    _ = heard.bearing, heard.range  # read before narrowing: carried over, not gathered again
    keep = heard.values("role") == 2
    sub = heard.where(keep)
    assert len(sub) == int(keep.sum())
    assert sub.count().tolist() == heard.count(keep).tolist()
    np.testing.assert_array_equal(_bits(sub.bearing), _bits(heard.bearing[keep]))
    np.testing.assert_array_equal(_bits(sub.rel_x), _bits(heard.rel_x[keep]))
    np.testing.assert_array_equal(sub.sender, heard.sender[keep])
    np.testing.assert_array_equal(sub.receiver, heard.receiver[keep])
    assert sub.count_role(2).tolist() == sub.count().tolist()


def test_bad_calls_are_refused() -> None:
    world = _world(31, 1, 20, 1.0)
    heard = world.hood.of()
    with pytest.raises(ValueError, match="terms must be"):
        heard.sum(np.zeros(len(heard) + 1))
    with pytest.raises(ValueError, match="one flag per pair"):
        heard.where(np.zeros(3, dtype=bool))
    blind = Neighbourhood(world.hood.links, world.hood.messages)
    assert blind.of().count().tolist() == heard.count().tolist()  # no headings: counts still work
    with pytest.raises(ValueError, match="without headings"):
        _ = blind.of().bearing


def test_a_node_written_on_it_is_short() -> None:
    # the worked example of the module docstring: head for the least hop count heard
    world = _world(32, 1, 300, 6.0)
    heard: Heard = world.hood.of(np.arange(50))
    hops, pair = heard.least_nonzero("gradient")
    bearing = heard.pick(pair, heard.bearing)
    assert ((hops > 0) == (pair >= 0)).all()
    assert np.isfinite(bearing[pair >= 0]).all() and np.isnan(bearing[pair < 0]).all()


def test_the_reductions_kept_for_the_step_are_each_views_own() -> None:
    # count_role and least_nonzero of whole-row views come from one computation over every row; a
    # narrowed view computes its own: both must give each row what the loops give
    world = _world(40, 2, 300, 6.0)
    rng = np.random.default_rng(40)
    for idx in _row_sets(600, rng):
        heard = world.hood.of(idx)
        narrowed = heard.where(np.ones(len(heard), dtype=bool))  # the same pairs, computed afresh
        assert heard.count_role(2).tolist() == narrowed.count_role(2).tolist()
        chosen = np.arange(600) if idx is None else idx
        want = [sum(int(world.sent("gradient", int(r), j)) in (1, 3) for j in world.heard_by(int(r))) for r in chosen]
        assert heard.count_sent("gradient", 1, 3).tolist() == narrowed.count_sent("gradient", 1, 3).tolist() == want
        v1, p1 = heard.least_nonzero("gradient")
        v2, p2 = narrowed.least_nonzero("gradient")
        assert v1.tolist() == v2.tolist() and p1.tolist() == p2.tolist()
    # a message composed anew is read anew, not answered from the step's earlier reduction
    before = world.hood.of().count_role(1)
    world.hood.messages["role"] = np.ones_like(world.hood.messages["role"])  # type: ignore[index]
    after = world.hood.of().count_role(1)
    assert after.tolist() == world.hood.of().count().tolist() != before.tolist()


def test_pick_by_name_reads_only_the_picked_pairs_and_gives_what_the_arrays_give() -> None:
    world = _world(41, 1, 300, 6.0)
    heard = world.hood.of(np.arange(0, 300, 3))
    _, pair = heard.least_nonzero("gradient")
    for name in ("range", "bearing", "rel_x", "rel_y", "sender", "sender_id"):
        by_name = heard.pick(pair, name, fill=-1)
        again = world.hood.of(np.arange(0, 300, 3))
        assert np.array_equal(by_name, again.pick(pair, getattr(again, name), fill=-1)), name
    fresh = Neighbourhood(world.hood.links, world.hood.messages, world.hood._cos, world.hood._sin)
    fresh.of(np.arange(0, 300, 3)).pick(pair, "bearing")
    known = fresh._memo["bearing"][1]
    assert 0 < known.sum() <= (pair >= 0).sum() < len(known)  # one atan2 a picked pair, no more
    with pytest.raises(ValueError, match="unknown per-pair field"):
        heard.pick(pair, "colour")


def test_a_field_read_whole_first_is_the_field_read_a_few_pairs_at_a_time() -> None:
    world = _world(43, 2, 300, 6.0)
    links, messages = world.hood.links, world.hood.messages
    rng = np.random.default_rng(43)
    for name in ("rel_x", "rel_y", "bearing"):
        whole = Neighbourhood(links, messages, world.hood._cos, world.hood._sin).field(name)
        for share in (5, 2, 1.25):  # a fifth, half, four fifths read first (then the rest at once)
            bit = Neighbourhood(links, messages, world.hood._cos, world.hood._sin)
            few = rng.choice(len(links), int(len(links) / share), replace=False)
            assert np.array_equal(_bits(bit.field(name, few)), _bits(whole.take(few))), name
            assert np.array_equal(_bits(bit.field(name)), _bits(whole)), name


def test_closer_is_the_pairs_within_a_smaller_range() -> None:
    world = _world(42, 2, 129, 3.0)
    rng = np.random.default_rng(42)
    for idx in _row_sets(258, rng):
        heard = world.hood.of(idx)
        near = heard.closer(0.4)
        want = heard.where(heard.range < 0.4)
        assert near.indptr.tolist() == want.indptr.tolist()
        assert near.sender.tolist() == want.sender.tolist()
        assert np.array_equal(_bits(near.bearing), _bits(want.bearing))
        assert np.array_equal(near.closer(0.2).sender, want.where(want.range < 0.2).sender)
    assert 0 < len(world.hood.of().closer(0.4)) < len(world.hood.of())


def test_minimum_is_the_loop() -> None:
    world = _world(43, 2, 40, 2.0)
    heard = world.hood.of()
    values = heard.values("gradient")
    got = heard.minimum(values, values > 1, empty=np.int32(99))
    for r in range(80):
        mine = [int(world.sent("gradient", r, j)) for j in world.heard_by(r)]  # type: ignore[call-overload]
        assert got[r] == min([v for v in mine if v > 1], default=99)


def test_a_radio_given_as_matrices_never_lists_a_robot_as_its_own_sender() -> None:
    n, rows = 4, 8
    heard = np.ones((rows, n), dtype=bool)  # a radio model that forgot the diagonal
    values = np.arange(rows * n, dtype=np.float64).reshape(rows, n)
    hood = Neighbourhood.from_matrices(heard, values + 1.0, values, -values, values / 100.0, {})
    every = hood.of()
    assert every.count().tolist() == [3] * rows
    assert (every.sender_id != every.rows[every.receiver] % n).all()
    assert np.array_equal(every.range, (values + 1.0)[every.receiver, every.sender_id])
    assert np.array_equal(every.bearing, (values / 100.0)[every.receiver, every.sender_id])
    assert np.array_equal(every.rel_y, -values[every.receiver, every.sender_id])
    assert np.array_equal(every.closer(10.0).sender, every.where(every.range < 10.0).sender)
