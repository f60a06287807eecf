"""``sweep --resume-from FILE``: a study carried on from a runs file into a new database."""

from __future__ import annotations

import csv
import gzip
from pathlib import Path

from .conftest import invoke
from .test_sweep_only import SIZES, rows
from .test_sweepfile import _write

OTHER = SIZES.replace("name: sizes", "name: other").replace("[0.5, 1.0]", "[0.75]")


def test_a_sweep_resumed_from_a_runs_file_ends_with_the_whole_sweeps_runs(tmp_path: Path) -> None:
    sweep = _write(tmp_path, SIZES)
    part, runs_file = tmp_path / "part.sqlite", tmp_path / "part.csv.gz"
    assert invoke("sweep", str(sweep), "--db", str(part), "--workers", "1", "--only", "swarm.robots=6").exit_code == 0
    assert invoke("report", str(part), "--csv", str(runs_file)).exit_code == 0
    resumed, whole = tmp_path / "resumed.sqlite", tmp_path / "whole.sqlite"
    result = invoke("sweep", str(sweep), "--db", str(resumed), "--workers", "1", "--resume-from", str(runs_file))
    assert result.exit_code == 0, result.output
    assert "4 runs copied" in result.output
    assert "same digest" in result.output
    assert "2 new runs; 4 already in the database" in result.output
    assert invoke("sweep", str(sweep), "--db", str(whole), "--workers", "1").exit_code == 0
    assert rows(resumed) == rows(whole)


def test_rows_this_sweep_does_not_make_are_left_out(tmp_path: Path) -> None:
    other = _write(tmp_path, OTHER, name="other.yaml")
    db, runs_file = tmp_path / "other.sqlite", tmp_path / "other.csv"
    assert invoke("sweep", str(other), "--db", str(db), "--workers", "1").exit_code == 0
    assert invoke("report", str(db), "--csv", str(runs_file)).exit_code == 0
    sweep = _write(tmp_path, SIZES)
    target = tmp_path / "sizes.sqlite"
    result = invoke("sweep", str(sweep), "--db", str(target), "--workers", "1", "--only", "swarm.robots=8",
                    "--resume-from", str(runs_file))
    assert result.exit_code == 0, result.output
    # the 8-robot cell is the same scenario in both sweeps (cells are keyed by content and seed, not
    # by the sweep's name): its two runs are copied; the 6-robot cell at 0.75 m is not this sweep's
    assert "2 runs copied" in result.output
    assert "2 that this sweep does not make, left out" in result.output
    assert rows(target) == [r for r in rows(db) if '"swarm.robots":8' in str(r[2])]


def test_a_runs_file_of_another_model_is_refused_and_nothing_is_copied(tmp_path: Path) -> None:
    sweep = _write(tmp_path, SIZES)
    db, runs_file = tmp_path / "a.sqlite", tmp_path / "a.csv.gz"
    assert invoke("sweep", str(sweep), "--db", str(db), "--workers", "1", "--only", "swarm.robots=8").exit_code == 0
    assert invoke("report", str(db), "--csv", str(runs_file)).exit_code == 0
    with gzip.open(runs_file, "rt", newline="") as fh:
        table = list(csv.reader(fh))
    digest = table[0].index("state_digest")
    for line in table[1:]:
        line[digest] = "0" * len(line[digest])
    tampered = tmp_path / "tampered.csv"
    with tampered.open("w", newline="") as fh:
        csv.writer(fh, lineterminator="\n").writerows(table)
    target = tmp_path / "b.sqlite"
    result = invoke("sweep", str(sweep), "--db", str(target), "--workers", "1", "--resume-from", str(tampered))
    assert result.exit_code == 2, result.output
    assert "another state digest" in result.output
    assert "Traceback" not in result.output
    assert not target.exists() or rows(target) == []


def test_a_missing_resume_file_is_a_clear_error(tmp_path: Path) -> None:
    sweep = _write(tmp_path, SIZES)
    result = invoke("sweep", str(sweep), "--db", str(tmp_path / "x.sqlite"), "--resume-from",
                    str(tmp_path / "nope.csv.gz"))
    assert result.exit_code == 2, result.output
    assert "no such runs file" in result.output
