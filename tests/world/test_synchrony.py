"""``contact_latency`` and ``never_contacted``: situations built by hand where every robot's first
radio path to a switched robot is known, the search against its plain reference, and a run whose
figures both executors and both geometry paths give alike."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pytest
import yaml

from swarmbt.experiments.stats import median, nearest_rank
from swarmbt.experiments.store import ResultsStore, row_from_result
from swarmbt.scenario.loader import load_scenario_text
from swarmbt.sim import Simulation
from swarmbt.testing import NodeHarness
from swarmbt.world.metrics import Metrics
from swarmbt.world.neighbours import Neighbours, find_neighbours
from swarmbt.world.synchrony import reached_from, reached_reference, summary

A, B = 0, 1
ROBOTS = 7
CHAIN = [(0.0, 0.0), (0.9, 0.0), (1.8, 0.0), (2.7, 0.0)]  # 0.9 m apart, range 1 m: one hop each
FAR = [(10.0, 0.0), (20.0, 0.0), (30.0, 0.0)]  # 4: never reached; 5: switches alone; 6: dead


class Colony:
    """Seven robots of one world in phases a/b, stepped by hand as the simulation steps them: the
    switch stage tells :class:`Metrics`, then the record stage shows the tracker the step's links."""

    def __init__(self) -> None:
        self.harness = NodeHarness("hold_position", robots=ROBOTS, hardware={"comm_range": 1.0})
        self.harness.place(CHAIN + FAR)
        self.metrics = Metrics(1, ROBOTS, ("a", "b"), A)
        self.phase = np.zeros(ROBOTS, dtype=np.int16)
        self.alive = np.ones(ROBOTS, dtype=bool)
        self.alive[6] = False

    def links(self) -> Neighbours:
        return self.harness.context().radio.neighbourhood.links

    def step(self, t: int, switching: Sequence[int] = (), to: int = B) -> None:
        rows = np.asarray(switching, dtype=np.intp)
        old = self.phase[rows].copy()
        self.phase[rows] = to
        links = self.links()
        if len(rows):
            self.metrics.observe_switch(t, rows, old, self.phase[rows], links)
        self.metrics.contacts.observe(t, lambda: links, self.phase, self.alive, np.ones(1, dtype=bool))

    def switches(self) -> list[dict[str, object]]:
        return [s.to_json() for s in self.metrics.switch_stats(0, self.phase)]


def test_a_chain_gives_each_robot_its_steps_from_first_path_to_switch() -> None:
    colony = Colony()
    for t, who in ((10, [0]), (11, [1]), (12, [2]), (13, [5]), (14, [3]), (15, []), (16, [])):
        colony.step(t, who)
    (switch,) = colony.switches()
    # robot 0 switched first (0); from step 11 the chain carries a path to robots 1-3: robot 1
    # switched at that first contact (0), robot 2 one step after it (1), robot 3 three (3)
    assert switch["contact_latency"] == {"median": 0.5, "p95": 3, "max": 3}
    # robot 4 was never reached and stayed behind, robot 5 switched alone; robot 6 is dead
    assert switch["never_contacted"] == 2
    assert (switch["robots"], switch["left_behind"]) == (5, 2)


def test_contact_is_the_steps_own_links_over_any_hops() -> None:
    colony = Colony()
    colony.step(10, [0])
    for t, who in ((11, [1]), (12, []), (13, [])):  # the link between robots 1 and 2 is lost both
        colony.harness.unlink(1, 2)  # ways: 2 and 3 are cut off from the switched robots
        colony.harness.unlink(2, 1)
        colony.step(t, who)
    colony.harness.place(CHAIN + FAR)
    colony.step(14)  # the link is back: robot 3 has a path (three hops from robot 0) at once
    colony.step(15, [2, 3])
    (switch,) = colony.switches()
    # robot 0 first (0), robot 1 at its first contact (0), robots 2 and 3 one step after theirs
    assert switch["contact_latency"] == {"median": 0.5, "p95": 1, "max": 1}
    assert switch["never_contacted"] == 2  # robots 4 and 5, left in a where no path reached


def test_a_robot_switching_with_the_first_is_not_its_neighbours_contact() -> None:
    colony = Colony()
    colony.step(10, [0, 1])  # both first: 0 each; robot 2 hears robot 1, but 1 switched only now
    colony.step(11)
    colony.step(12, [2])
    (switch,) = colony.switches()
    assert switch["contact_latency"] == {"median": 0.0, "p95": 1, "max": 1}  # 2: path at 11, switch at 12


