"""The node library's fast stand-ins for NumPy idioms give exactly what the idioms give.

``fill_outside`` replaces ``np.where`` with a scalar, ``row_count``/``row_any`` replace sums along
the neighbour axis, ``rows_of`` replaces fancy row indexing: each is faster, and each must be bit
for bit the same, since both executors run them and the state digests must not move.
"""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.behaviors._util import fill_outside, row_any, row_count, rows_of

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
