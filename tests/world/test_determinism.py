"""A world's trajectory depends only on its scenario and seed: not on its batch or on re-running."""

from __future__ import annotations

from swarmbt.sim import Simulation
from tests.world.helpers import factory, scenario, wander


def _digests(seeds, **sc):
    sim = Simulation(scenario(**sc), {"t": None}, seeds, runner_factory=factory(wander))
    return [r.state_digest for r in sim.run()]


def test_same_seed_same_digest_twice() -> None:
    assert _digests([11]) == _digests([11])


def test_seed_alone_equals_seed_inside_a_batch() -> None:
    alone = _digests([11])[0]
    batch = _digests([10, 11, 12])
    assert batch[1] == alone
    assert len(set(batch)) == 3


def test_batch_order_does_not_matter_with_message_loss() -> None:
    sc = {"swarm": {"message_loss": 0.3}}
    a = _digests([4, 5, 6], **sc)
    b = _digests([6, 4, 5], **sc)
    assert a == [b[1], b[2], b[0]]


def test_a_world_that_stops_early_is_frozen_and_unaffected_by_its_neighbours() -> None:
    # food next to the start cluster: found at once, and each world stops 5 steps later
    sc = {"world": {"food": {"distance": 0.2, "radius": 0.1}}, "stop": {"after_found": 5}, "steps": 60}
    sim = Simulation(scenario(**sc), {"t": None}, [1, 2, 3], runner_factory=factory(wander))
    res = sim.run()
    alone = Simulation(scenario(**sc), {"t": None}, [2], runner_factory=factory(wander)).run()[0]
    assert res[1].state_digest == alone.state_digest
    for r in res:
        assert r.found and r.steps_run == r.time_found + 5
