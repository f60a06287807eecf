"""enabled: the gate of a switch, SUCCESS while its value is true."""

from __future__ import annotations

from swarmbt.bt import status as st
from swarmbt.testing import NodeHarness


def test_true_succeeds_and_false_fails_for_every_robot() -> None:
    assert set(NodeHarness("enabled", True, robots=6, worlds=2).tick().tolist()) == {st.SUCCESS}
    assert set(NodeHarness("enabled", False, robots=6, worlds=2).tick().tolist()) == {st.FAILURE}
