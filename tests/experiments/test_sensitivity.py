"""The sensitivity study (docs/sensitivity.md): boundary labels, success at a cap read off longer
runs, the shipped sweep files, and the figures."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

import swarmbt
from swarmbt.experiments.calibrated import CALIBRATED, basis_of
from swarmbt.experiments.report import build_report
from swarmbt.experiments.reproduce import region_basis
from swarmbt.experiments.sensitivity import ARENA_KEY, CONSTANTS, constant_factors, success_by_cap
from swarmbt.experiments.sensitivity_figures import (
    CAP_FIGURE,
    CONSTANT_FIGURE,
    RANGE_FIGURE,
    write_sensitivity_figures,
)
from swarmbt.experiments.sweepfile import load_sweep
from swarmbt.scenario.library import describe_tree
from swarmbt.scenario.loader import load_document
from tests.experiments.rows import run_row
from tests.shipped import ROOT, SCENARIOS

RANGE_KEY = "swarm.comm_range"
SPRING_KEY = "phases.sweeper.tree.with.spring_a"


def _curve(scenario: str, file: str, grid: dict[str, object], found: list[int]) -> list:
    """Four runs at each of 1, 2 and 3 m, ``found[i]`` of them finding the food."""
    rows = []
    for i, (d, k) in enumerate(zip((1.0, 2.0, 3.0), found, strict=True)):
        for seed in range(4):
            rows.append(run_row(scenario=scenario, scenario_file=file, grid={**grid, "world.food.distance": d},
                                food_distance=d, seed=seed, scenario_hash=f"{scenario}{i}{grid}".ljust(64, "h"),
                                found=seed < k, time_found=100 if seed < k else None))
    return rows


def test_the_gradient_boundary_is_calibrated_only_at_the_chosen_range() -> None:
    rows = [*_curve("gradient", "scenarios/gradient.yaml", {RANGE_KEY: 1.5}, [4, 2, 0]),
            *_curve("gradient", "scenarios/gradient.yaml", {RANGE_KEY: 1.0}, [4, 1, 0])]
    report = build_report(rows)
    by_range = {s.grid[RANGE_KEY]: s.boundary for s in report.series}
    assert by_range[1.5] is not None and by_range[1.0] is not None
    assert (by_range[1.5].basis, by_range[1.5].calibrated_by) == ("calibrated", (RANGE_KEY,))
    assert (by_range[1.0].basis, by_range[1.0].calibrated_by) == ("measured", ())
    doc = report.to_json()["algorithms"]
    assert doc["gradient [swarm.comm_range=1.0]"]["boundary"]["basis"] == "measured"
    assert doc["gradient [swarm.comm_range=1.5]"]["boundary"]["calibrated_by"] == [RANGE_KEY]


def test_the_range_is_calibrated_for_the_gradient_and_the_springs_for_the_sweeper_only() -> None:
    # no grid: the runs used the shipped defaults, which are the chosen values
    assert basis_of(_curve("gradient", "gradient.yaml", {}, [4, 2, 0])) == ("calibrated", (RANGE_KEY,))
    assert basis_of(_curve("sweeper", "sweeper.yaml", {}, [4, 4, 0])) == ("calibrated", (SPRING_KEY,))
    assert basis_of(_curve("sweeper-a-x2", "sweeper.yaml", {SPRING_KEY: 7.5}, [4, 4, 0]))[0] == "measured"
    assert basis_of(_curve("adaptive", "adaptive.yaml", {}, [4, 4, 4]))[0] == "measured"
    assert basis_of(_curve("random_walk", "random_walk.yaml", {}, [4, 4, 4]))[0] == "measured"


def test_a_scenario_file_that_sets_the_key_itself_is_read(tmp_path: Path) -> None:
    own = tmp_path / "gradient.yaml"
    own.write_text("extends: " + str(SCENARIOS / "gradient.yaml") + "\nswarm: {comm_range: 1.0}\n", encoding="utf-8")
    assert basis_of(_curve("gradient", str(own), {}, [4, 2, 0]))[0] == "measured"


def test_the_reproduced_regions_take_the_basis_of_their_algorithm() -> None:
    report = build_report([*_curve("gradient", "gradient.yaml", {}, [4, 2, 0]),
                           *_curve("sweeper", "sweeper.yaml", {SPRING_KEY: 1.875}, [4, 4, 0])])
    assert region_basis(report.get("gradient"), report.get("sweeper")) == {
        "r1": "calibrated", "r2": "calibrated", "r3": "measured"}


def test_the_listed_values_are_the_shipped_defaults() -> None:
    paper, _ = load_document(SCENARIOS / "include" / "paper.yaml")
    sweep_params = describe_tree("sweep")["params"]
    shipped = {RANGE_KEY: paper["swarm"]["comm_range"], SPRING_KEY: sweep_params["spring_a"]["default"]}
    assert {e.key: e.value for e in CALIBRATED} == shipped
    for e in CALIBRATED:
        assert (ROOT / e.doc.split("#")[0]).is_file()
    # the calibration pages tag the same rows as chosen for an outcome
    rows = {"calibration.md": "| `swarm.comm_range` |", "calibration-sweeper.md": "| `a` |"}
    for page, start in rows.items():
        lines = (ROOT / "docs" / page).read_text(encoding="utf-8").splitlines()
        assert any(line.startswith(start) and "[outcome: " in line and "boundary" in line for line in lines)


def test_success_at_a_cap_is_read_off_a_longer_run() -> None:
    """Nothing a robot does depends on the cap: a world run to a larger cap finds the food at the
    same step whenever it found it within the smaller one (docs/sensitivity.md)."""
    cap = 150
    short = swarmbt.run("random_walk", runs=6, seed=0, steps=cap, set={"world.food.distance": 1.5})
    long = swarmbt.run("random_walk", runs=6, seed=0, steps=4 * cap, set={"world.food.distance": 1.5})
    pairs = [(a.time_found, b.time_found) for a, b in zip(short.runs, long.runs, strict=True)]
    assert any(b is not None and b <= cap for _, b in pairs)  # the case proves something: finds within
    assert any(b is not None and b > cap for _, b in pairs)  # the cap, and finds only after it
    for a, b in pairs:
        assert a == (b if b is not None and b <= cap else None)


def test_the_cap_arena_sweep_loads_every_arena_with_its_food_inside() -> None:
    sweep = load_sweep(SCENARIOS / "sensitivity" / "cap-arena.yaml")
    assert len(sweep.seeds) == 20 and sweep.runs == 2 * 4 * 2 * 20
    assert {c.steps for c in sweep.cells} == {30000}


def test_each_sweeper_variant_records_its_constant_in_the_grid() -> None:
    """A per_scenario setting is not stored with the runs; the grid key of one value is, and the
    boundary labels and the figure read it there."""
    spec = yaml.safe_load((SCENARIOS / "sensitivity" / "sweeper-constants.yaml").read_text(encoding="utf-8"))
    variants = [g for g in spec["grids"] if "per_scenario" in g]
    assert spec["seeds"] == 20 and len(variants) == 9
    for g in variants:
        (settings,) = g["per_scenario"].values()
        constant = settings["name"].split("-")[1]
        assert all(k in g for k in CONSTANTS[constant][0]) and set(settings) == {"name"}


def _runs(scenario: str, grid: dict[str, object], distance: float, times: list[int | None], steps: int = 30000,
          file: str = "sweeper.yaml") -> list:
    tag = json.dumps(grid, sort_keys=True) + scenario + str(distance)
    return [run_row(scenario=scenario, scenario_file=file, grid={**grid, "world.food.distance": distance},
                    food_distance=distance, seed=s, steps=steps, found=t is not None, time_found=t,
                    scenario_hash=(tag + "h" * 64)[:64] if len(tag) < 64 else tag[:64])
            for s, t in enumerate(times)]


def test_success_at_each_cap_counts_the_finds_by_then() -> None:
    rows = [*_runs("random_walk", {ARENA_KEY: 5.0}, 3.75, [1500, 2500, 9000, None], file="random_walk.yaml"),
            *_runs("random_walk", {ARENA_KEY: 15.0}, 3.75, [None, None, 29000, 2100], file="random_walk.yaml")]
    curves = {c.arena: c for c in success_by_cap(rows, caps=(2000, 10000, 30000, 40000))}
    assert curves[5.0].caps == (2000, 10000, 30000)  # no cap beyond the runs' own
    assert curves[5.0].found == (1, 3, 3) and curves[15.0].found == (0, 1, 2)
    assert curves[15.0].rate(30000) == 0.5


def test_the_constants_line_up_by_factor_with_the_shipped_sweeper_at_one() -> None:
    shipped = [r for d, k in ((2.0, 4), (3.0, 2), (4.0, 0))
               for r in _runs("sweeper", {}, d, [100] * k + [None] * (4 - k))]
    stiff = [r for d, k in ((2.0, 1), (3.0, 0), (4.0, 0))
             for r in _runs("sweeper-a-x2", {SPRING_KEY: 7.5}, d, [100] * k + [None] * (4 - k))]
    slow = [r for d in (2.0, 3.0, 4.0) for r in _runs(
        "sweeper-T-x2", {"phases.sweeper.tree.with.clock_period_base": 2000.0,
                         "phases.sweeper.tree.with.clock_period_per_hop": 2000.0}, d, [100] * 4)]
    lines = constant_factors([*shipped, *stiff, *slow])
    assert set(lines) == {"a", "T"}
    assert [(p.scenario, p.value) for p in lines["a"]] == [("sweeper", 1.0), ("sweeper-a-x2", 2.0)]
    assert lines["a"][0].boundary.basis == "calibrated" and lines["a"][1].boundary.basis == "measured"
    assert lines["a"][1].boundary.estimate == float("-inf") and lines["T"][1].boundary.estimate == float("inf")


def test_the_figures_are_written_for_the_runs_that_hold_them(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    rows = [*_runs("random_walk", {ARENA_KEY: 5.0}, 3.75, [1500, None], file="random_walk.yaml"),
            *_runs("random_walk", {ARENA_KEY: 10.0}, 3.75, [2500, 9000], file="random_walk.yaml"),
            *[r for c in (1.0, 1.5) for d in (1.0, 2.0) for r in _runs(
                "gradient", {RANGE_KEY: c}, d, [50, None] if d > 1 else [50, 60], file="gradient.yaml")],
            *[r for d in (2.0, 3.0) for r in _runs("sweeper", {}, d, [100, None])],
            *[r for d in (2.0, 3.0) for r in _runs("sweeper-c-x4", {"phases.sweeper.tree.with.clock_c": 0.5}, d,
                                                   [100, 100])]]
    written = write_sensitivity_figures(rows, tmp_path / "img", dpi=40)
    assert sorted(p.name for p in written) == sorted([CAP_FIGURE, RANGE_FIGURE, CONSTANT_FIGURE])
    assert all(p.stat().st_size > 500 for p in written)
    assert write_sensitivity_figures([], tmp_path / "none") == []


@pytest.mark.slow
@pytest.mark.parametrize("name", ["cap-arena", "range", "sweeper-constants"])
def test_every_sensitivity_sweep_loads_and_expands_to_its_documented_size(name: str) -> None:
    """docs/sensitivity.md gives the sweeps as 320, 1600 and 1200 runs."""
    sweep = load_sweep(SCENARIOS / "sensitivity" / f"{name}.yaml")
    assert sweep.runs == {"cap-arena": 320, "range": 1600, "sweeper-constants": 1200}[name]
