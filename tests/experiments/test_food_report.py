"""Per-source food results through the results database and ``swarmbt report`` (table, --group-by)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from swarmbt.errors import ResultsError
from swarmbt.experiments.report import build_report, load_report
from swarmbt.experiments.store import ResultsStore, RunRow
from tests.experiments.test_store import row


def _two(seed: int, second: float, found1: int | None, left0: int) -> RunRow:
    return replace(
        row(seed), scenario="two", grid={"world.food.1.distance": second}, food_distance=0.8,
        stopped_by="food_gone" if left0 == 0 and found1 is not None else "steps",
        food=[{"source": 0, "found": 10 + seed, "returned": 3 - left0, "units_left": left0},
              {"source": 1, "found": found1, "returned": 0 if found1 is None else 3,
               "units_left": 3 if found1 is None else 0}],
    )


ROWS = [_two(0, 0.6, 100, 0), _two(1, 0.6, None, 1), _two(2, 1.2, 300, 0), _two(3, 1.2, 500, 0)]


def test_food_and_stopped_by_round_trip_through_the_database(tmp_path: Path) -> None:
    db = tmp_path / "r.sqlite"
    with ResultsStore.open(db, create=True) as store:
        store.insert([*ROWS, row(9)])  # a run of one endless source, stored without per-source results
        back = {r.seed: r for r in store.rows()}
    assert [back[r.seed] for r in ROWS] == ROWS
    assert back[9].food is None and back[9].stopped_by is None


def test_the_report_has_a_row_per_algorithm_and_source_and_leaves_plain_food_out() -> None:
    report = build_report([*ROWS, row(9)])
    near, far = "two [world.food.1.distance=0.6]", "two [world.food.1.distance=1.2]"
    by = {(p.label, p.source): p for p in report.sources}
    assert list(by) == [(near, 0), (near, 1), (far, 0), (far, 1)]  # no row for the plain 'gradient' run
    assert (by[(near, 1)].runs, by[(near, 1)].found, by[(near, 1)].found_mean) == (2, 1, 100.0)
    assert (by[(near, 0)].returned_mean, by[(near, 0)].emptied) == (2.5, 1)
    assert by[(far, 1)].found_mean == 400.0


def test_group_by_runs_the_tables_along_a_grid_key() -> None:
    plain = build_report(ROWS)
    assert [s.label for s in plain.series] == ["two [world.food.1.distance=0.6]", "two [world.food.1.distance=1.2]"]
    grouped = build_report(ROWS, group_by="world.food.1.distance")
    assert grouped.x_axis == "world.food.1.distance" and [s.label for s in grouped.series] == ["two"]
    (series,) = grouped.series
    assert [d for d, _ in series.by_distance] == [0.6, 1.2]
    assert [st.runs for _, st in series.by_distance] == [2, 2]
    (src0, src1) = grouped.sources
    assert (src1.source, src1.runs, src1.found, src1.found_mean, src1.emptied) == (1, 4, 3, 300.0, 3)
    assert (src0.returned_mean, src0.emptied) == (2.75, 3)
    assert grouped.to_json()["sources"][1]["found_mean"] == 300.0
    with pytest.raises(ResultsError, match="no such grid key"):
        build_report(ROWS, group_by="swarm.robots")


def test_load_report_passes_group_by_on(tmp_path: Path) -> None:
    db = tmp_path / "r.sqlite"
    with ResultsStore.open(db, create=True) as store:
        store.insert(ROWS)
    assert load_report(db, group_by="world.food.1.distance").x_axis == "world.food.1.distance"
