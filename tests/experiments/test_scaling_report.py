"""The scaling study in ``swarmbt report``: each algorithm's region boundary per swarm size, the
table, the JSON and the figure, from hand-made runs with known numbers."""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path
from typing import Any

import pytest

from swarmbt.experiments.regions import boundary
from swarmbt.experiments.report import build_report
from swarmbt.experiments.scaling import scaling

from .conftest import invoke
from .rows import database_of, run_row


def size_grid(robots: int) -> dict[str, Any]:
    """What a scaling sweep's grid sets for one swarm size besides the food distance."""
    return {"swarm.robots": robots, "world.arena_radius": robots / 4, "steps": 850 * robots}


def curve(scenario: str, robots: int, found: dict[float, int], runs: int = 4, **extra: Any) -> list[Any]:
    """``runs`` runs at each distance, the first ``found[d]`` of which found the food."""
    out = []
    for d, k in found.items():
        grid = {**size_grid(robots), **extra, "world.food.distance": d}
        digest = hashlib.sha256((scenario + json.dumps(grid, sort_keys=True)).encode()).hexdigest()
        for seed in range(runs):
            out.append(
                run_row(
                    sweep="scaling",
                    scenario=scenario,
                    scenario_file=f"{scenario}.yaml",
                    scenario_hash=digest,
                    grid=grid,
                    food_distance=d,
                    seed=seed,
                    found=seed < k,
                    time_found=100 if seed < k else None,
                )
            )
    return out


GRADIENT_20 = {1.0: 4, 2.0: 1, 3.0: 0}  # falls below one half between 1 and 2 m: at 1 + 0.5/0.75 m
GRADIENT_80 = {2.0: 4, 4.0: 3, 6.0: 0}  # between 4 and 6 m: at 4 + 0.25/0.75 × 2 m
SWEEPER_20 = {1.0: 4, 3.0: 4, 4.0: 0}
SWEEPER_80 = {4.0: 4, 12.0: 4, 16.0: 1}
ADAPTIVE = {1.0: 4, 4.0: 4}  # never below one half: beyond the grid

ROWS = [
    *curve("gradient", 20, GRADIENT_20),
    *curve("gradient", 80, GRADIENT_80),
    *curve("sweeper", 20, SWEEPER_20),
    *curve("sweeper", 80, SWEEPER_80),
    *curve("adaptive", 20, ADAPTIVE),
    *curve("adaptive", 80, ADAPTIVE),
    # one size only: no line to draw
    *curve("random_walk", 20, ADAPTIVE),
]


def test_each_algorithm_gets_a_boundary_per_swarm_size() -> None:
    points = scaling(ROWS)
    assert [(p.scenario, p.robots) for p in points] == [
        ("gradient", 20), ("gradient", 80), ("sweeper", 20), ("sweeper", 80), ("adaptive", 20), ("adaptive", 80),
    ]
    by = {(p.scenario, p.robots): p for p in points}
    g20 = by[("gradient", 20)]
    assert g20.distances == (1.0, 2.0, 3.0) and g20.runs == (4, 4, 4) and g20.found == (4, 1, 0)
    assert g20.boundary.estimate == pytest.approx(1.0 + 0.5 / 0.75)
    assert by[("gradient", 80)].boundary.estimate == pytest.approx(4.0 + 0.25 / 0.75 * 2.0)
    assert by[("sweeper", 20)].boundary.estimate == pytest.approx(3.5)
    assert by[("sweeper", 80)].boundary.estimate == pytest.approx(12.0 + 0.5 / 0.75 * 4.0)
    assert by[("adaptive", 80)].boundary.estimate == math.inf
    # the interval is the regions module's bootstrap of the same curve
    for (scenario, robots), found in {("gradient", 20): GRADIENT_20, ("sweeper", 80): SWEEPER_80}.items():
        p = by[(scenario, robots)]
        plain = boundary(list(found), list(found.values()), [4] * len(found))
        assert (p.boundary.estimate, p.boundary.low, p.boundary.high) == (plain.estimate, plain.low, plain.high)
        assert p.boundary.low <= p.boundary.estimate <= p.boundary.high


def test_a_size_whose_runs_differ_in_another_grid_key_is_no_point() -> None:
    faulted = [
        *curve("gradient", 20, GRADIENT_20, faults=[]),
        *curve("gradient", 20, GRADIENT_20, faults=[{"mode": "motor", "fraction": 0.1, "at": 200}]),
        *curve("gradient", 80, GRADIENT_80, faults=[]),
    ]
    assert scaling(faulted) == ()  # 20 robots is two curves, leaving one size
    assert [p.robots for p in scaling([*faulted, *curve("gradient", 160, GRADIENT_80, faults=[])])] == [80, 160]


def test_runs_that_do_not_vary_the_swarm_size_have_no_scaling() -> None:
    plain = [run_row(seed=s, grid={"world.food.distance": 1.0}) for s in range(3)]
    assert scaling(plain) == ()
    assert build_report(plain).to_json()["scaling"] == []
    assert scaling(curve("gradient", 20, GRADIENT_20)) == ()


def test_report_prints_the_table_and_the_json(tmp_path: Path) -> None:
    db = database_of(tmp_path / "s.sqlite", ROWS)
    doc = json.loads(invoke("report", str(db), "--json").stdout)
    entries = {(e["scenario"], e["robots"]): e for e in doc["scaling"]}
    assert len(doc["scaling"]) == 6 and set(doc["scaling"][0]) == {
        "scenario", "robots", "boundary", "low", "high", "basis", "distances",
    }
    g20 = entries[("gradient", 20)]
    assert g20["boundary"] == pytest.approx(1.0 + 0.5 / 0.75, abs=1e-4)
    assert g20["low"] <= g20["boundary"] <= g20["high"]
    assert g20["distances"] == [1.0, 2.0, 3.0]
    assert entries[("adaptive", 20)]["boundary"] == "beyond"
    text = invoke("report", str(db)).stdout
    title = "scaling: region boundary against swarm size"
    assert title in text
    table = text.split(title, 1)[1]
    line = next(ln for ln in table.splitlines() if "1.67 m" in ln)
    assert "gradient" in line and " 20 " in line and "3: 1–3 m" in line
    assert "beyond the grid" in table and "random_walk" not in table


def test_report_draws_the_region_boundaries(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    from matplotlib.image import imread

    from swarmbt.experiments.figures import _matplotlib
    from swarmbt.experiments.scaling_figures import write_scaling_figure

    Figure, Canvas = _matplotlib()
    written = write_scaling_figure(scaling(ROWS), tmp_path, Figure, Canvas)
    assert written == [tmp_path / "region_boundaries.png"]
    image = imread(written[0])
    assert image.shape[0] > 300 and image.shape[1] > 400
    assert write_scaling_figure((), tmp_path / "none", Figure, Canvas) == []


@pytest.mark.slow
def test_report_plots_write_the_figure_only_for_a_study_of_sizes(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    db = database_of(tmp_path / "s.sqlite", ROWS)
    doc = json.loads(invoke("report", str(db), "--json", "--plots", str(tmp_path / "plots")).stdout)
    assert str(tmp_path / "plots" / "region_boundaries.png") in doc["plots"]
    plain = database_of(tmp_path / "p.sqlite", curve("gradient", 20, GRADIENT_20))
    doc = json.loads(invoke("report", str(plain), "--json", "--plots", str(tmp_path / "plain")).stdout)
    assert {Path(p).name for p in doc["plots"]} == {"success_rate.png", "time_found.png", "return_rate.png"}
