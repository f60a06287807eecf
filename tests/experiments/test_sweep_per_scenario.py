"""``per_scenario`` inside a grid: keys set for one scenario's cells of that grid only (its own step
cap, its own size-dependent keys), with errors at their key paths."""

from __future__ import annotations

from pathlib import Path

import pytest

from swarmbt.errors import ScenarioError
from swarmbt.experiments.executors import InProcessExecutor
from swarmbt.experiments.runner import run_sweep
from swarmbt.experiments.store import ResultsStore
from swarmbt.experiments.sweepfile import load_sweep

from .test_sweepfile import _write

SWEEP = """name: split
scenarios: [random_walk.yaml, slower.yaml]
seeds: 2
grids:
  - swarm.robots: [6]
    world.food.distance: [0.5, 1.0]
    per_scenario:
      random_walk.yaml: {steps: 40}
      slower.yaml: {steps: 60, swarm.max_speed: 0.04}
  - swarm.robots: [8]
    world.food.distance: [1.0]
    steps: [30]
"""
SLOWER = "extends: random_walk.yaml\nname: slower\n"


def sweep_file(tmp_path: Path, text: str = SWEEP) -> Path:
    path = _write(tmp_path, text)
    (tmp_path / "slower.yaml").write_text(SLOWER)
    return path


def test_each_scenario_gets_its_own_keys_in_that_grid_only(tmp_path: Path) -> None:
    sweep = load_sweep(sweep_file(tmp_path))
    first = [c for c in sweep.cells if c.grid["swarm.robots"] == 6]
    assert [(c.scenario, c.grid["world.food.distance"], c.loaded.model.steps) for c in first] == [
        ("random_walk", 0.5, 40), ("random_walk", 1.0, 40), ("slower", 0.5, 60), ("slower", 1.0, 60),
    ]
    assert {c.loaded.model.swarm.max_speed for c in first if c.scenario == "slower"} == {0.04}
    assert {c.loaded.model.swarm.max_speed for c in first if c.scenario == "random_walk"} == {0.05}
    # the per-scenario keys are not grid keys: the report groups by the grid as before
    assert all(set(c.grid) == {"swarm.robots", "world.food.distance"} for c in first)
    assert first[2].settings == {"steps": 60, "swarm.max_speed": 0.04}
    assert first[2].describe().endswith("with steps=60, swarm.max_speed=0.04")
    second = [c for c in sweep.cells if c.grid["swarm.robots"] == 8]
    assert [(c.scenario, c.loaded.model.steps, dict(c.settings)) for c in second] == [
        ("random_walk", 30, {}), ("slower", 30, {}),
    ]
    assert sweep.runs == 6 * 2 and len(sweep.keys()) == 12


def test_the_runs_of_a_split_sweep_stop_at_their_scenarios_caps(tmp_path: Path) -> None:
    sweep = load_sweep(sweep_file(tmp_path), only={"swarm.robots": [6]})
    db = tmp_path / "split.sqlite"
    with ResultsStore.open(db, create=True) as store:
        outcome = run_sweep(sweep, store, InProcessExecutor())
        rows = store.rows()
    assert outcome.done == sweep.runs == 8
    assert {(r.scenario, r.steps) for r in rows} == {("random_walk", 40), ("slower", 60)}
    assert {(r.scenario_hash, r.seed) for r in rows} == sweep.keys()


def test_the_per_scenario_keys_change_the_cells_hash(tmp_path: Path) -> None:
    split = load_sweep(sweep_file(tmp_path))
    plain = load_sweep(sweep_file(tmp_path, SWEEP.replace("steps: 60, swarm.max_speed: 0.04", "steps: 40")))
    hashes = {(c.scenario, c.grid["world.food.distance"], c.grid["swarm.robots"]): c.content_hash for c in plain.cells}
    for cell in split.cells:
        same = hashes[(cell.scenario, cell.grid["world.food.distance"], cell.grid["swarm.robots"])] == cell.content_hash
        assert same == (cell.scenario == "random_walk" or cell.grid["swarm.robots"] == 8)


@pytest.mark.parametrize(
    ("change", "path", "line", "message"),
    [
        (("slower.yaml: {", "nope.yaml: {"), ("grids", 0, "per_scenario", "nope.yaml"), 9,
         "'nope.yaml' is not one of the sweep's scenarios"),
        (("steps: 60,", "world.food.distance: 2.0,"), ("grids", 0, "per_scenario", "slower.yaml",
                                                        "world.food.distance"), 9, "is varied by this grid"),
        (("steps: 60,", "extends: x.yaml,"), ("grids", 0, "per_scenario", "slower.yaml", "extends"), 9,
         "cannot be set per scenario"),
        (("steps: 60,", "steps: -5,"), ("steps",), 9, "must be at least 1"),
        (("swarm.max_speed: 0.04", "swarm.max_sped: 0.04"), ("swarm", "max_sped"), 9,
         "unknown key 'max_sped'"),
        (("    per_scenario:\n      random_walk.yaml: {steps: 40}\n      slower.yaml: {steps: 60, "
          "swarm.max_speed: 0.04}\n", "    per_scenario: [1]\n"), ("grids", 0, "per_scenario"), 7,
         "maps scenario files"),
        (("swarm.robots: [6]", "swarm.robots: {a: {b: 1}}"), ("grids", 0, "swarm.robots"), 5,
         "must list the values it takes"),
    ],
)
def test_bad_per_scenario_keys_are_errors_at_their_key_paths(
    tmp_path: Path, change: tuple[str, str], path: tuple[object, ...], line: int, message: str
) -> None:
    old, new = change
    assert old in SWEEP
    with pytest.raises(ScenarioError, match=message) as err:
        load_sweep(sweep_file(tmp_path, SWEEP.replace(old, new)))
    assert tuple(err.value.path) == path
    assert err.value.location.line == line


def test_the_sweeps_own_steps_and_per_scenario_steps_are_not_both_given(tmp_path: Path) -> None:
    text = SWEEP.replace("seeds: 2\n", "seeds: 2\nsteps: 100\n").replace("    steps: [30]\n", "")
    with pytest.raises(ScenarioError, match="not both") as err:
        load_sweep(sweep_file(tmp_path, text))
    assert tuple(err.value.path) == ("grids", 0, "per_scenario", "random_walk.yaml", "steps")
