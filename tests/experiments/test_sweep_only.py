"""``sweep --only KEY=V1,V2``: part of a sweep's grid now, as the very runs of the whole sweep."""

from __future__ import annotations

import sqlite3
from pathlib import Path

from .conftest import invoke
from .test_sweepfile import _write

SIZES = """name: sizes
scenarios: [random_walk.yaml]
seeds: 2
steps: 40
grids:
  - swarm.robots: [6]
    world.food.distance: [0.5, 1.0]
  - swarm.robots: [8]
    world.food.distance: [1.5]
"""


def rows(db: Path) -> list[tuple[object, ...]]:
    with sqlite3.connect(db) as conn:
        return conn.execute(
            "SELECT scenario_hash, seed, grid, state_digest FROM runs ORDER BY scenario_hash, seed"
        ).fetchall()


def test_only_runs_the_named_grid_points_and_the_whole_sweep_adds_the_rest(tmp_path: Path) -> None:
    sweep = _write(tmp_path, SIZES)
    part, whole = tmp_path / "part.sqlite", tmp_path / "whole.sqlite"
    first = invoke("sweep", str(sweep), "--db", str(part), "--workers", "1", "--only", "swarm.robots=8")
    assert first.exit_code == 0, first.output
    assert [r[2] for r in rows(part)] == ['{"swarm.robots":8,"world.food.distance":1.5}'] * 2
    assert invoke("sweep", str(sweep), "--db", str(part), "--workers", "1").exit_code == 0
    assert invoke("sweep", str(sweep), "--db", str(whole), "--workers", "1").exit_code == 0
    assert rows(part) == rows(whole)
    assert len(rows(whole)) == 6


def test_only_takes_several_values_and_keys(tmp_path: Path) -> None:
    sweep = _write(tmp_path, SIZES)
    db, two = tmp_path / "one.sqlite", tmp_path / "two.sqlite"
    result = invoke("sweep", str(sweep), "--db", str(db), "--workers", "1",
                    "--only", "swarm.robots=6", "--only", "world.food.distance=1")
    assert result.exit_code == 0, result.output
    assert {r[2] for r in rows(db)} == {'{"swarm.robots":6,"world.food.distance":1.0}'}
    result = invoke("sweep", str(sweep), "--db", str(two), "--workers", "1", "--only", "world.food.distance=1.5, 1")
    assert result.exit_code == 0, result.output
    assert {r[2] for r in rows(two)} == {
        '{"swarm.robots":6,"world.food.distance":1.0}', '{"swarm.robots":8,"world.food.distance":1.5}'
    }


def test_a_bad_only_is_refused_before_anything_runs(tmp_path: Path) -> None:
    sweep = _write(tmp_path, SIZES)
    db = tmp_path / "none.sqlite"
    for flag, message in (
        ("swarm.robot=6", "no grid key 'swarm.robot'"),
        ("swarm.robots=7", "7 is not among the values of grid key 'swarm.robots'"),
        ("swarm.robots", "expected KEY=V1,V2"),
        ("swarm.robots=[6]", "is not one value"),
    ):
        result = invoke("sweep", str(sweep), "--db", str(db), "--only", flag)
        assert result.exit_code == 2, (flag, result.output)
        assert message in result.output, (flag, result.output)
        assert "Traceback" not in result.output
    assert not db.exists()
