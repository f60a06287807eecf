"""Messages reach exactly the robots in range, with range and bearing in the receiver's frame."""

from __future__ import annotations

import numpy as np

from swarmbt import pmath
from swarmbt.bt.context import Radio
from swarmbt.world.neighbours import find_neighbours
from swarmbt.world.radio import hear


def _hear(pos, heading, comm_range=1.0, loss=0.0, seeds=(0,), step=1) -> Radio:
    pos = np.asarray(pos, dtype=float)
    heading = np.asarray(heading, dtype=float)
    w, n = heading.shape
    sin, cos = pmath.sincos(heading)
    return hear(find_neighbours(pos, comm_range), comm_range=comm_range, message_loss=loss,
                seeds=np.asarray(seeds, dtype=np.uint64), step=step, messages={},
                world_of=np.repeat(np.arange(w), n), cos=cos, sin=sin)


def test_hand_placed_range_and_bearing() -> None:
    # robot 0 at the origin facing east; 1 north-east; 2 behind 0; 3 out of range; 4 faces north
    pos = [[(0.0, 0.0), (0.5, 0.5), (-0.3, 0.0), (1.2, 0.0), (0.0, -0.4)]]
    heading = [[0.0, np.pi, 0.3, 0.0, np.pi / 2]]
    radio = _hear(pos, heading)
    h = radio.to_dense("heard")
    r, b = radio.to_dense("range"), radio.to_dense("bearing")
    assert h[0].tolist() == [False, True, True, False, True]
    assert h[3].tolist() == [False, True, False, False, False]  # 3 hears only 1 (0.86 m away)
    assert abs(r[0, 1] - np.sqrt(0.5)) < 1e-9
    assert abs(b[0, 1] - np.pi / 4) < 1e-9
    assert abs(abs(b[0, 2]) - np.pi) < 1e-9
    # robot 1 faces west; robot 0, to its south-west, is ahead and to the left: +pi/4
    assert abs(b[1, 0] - np.pi / 4) < 1e-9
    # robot 4 faces north; robot 0 is straight ahead, 0.4 m
    assert abs(b[4, 0]) < 1e-9
    assert abs(r[4, 0] - 0.4) < 1e-9
    assert abs(radio.to_dense("rel_x")[4, 0] - 0.4) < 1e-9 and abs(radio.to_dense("rel_y")[4, 0]) < 1e-9
    # robot 2 at (-0.3, 0) heading 0.3 rad: robot 0 lies at world angle 0, i.e. -0.3 rad in its frame
    assert abs(b[2, 0] + 0.3) < 1e-9


def test_hearing_is_exactly_the_disc_of_comm_range() -> None:
    rng = np.random.default_rng(4)
    pos = rng.uniform(-2, 2, size=(3, 30, 2))
    heading = rng.uniform(-np.pi, np.pi, size=(3, 30))
    radio = _hear(pos, heading, comm_range=0.8, seeds=(0, 1, 2))
    d = np.sqrt(((pos[:, None, :, :] - pos[:, :, None, :]) ** 2).sum(-1)).reshape(90, 30)
    expected = (d <= 0.8) & ~np.tile(np.eye(30, dtype=bool), (3, 1))
    assert np.array_equal(radio.to_dense("heard"), expected)


def test_worlds_never_hear_each_other() -> None:
    # two worlds with robots at identical positions: each row has only its own world's n columns
    pos = [[(0.0, 0.0), (0.1, 0.0)], [(0.0, 0.0), (0.1, 0.0)]]
    radio = _hear(pos, [[0.0, 0.0], [0.0, 0.0]], seeds=(0, 1))
    assert radio.to_dense("heard").shape == (4, 2)
    assert radio.links.senders.tolist() == [1, 0, 3, 2]
    assert radio.world_of.tolist() == [0, 0, 1, 1]


def test_message_loss_drops_about_the_requested_fraction_and_is_seeded() -> None:
    rng = np.random.default_rng(0)
    pos = rng.uniform(-0.3, 0.3, size=(1, 40, 2))
    heading = np.zeros((1, 40))
    full = len(_hear(pos, heading).links)
    kept = [len(_hear(pos, heading, loss=0.2, step=s).links) for s in range(1, 21)]
    frac = 1 - np.mean(kept) / full
    assert 0.17 < frac < 0.23
    again = _hear(pos, heading, loss=0.2, step=7).to_dense("heard")
    assert np.array_equal(again, _hear(pos, heading, loss=0.2, step=7).to_dense("heard"))
    assert not np.array_equal(again, _hear(pos, heading, loss=0.2, step=8).to_dense("heard"))
