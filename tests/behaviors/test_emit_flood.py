"""emit_flood: raise a flood on this robot (the pullers' "swept twice" command)."""

from __future__ import annotations

import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent

SIGNALS = {"give_up": "flood", "nest_gradient": "gradient"}


def test_raises_the_flood_and_broadcasts_it() -> None:
    h = NodeHarness("emit_flood", "give_up", robots=3, signals=SIGNALS)
    assert h.tick(rows=[1]).tolist() == [st.SUCCESS]
    assert h.bb["give_up"].tolist() == [False, True, False]
    assert h.messages()["give_up"].tolist() == [[False, True, False]]


def test_raising_twice_keeps_it_raised() -> None:
    h = NodeHarness("emit_flood", "give_up", robots=1, signals=SIGNALS)
    h.tick()
    assert h.tick().tolist() == [st.SUCCESS]
    assert h.bb["give_up"].tolist() == [True]


def test_gradients_cannot_be_emitted() -> None:
    with pytest.raises(ScenarioError, match="is a gradient") as err:
        NodeHarness("emit_flood", "nest_gradient", signals=SIGNALS)
    assert "give_up" in str(err.value)


def test_rows_independent() -> None:
    h = NodeHarness("emit_flood", "give_up", robots=3, worlds=2, signals=SIGNALS)
    assert_rows_independent(h, rows=[0, 4, 5])
