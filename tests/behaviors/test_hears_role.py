"""hears_role: counting heard neighbours by the role in their messages (the paper's role switches)."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.bt import status as st
from swarmbt.errors import ScenarioError
from swarmbt.testing import NodeHarness, assert_rows_independent

WALKER, BEACON = 0, 1

ONE_METRE = {"comm_range": 1.0}
"""The radio range the distances below are chosen for."""


def ring(k_beacons: int, params: object, others: int = 6) -> NodeHarness:
    """Robot 0 at the origin, ``others`` robots 0.5 m around it; the first ``k_beacons`` are beacons."""
    h = NodeHarness("hears_role", params, robots=others + 1, hardware=ONE_METRE)
    angles = np.linspace(0, 2 * np.pi, others, endpoint=False)
    h.place([(0.0, 0.0, 0.0)] + [(0.5 * np.cos(a), 0.5 * np.sin(a), 0.0) for a in angles])
    roles = [WALKER] + [BEACON if i < k_beacons else WALKER for i in range(others)]
    h.set("role", roles)
    return h


@pytest.mark.parametrize("k", range(7))
def test_walker_becomes_beacon_threshold_only_one_or_two(k: int) -> None:
    # the paper: a walker becomes a beacon if it can only detect 1 or 2 other beacons
    h = ring(k, {"role": "beacon", "at_least": 1, "at_most": 2})
    assert h.tick(rows=[0])[0] == (st.SUCCESS if k in (1, 2) else st.FAILURE)


@pytest.mark.parametrize("k", range(7))
def test_beacon_becomes_walker_threshold_more_than_four(k: int) -> None:
    # the paper: a beacon that detects more than 4 other beacons may become a walker
    h = ring(k, {"role": "beacon", "at_least": 5})
    assert h.tick(rows=[0])[0] == (st.SUCCESS if k > 4 else st.FAILURE)


def test_only_heard_senders_count() -> None:
    h = NodeHarness("hears_role", {"role": "beacon", "at_least": 2}, robots=4, hardware=ONE_METRE)
    # robot 3 is a beacon but 1.5 m away: out of radio range (1 m)
    h.place([(0, 0, 0), (0.4, 0, 0), (0, 0.4, 0), (1.5, 0, 0)])
    h.set("role", [WALKER, BEACON, WALKER, BEACON])
    assert h.tick(rows=[0])[0] == st.FAILURE
    h.set("role", [WALKER, BEACON, BEACON, BEACON])
    assert h.tick(rows=[0])[0] == st.SUCCESS
    h.unlink(0, 2)  # message lost on this link this step
    assert h.tick(rows=[0])[0] == st.FAILURE


def test_counts_what_neighbours_broadcast_and_never_itself() -> None:
    h = NodeHarness("hears_role", {"role": "beacon", "at_least": 1}, robots=2, hardware=ONE_METRE)
    h.place([(0, 0, 0), (0.3, 0, 0)])
    h.set("role", [BEACON, WALKER])
    # robot 0 is a beacon but hears only robot 1, a walker; it never counts itself
    assert h.tick().tolist() == [st.FAILURE, st.SUCCESS]
    h.broadcast("role", [BEACON, BEACON])  # the message, not the sender's blackboard, is what counts
    assert h.tick().tolist() == [st.SUCCESS, st.SUCCESS]


def test_zero_bounds_mean_hears_none() -> None:
    h = ring(0, {"role": "beacon", "at_most": 0})
    assert h.tick(rows=[0])[0] == st.SUCCESS
    h.set("role", BEACON, rows=[3])
    assert h.tick(rows=[0])[0] == st.FAILURE


def test_count_helper() -> None:
    h = ring(4, {"role": "walker"})
    ctx = h.context()
    node = h.node
    # robot 0 hears walkers 5 and 6; robot 1 (at 0.5, 0) hears robot 0 and walkers 5 and 6
    assert node.count(ctx, np.array([0, 1])).tolist() == [2, 3]  # type: ignore[attr-defined]


def test_bounds_out_of_order_rejected_at_load() -> None:
    with pytest.raises(ScenarioError) as err:
        NodeHarness("hears_role", {"role": "beacon", "at_least": 3, "at_most": 1})
    assert err.value.path == ("hears_role", "at_most")


def test_unknown_role_rejected() -> None:
    with pytest.raises(ScenarioError) as err:
        NodeHarness("hears_role", {"role": "walkr"})
    assert err.value.hint == "walker"


def test_rows_independent() -> None:
    h = NodeHarness("hears_role", {"role": "beacon", "at_least": 1, "at_most": 2}, robots=6, worlds=2,
                    hardware=ONE_METRE)
    rng = np.random.default_rng(3)
    h.place(np.column_stack([rng.uniform(-0.8, 0.8, (12, 2)), rng.uniform(-3, 3, 12)]))
    h.set("role", rng.integers(0, 2, 12))
    h.unlink(4, 1)
    assert_rows_independent(h)
