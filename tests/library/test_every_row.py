"""The canonical "every row" index: nodes ticked with it read and write whole columns, and get
exactly what indexing would give them."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.bt.context import KeySpec, all_rows, read_rows, write_rows
from tests.bt_doubles import blank_context


def test_all_rows_is_one_read_only_array_per_size() -> None:
    every = all_rows(300)
    assert every is all_rows(300) and every is not all_rows(301)
    assert np.array_equal(every, np.arange(300)) and every.dtype == np.intp
    with pytest.raises(ValueError):
        every[0] = 5


def test_only_the_array_itself_counts_as_every_row() -> None:
    ctx = blank_context(1, worlds=30, n=10)  # 300 rows
    assert ctx.is_every_row(all_rows(300))
    assert not ctx.is_every_row(np.arange(300))  # equal, but indexed as any other rows
    assert not ctx.is_every_row(all_rows(299))


def test_whole_column_paths_give_what_indexing_gives() -> None:
    ctx = blank_context(1, worlds=30, n=10)
    every, plain = all_rows(300), np.arange(300)
    for key in ("x", "cmd_x", "cmd_y"):
        ctx.bb.declare(key, KeySpec(np.float64, 0.0))
    ctx.bb["x"][:] = np.linspace(0.0, 1.0, 300)
    assert np.array_equal(read_rows(ctx.bb["x"], every), ctx.bb["x"][plain])
    assert read_rows(ctx.bb["x"], every) is ctx.bb["x"]  # the column itself: read only
    assert read_rows(ctx.bb["x"], plain) is not ctx.bb["x"]
    col, other = np.zeros(300), np.zeros(300)
    write_rows(col, every, vx := np.linspace(-1.0, 1.0, 300))
    write_rows(other, plain, vx)
    assert np.array_equal(col, other)
    ctx.set_motion(every, vx, 0.5)
    whole = ctx.bb["cmd_x"].copy(), ctx.bb["cmd_y"].copy()
    ctx.bb["cmd_x"][:] = 0.0
    ctx.bb["cmd_y"][:] = 0.0
    ctx.set_motion(plain, vx, 0.5)
    assert np.array_equal(whole[0], ctx.bb["cmd_x"]) and np.array_equal(whole[1], ctx.bb["cmd_y"])
