"""The run table: every switch shown (back into the initial phase too), captions only for what it
shows, whole in 80 columns or in a file, and as Markdown with --format markdown."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from swarmbt.cli.app import app
from tests.shipped import SCENARIOS

RUNNER = CliRunner()
ADAPTIVE = str(SCENARIOS / "adaptive.yaml")


def _run(*args: str, columns: str = "80") -> str:
    result = RUNNER.invoke(app, ["run", *args], env={"COLUMNS": columns})
    assert result.exit_code == 0, result.output
    return result.stdout


def test_in_80_columns_nothing_is_cut_or_wrapped() -> None:
    text = _run(ADAPTIVE, "--runs", "3", "--steps", "1000", "--set", "world.food.distance=3")
    assert "…" not in text
    assert all(len(line) <= 80 for line in text.splitlines())
    rows = [line.split() for line in text.splitlines() if line.strip()[:1].isdigit()][:3]
    assert [r[0] for r in rows] == ["0", "1", "2"]  # one line per world
    assert "→ random_walk" in text and "→ sweeper" in text


def test_a_scenario_without_phase_columns_has_no_phase_caption() -> None:
    text = _run(str(SCENARIOS / "gradient.yaml"), "--steps", "50")
    assert "switched in" not in text
    assert "switched in" in _run(ADAPTIVE, "--steps", "50")


def test_markdown_is_one_table_line_per_world() -> None:
    text = _run(ADAPTIVE, "--runs", "2", "--steps", "400", "--format", "markdown", columns="40")
    lines = text.splitlines()
    header = next(line for line in lines if line.startswith("| seed"))
    assert header.split("|")[1:-1] == [" seed ", " found ", " returned ", " rate ", " in phase ", " → sweeper ",
                                       " → random_walk "]
    assert sum(1 for line in lines if line.startswith(("| 0 |", "| 1 |"))) == 2
    assert "| summary | |" in text


def test_switches_back_into_the_initial_phase_are_shown(tmp_path: Path) -> None:
    there_and_back = tmp_path / "back.yaml"
    there_and_back.write_text(
        f"name: back\nextends: {SCENARIOS / 'include' / 'paper.yaml'}\nphases:\n  initial: walk\n"
        "  walk: {tree: random_walk, switch: [{to: rest, when: {in_phase_for: 5}}]}\n"
        "  rest: {tree: random_walk, switch: [{to: walk, when: {in_phase_for: 5}}]}\n", encoding="utf-8")
    text = _run(str(there_and_back), "--steps", "22")
    assert "→ walk (back)" in text and "phase changes" in text
    row = next(line for line in text.splitlines() if line.strip().startswith("0 "))
    assert "5→15 (10)" in row and "10→20 (2×)" in row  # out at 5 and 15, back at 10 and 20
    assert "4 / 4.00" in row
