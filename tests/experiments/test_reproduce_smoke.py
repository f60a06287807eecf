"""``reproduce --distances`` and ``--steps``: a smoke test of the whole pipeline, with checked flags."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from swarmbt.errors import ScenarioError
from swarmbt.experiments import reproduce as repro
from swarmbt.experiments.reproduce import HOFF2010, experiment_sweep
from swarmbt.experiments.store import ResultsStore

from .conftest import TINY, invoke


@pytest.fixture
def tiny(monkeypatch: pytest.MonkeyPatch) -> str:
    """A stand-in experiment running tests/experiments/data/tiny.yaml (food at 0.5 m and 1 m)."""
    stand_in = repro.Experiment(
        name="tiny",
        title="a tiny stand-in",
        sweep_file="unused",
        table={"random_walk": {"near": repro.PaperNumbers(0.5, 50, 10)}},
    )
    monkeypatch.setitem(repro.EXPERIMENTS, "tiny", stand_in)
    monkeypatch.setattr(repro, "sweep_path", lambda exp: TINY)
    return "tiny"


@pytest.mark.slow  # builds the 48 cells of the shipped sweep
def test_distances_and_steps_select_cells_of_the_sweep() -> None:
    full = experiment_sweep(HOFF2010, runs=2)
    part = experiment_sweep(HOFF2010, runs=2, distances=[3, 1.5])
    assert sorted({c.food_distance for c in part.cells}) == [1.5, 3.0]
    assert part.scenarios == full.scenarios and part.runs == 3 * 2 * 2
    # the subset's cells are the full sweep's: their runs count towards it
    assert {c.content_hash for c in part.cells} <= {c.content_hash for c in full.cells}
    capped = experiment_sweep(HOFF2010, runs=2, distances=[1.0], steps=40)
    assert all(c.steps == 40 for c in capped.cells)
    assert not {c.content_hash for c in capped.cells} & {c.content_hash for c in full.cells}
    with pytest.raises(ScenarioError, match=r"1\.1 is not among the values of grid key 'world\.food\.distance'"):
        experiment_sweep(HOFF2010, distances=[1.1])


def test_a_smoke_run_caps_steps_keeps_to_the_distances_and_has_its_own_database(
    tiny: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    result = invoke("reproduce", tiny, "--runs", "2", "--distances", "0.5", "--steps", "30", "--workers", "1",
                    "--json")
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["sweep"]["done"] == 2 and doc["report"]["runs"] == 2
    db = tmp_path / "results" / "tiny-steps30.sqlite"
    assert doc["sweep"]["db"] == str(db)
    with ResultsStore.open(db) as store:
        rows = store.rows()
    assert {(r.food_distance, r.steps) for r in rows} == {(0.5, 30)}
    assert all(r.steps_run <= 30 for r in rows)
    assert not (tmp_path / "results" / "tiny.sqlite").exists()


@pytest.mark.parametrize(
    ("flag", "value", "message"),
    [
        ("--steps", "0", "--steps: must be at least 1, got 0"),
        ("--steps", "10000001", "--steps: must be at most 10000000"),
        ("--runs", "0", "--runs: must be at least 1, got 0"),
        ("--chunk", "0", "--chunk: must be at least 1, got 0"),
        ("--chunk", "257", "--chunk: must be at most 256"),
        ("--workers", "0", "--workers: must be at least 1, got 0"),
        ("--distances", "1,abc", "--distances: expected food distances in metres separated by commas"),
        ("--distances", "1,-2", "--distances: must be positive finite numbers, got -2"),
        ("--distances", "nan", "--distances: must be positive finite numbers, got nan"),
        ("--distances", "0.75", "0.75 is not among the values of grid key 'world.food.distance'"),
    ],
)
def test_a_bad_flag_is_one_error_line_and_exit_2(
    tiny: str, tmp_path: Path, flag: str, value: str, message: str
) -> None:
    db = tmp_path / "never.sqlite"
    result = invoke("reproduce", tiny, "--runs", "1", "--db", str(db), "--workers", "1", flag, value)
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    assert message in lines[0]
    assert not db.exists()


def test_reproduce_prints_the_whole_world_both_ways_and_boundary_intervals(
    tiny: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    args = ("reproduce", tiny, "--runs", "2", "--steps", "30", "--workers", "1")
    doc = json.loads(invoke(*args, "--json").stdout)
    regions = [row["region"] for row in doc["table"] if row["algorithm"] == "random_walk"]
    assert regions == ["near", "whole", "whole_area"]
    # the area weighting reaches the arena's edge, as far as a food centre can lie
    assert doc["report"]["area_edge"] == pytest.approx(
        min(c.loaded.model.world.arena_radius - c.loaded.model.world.food.radius
            for c in repro.load_sweep(TINY).cells)
    )
    assert set(doc["boundary_intervals"]["random_walk"]) == {"estimate", "low", "high", "basis", "calibrated_by"}
    assert set(doc["region_basis"]) == {"r1", "r2", "r3"}
    text = invoke(*args).stdout
    assert "uniform in distance" in text and "uniform over the area" in text
    assert "random_walk: success falls below one half" in text and "95 % interval" in text
