"""The node library's fast stand-ins for NumPy idioms give exactly what the idioms give.

``fill_outside`` replaces ``np.where`` with a scalar, ``row_count``/``row_any`` replace sums along
the neighbour axis, ``rows_of`` replaces fancy row indexing, the sender-by-sender layout of
``spring_sums`` replaces the row-by-row one: each is faster, and each must be bit for bit the same,
since both executors run them and the state digests must not move.
"""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.behaviors._util import (
    fill_outside,
    row_any,
    row_count,
    row_sum,
    rows_of,
    spring_sums,
)

RNG = np.random.default_rng(20261212)


@pytest.mark.parametrize(
    ("dtype", "fill"),
    [
        (np.int64, np.int64(np.iinfo(np.int64).max)),  # follow_gradient's "unheard" value
        (np.uint8, np.int64(np.iinfo(np.int64).max)),  # promoted to int64, as np.where does
        (np.int16, 5),
        (np.uint8, 3),
        (np.float64, np.inf),
        (np.float32, np.inf),
        (np.float32, -0.0),
        (np.float64, np.nan),
        (np.int32, 2.5),  # promoted to float64
        (np.bool_, False),  # no bit blend for booleans: np.where itself
    ],
)
def test_fill_outside_is_np_where(dtype: type, fill: object) -> None:
    values = (RNG.normal(size=(600, 19)) * 100).astype(dtype)  # large enough for the bit blend
    if np.dtype(dtype).kind == "f":
        values[RNG.random(values.shape) < 0.05] = -0.0
        values[RNG.random(values.shape) < 0.02] = np.nan
    mask = RNG.random(values.shape) < 0.5
    got, want = fill_outside(mask, values, fill), np.where(mask, values, fill)
    assert got.dtype == want.dtype
    assert got.tobytes() == want.tobytes()


def test_fill_outside_of_a_view() -> None:
    values = RNG.normal(size=(40, 30))[:, ::3]  # not contiguous
    mask = RNG.random(values.shape) < 0.3
    assert fill_outside(mask, values, np.inf).tobytes() == np.where(mask, values, np.inf).tobytes()


@pytest.mark.parametrize("shape", [(0, 5), (7, 0), (1, 1), (2000, 20), (3, 300)])
def test_row_count_and_row_any(shape: tuple[int, int]) -> None:
    mask = RNG.random(shape) < 0.4
    assert np.array_equal(row_count(mask), mask.sum(axis=1))
    assert row_count(mask).dtype == np.int64
    assert np.array_equal(row_any(mask), mask.any(axis=1))
    assert np.array_equal(row_count(mask[:, ::2]), mask[:, ::2].sum(axis=1))


def test_rows_of_is_fancy_indexing() -> None:
    values = RNG.normal(size=(50, 9))
    idx = np.array([3, 3, 0, 49, 17], dtype=np.intp)
    assert np.array_equal(rows_of(values, idx), values[idx])
    assert rows_of(values, np.zeros(0, dtype=np.intp)).shape == (0, 9)


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.int64)


def _pairwise_reference(row: list[float]) -> float:
    """The fixed order of :func:`swarmbt.pmath.column_sums`, one Python float addition at a time."""
    n = len(row)
    if n < 8:
        total = 0.0
        for v in row:
            total += v
        return total
    if n > 128:
        half = n // 2
        half -= half % 8
        return _pairwise_reference(row[:half]) + _pairwise_reference(row[half:])
    full = n - n % 8
    lanes = list(row[:8])
    for block in range(8, full, 8):
        for lane in range(8):
            lanes[lane] += row[block + lane]
    total = ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]))
    for v in row[full:]:
        total += v
    return total + 0.0


