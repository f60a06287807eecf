"""Numeric CLI flags are checked against the limits of the scenario keys they stand for.

A value out of range is bad input: exit code 2, one ``error:`` line on stderr naming the flag,
nothing on stdout, no traceback, and nothing simulated. The limits are the scenario format's own,
so at each boundary the flag and the scenario key accept and refuse the same values.
"""

from __future__ import annotations

import re
import types
import typing
from pathlib import Path
from typing import Any

import pytest
import typer
import typer.models
from typer.testing import CliRunner

import swarmbt.bench
import swarmbt.sim
import swarmbt.viz.pictures
from swarmbt.cli import bench, pictures, run
from swarmbt.cli.app import app
from swarmbt.errors import ScenarioError
from swarmbt.results import RunReport
from swarmbt.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parents[1]
TINY = Path(__file__).parent / "malformed" / "base" / "tiny.yaml"
SEED_LIMIT = 2**48  # the scenario key 'seed' is below this
STEPS_LIMIT = 10_000_000  # the scenario key 'steps' is at most this
ROBOTS_LIMIT = 100_000  # the scenario key 'swarm.robots' is at most this

runner = CliRunner()


def invoke(*args: str) -> Any:
    return runner.invoke(app, list(args), env={"COLUMNS": "400"})


@pytest.fixture
def nothing_runs(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """Replace every long call the commands make with a recorder; returns what was called."""
    called: list[str] = []

    def fake_run(scenario: Any, **kwargs: Any) -> RunReport:
        called.append("run")
        return RunReport(scenario=scenario.model.name)

    def fake_picture(*args: Any, **kwargs: Any) -> Any:
        called.append("picture")
        raise typer.Exit(0)

    def fake_bench(*args: Any, **kwargs: Any) -> Any:
        called.append("bench")
        raise typer.Exit(0)

    monkeypatch.setattr(swarmbt.sim, "run_scenario", fake_run)
    monkeypatch.setattr(swarmbt.viz.pictures, "snapshot_scenario", fake_picture)
    monkeypatch.setattr(swarmbt.viz.pictures, "animate_scenario", fake_picture)
    monkeypatch.setattr(swarmbt.bench, "run_all", fake_bench)
    return called


def assert_refused(result: Any, flag: str, called: list[str]) -> str:
    """Exit 2, exactly one ``error:`` line naming ``flag``, no stdout, no traceback, nothing run."""
    assert result.exit_code == 2, (result.exit_code, result.output)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"error: {flag}"), lines[0]
    assert result.stdout == ""
    assert "Traceback" not in result.output
    assert called == []
    return lines[0]


# -- every numeric flag of these commands, at both ends ------------------------------------------

COMMANDS: dict[str, list[str]] = {
    "run": [str(TINY)],
    "snapshot": [str(TINY), "--step", "5", "-o", "x.png"],
    "animate": [str(TINY), "--steps", "5", "-o", "x.gif"],
    "bench": [],
}
"""Each command with the least it needs; the flag under test is appended (the last one wins)."""
FUNCTIONS = {"run": run.run, "snapshot": pictures.snapshot, "animate": pictures.animate, "bench": bench.bench}


def numeric_flags() -> list[tuple[str, str]]:
    """(command, flag) for every int or float option of :data:`COMMANDS`, read from the commands.

    Read from the command functions' signatures, not listed by hand, so that a numeric flag added
    later is checked too.
    """
    out = []
    for name, function in FUNCTIONS.items():
        for hint in typing.get_type_hints(function, include_extras=True).values():
            if typing.get_origin(hint) is not typing.Annotated:
                continue
            base, *extras = typing.get_args(hint)
            kinds = set(typing.get_args(base)) - {type(None)} if isinstance(base, types.UnionType) else {base}
            options = [e for e in extras if isinstance(e, typer.models.OptionInfo)]
            if options and kinds and kinds <= {int, float}:
                info = options[0]  # typer takes an Annotated option's first string as its name
                names = [d for d in (info.default, *info.param_decls) if isinstance(d, str) and d.startswith("--")]
                out.append((name, names[0]))
    return out


def test_the_commands_have_the_numeric_flags_this_file_expects() -> None:
    flags = set(numeric_flags())
    expected = {
        ("run", "--seed"), ("run", "--runs"), ("run", "--steps"),
        ("snapshot", "--step"), ("snapshot", "--seed"), ("snapshot", "--dpi"),
        ("animate", "--steps"), ("animate", "--every"), ("animate", "--seed"), ("animate", "--fps"),
        ("animate", "--dpi"),
        ("bench", "--worlds"), ("bench", "--robots"), ("bench", "--crowd"),
    }
    assert expected <= flags


