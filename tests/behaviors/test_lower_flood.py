"""lower_flood: lower a flood on this robot, opening the next epoch (a flood that can be lowered)."""

from __future__ import annotations

import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent
from swarmbt.world.signals import MAX_AGE

SIGNALS = {"found": "flood", "nest_gradient": "gradient"}


def test_lowers_a_raised_flood_into_the_next_epoch_with_age_zero() -> None:
    h = NodeHarness("lower_flood", "found", robots=3, signals=SIGNALS)
    h.set("found", [True, True, False])
    h.set("found.epoch", [7, 2, 2])
    assert h.tick(rows=[0, 2]).tolist() == [st.SUCCESS, st.SUCCESS]
    assert h.bb["found"].tolist() == [False, True, False]
    assert h.bb["found.epoch"].tolist() == [0, 2, 2]  # epochs wrap at 8
    assert h.bb["found.age"].tolist() == [0, MAX_AGE, MAX_AGE]  # lowering a lowered flood changes nothing


def test_declares_the_version_keys() -> None:
    h = NodeHarness("lower_flood", "found", robots=1, signals=SIGNALS)
    assert {"found.epoch", "found.age", "found.heals"} <= set(h.bb)


def test_gradients_cannot_be_lowered() -> None:
    with pytest.raises(ScenarioError, match="is a gradient"):
        NodeHarness("lower_flood", "nest_gradient", signals=SIGNALS)


def test_rows_independent() -> None:
    h = NodeHarness("lower_flood", "found", robots=3, worlds=2, signals=SIGNALS)
    h.set("found", [True, False, True, True, False, True])
    assert_rows_independent(h, rows=[0, 4, 5])
