"""Sweep files load into checked cells, and bad ones are rejected with file, line and column."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from swarmbt.errors import ScenarioError
from swarmbt.experiments.reproduce import HOFF2010, experiment_sweep, sweep_path
from swarmbt.experiments.sweepfile import load_sweep
from swarmbt.experiments.work import make_task, plan_units, run_unit, split_even
from swarmbt.scenario.loader import load_scenario
from tests.shipped import sweep_files

from .conftest import REPO, TINY, invoke


def test_tiny_sweep_expands_to_cells_with_the_grid_applied() -> None:
    sweep = load_sweep(TINY)
    assert sweep.name == "tiny"
    assert sweep.seeds == (0, 1, 2, 3, 4, 5)
    assert [c.grid for c in sweep.cells] == [
        {"swarm.robots": 6, "world.food.distance": 0.5},
        {"swarm.robots": 6, "world.food.distance": 1.0},
    ]
    assert [c.food_distance for c in sweep.cells] == [0.5, 1.0]
    assert all(c.loaded.model.swarm.robots == 6 and c.steps == 200 for c in sweep.cells)
    assert sweep.runs == 12
    # the cell is exactly the scenario loaded with the same values as --set overrides
    same = load_scenario(
        REPO / "scenarios" / "random_walk.yaml",
        ["swarm.robots=6", "world.food.distance=0.5", "steps=200"],
    )
    assert sweep.cells[0].content_hash == same.content_hash
    assert sweep.cells[0].content_hash != sweep.cells[1].content_hash


def _write(tmp_path: Path, text: str, name: str = "sweep.yaml") -> Path:
    shutil.copy(REPO / "scenarios" / "random_walk.yaml", tmp_path / "random_walk.yaml")
    (tmp_path / "include").mkdir(exist_ok=True)
    shutil.copy(REPO / "scenarios" / "include" / "paper.yaml", tmp_path / "include" / "paper.yaml")
    path = tmp_path / name
    path.write_text(text)
    return path


def test_seed_range_and_step_cap_change_what_runs(tmp_path: Path) -> None:
    a = load_sweep(_write(tmp_path, "name: a\nscenarios: [random_walk.yaml]\nseeds: {start: 7, count: 3}\n"))
    assert a.seeds == (7, 8, 9)
    assert a.cells[0].steps == load_scenario(tmp_path / "random_walk.yaml").model.steps
    b_file = _write(tmp_path, "name: b\nscenarios: [random_walk.yaml]\nseeds: 2\nsteps: 50\n", "b.yaml")
    b = load_sweep(b_file)
    assert b.cells[0].steps == 50
    # the step cap is part of what ran, so it is part of the key
    assert a.cells[0].content_hash != b.cells[0].content_hash
    assert load_sweep(tmp_path / "b.yaml", seed_count=5).seeds == (0, 1, 2, 3, 4)


HEAD = "name: x\nscenarios: [random_walk.yaml]\n"

BAD = [
    (HEAD + "seeds: 3\ngrdi: {}\n", ":4:1:", "did you mean 'grid'"),
    (HEAD + "seeds: '3'\n", ":3:8:", "expected a whole number"),
    ("name: x\nscenarios: [randm_walk.yaml]\nseeds: 3\n", ":2:13:", "did you mean 'random_walk.yaml'"),
    (HEAD + "seeds: {start: 1, cont: 2}\n", ":3:19:", "did you mean 'count'"),
    (
        HEAD + "seeds: 3\ngrid:\n  world.food.distance: [1.0, 9.0]\n",
        ":5:30:",
        "outside the arena",
    ),
    (
        HEAD + "seeds: 3\ngrid:\n  world.food.distnce: [1.0]\n",
        ":5:24:",
        "did you mean 'distance'",
    ),
    (
        HEAD + "seeds: 3\ngrid:\n  wrld.food.distance: [1.0]\n",
        ":5:3:",
        "did you mean 'world'",
    ),
    (
        HEAD + "seeds: 3\ngrid:\n  world.food.distance: [1.0, 1]\n",
        ":5:30:",
        "listed twice",
    ),
    ("name: x\nscenarios: [random_walk.yaml, random_walk.yaml]\nseeds: 3\n", ":2:31:", "listed twice"),
    ("name: x y\nscenarios: [random_walk.yaml]\nseeds: 3\n", ":1:7:", "not a valid name"),
    (HEAD + "seeds: 3\nsteps: 10\ngrid: {steps: [5]}\n", ":5:8:", "not both"),
]


@pytest.mark.parametrize(("text", "where", "message"), BAD, ids=[m for _, _, m in BAD])
def test_bad_sweep_file_exits_2_naming_file_line_and_column(
    tmp_path: Path, text: str, where: str, message: str
) -> None:
    path = _write(tmp_path, text)
    result = invoke("sweep", str(path), "--db", str(tmp_path / "r.sqlite"), "--workers", "1")
    assert result.exit_code == 2, result.stderr
    assert f"{path}{where}" in result.stderr
    assert message in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "r.sqlite").exists()  # nothing runs, nothing is created


def test_error_inside_a_base_scenario_names_the_grid_point(tmp_path: Path) -> None:
    path = _write(tmp_path, HEAD + "seeds: 3\ngrid:\n  swarm.pullers: [2, 50]\n")
    with pytest.raises(ScenarioError) as info:
        load_sweep(path)
    assert "grid point swarm.pullers=50" in str(info.value)


def test_units_are_even_chunks_ordered_chunk_first_and_skip_done_runs() -> None:
    assert split_even(list(range(10)), 4) == [(0, 1, 2, 3), (4, 5, 6), (7, 8, 9)]
    assert split_even(list(range(4)), 50) == [(0, 1, 2, 3)]
    assert split_even([], 3) == []
    sweep = load_sweep(TINY)
    units = plan_units(sweep, chunk=4)
    first, second = (0, 1, 2), (3, 4, 5)
    assert [(u.cell, u.seeds) for u in units] == [(0, first), (1, first), (0, second), (1, second)]
    h0, h1 = (c.content_hash for c in sweep.cells)
    done = {(h0, 0), (h0, 1), (h1, 5)}
    left = plan_units(sweep, done, chunk=50)
    assert [(u.cell, u.seeds) for u in left] == [(0, (2, 3, 4, 5)), (1, (0, 1, 2, 3, 4))]


def test_a_worker_refuses_a_task_whose_scenario_it_builds_differently() -> None:
    sweep = load_sweep(TINY)
    task = make_task(sweep, plan_units(sweep, chunk=1)[0])
    assert [r.seed for r in run_unit(task).results] == [0]
    forged = type(task)(key=task.key, document=task.document, content_hash="0" * 64, seeds=task.seeds)
    with pytest.raises(Exception, match="different swarmbt"):
        run_unit(forged)


@pytest.mark.slow
def test_the_shipped_hoff2010_sweep_is_found_as_an_installed_resource() -> None:
    path = sweep_path(HOFF2010)
    assert path.name == "hoff2010-sweep.yaml"
    sweep = experiment_sweep(HOFF2010, runs=3)
    assert sweep.scenarios == ("gradient", "sweeper", "adaptive")
    distances = sorted({c.food_distance for c in sweep.cells})
    assert distances == [1.0 + 0.25 * i for i in range(16)]
    assert len(sweep.cells) == 48 and sweep.seeds == (0, 1, 2)
    assert experiment_sweep(HOFF2010).seeds == tuple(range(100))


def test_reproduce_unknown_experiment_exits_2_with_a_suggestion() -> None:
    result = invoke("reproduce", "hoff201")
    assert result.exit_code == 2
    assert "did you mean 'hoff2010'" in result.stderr


# the robustness and scaling studies expand to 279 and 195 cells: seconds to build and check them all
HEAVY_SWEEPS = {"robustness-sweep", "scaling-sweep"}
# the ablation's 1008 cells would take minutes: tests/test_switches_ablation.py loads one distance
TOO_HEAVY = {"ablation-sweep"}


@pytest.mark.parametrize(
    "path",
    [pytest.param(p, marks=pytest.mark.slow) if p.stem in HEAVY_SWEEPS else p
     for p in sweep_files() if p.stem not in TOO_HEAVY],
    ids=lambda p: p.stem,
)
def test_every_shipped_sweep_file_loads(path: Path) -> None:
    sweep = load_sweep(path, seed_count=1)
    assert sweep.cells and sweep.runs == len(sweep.cells)