@pytest.mark.parametrize(("command", "flag"), numeric_flags())
@pytest.mark.parametrize("value", ["1000000000000000000000000000000", "-1", "nan"])
def test_every_numeric_flag_refuses_huge_negative_and_non_finite_values(
    nothing_runs: list[str], command: str, flag: str, value: str
) -> None:
    result = invoke(command, *COMMANDS[command], flag, value)
    if value == "nan" and result.exit_code == 2 and "Invalid value" in result.output:
        return  # an integer flag: the parser itself refuses 'nan', before any limit is looked at
    line = assert_refused(result, flag, nothing_runs)
    assert re.search(r"must be (at least|at most|less than|greater than|a finite number)", line), line


# -- the limits are the scenario keys' -----------------------------------------------------------


def scenario_accepts(override: str) -> bool:
    try:
        load_scenario(TINY, [override])
    except ScenarioError:
        return False
    return True


@pytest.mark.parametrize(
    ("key", "flag", "inside", "outside"),
    [
        ("steps", "--steps", STEPS_LIMIT, STEPS_LIMIT + 1),
        ("steps", "--steps", 1, 0),
        ("seed", "--seed", SEED_LIMIT - 1, SEED_LIMIT),
        ("seed", "--seed", 0, -1),
    ],
)
def test_run_flags_accept_and_refuse_what_the_scenario_key_does(
    nothing_runs: list[str], key: str, flag: str, inside: int, outside: int
) -> None:
    assert scenario_accepts(f"{key}={inside}") and not scenario_accepts(f"{key}={outside}")
    accepted = invoke("run", str(TINY), flag, str(inside))
    assert accepted.exit_code == 0, accepted.output
    assert nothing_runs == ["run"]
    nothing_runs.clear()
    line = assert_refused(invoke("run", str(TINY), flag, str(outside)), flag, nothing_runs)
    assert f"got {outside} (the limit of the scenario key '{key}')" in line


def test_the_big_step_count_of_the_issue_is_refused_before_anything_runs(nothing_runs: list[str]) -> None:
    line = assert_refused(invoke("run", str(TINY), "--steps", "100000000000"), "--steps", nothing_runs)
    assert line == (
        "error: --steps: must be at most 10000000, got 100000000000 (the limit of the scenario key 'steps')"
    )


def test_bench_crowd_has_the_robot_limit_of_a_scenario(nothing_runs: list[str]) -> None:
    assert scenario_accepts(f"swarm.robots={ROBOTS_LIMIT}") and not scenario_accepts(f"swarm.robots={ROBOTS_LIMIT + 1}")
    assert invoke("bench", "--crowd", str(ROBOTS_LIMIT)).exit_code == 0
    assert nothing_runs == ["bench"]
    nothing_runs.clear()
    assert_refused(invoke("bench", "--crowd", str(ROBOTS_LIMIT + 1)), "--crowd", nothing_runs)


def test_the_last_seed_of_a_run_must_be_a_valid_seed_too(nothing_runs: list[str]) -> None:
    last_ok = invoke("run", str(TINY), "--seed", str(SEED_LIMIT - 2), "--runs", "2")
    assert last_ok.exit_code == 0, last_ok.output
    nothing_runs.clear()
    too_many = invoke("run", str(TINY), "--seed", str(SEED_LIMIT - 2), "--runs", "3")
    line = assert_refused(too_many, "--runs", nothing_runs)
    assert f"the last seed, {SEED_LIMIT}, must be less than {SEED_LIMIT}" in line
    # without --seed, the scenario's own seed is the first
    line = assert_refused(
        invoke("run", str(TINY), "--set", f"seed={SEED_LIMIT - 1}", "--runs", "2"), "--runs", nothing_runs
    )
    assert f"from the scenario's seed {SEED_LIMIT - 1}" in line


def test_help_states_the_ranges() -> None:
    assert "1 to 10000000" in invoke("run", "--help").stdout
    assert f"0 to {SEED_LIMIT - 1}" in invoke("run", "--help").stdout
    assert "0.1 to 1000" in invoke("animate", "--help").stdout


# -- the table in docs/errors.md is what the commands print --------------------------------------


def documented_flag_rows() -> list[tuple[str, str]]:
    """(command line, message) of each "flag out of range" row of docs/errors.md."""
    text = (ROOT / "docs" / "errors.md").read_text()
    return re.findall(r"^\| flag out of range: `swarmbt ([^`]+)` \| `([^`]+)` \|$", text, re.M)


def test_the_docs_table_has_a_row_for_every_flag_kind() -> None:
    rows = documented_flag_rows()
    documented = {flag for line, _ in rows for flag in re.findall(r"--[a-z]+", line)}
    assert {flag for _, flag in numeric_flags()} <= documented


@pytest.mark.parametrize(("line", "message"), documented_flag_rows())
def test_each_documented_flag_error_is_printed_as_written(
    nothing_runs: list[str], tmp_path: Path, line: str, message: str
) -> None:
    args = [
        str(TINY) if word == "S" else str(tmp_path / word) if word.endswith((".png", ".gif")) else word
        for word in line.split()
    ]
    result = invoke(*args)
    assert result.exit_code == 2, result.output
    assert result.stderr.strip() == f"error: {message}"
    assert nothing_runs == []
