"""The stages of a step give, from the list of pairs, what a plain all-pairs computation gives.

Each stage in turn -- the near pairs the proximity sensor and the governor read, who hears whom
(message loss included), the radio's deprecated matrices rebuilt from the pairs, worlds left out of
a step, the parts of the radio network -- against :mod:`tests.world.all_pairs` on the same layout.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from swarmbt import pmath
from swarmbt.bt import context
from swarmbt.bt.context import DENSE_CELLS, Radio
from swarmbt.errors import SwarmBTError
from swarmbt.neighbourhood import Neighbourhood
from swarmbt.world.metrics import _world_links, radio_components
from swarmbt.world.neighbours import Method, find_neighbours
from swarmbt.world.radio import hear
from tests.world import all_pairs as ref

RNG = np.random.default_rng(77)
MATRICES = ("heard", "range", "bearing", "rel_x", "rel_y")


def _layout(worlds: int, n: int, spread: float) -> tuple[np.ndarray, np.ndarray]:
    pos = RNG.uniform(-spread, spread, (worlds, n, 2))
    pos[:, : n // 4] = np.round(pos[:, : n // 4] * 20.0) / 20.0  # pairs at exactly the ranges
    pos[:, -2:] = pos[:, :2]  # and at zero
    return pos, RNG.uniform(-np.pi, np.pi, (worlds, n))


def _radio(pos: np.ndarray, heading: np.ndarray, comm: float, loss: float, step: int = 3,
           method: Method = "auto") -> Radio:
    worlds, n, _ = pos.shape
    sin, cos = pmath.sincos(heading)
    messages = {"role": RNG.integers(0, 2, (worlds, n)).astype(np.int8)}
    return hear(find_neighbours(pos, max(comm, 0.3), method=method), comm_range=comm, message_loss=loss,
                seeds=np.arange(5, 5 + worlds, dtype=np.uint64), step=step, messages=messages,
                world_of=np.repeat(np.arange(worlds), n), cos=cos, sin=sin)


@pytest.mark.parametrize("method", ["grid", "kdtree"])
@pytest.mark.parametrize(("worlds", "n", "spread"), [(3, 20, 1.0), (2, 300, 5.0)])
def test_near_pairs_are_every_pair_closer_than_the_near_range(method: Method, worlds: int, n: int,
                                                              spread: float) -> None:
    pos, _ = _layout(worlds, n, spread)
    near = 0.2225
    got = find_neighbours(pos, 1.0, method=method).near_pairs(near)
    want = ref.within(pos, near, strict=True).reshape(worlds, n, n)
    w, i, j = np.nonzero(want)
    assert len(got) == len(w) > 0
    assert np.array_equal(got.w, w) and np.array_equal(got.i, i) and np.array_equal(got.j, j)
    every = ref.all_pairs(pos)
    for name in ("dist", "dx", "dy"):
        assert np.array_equal(ref.bits(getattr(got, name)), ref.bits(getattr(every, name)[w, i, j])), name
    assert got.near_range == near


@pytest.mark.parametrize("loss", [0.0, 0.25])
@pytest.mark.parametrize(("worlds", "n", "spread", "comm"), [(3, 20, 1.0, 0.6), (2, 300, 5.0, 1.0)])
def test_who_hears_whom_and_the_matrices_rebuilt_from_the_pairs(
    loss: float, worlds: int, n: int, spread: float, comm: float
) -> None:
    pos, heading = _layout(worlds, n, spread)
    radio = _radio(pos, heading, comm, loss)
    seeds = np.arange(5, 5 + worlds, dtype=np.uint64)
    want = ref.heard(pos, comm, loss, seeds, 3)
    assert np.array_equal(radio.to_dense("heard"), want)
    every = ref.all_pairs(pos, heading)
    for name in ("range", "bearing", "rel_x", "rel_y"):
        got = radio.to_dense(name)
        plain = every.rows("dist" if name == "range" else name)
        assert np.array_equal(ref.bits(got[want]), ref.bits(plain[want])), name
        assert np.isnan(got[~want]).all(), name  # nothing is known of a sender not heard
    if loss:
        assert want.sum() < ref.within(pos, comm).sum()  # messages were lost


def test_the_deprecated_matrices_are_the_pairs_view_and_warn_once_each(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(context, "_WARNED", set())
    pos, heading = _layout(2, 20, 1.0)
    radio = _radio(pos, heading, 0.6, 0.1)
    for name in MATRICES:
        with pytest.warns(DeprecationWarning, match=rf"ctx\.radio\.{name} .*ctx\.heard\(idx\).*0\.4"):
            view = getattr(radio, name)
        if view.dtype == np.bool_:
            assert np.array_equal(view, radio.to_dense(name))
        else:
            assert np.array_equal(ref.bits(view), ref.bits(radio.to_dense(name)))
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        again = _radio(pos, heading, 0.6, 0.1)
        for name in MATRICES:
            getattr(again, name)  # once per attribute: no second warning
    heard = radio.heard
    assert np.array_equal(radio.values("role", np.arange(40)),
                          np.where(heard, radio.messages["role"][radio.world_of], 0))


def test_a_hand_made_radio_is_its_matrices_pairs() -> None:
    heard = np.array([[False, True, True], [True, False, False], [False, False, True]])
    rng_ = np.full((3, 3), 0.5)
    radio = Radio.from_matrices(heard, rng_, rng_ * 0.0, rng_, rng_ * 0.0, {}, np.zeros(3, dtype=np.intp))
    assert radio.to_dense("heard").tolist() == [[False, True, True], [True, False, False], [False, False, False]]
    assert radio.neighbourhood.of().count().tolist() == [2, 1, 0]  # a robot never hears itself


def test_a_batch_of_worlds_left_out_keeps_the_rows_of_the_others() -> None:
    pos, heading = _layout(4, 30, 1.5)
    act = np.array([1, 3])
    seeds = np.arange(4, dtype=np.uint64)
    sin, cos = pmath.sincos(heading)
    world_of = np.repeat(np.arange(4), 30)
    some = hear(find_neighbours(pos[act], 1.0), comm_range=1.0, message_loss=0.2, seeds=seeds[act], step=2,
                messages={}, world_of=world_of, cos=cos, sin=sin, into=(act, 4))
    every = hear(find_neighbours(pos, 1.0), comm_range=1.0, message_loss=0.2, seeds=seeds, step=2,
                 messages={}, world_of=world_of, cos=cos, sin=sin)
    rows = np.concatenate([np.arange(30, 60), np.arange(90, 120)])
    assert np.array_equal(some.to_dense("heard")[rows], every.to_dense("heard")[rows])
    assert not some.to_dense("heard")[:30].any() and not some.to_dense("heard")[60:90].any()
    assert some.links.rows == every.links.rows == 120
    assert np.array_equal(np.diff(some.links.indptr)[rows], np.diff(every.links.indptr)[rows])
    assert np.array_equal(ref.bits(some.neighbourhood.of(rows).bearing), ref.bits(every.neighbourhood.of(rows).bearing))


def test_the_matrices_of_a_huge_world_are_refused_not_built() -> None:
    n = int(np.sqrt(DENSE_CELLS)) + 10
    pos = RNG.uniform(0.0, 2000.0, (1, n, 2))  # spread out: few pairs, a cheap structure
    links = find_neighbours(pos, 1.0)
    radio = Radio(Neighbourhood(links, {}, np.ones(n), np.zeros(n)), np.zeros(n, dtype=np.intp))
    with pytest.raises(SwarmBTError, match=r"ctx\.heard\(idx\)"):
        radio.to_dense("range")
    assert radio.neighbourhood.of().count().sum() == len(links)  # the pairs serve it still


def test_the_parts_of_the_network_are_those_of_every_pair() -> None:
    pos, heading = _layout(3, 60, 4.0)
    radio = _radio(pos, heading, 0.8, 0.1)
    want = ref.heard(pos, 0.8, 0.1, np.arange(5, 8, dtype=np.uint64), 3)
    for w in range(3):
        got = radio_components(_world_links(radio.links, w, 60))
        assert got == radio_components(want[w * 60 : (w + 1) * 60]) > 1
