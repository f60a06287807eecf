"""chance: a per-robot, per-tick coin flip from the counter-based random stream."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent


def test_extremes() -> None:
    assert set(NodeHarness("chance", 0.0, robots=50).tick().tolist()) == {st.FAILURE}
    assert set(NodeHarness("chance", 1.0, robots=50).tick().tolist()) == {st.SUCCESS}


def test_frequency_matches_p() -> None:
    # the paper's 20% beacon -> walker chance
    h = NodeHarness("chance", 0.2, robots=400, worlds=2)
    hits = np.concatenate([h.tick() == st.SUCCESS for _ in range(5)])
    assert hits.size == 4000
    assert abs(hits.mean() - 0.2) < 0.025


def test_same_seed_same_draws_other_seed_or_stream_other_draws() -> None:
    a = NodeHarness("chance", 0.5, robots=64, seed=7, stream=11).tick()
    b = NodeHarness("chance", 0.5, robots=64, seed=7, stream=11).tick()
    c = NodeHarness("chance", 0.5, robots=64, seed=8, stream=11).tick()
    d = NodeHarness("chance", 0.5, robots=64, seed=7, stream=12).tick()
    assert a.tolist() == b.tolist()
    assert a.tolist() != c.tolist()
    assert a.tolist() != d.tolist()


def test_draws_change_from_step_to_step() -> None:
    h = NodeHarness("chance", 0.5, robots=64)
    assert h.tick().tolist() != h.tick().tolist()


def test_a_robots_draw_does_not_depend_on_who_else_ticks() -> None:
    full = NodeHarness("chance", 0.5, robots=10).tick()
    part = NodeHarness("chance", 0.5, robots=10).tick(rows=[3, 7])
    assert part.tolist() == full[[3, 7]].tolist()


def test_probability_out_of_range_rejected() -> None:
    with pytest.raises(ScenarioError) as err:
        NodeHarness("chance", 1.5)
    assert err.value.path == ("chance",)


def test_rows_independent() -> None:
    assert_rows_independent(NodeHarness("chance", 0.3, robots=8, worlds=3), steps=4)
