"""Region boundaries with bootstrap intervals, and area-weighted "whole world" numbers."""

from __future__ import annotations

import math

import pytest

from swarmbt.experiments.regions import area_weights, boundary, crossing
from swarmbt.experiments.report import Stats, build_report

from .rows import run_row


def test_crossing_interpolates_between_the_grid_points_around_one_half() -> None:
    # 0.8 at 1.0 m, 0.2 at 2.0 m: one half is crossed halfway
    assert crossing([1.0, 2.0, 3.0], [0.8, 0.2, 0.0]) == pytest.approx(1.5)
    # 0.6 -> 0.4 between 2 and 3 m, after a plateau at one half
    assert crossing([1.0, 2.0, 3.0], [0.5, 0.6, 0.4]) == pytest.approx(2.5)
    # exactly one half still "works"; the first point below it ends the region
    assert crossing([1.0, 2.0], [0.5, 0.0]) == pytest.approx(1.0)


def test_crossing_outside_the_grid_is_infinite() -> None:
    assert crossing([1.0, 2.0], [0.2, 0.0]) == -math.inf
    assert crossing([1.0, 2.0], [1.0, 0.9]) == math.inf


def test_boundary_interval_contains_the_estimate_and_narrows_with_more_runs() -> None:
    d = [1.0, 1.5, 2.0, 2.5, 3.0]
    rates = [1.0, 0.8, 0.5, 0.2, 0.0]
    few = boundary(d, [round(p * 20) for p in rates], [20] * 5)
    many = boundary(d, [round(p * 400) for p in rates], [400] * 5)
    for b in (few, many):
        assert b.low <= b.estimate <= b.high
    assert few.estimate == pytest.approx(2.0 + 0.0)  # 0.5 at 2.0 still works, 0.2 at 2.5 does not
    assert many.high - many.low < few.high - few.low


def test_boundary_is_the_same_on_every_call_and_certain_for_certain_curves() -> None:
    d = [1.0, 2.0, 3.0]
    a = boundary(d, [18, 9, 1], [20, 20, 20])
    assert a == boundary(d, [18, 9, 1], [20, 20, 20])
    sure = boundary(d, [20, 20, 0], [20, 20, 20])
    assert sure.estimate == sure.low == sure.high == pytest.approx(2.5)


def test_boundary_json_names_the_open_ends() -> None:
    never = boundary([1.0, 2.0], [20, 20], [20, 20])
    assert never.to_json() == {"estimate": "beyond", "low": "beyond", "high": "beyond", "basis": "measured",
                               "calibrated_by": []}
    none = boundary([1.0, 2.0], [0, 0], [20, 20])
    assert none.to_json()["estimate"] == "before"


def test_boundary_refuses_bad_grids() -> None:
    with pytest.raises(ValueError):
        boundary([2.0, 1.0], [1, 1], [2, 2])
    with pytest.raises(ValueError):
        boundary([1.0, 2.0], [1, 1], [2, 0])


def test_area_weights_are_ring_areas_out_to_the_edge() -> None:
    w = area_weights([1.0, 2.0, 3.0], 4.0)
    # rings [1, 1.5], [1.5, 2.5], [2.5, 4]: areas 1.25, 4, 9.75 (times pi) of 15
    assert w == pytest.approx([1.25 / 15, 4 / 15, 9.75 / 15])
    assert sum(w) == pytest.approx(1.0)
    # an edge inside the grid stops at the last point
    assert area_weights([1.0, 2.0], 1.5) == pytest.approx([1.25 / 3, 1.75 / 3])


def _rows(distance: float, found: int, runs: int, time: int) -> list:
    return [
        run_row(food_distance=distance, grid={"world.food.distance": distance}, seed=s,
                found=s < found, time_found=time if s < found else None)
        for s in range(runs)
    ]


def test_area_uniform_whole_world_weighs_far_placements_more() -> None:
    rows = _rows(1.0, 10, 10, 100) + _rows(3.0, 0, 10, 0)
    report = build_report(rows, edge=4.0)
    series = report.series[0]
    assert series.whole.success_rate == pytest.approx(0.5)  # uniform in distance
    area = series.whole_area
    assert area is not None
    # rings [1, 2] and [2, 4]: weights 3/15 and 12/15, success only in the first
    assert area.success_rate == pytest.approx(3 / 15)
    assert area.time_found_mean == pytest.approx(100)
    assert series.boundary is not None and series.boundary.estimate == pytest.approx(2.0)


def test_whole_limit_keeps_the_distance_uniform_row_to_the_papers_range() -> None:
    rows = _rows(1.0, 10, 10, 100) + _rows(4.0, 0, 10, 0) + _rows(4.5, 0, 10, 0)
    report = build_report(rows, edge=4.9, whole_limit=4.0)
    s = report.series[0]
    assert s.whole.runs == 20 and s.whole.success_rate == pytest.approx(0.5)
    assert s.whole_area is not None and s.whole_area.runs == 30


def test_weighted_stats_with_equal_weights_equal_the_plain_ones() -> None:
    a = _rows(1.0, 6, 10, 100)
    b = [run_row(food_distance=2.0, seed=s, found=True, time_found=200 + 10 * s) for s in range(10)]
    plain = Stats.of(a + b)
    weighted = Stats.weighted([(0.5, a), (0.5, b)])
    assert weighted.success_rate == pytest.approx(plain.success_rate)
    assert weighted.runs == plain.runs and weighted.found == plain.found
    # equal per-run weights: the weighted mean and sd are the plain sample ones
    c = [run_row(food_distance=1.0, seed=s, found=True, time_found=100 + s) for s in range(10)]
    d = [run_row(food_distance=2.0, seed=s, found=True, time_found=300 + s) for s in range(10)]
    p, w = Stats.of(c + d), Stats.weighted([(1.0, c), (1.0, d)])
    assert w.time_found_mean == pytest.approx(p.time_found_mean)
    assert w.time_found_sd == pytest.approx(p.time_found_sd)
