"""Food sources that run out: placement, presence, the contention rule, stop rules, per-source results."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from swarmbt.errors import ScenarioError, ScenarioWarning
from swarmbt.scenario.loader import load_scenario, load_scenario_text
from swarmbt.sim import Simulation, run_seeds
from swarmbt.timeseries import SeriesRecorder
from swarmbt.world.food import FoodSources
from swarmbt.world.layout import food_positions, source_positions

ROOT = Path(__file__).resolve().parents[2]
GALLERY = ROOT / "scenarios" / "gallery" / "two_finite_sources.yaml"
RANDOM_WALK = ROOT / "scenarios" / "random_walk.yaml"


def _scenario(text: str) -> object:
    return load_scenario_text(text, base_dir=ROOT / "scenarios").model


def _sources(units: list[int | None], appears: list[int] | None = None, n: int = 4) -> FoodSources:
    """Sources of one world at x = 0, 1, 2, ... (0.1 m discs, bodies of 0.035 m)."""
    appears = appears or [0] * len(units)
    food = ", ".join(
        f"{{at: [{k}.0, 1.0]{'' if u is None else f', units: {u}'}, appears: {a}}}"
        for k, (u, a) in enumerate(zip(units, appears, strict=True))
    )
    model = _scenario(f"name: t\nextends: include/paper.yaml\nworld: {{food: [{food}]}}\n"
                      "phases: {initial: g, g: {tree: gradient}}\n")
    seeds = np.zeros(1, dtype=np.uint64)
    return FoodSources(model, source_positions(model, seeds), n)  # type: ignore[arg-type]


def test_source_zero_keeps_the_draw_a_single_source_has_and_the_second_draws_its_own() -> None:
    one = _scenario("name: a\nextends: include/paper.yaml\nphases: {initial: g, g: {tree: gradient}}\n")
    two = _scenario("name: b\nextends: include/paper.yaml\nworld: {food: [{distance: 2.0}, {distance: 2.0}]}\n"
                    "phases: {initial: g, g: {tree: gradient}}\n")
    seeds = np.arange(6, dtype=np.uint64)
    both = source_positions(two, seeds)  # type: ignore[arg-type]
    assert np.array_equal(both[:, 0], food_positions(one, seeds))  # type: ignore[arg-type]
    assert not np.allclose(both[:, 0], both[:, 1])
    assert np.allclose(np.hypot(both[:, 1, 0], both[:, 1, 1]), 2.0)


def test_the_lowest_robot_indices_get_the_last_units_and_the_others_find_their_hands_empty() -> None:
    food = _sources([2])
    food.touch = np.ones((1, 4, 1), dtype=bool)
    before = np.zeros(4, dtype=bool)
    carrying = np.array([False, True, True, True])  # robots 1, 2 and 3 reach for the 2 units left
    delivered = np.zeros(4, dtype=np.int32)
    food.settle(carrying, before, delivered, delivered.copy())
    assert carrying.tolist() == [False, True, True, False]
    assert food.units_left.tolist() == [[0]] and food.carried_from.tolist() == [-1, 0, 0, -1]
    # robot 2 drops its unit at the nest: it counts as returned from source 0
    food.settle(np.array([False, True, False, False]), carrying.copy(), np.array([0, 0, 1, 0], dtype=np.int32),
                delivered)
    assert food.returned.tolist() == [[1]] and food.carried_from.tolist() == [-1, 0, -1, -1]


def test_a_robot_touching_two_sources_takes_from_the_one_listed_first() -> None:
    food = _sources([None, 5])
    food.touch = np.zeros((1, 4, 2), dtype=bool)
    food.touch[0, 3] = True
    carrying = np.array([False, False, False, True])
    food.settle(carrying, np.zeros(4, dtype=bool), np.zeros(4, dtype=np.int32), np.zeros(4, dtype=np.int32))
    assert carrying[3] and food.carried_from[3] == 0 and food.units_left.tolist() == [[0, 5]]


def test_a_source_is_not_there_before_it_appears_nor_once_it_is_empty() -> None:
    food = _sources([1, None], appears=[0, 10])
    pos = np.array([[[0.0, 1.0], [1.0, 1.0], [5.0, 5.0], [5.0, 5.0]]])
    worlds = np.arange(1)
    assert food.touching(pos, 9, worlds)[0, :2].tolist() == [[True, False], [False, False]]
    assert food.touching(pos, 10, worlds)[0, :2].tolist() == [[True, False], [False, True]]
    food.units_left[0, 0] = 0
    assert food.touching(pos, 10, worlds)[0, :2].tolist() == [[False, False], [False, True]]


def _gallery(*overrides: str) -> object:
    return load_scenario(GALLERY, list(overrides))


def test_finite_sources_give_the_same_worlds_on_both_executors_and_in_any_batch() -> None:
    sc = load_scenario(GALLERY, ["swarm.robots=6", "world.food.0.distance=0.25", "world.food.0.units=1"])
    batched = run_seeds(sc.model, sc.trees, [0, 1], executor="batched", steps=60)
    oracle = run_seeds(sc.model, sc.trees, [0, 1], executor="py_trees", steps=60)
    alone = run_seeds(sc.model, sc.trees, [1], executor="batched", steps=60)
    assert [r.state_digest for r in batched] == [r.state_digest for r in oracle]
    assert [r.food for r in batched] == [r.food for r in oracle]
    assert batched[1].state_digest == alone[0].state_digest and batched[1].food == alone[0].food
    assert any(f["units_left"] == 0 for r in batched for f in r.food)  # the source did run out


def test_the_gallery_empties_both_sources_in_most_worlds_and_every_unit_taken_comes_home() -> None:
    sc = load_scenario(GALLERY)
    results = run_seeds(sc.model, sc.trees, range(10), steps=400)
    emptied = [r for r in results if all(f["units_left"] == 0 for f in r.food)]
    assert len(emptied) >= 7
    for r in results:
        assert r.returned == sum(f["returned"] for f in r.food)
        if r.stopped_by == "food_gone":
            assert [f["returned"] for f in r.food] == [3, 3]  # every unit taken came home
        else:
            assert r.stopped_by == "steps" and r.steps_run == 400
    assert sum(r.stopped_by == "food_gone" for r in results) >= 7
    assert all(r.steps_run < 400 for r in emptied if r.stopped_by == "food_gone")


def test_stop_rules_name_what_stopped_each_world() -> None:
    sc = load_scenario(GALLERY, ["stop.food_gone=null", "stop.returned=1", "swarm.robots=10"])
    results = run_seeds(sc.model, sc.trees, [0, 1], steps=300)
    for r in results:
        assert r.stopped_by == "returned" and r.returned >= 1
        assert r.steps_run < 300
    quiet = load_scenario(RANDOM_WALK, ["stop.quiet_for=7", "swarm.robots=5"])
    (r,) = run_seeds(quiet.model, quiet.trees, [0], steps=50)
    assert r.stopped_by == "quiet_for" and r.steps_run == 7  # a random walk never changes role or phase
    (capped,) = run_seeds(quiet.model, quiet.trees, [0], steps=5)
    assert capped.stopped_by == "steps" and capped.steps_run == 5


def test_one_endless_source_reports_itself_as_source_zero() -> None:
    sc = load_scenario(RANDOM_WALK, ["swarm.robots=6", "world.food.distance=0.3"])
    (r,) = run_seeds(sc.model, sc.trees, [2], steps=60)
    assert r.food == [{"source": 0, "found": r.time_found, "returned": r.returned, "units_left": None}]


def test_the_series_counts_units_home_per_source() -> None:
    sc = load_scenario(GALLERY, ["swarm.robots=10"])
    recorder = SeriesRecorder(every=50)
    sim = Simulation(sc.model, sc.trees, [0, 1], steps=250)
    recorder.attach(sim)
    results = sim.run()
    rows = recorder.rows()
    cols = recorder.columns
    k, k0, k1 = cols.index("delivered"), cols.index("delivered.0"), cols.index("delivered.1")
    assert np.array_equal(rows[:, k], rows[:, k0] + rows[:, k1])
    last = {int(row[0]): row for row in rows}
    for r in results:
        assert [int(last[r.seed][k0]), int(last[r.seed][k1])] == [f["returned"] for f in r.food]


def _problem(text: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text, filename="t.yaml", base_dir=ROOT / "scenarios")
    return info.value


HEAD = "name: t\nextends: include/paper.yaml\nphases: {initial: g, g: {tree: gradient}}\n"


def test_bad_sources_and_rules_that_can_never_stop_a_run_are_refused_at_their_key() -> None:
    outside = str(_problem(HEAD + "world:\n  food:\n    - {units: 3}\n    - {at: [4.95, 0.0]}\n"))
    assert "t.yaml:7:" in outside and "world.food[1].at" in outside and "outside the arena" in outside
    endless = str(_problem(HEAD + "stop: {food_gone: true}\n"))
    assert "t.yaml:4:" in endless and "stop.food_gone" in endless and "no food source is finite" in endless
    too_many = str(_problem(HEAD + "stop: {returned: 7}\nworld: {food: [{units: 3}, {units: 3, distance: 1.0}]}\n"))
    assert "stop.returned" in too_many and "hold 6" in too_many
    # with an endless source any number can come home
    load_scenario_text(HEAD + "stop: {returned: 7}\nworld: {food: [{units: 3}, {distance: 1.0}]}\n",
                       base_dir=ROOT / "scenarios")


def test_a_source_that_appears_after_the_cap_is_a_warning() -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load_scenario_text(HEAD + "steps: 100\nworld: {food: [{units: 3}, {appears: 200}]}\n",
                           base_dir=ROOT / "scenarios")
    notes = [str(w.message) for w in caught if issubclass(w.category, ScenarioWarning)]
    assert any("world.food[1].appears" in n and "never appears" in n for n in notes)
