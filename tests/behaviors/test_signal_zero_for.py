"""signal_zero_for: a gradient has been 0 for k steps in a row (the adaptive switch's trigger)."""

from __future__ import annotations

import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent

SIGNALS = {"walker_gradient": "gradient", "give_up": "flood"}


def test_threshold_on_the_zero_counter() -> None:
    h = NodeHarness("signal_zero_for", {"signal": "walker_gradient", "steps": 20}, robots=4, signals=SIGNALS)
    h.set("walker_gradient.zero_for", [0, 19, 20, 500])
    assert h.tick().tolist() == [st.FAILURE, st.FAILURE, st.SUCCESS, st.SUCCESS]


def test_counter_as_the_world_keeps_it() -> None:
    # the world increments <signal>.zero_for each step the value is 0 and resets it otherwise
    h = NodeHarness("signal_zero_for", {"signal": "walker_gradient", "steps": 3}, robots=1, signals=SIGNALS)
    seen = []
    for value in [2, 0, 0, 0, 0, 1, 0]:
        h.set("walker_gradient", value)
        zf = 0 if value else h.bb["walker_gradient.zero_for"][0] + 1
        h.set("walker_gradient.zero_for", zf)
        seen.append(int(h.tick()[0]))
    assert seen == [st.FAILURE] * 3 + [st.SUCCESS] * 2 + [st.FAILURE] * 2


def test_shorthand_defaults_to_one_step() -> None:
    h = NodeHarness("signal_zero_for", "walker_gradient", robots=2, signals=SIGNALS)
    h.set("walker_gradient.zero_for", [0, 1])
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS]


def test_floods_have_no_zero_counter() -> None:
    with pytest.raises(ScenarioError, match="is a flood"):
        NodeHarness("signal_zero_for", {"signal": "give_up", "steps": 3}, signals=SIGNALS)


def test_steps_must_be_positive() -> None:
    with pytest.raises(ScenarioError) as err:
        NodeHarness("signal_zero_for", {"signal": "walker_gradient", "steps": 0}, signals=SIGNALS)
    assert err.value.path == ("signal_zero_for", "steps")


def test_rows_independent() -> None:
    h = NodeHarness("signal_zero_for", {"signal": "walker_gradient", "steps": 5}, robots=3, worlds=2,
                    signals=SIGNALS)
    h.set("walker_gradient.zero_for", [0, 5, 4, 6, 10, 1])
    assert_rows_independent(h)
