"""The node library's helpers give every robot the same bits whether it is ticked alone or in a
batch, and the spring sum is the fold the neighbourhood API defines.

The spring of ``spring_force`` and ``line_spring`` is summed over pairs (:func:`spring`) one by one
in sender order from +0.0 (unheard senders would add 0.0, which changes no such sum); the
steering of ``follow_gradient`` (:func:`swarmbt.kernels.steering.steer`) scores its candidates per
(robot, body) pair, the NumPy reference with a maximum over each robot's bodies. Both executors run
them, so neither may depend on the batch.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from swarmbt.behaviors._util import spring
from swarmbt.kernels import steering
from swarmbt.testing import NodeHarness

RNG = np.random.default_rng(20261212)


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.int64)


def _fold(values: list[float]) -> float:
    total = 0.0
    for v in values:
        total += v
    return total


@pytest.mark.parametrize(("worlds", "n"), [(1, 5), (30, 20), (1, 200), (1, 300)])
def test_spring_is_the_fold_over_senders_and_the_same_for_each_row_alone(worlds: int, n: int) -> None:
    h = NodeHarness("hold_position", robots=n, worlds=worlds, hardware={"comm_range": 1.0})
    spread = 0.5 * np.sqrt(n)
    rows = worlds * n
    h.place(np.stack([RNG.uniform(-spread, spread, rows), RNG.uniform(-spread, spread, rows),
                      RNG.uniform(-np.pi, np.pi, rows)], axis=1))
    ctx = h.context()
    every = np.arange(h.rows)
    heard = ctx.heard(every)
    fx, fy = spring(ctx, heard, heard.range > 0, 2.5, 0.25)
    radio = ctx.radio  # the matrices, built from the pairs without the deprecation warning
    heard_m, range_m, rel_x, rel_y = (radio.to_dense(name) for name in ("heard", "range", "rel_x", "rel_y"))
    mask = heard_m & (range_m > 0)
    with np.errstate(divide="ignore", invalid="ignore"):  # at zero range (a robot's own column)
        k = np.float64(2.5) / np.float64(1.0) - np.float64(0.25) / range_m
        dense_x, dense_y = np.where(mask, k * rel_x, 0.0), np.where(mask, k * rel_y, 0.0)
    assert np.array_equal(_bits(fx), _bits(np.array([_fold(row) for row in dense_x.tolist()])))
    assert np.array_equal(_bits(fy), _bits(np.array([_fold(row) for row in dense_y.tolist()])))
    assert mask.any()
    for r in range(0, h.rows, max(1, h.rows // 11)):
        one = ctx.heard(np.array([r]))
        gx, gy = spring(ctx, one, one.range > 0, 2.5, 0.25)
        narrowed = one.where(one.range > 0)  # the same pairs given as a narrower view
        hx, hy = spring(ctx, narrowed, np.ones(len(narrowed), dtype=bool), 2.5, 0.25)
        assert _bits(hx)[0] == _bits(gx)[0] and _bits(hy)[0] == _bits(gy)[0]
        assert _bits(gx)[0] == _bits(fx)[r] and _bits(gy)[0] == _bits(fy)[r]


@pytest.mark.parametrize("steer", [steering.steer_reference, steering.steer])
def test_steer_same_for_each_robot_alone_as_in_the_batch(steer: Callable[..., tuple[np.ndarray, np.ndarray]]) -> None:
    """Robots touching one, several or no bodies, some blocked ahead, steered together, each get
    what they get steered alone."""
    k = 60
    per_robot = RNG.integers(0, 4, k)
    per_robot[RNG.random(k) < 0.4] = 1
    indptr = np.concatenate([[0], np.cumsum(per_robot)])
    bearings = RNG.uniform(-np.pi, np.pi, int(indptr[-1]))
    blocked = RNG.random(k) < 0.2
    want = RNG.uniform(-np.pi, np.pi, k)
    side = np.where(RNG.random(k) < 0.5, 1.0, -1.0)
    spun = RNG.choice([-1, 0, 1], k).astype(np.int8)
    heading, spin = steer(indptr, bearings, blocked, want, side, spun, 0.4)
    for i in range(k):
        one = slice(i, i + 1)
        h1, s1 = steer(np.array([0, per_robot[i]]), bearings[indptr[i]:indptr[i + 1]], blocked[one], want[one],
                       side[one], spun[one], 0.4)
        assert _bits(h1)[0] == _bits(heading)[i] and s1[0] == spin[i]
    assert (spin != 0).any() and (heading != want).any()  # some robots turned on the spot, some were steered