@pytest.mark.parametrize("n", [1, 5, 7, 8, 9, 15, 16, 20, 23, 64, 127, 128, 129, 300, 1000])
def test_row_sum_adds_in_its_fixed_order(n: int) -> None:
    rows = RNG.standard_normal((40, n)) * np.exp(RNG.uniform(-40.0, 40.0, (40, n)))
    rows[RNG.random(rows.shape) < 0.6] = 0.0
    rows[RNG.random(rows.shape) < 0.05] = -0.0
    rows[:3] = -0.0  # rows of negative zeros only
    want = np.array([_pairwise_reference([float(v) for v in row]) for row in rows])
    assert np.array_equal(_bits(row_sum(rows)), _bits(want))
    for i in (0, 5, 17):  # a row alone (the py_trees executor's case) takes the Python-float path
        assert _bits(row_sum(rows[i : i + 1]))[0] == _bits(want)[i]
        assert np.array_equal(_bits(row_sum(rows[i : i + 2])), _bits(want[i : i + 2]))


@pytest.mark.parametrize("n", [5, 20, 200])
def test_spring_sums_same_for_a_batch_and_each_row_alone(n: int) -> None:
    m = 300  # past the lane path's threshold
    r = RNG.uniform(0.05, 1.0, (m, n))
    bearing = RNG.uniform(-np.pi, np.pi, (m, n))
    rx, ry = r * np.cos(bearing), r * np.sin(bearing)
    mask = RNG.random((m, n)) < 0.3
    a_rc, b = np.float64(2.5), np.float64(0.25)
    fx, fy = spring_sums(mask, r, rx, ry, a_rc, b)
    k = a_rc - b / r
    assert np.array_equal(_bits(fx), _bits(row_sum(np.where(mask, k * rx, 0.0))))
    assert np.array_equal(_bits(fy), _bits(row_sum(np.where(mask, k * ry, 0.0))))
    for i in range(0, m, 37):
        one = slice(i, i + 1)
        gx, gy = spring_sums(mask[one], r[one], rx[one], ry[one], a_rc, b)
        assert _bits(gx)[0] == _bits(fx)[i] and _bits(gy)[0] == _bits(fy)[i]
    # the same links laid out sender by sender, as relative_links returns them
    by_sender = np.ascontiguousarray(mask.T).T
    assert by_sender.flags.f_contiguous and not by_sender.flags.c_contiguous
    hx, hy = spring_sums(by_sender, r, rx, ry, a_rc, b)
    assert np.array_equal(_bits(hx), _bits(fx)) and np.array_equal(_bits(hy), _bits(fy))


def test_steer_same_for_one_pair_each_and_for_many() -> None:
    """``_steer`` skips the per-robot maximum when every robot has one pair; a batch mixing robots
    with one and several pairs must give each robot what it gets alone (the one-pair path)."""
    from swarmbt.behaviors._util import _steer

    k, n = 60, 9
    touching = RNG.random((k, n)) < 0.15
    blocked = RNG.random(k) < 0.2
    lonely = ~touching.any(axis=1) & ~blocked
    touching[lonely, RNG.integers(0, n, lonely.sum())] = True  # every robot touches something
    bearings = RNG.uniform(-np.pi, np.pi, (k, n))
    want = RNG.uniform(-np.pi, np.pi, k)
    side = np.where(RNG.random(k) < 0.5, 1.0, -1.0)
    spun = RNG.choice([-1.0, 0.0, 1.0], k)
    hw = np.float64(0.4)
    heading, spin = _steer(hw, want, side, touching, blocked, bearings, spun)
    singles = 0
    for i in range(k):
        one = slice(i, i + 1)
        h1, s1 = _steer(hw, want[one], side[one], touching[one], blocked[one], bearings[one], spun[one])
        singles += int(touching[i].sum() + blocked[i]) == 1
        assert _bits(h1)[0] == _bits(heading)[i] and s1[0] == spin[i]
    assert 0 < singles < k  # both paths were taken


@pytest.mark.parametrize(("shape", "dtype"), [((20, 2000), np.float32), ((2, 20, 300), np.float64), ((7,), np.int32)])
def test_scratch_arrays_start_on_a_cache_line(shape: tuple[int, ...], dtype: type) -> None:
    from swarmbt.behaviors._util import aligned_empty, scratch

    for a in (aligned_empty(shape, dtype), *scratch(shape, 3, f"test-{len(shape)}", dtype)):
        assert a.shape == shape and a.dtype == dtype and a.flags.c_contiguous and a.flags.writeable
        assert a.ctypes.data % 64 == 0
        a[...] = 1  # the whole array is usable memory
        assert a.reshape(-1).sum() == a.size
