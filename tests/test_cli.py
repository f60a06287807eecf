"""The CLI commands, through typer's CliRunner: output, options, exit codes."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

import swarmbt.sim
from swarmbt.bt.node import REGISTRY
from swarmbt.cli import run as run_module
from swarmbt.cli.app import app
from swarmbt.errors import RegistryError
from swarmbt.results import RunReport, RunResult

TINY = Path(__file__).parent / "malformed" / "base" / "tiny.yaml"

runner = CliRunner()


def invoke(*args: str) -> Any:
    result = runner.invoke(app, list(args), env={"COLUMNS": "200"})
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result


def _result(seed: int, found: bool) -> RunResult:
    return RunResult(
        seed=seed,
        found=found,
        time_found=321 if found else None,
        returned=12 if found else 0,
        return_rate=0.0375 if found else None,
        found_in_phase="search" if found else None,
        phases={
            "search": {"first": 0, "last": 0, "spread": 0, "robots": 4},
            "rest": {"first": 120, "last": 130, "spread": 10, "robots": 4}
            if found
            else {"first": None, "last": None, "spread": None, "robots": 0},
        },
        state_digest="ab" * 32,
        steps_run=400,
    )


@pytest.fixture
def fake_sim(monkeypatch: pytest.MonkeyPatch) -> dict[str, Any]:
    """Replace run_scenario with a recorder returning a fixed two-world report."""
    calls: dict[str, Any] = {}

    def fake_run_scenario(scenario: Any, **kwargs: Any) -> RunReport:
        calls["scenario"] = scenario
        calls.update(kwargs)
        return RunReport(scenario=scenario.model.name, runs=[_result(7, True), _result(8, False)])

    monkeypatch.setattr(swarmbt.sim, "run_scenario", fake_run_scenario)
    return calls


# -- validate -------------------------------------------------------------------------------------


def test_validate_prints_ok_and_summary() -> None:
    result = invoke("validate", str(TINY))
    assert result.exit_code == 0
    assert result.stdout.startswith("OK ")
    assert "scenario 'tiny'" in result.stdout
    assert "2 phases (search, rest; initial search)" in result.stdout
    assert "warning" not in result.output


def test_validate_prints_warnings_for_unreachable_phases(tmp_path: Path) -> None:
    path = tmp_path / "island.yaml"
    path.write_text(f"extends: {TINY}\nphases:\n  idle:\n    tree: rest\n")
    result = invoke("validate", str(path))
    assert result.exit_code == 0
    assert "OK" in result.stdout
    assert "warning: phases.idle: phase 'idle' is unreachable" in result.stderr
    assert result.stderr.count("unreachable") == 1  # not repeated by Python's warnings machinery


def _hash(output: str) -> str:
    match = re.search(r"content hash ([0-9a-f]{12})", output)
    assert match, output
    return match.group(1)


def test_validate_set_changes_the_content_hash() -> None:
    plain = _hash(invoke("validate", str(TINY)).stdout)
    same = _hash(invoke("validate", str(TINY), "--set", "swarm.robots=4").stdout)
    other = _hash(invoke("validate", str(TINY), "--set", "swarm.robots=5").stdout)
    assert plain == same
    assert plain != other


# -- schema, behaviors ----------------------------------------------------------------------------


def test_schema_prints_the_json_schema() -> None:
    result = invoke("schema")
    assert result.exit_code == 0
    schema = json.loads(result.stdout)
    assert schema["$schema"].startswith("https://json-schema.org/")
    assert {"name", "phases", "swarm", "signals", "trees"} <= set(schema["properties"])
    assert schema["then"] == {"required": ["phases"]}  # a named file that extends nothing


def test_behaviors_json_lists_the_registry() -> None:
    result = invoke("behaviors", "--json")
    assert result.exit_code == 0
    described = json.loads(result.stdout)
    assert [d["name"] for d in described] == REGISTRY.names()
    chance = next(d for d in described if d["name"] == "chance")
    assert chance["kind"] == "condition"
    p = next(param for param in chance["params"] if param["name"] == "p")
    assert p["type"] == "float"
    assert p["description"]


def test_behaviors_table_shows_names_params_and_docs() -> None:
    result = invoke("behaviors")
    assert result.exit_code == 0
    assert "behaviour nodes" in result.stdout
    for name in ("at_nest", "chance", "random_walk"):
        assert name in result.stdout
    assert "p: float" in result.stdout
    assert "(required)" in result.stdout  # chance.p has no default


# -- tree ----------------------------------------------------------------------------------------


def test_tree_renders_every_phase() -> None:
    result = invoke("tree", str(TINY))
    assert result.exit_code == 0
    assert "phase search: tree search" in result.stdout
    assert "phase rest: tree rest" in result.stdout
    assert "random_walk" in result.stdout
    assert "hold_position" in result.stdout


def test_tree_renders_one_phase() -> None:
    result = invoke("tree", str(TINY), "--phase", "rest")
    assert result.exit_code == 0
    assert "phase rest: tree rest" in result.stdout
    assert "phase search" not in result.stdout


def test_tree_unknown_phase_is_bad_input() -> None:
    result = invoke("tree", str(TINY), "--phase", "rst")
    assert result.exit_code == 2
    assert "no phase 'rst'" in result.output
    assert "did you mean 'rest'?" in result.output


# -- run -----------------------------------------------------------------------------------------


def test_run_prints_a_row_per_world(fake_sim: dict[str, Any]) -> None:
    result = invoke("run", str(TINY), "--runs", "2")
    assert result.exit_code == 0, result.output
    out = result.stdout
    assert "tiny: 2 worlds" in out
    assert "→ rest" in out  # a column for each non-initial phase
    assert "120→130 (10)" in out
    assert "0.0375" in out
    assert "321" in out
    rows = [line for line in out.splitlines() if re.match(r"^\W*[78]\W", line)]
    assert len(rows) == 2
    assert rows[0].split()[1] == "321" and rows[1].split()[1] == "no"  # found: the step, or no
    assert "success rate" in out


def test_run_passes_options_through(fake_sim: dict[str, Any]) -> None:
    result = invoke(
        "run", str(TINY), "--seed", "5", "--runs", "3", "--steps", "9", "--executor", "py_trees",
        "--set", "swarm.robots=6",
    )
    assert result.exit_code == 0, result.output
    assert fake_sim["seed"] == 5
    assert fake_sim["runs"] == 3
    assert fake_sim["steps"] == 9
    assert fake_sim["executor"] == "py_trees"
    assert fake_sim["progress"] is None  # not a terminal: no progress bar
    assert fake_sim["scenario"].model.swarm.robots == 6


def test_run_json_is_exactly_one_document(fake_sim: dict[str, Any]) -> None:
    result = invoke("run", str(TINY), "--runs", "2", "--json")
    assert result.exit_code == 0
    document = json.loads(result.stdout)  # the whole of stdout parses as one document
    assert document["scenario"] == "tiny"
    assert [r["seed"] for r in document["runs"]] == [7, 8]
    for r in document["runs"]:
        assert {"seed", "found", "time_found", "returned", "return_rate", "found_in_phase", "phases",
                "state_digest"} <= set(r)
    assert document["summary"]["runs"] == 2


def test_run_real_simulation_json_and_executors_agree() -> None:
    digests = {}
    for executor in ("batched", "py_trees"):
        result = invoke("run", str(TINY), "--runs", "2", "--steps", "3", "--json", "--executor", executor)
        assert result.exit_code == 0, result.output
        document = json.loads(result.stdout)
        assert [r["seed"] for r in document["runs"]] == [7, 8]
        assert all(r["steps_run"] == 3 for r in document["runs"])
        digests[executor] = [r["state_digest"] for r in document["runs"]]
    assert digests["batched"] == digests["py_trees"]


def test_batch_progress_carries_on_across_batches() -> None:
    seen: list[tuple[int, int]] = []
    progress = run_module.BatchProgress(2, lambda done, total: seen.append((done, total)))
    for step in (1, 2, 3):
        progress(step, 3)
    for step in (1, 2, 3):
        progress(step, 3)
    assert seen[0] == (1, 6)
    assert seen[2] == (3, 6)
    assert seen[3] == (4, 6)
    assert seen[-1] == (6, 6)


# -- errors and exit codes -------------------------------------------------------------------------


def test_internal_error_exits_1_without_traceback(monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(*args: Any, **kwargs: Any) -> None:
        raise RuntimeError("boom")

    monkeypatch.setattr(swarmbt.sim, "run_scenario", broken)
    result = invoke("run", str(TINY))
    assert result.exit_code == 1
    assert "internal error: RuntimeError: boom" in result.stderr
    assert "--debug" in result.stderr
    assert "Traceback" not in result.output

    debug = invoke("run", str(TINY), "--debug")
    assert debug.exit_code == 1
    assert "Traceback" in debug.stderr


def test_global_debug_flag_before_the_command(monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(*args: Any, **kwargs: Any) -> None:
        raise RuntimeError("boom")

    monkeypatch.setattr(swarmbt.sim, "run_scenario", broken)
    result = invoke("--debug", "run", str(TINY))
    assert result.exit_code == 1
    assert "Traceback" in result.stderr


def test_deliberate_non_input_error_exits_1_with_its_message(monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(*args: Any, **kwargs: Any) -> None:
        raise RegistryError("node name 'x' registered twice")

    monkeypatch.setattr(swarmbt.sim, "run_scenario", broken)
    result = invoke("run", str(TINY))
    assert result.exit_code == 1
    assert "error: node name 'x' registered twice" in result.stderr
    assert "internal error" not in result.stderr
    assert "Traceback" not in result.output


@pytest.mark.parametrize(
    "args",
    [
        ["run", str(TINY), "--executor", "nope"],
        ["run", str(TINY), "--runs", "0"],
        ["run", str(TINY), "--seed", "-1"],
        ["run"],
        ["frobnicate"],
    ],
)
def test_bad_options_exit_2(args: list[str]) -> None:
    result = invoke(*args)
    assert result.exit_code == 2
    assert "Traceback" not in result.output


def test_every_command_help_has_an_example() -> None:
    names = [c.name for c in app.registered_commands]
    assert {"run", "validate", "tree", "behaviors", "schema"} <= set(names)
    for name in names:
        result = invoke(name, "--help")
        assert result.exit_code == 0
        assert "Example:" in result.stdout, name
        assert f"swarmbt {name}" in result.stdout, name


@pytest.mark.slow
def test_console_script_entry_point_maps_exit_codes(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nswarm:\n  robots: 0\n")
    code = "from swarmbt.cli.app import main; main()"
    failed = subprocess.run(
        [sys.executable, "-c", code, "validate", str(bad)], capture_output=True, text=True
    )
    assert failed.returncode == 2
    assert f"{bad}:3:" in failed.stderr
    assert "Traceback" not in failed.stderr
    ok = subprocess.run([sys.executable, "-c", code, "validate", str(TINY)], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert ok.stdout.startswith("OK")
    version = subprocess.run([sys.executable, "-c", code, "--version"], capture_output=True, text=True)
    assert version.returncode == 0
    assert version.stdout.startswith("swarmbt ")
