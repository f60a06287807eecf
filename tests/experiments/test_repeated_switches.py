"""The report counts every occurrence of a switch: worlds that took one more than once, and the
phase changes per robot, beside the synchrony tables (which keep the first occurrence)."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.experiments.report import load_report, repeated_switches
from tests.experiments.rows import database_of, run_row


def _switch(source: str, target: str, first: int, occurrence: int) -> dict[str, object]:
    return {"from": source, "to": target, "first": first, "last": first + 3, "spread": 3, "robots": 20,
            "left_behind": 0, "components": 1, "occurrence": occurrence}


ROWS = [
    run_row(seed=0, scenario="back", switches=[_switch("a", "b", 10, 0), _switch("b", "a", 50, 0),
                                                _switch("a", "b", 90, 1)], phase_changes={"max": 3, "mean": 2.5}),
    run_row(seed=1, scenario="back", switches=[_switch("a", "b", 12, 0)], phase_changes={"max": 1, "mean": 1.0}),
    run_row(seed=2, scenario="back", switches=[], phase_changes={"max": 0, "mean": 0.0}),
]


def test_every_occurrence_is_counted() -> None:
    a_to_b, b_to_a = repeated_switches(ROWS)
    assert (a_to_b.source, a_to_b.target, a_to_b.worlds, a_to_b.repeated, a_to_b.most) == ("a", "b", 2, 1, 2)
    assert (b_to_a.source, b_to_a.target, b_to_a.worlds, b_to_a.repeated, b_to_a.most) == ("b", "a", 1, 0, 1)
    assert a_to_b.phase_changes_max == 3 and a_to_b.phase_changes_mean == 3.5 / 3


def test_the_report_shows_them_and_the_synchrony_tables_keep_the_first(tmp_path: Path) -> None:
    db = database_of(tmp_path / "r.sqlite", ROWS)
    report = load_report(db)
    assert [r.to_json()["repeated"] for r in report.repeats] == [1, 0]
    assert all(s.worlds <= 2 for s in report.switches if s.source == "a")  # occurrence 0 only
    result = CliRunner().invoke(app, ["report", str(db)], env={"COLUMNS": "160"})
    assert result.exit_code == 0, result.output
    assert "switches taken more than once" in result.output
    assert "3 / 1.17" in result.output