def test_switching_back_closes_the_occurrence_and_its_figures() -> None:
    colony = Colony()
    colony.step(10, [0])
    colony.step(11)
    colony.step(12, [0], to=A)  # robot 0 switches back: the occurrence ends; 1-4 never switched
    colony.step(13, [1])  # a second occurrence opens with robot 1 as its first
    colony.step(14)
    first, back, second = colony.switches()
    assert [(s["from"], s["occurrence"]) for s in (first, back, second)] == [("a", 0), ("b", 0), ("a", 1)]
    # the first: robot 0 only (0); robots 1-3 had contact at 11, robots 4 and 5 never had; its
    # figures stood still when it ended, though robot 1 switched again, in the second, at 13
    assert (first["contact_latency"], first["never_contacted"]) == ({"median": 0.0, "p95": 0, "max": 0}, 2)
    assert (second["contact_latency"], second["never_contacted"]) == ({"median": 0.0, "p95": 0, "max": 0}, 2)
    assert back["never_contacted"] == 0  # robot 0 was the only robot in b


def test_no_switch_costs_no_search() -> None:
    colony = Colony()
    colony.step(1)
    assert colony.switches() == [] and len(colony.metrics.contacts.source) == 0


@pytest.mark.parametrize("seed", range(4))
def test_the_search_agrees_with_the_plain_reference(seed: int) -> None:
    rng = np.random.default_rng(seed)
    worlds, n = 3, 40
    links = find_neighbours(rng.uniform(0, 6, size=(worlds, n, 2)), 1.0)
    links = links.where(rng.uniform(size=len(links)) < 0.6)  # lost messages: one-way links
    sources = rng.uniform(size=worlds * n) < 0.03
    need = np.array([True, False, True])
    got = reached_from(links, sources, need)
    want = reached_reference(links, (int(r) for r in np.flatnonzero(sources) if need[r // n]))
    assert set(np.flatnonzero(got).tolist()) == want
    everywhere = reached_reference(links, np.flatnonzero(sources).tolist())
    assert set(np.flatnonzero(reached_from(links, sources)).tolist()) == everywhere


def test_the_summary_is_the_reports_median_and_nearest_rank() -> None:
    rng = np.random.default_rng(1)
    for size in (1, 2, 3, 19, 20, 21, 40):
        values = rng.integers(0, 50, size=size).tolist()
        assert summary(values) == {"median": median(values), "p95": nearest_rank(values, 95), "max": max(values)}
    assert summary([]) == {"median": None, "p95": None, "max": None}


FLOOD = {
    "name": "flood",
    "steps": 40,
    "swarm": {"robots": 12, "pullers": 2, "message_loss": 0.6, "comm_range": 0.35},
    "signals": {"go": {"flood": {}}},
    "phases": {"initial": "a", "a": {"tree": "raise", "switch": [{"to": "b", "when": {"flood": "go"}}]},
               "b": {"tree": "still"}},
    "trees": {"still": "hold_position",
              "raise": {"selector": [{"sequence": ["is_puller", {"steps_in_phase_at_least": 3},
                                                   {"emit_flood": "go"}]}, "hold_position"]}},
}


def test_a_runs_figures_survive_the_results_database(tmp_path: Path) -> None:
    loaded = load_scenario_text(yaml.safe_dump(FLOOD), filename="flood.yaml", base_dir=Path("."))
    (result,) = Simulation(loaded.model, loaded.trees, [3]).run()
    row = row_from_result(result, sweep="s", scenario="flood", scenario_file="flood.yaml", scenario_hash="f" * 64,
                          grid={}, food_distance=1.0, steps=40, version="test")
    with ResultsStore.open(tmp_path / "r.sqlite", create=True) as store:
        store.insert([row])
        (back,) = store.rows()
    assert back.switches == result.switches
    assert all({"contact_latency", "never_contacted"} <= set(s) for s in back.switches) and back.switches


def _flood_switches(executor: str) -> list[list[dict[str, object]]]:
    loaded = load_scenario_text(yaml.safe_dump(FLOOD), filename="flood.yaml", base_dir=Path("."))
    sim = Simulation(loaded.model, loaded.trees, [3, 4], executor=executor)
    return [r.switches for r in sim.run()]


def test_both_executors_give_the_same_figures() -> None:
    batched = _flood_switches("batched")
    assert _flood_switches("py_trees") == batched
    figures = [(s["contact_latency"], s["never_contacted"]) for world in batched for s in world]
    assert figures and all(f[0]["max"] is not None for f in figures)
    assert any(f[0]["max"] > 0 for f in figures), figures  # lost messages delay some robots


def test_dead_robots_are_left_out_and_a_deaf_one_is_never_contacted() -> None:
    # robots 0-2 die at step 1 and stay in a; robot 3's radio fails: it never hears the flood
    faults = [{"mode": "complete", "robots": [0, 1, 2], "at": 1}, {"mode": "radio", "robots": [3], "from": 1}]
    doc = {**FLOOD, "faults": faults, "swarm": {**FLOOD["swarm"], "message_loss": 0.0}}
    loaded = load_scenario_text(yaml.safe_dump(doc), filename="faults.yaml", base_dir=Path("."))
    (result,) = Simulation(loaded.model, loaded.trees, [3]).run()
    (switch,) = result.switches
    assert (switch["robots"], switch["left_behind"], switch["never_contacted"]) == (8, 4, 1), switch
