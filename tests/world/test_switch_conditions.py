"""Every switch condition of the scenario format, in a scenario that runs.

A still swarm of six robots in which only the two pullers are a gradient's source (``mark``, with
``max_hops: 1``, so nobody else ever holds a value) makes every condition's answer known in
advance for every robot at every step: the tests run the world and compare each robot's switch
step with it. The colony-level ``switches`` metric is checked on the same runs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from swarmbt.scenario.loader import load_scenario_text
from swarmbt.sim import Simulation
from swarmbt.world.metrics import radio_components

ROBOTS, PULLERS = 6, 2
MARKED = set(range(ROBOTS - PULLERS, ROBOTS))  # the pullers: the last robots
OTHERS = set(range(ROBOTS)) - MARKED
NEVER = None


def _scenario(when: dict[str, Any], *, tree: str = "still", extra_trees: dict[str, Any] | None = None) -> str:
    doc = {
        "name": "conditions",
        "steps": 60,
        "swarm": {"robots": ROBOTS, "pullers": PULLERS},
        "signals": {"mark": {"gradient": {"source": "puller", "relay": "all", "max_hops": 1}}, "go": {"flood": {}}},
        "phases": {"initial": "a", "a": {"tree": tree, "switch": [{"to": "b", "when": when}]}, "b": {"tree": "still"}},
        "trees": {"still": "hold_position", **(extra_trees or {})},
    }
    return yaml.safe_dump(doc, sort_keys=False)


def _switch_steps(text: str, steps: int = 40) -> tuple[dict[int, int | None], Simulation]:
    """The step at which each robot of world 0 entered phase b (None: never)."""
    loaded = load_scenario_text(text, filename="conditions.yaml", base_dir=Path("."))
    sim = Simulation(loaded.model, loaded.trees, [0], steps=steps)
    b = sim.machine.names.index("b")
    when: dict[int, int | None] = dict.fromkeys(range(ROBOTS))
    while not sim.done:
        sim.step()
        phase = sim.bb["phase"][:ROBOTS]
        for r in range(ROBOTS):
            if when[r] is None and phase[r] == b:
                when[r] = sim.step_count
    return when, sim


def _expect(marked: int | None, others: int | None) -> dict[int, int | None]:
    return {r: (marked if r in MARKED else others) for r in range(ROBOTS)}


@pytest.mark.parametrize(
    ("when", "marked", "others"),
    [
        ({"in_phase_for": 7}, 7, 7),
        ({"signal": "mark", "nonzero_for": 5}, 5, NEVER),
        ({"signal": "mark", "zero_for": 5}, NEVER, 5),
        ({"signal": "mark", "above": 0}, 1, NEVER),
        ({"signal": "mark", "below": 1}, NEVER, 1),
        ({"not": {"signal": "mark", "above": 0}}, NEVER, 1),
        ({"all": [{"in_phase_for": 10}, {"signal": "mark", "above": 0}]}, 10, NEVER),
        ({"any": [{"in_phase_for": 10}, {"signal": "mark", "above": 0}]}, 1, 10),
        ({"all": [{"in_phase_for": 3}, {"not": {"signal": "mark", "zero_for": 2}}]}, 3, NEVER),
    ],
    ids=["in_phase_for", "nonzero_for", "zero_for", "above", "below", "not", "all", "any", "nested"],
)
def test_each_condition_switches_exactly_the_robots_it_names(
    when: dict[str, Any], marked: int | None, others: int | None
) -> None:
    got, _ = _switch_steps(_scenario(when))
    assert got == _expect(marked, others)


def test_a_flood_switches_everyone_who_hears_it_one_hop_a_step() -> None:
    # the pullers raise the flood after 4 steps; it spreads by radio to the whole (connected) swarm
    tree = {"raise": {"selector": [{"sequence": ["is_puller", {"steps_in_phase_at_least": 4}, {"emit_flood": "go"}]},
                                   "hold_position"]}}
    got, sim = _switch_steps(_scenario({"flood": "go"}, tree="raise", extra_trees=tree))
    assert all(got[r] is not None for r in range(ROBOTS)), got
    first = min(v for v in got.values() if v is not None)
    assert all(got[r] == first for r in MARKED)  # the emitters switch first, together
    assert all(v is not None and first < v <= first + ROBOTS for r, v in got.items() if r in OTHERS)
    (switch,) = sim.metrics.switch_stats(0, sim.bb["phase"][:ROBOTS])
    assert (switch.source, switch.target, switch.robots, switch.left_behind) == ("a", "b", ROBOTS, 0)
    assert switch.first == first and switch.last == max(v for v in got.values() if v is not None)


def test_switch_stats_count_the_robots_left_behind() -> None:
    _, sim = _switch_steps(_scenario({"signal": "mark", "above": 0}), steps=20)
    (switch,) = sim.metrics.switch_stats(0, sim.bb["phase"][:ROBOTS])
    assert switch.to_json() == {"from": "a", "to": "b", "first": 1, "last": 1, "spread": 0,
                                "robots": PULLERS, "left_behind": ROBOTS - PULLERS, "components": 1, "occurrence": 0,
                                # the pullers switched first; the others heard them at once, and stayed
                                "contact_latency": {"median": 0.0, "p95": 0, "max": 0}, "never_contacted": 0}


def test_no_switch_no_switch_stats() -> None:
    _, sim = _switch_steps(_scenario({"in_phase_for": 1000}), steps=10)
    assert sim.metrics.switch_stats(0, sim.bb["phase"][:ROBOTS]) == []
    assert np.all(sim.bb["phase"][:ROBOTS] == 0)


def test_radio_components_count_the_parts_of_the_network() -> None:
    heard = np.zeros((5, 5), dtype=bool)
    assert radio_components(heard) == 5
    heard[0, 1] = heard[2, 1] = True  # one-way hearing joins too
    heard[3, 4] = heard[4, 3] = True
    assert radio_components(heard) == 2
    assert radio_components(np.ones((4, 4), dtype=bool)) == 1
    assert radio_components(np.zeros((0, 0), dtype=bool)) == 0
