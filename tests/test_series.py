"""``swarmbt run --series`` and the recorder behind it: columns, counts, strides, files, errors."""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import run_scenario
from swarmbt.timeseries import SeriesRecorder, series_columns

ROOT = Path(__file__).parent.parent
TINY = Path(__file__).parent / "malformed" / "base" / "tiny.yaml"
ADAPTIVE = ROOT / "scenarios" / "adaptive.yaml"
RANDOM_WALK = ROOT / "scenarios" / "random_walk.yaml"
# food close to the nest and a short stop after it is found: food comes home within a few hundred
# steps, and the worlds stop at different steps
RETURNING = ["world.food.distance=0.3", "swarm.robots=10", "stop.after_found=150"]

runner = CliRunner()


def invoke(*args: str) -> Any:
    result = runner.invoke(app, list(args), env={"COLUMNS": "200"})
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result


def _overrides(pairs: list[str]) -> list[str]:
    return [x for pair in pairs for x in ("--set", pair)]


def _read_csv(path: Path) -> tuple[list[str], list[dict[str, int]]]:
    with path.open(newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        rows = [dict(zip(header, map(int, line), strict=True)) for line in reader]
    return header, rows


def _record(path: Path, overrides: list[str], *, runs: int, steps: int | None = None, every: int = 1,
            seed: int | None = None) -> tuple[SeriesRecorder, Any]:
    loaded = load_scenario(path, overrides)
    recorder = SeriesRecorder(every)
    report = run_scenario(loaded, runs=runs, steps=steps, seed=seed, attach=recorder.attach)
    return recorder, report


@pytest.fixture(scope="module")
def returning(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    """A CSV series (every 25 steps) and the JSON report of the same three random-walk worlds."""
    out = tmp_path_factory.mktemp("series") / "walk.csv"
    result = invoke("run", str(RANDOM_WALK), "--runs", "3", "--seed", "0", *_overrides(RETURNING),
                    "--series", str(out), "--series-every", "25", "--json")
    assert result.exit_code == 0, result.output
    return out, json.loads(result.stdout)


def test_columns_are_the_contract_and_follow_the_scenario() -> None:
    loaded = load_scenario(ADAPTIVE)
    recorder, _ = _record(ADAPTIVE, [], runs=1, steps=3)
    assert recorder.columns == [
        "seed", "step",
        "phase.gradient", "phase.sweeper", "phase.random_walk",
        *(f"role.{r}" for r in loaded.model.swarm.roles),
        "carrying", "delivered", "delivered.0",
        *(f"signal.{name}" for name, s in loaded.model.signals.items() if s.kind == "gradient"),
        *(f"flood.{name}" for name, s in loaded.model.signals.items() if s.kind == "flood"),
    ]
    assert "flood.give_up" in recorder.columns and "signal.walker_gradient" in recorder.columns
    assert series_columns(["a"], ["r"], [], ["f"]) == ["seed", "step", "phase.a", "role.r", "carrying",
                                                      "delivered", "flood.f"]


def test_phase_and_role_counts_add_up_to_the_swarm_in_every_row() -> None:
    recorder, _ = _record(ADAPTIVE, ["swarm.robots=12"], runs=2, steps=120, every=10)
    cols = recorder.columns
    data = recorder.rows()
    phases = [k for k, c in enumerate(cols) if c.startswith("phase.")]
    roles = [k for k, c in enumerate(cols) if c.startswith("role.")]
    assert len(data) == 2 * 13  # steps 0, 10, …, 120 for each of the two worlds
    assert (data[:, phases].sum(axis=1) == 12).all()
    assert (data[:, roles].sum(axis=1) == 12).all()
    # the gradient trees turn walkers into beacons: the role counts move, not only sum
    assert len({tuple(row) for row in data[:, roles].tolist()}) > 1
    for k, name in enumerate(cols):
        if name.startswith(("signal.", "flood.")) or name == "carrying":
            assert ((data[:, k] >= 0) & (data[:, k] <= 12)).all(), name


def test_delivered_never_decreases_and_ends_at_the_runs_returned(
    returning: tuple[Path, dict[str, Any]],
) -> None:
    path, report = returning
    _, rows = _read_csv(path)
    assert sum(r["returned"] for r in report["runs"]) > 0, "the case must bring food home to mean anything"
    for run in report["runs"]:
        mine = [r for r in rows if r["seed"] == run["seed"]]
        delivered = [r["delivered"] for r in mine]
        assert delivered == sorted(delivered)
        assert mine[-1]["step"] == run["steps_run"]
        assert mine[-1]["delivered"] == run["returned"]
        assert mine[0]["step"] == 0 and mine[0]["delivered"] == 0


def test_recorded_steps_are_zero_the_stride_and_each_worlds_last(returning: tuple[Path, dict[str, Any]]) -> None:
    path, report = returning
    _, rows = _read_csv(path)
    ends = {run["seed"]: run["steps_run"] for run in report["runs"]}
    assert len(set(ends.values())) > 1, "the worlds should stop at different steps"
    assert [r["seed"] for r in rows] == sorted(r["seed"] for r in rows)  # by world, then step
    for seed, end in ends.items():
        steps = [r["step"] for r in rows if r["seed"] == seed]
        expected = sorted({0, *range(25, end + 1, 25), end})
        assert steps == expected


def test_stride_one_records_every_step_and_agrees_with_a_coarser_stride() -> None:
    fine, _ = _record(TINY, [], runs=2, steps=20, every=1)
    coarse, _ = _record(TINY, [], runs=2, steps=20, every=6)
    f, c = fine.rows(), coarse.rows()
    assert len(f) == 2 * 21
    assert sorted(set(c[:, 1].tolist())) == [0, 6, 12, 18, 20]
    by_key = {(int(r[0]), int(r[1])): r.tolist() for r in f}
    for row in c:
        assert by_key[(int(row[0]), int(row[1]))] == row.tolist()  # the same numbers at the same steps


def test_a_stride_longer_than_the_run_keeps_the_first_and_last_step() -> None:
    recorder, _ = _record(TINY, [], runs=1, steps=20, every=1000)
    assert recorder.rows()[:, 1].tolist() == [0, 20]


def test_both_executors_give_the_same_series() -> None:
    batched, _ = _record(ROOT / "scenarios" / "gradient.yaml", ["swarm.robots=8"], runs=1, steps=150, every=5)
    loaded = load_scenario(ROOT / "scenarios" / "gradient.yaml", ["swarm.robots=8"])
    reference = SeriesRecorder(5)
    run_scenario(loaded, runs=1, steps=150, executor="py_trees", attach=reference.attach)
    assert reference.rows().tolist() == batched.rows().tolist()
    roles = [k for k, c in enumerate(batched.columns) if c.startswith("role.")]
    assert len({tuple(r) for r in batched.rows()[:, roles].tolist()}) > 1  # something happened


def test_recording_changes_no_result() -> None:
    loaded = load_scenario(RANDOM_WALK, RETURNING)
    plain = run_scenario(loaded, runs=2, seed=3)
    recorder = SeriesRecorder(1)
    watched = run_scenario(loaded, runs=2, seed=3, attach=recorder.attach)
    assert [r.state_digest for r in plain.runs] == [r.state_digest for r in watched.runs]
    assert plain.runs == watched.runs


def test_a_run_of_several_batches_is_one_series_in_seed_order(monkeypatch: pytest.MonkeyPatch) -> None:
    import swarmbt.sim

    whole, _ = _record(TINY, [], runs=5, steps=8, every=4)
    monkeypatch.setattr(swarmbt.sim, "MAX_BATCH", 2)
    split, _ = _record(TINY, [], runs=5, steps=8, every=4)
    assert split.rows().tolist() == whole.rows().tolist()
    assert [int(s) for s in split.rows()[::3, 0]] == [7, 8, 9, 10, 11]


def test_csv_round_trip(tmp_path: Path, returning: tuple[Path, dict[str, Any]]) -> None:
    recorder, _ = _record(RANDOM_WALK, RETURNING, runs=3, seed=0, every=25)
    header, rows = _read_csv(returning[0])
    assert header == recorder.columns
    assert [[r[c] for c in header] for r in rows] == recorder.rows().tolist()
    again = tmp_path / "again.csv"
    assert recorder.write(again) == len(rows)
    assert again.read_text() == returning[0].read_text()


def test_parquet_round_trip(tmp_path: Path) -> None:
    pq = pytest.importorskip("pyarrow.parquet", reason="the parquet extra is not installed")
    out = tmp_path / "tiny.parquet"
    result = invoke("run", str(TINY), "--runs", "2", "--series", str(out), "--series-every", "5", "--json")
    assert result.exit_code == 0, result.output
    table = pq.read_table(out)
    recorder, _ = _record(TINY, [], runs=2, every=5)
    assert table.column_names == recorder.columns
    assert np.array([table.column(c).to_pylist() for c in table.column_names]).T.tolist() == recorder.rows().tolist()


def test_parquet_without_pyarrow_is_bad_input_before_running(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "pyarrow", None)  # "import pyarrow" now raises ImportError
    monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    import swarmbt.sim

    def must_not_run(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("the run started although the series could not be written")

    monkeypatch.setattr(swarmbt.sim, "run_scenario", must_not_run)
    out = tmp_path / "x.parquet"
    result = invoke("run", str(TINY), "--series", str(out))
    assert result.exit_code == 2
    assert "pip install 'swarmbt[parquet]'" in result.output
    assert "Traceback" not in result.output
    assert not out.exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--series", "{dir}/s.csv", "--series-every", "0"], "--series-every: must be at least 1 (got 0)"),
        (["--series", "{dir}/s.csv", "--series-every", "-3"], "--series-every: must be at least 1 (got -3)"),
        (["--series", "{dir}/s.csv", "--series-every", "2.5"], "must be a whole number of steps"),
        (["--series", "{dir}/s.csv", "--series-every", "ten"], "must be a whole number of steps"),
        (["--series-every", "5"], "--series-every: is only meaningful with --series FILE"),
        (["--series", "{dir}/s.txt"], "a series is written as .csv or .parquet, not '.txt'"),
        (["--series", "{dir}/no/such/folder/s.csv"], "does not exist"),
    ],
)
def test_bad_series_flags_are_one_line_errors_exit_2(tmp_path: Path, args: list[str], message: str) -> None:
    result = invoke("run", str(TINY), *(a.format(dir=tmp_path) for a in args))
    assert result.exit_code == 2
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1, result.output
    assert lines[0].startswith("error: ") and message in lines[0]
    assert not list(tmp_path.rglob("*.csv"))


def test_the_summary_says_where_the_series_went_and_json_stays_one_document(tmp_path: Path) -> None:
    out = tmp_path / "s.csv"
    result = invoke("run", str(TINY), "--series", str(out))
    assert result.exit_code == 0
    assert f"wrote 21 series rows to {out}" in result.stdout  # steps 0 … 20 of one world
    again = invoke("run", str(TINY), "--series", str(out), "--json")
    assert json.loads(again.stdout)["runs"][0]["steps_run"] == 20
    assert len(out.read_text().splitlines()) == 1 + 21
