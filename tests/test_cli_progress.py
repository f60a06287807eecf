"""Progress: the simulation's cheap progress hook, and the bars of run, snapshot, animate and bench.

A bar shows on stderr only when stderr is a terminal, never on stdout and never with ``--json``.
Here a terminal is stood in for by a rich console forced to behave as one on the test runner's
stderr (the real terminal is exercised by tests/test_cli_interrupt.py, under a pseudo-terminal).
"""

from __future__ import annotations

import itertools
import json
import re
import sys
from pathlib import Path
from typing import Any

import pytest
from rich.console import Console
from typer.testing import CliRunner

import swarmbt.bench
import swarmbt.cli.output
import swarmbt.errors
import swarmbt.sim
from swarmbt.bench import QUICK, Settings
from swarmbt.cli import pictures as pictures_module
from swarmbt.cli import progress as bars
from swarmbt.cli import run as run_module
from swarmbt.cli.app import app
from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import Simulation, run_seeds

TINY = Path(__file__).parent / "malformed" / "base" / "tiny.yaml"
ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")

runner = CliRunner()


def invoke(*args: str) -> Any:
    result = runner.invoke(app, list(args), env={"COLUMNS": "200"})
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result


@pytest.fixture
def terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make the CLI's stderr console a terminal (stdout stays what it is: not one)."""

    def err() -> Console:
        return Console(file=sys.stderr, force_terminal=True, width=120, highlight=False)

    monkeypatch.setattr(swarmbt.cli.output, "err", err)


def plain(text: str) -> str:
    return ANSI.sub("", text)


# -- the simulation's hook --------------------------------------------------------------------------


def test_simulation_reports_every_k_steps_and_the_last_without_changing_anything() -> None:
    loaded = load_scenario(TINY, [])
    seen: list[tuple[int, int]] = []
    sim = Simulation(loaded.model, loaded.trees, [7, 8, 9], steps=25)
    watched = sim.run(lambda step, cap: seen.append((step, cap)), every=10)
    assert seen == [(0, 25), (10, 25), (20, 25), (25, 25)]
    unwatched = Simulation(loaded.model, loaded.trees, [7, 8, 9], steps=25).run()
    assert watched == unwatched  # every field, state digests included


def test_a_batch_that_stops_early_reports_its_last_step() -> None:
    loaded = load_scenario(TINY, ["stop.after_found=0", "world.food.distance=0", "world.food.radius=0.5"])
    seen: list[int] = []
    results = Simulation(loaded.model, loaded.trees, [1, 2], steps=1000).run(lambda s, c: seen.append(s), every=10)
    end = max(r.steps_run for r in results)
    assert end < 10 and seen == [0, end]


def test_run_seeds_gives_each_batch_its_own_count_from_zero(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(swarmbt.sim, "MAX_BATCH", 2)
    loaded = load_scenario(TINY, [])
    seen: list[int] = []
    results = run_seeds(loaded.model, loaded.trees, [1, 2, 3], steps=12, progress=lambda s, c: seen.append(s), every=5)
    assert seen == [0, 5, 10, 12, 0, 5, 10, 12]
    assert results == run_seeds(loaded.model, loaded.trees, [1, 2, 3], steps=12)


def test_batch_progress_carries_on_after_a_batch_that_stopped_early() -> None:
    seen: list[tuple[int, int]] = []
    total = bars.BatchProgress(2, lambda done, of: seen.append((done, of)))
    for step in (0, 10, 13):  # the first batch's worlds all stopped at step 13 of 100
        total(step, 100)
    for step in (0, 10, 100):
        total(step, 100)
    assert seen == [(0, 200), (10, 200), (13, 200), (100, 200), (110, 200), (200, 200)]


def test_throttle_passes_on_one_report_in_k_and_always_the_target() -> None:
    seen: list[int] = []
    throttle = bars.Throttle(lambda step, target: seen.append(step), every=10)
    for step in range(1, 26):
        throttle(step, 25)
    assert seen == [1, 11, 21, 25]


# -- run ----------------------------------------------------------------------------------------------


def test_run_shows_a_bar_with_an_eta_on_a_terminal_stderr_only(
    terminal: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(run_module, "LONG_RUN", 1)
    result = invoke("run", str(TINY), "--runs", "2", "--steps", "30")
    assert result.exit_code == 0, result.output
    err = plain(result.stderr)
    assert "simulating" in err and "eta" in err
    assert re.search(r"\b30/30 steps", err), err  # two worlds in one batch: 30 steps of 30
    assert "simulating" not in result.stdout and "\x1b[" not in result.stdout
    assert "tiny: 2 worlds" in result.stdout


def test_run_json_shows_no_bar_even_on_a_terminal(terminal: None, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(run_module, "LONG_RUN", 1)
    result = invoke("run", str(TINY), "--runs", "2", "--steps", "30", "--json")
    assert result.exit_code == 0, result.output
    assert result.stderr == ""
    assert [r["steps_run"] for r in json.loads(result.stdout)["runs"]] == [30, 30]


def test_run_shows_no_bar_when_stderr_is_not_a_terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(run_module, "LONG_RUN", 1)
    result = invoke("run", str(TINY), "--steps", "30")
    assert result.exit_code == 0, result.output
    assert result.stderr == ""


# -- snapshot and animate -------------------------------------------------------------------------------


@pytest.mark.slow
def test_snapshot_and_animate_show_a_bar_on_a_terminal(
    terminal: None, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    pytest.importorskip("matplotlib")
    pytest.importorskip("PIL")
    monkeypatch.setattr(pictures_module, "LONG_RUN", 1)
    snap = invoke("snapshot", str(TINY), "--step", "15", "-o", str(tmp_path / "s.png"))
    assert snap.exit_code == 0, snap.output
    assert re.search(r"simulating.*\b15/15 steps eta", plain(snap.stderr)), plain(snap.stderr)
    assert (tmp_path / "s.png").is_file() and "\x1b[" not in snap.stdout
    anim = invoke("animate", str(TINY), "--steps", "12", "--every", "6", "-o", str(tmp_path / "a.gif"))
    assert anim.exit_code == 0, anim.output
    assert re.search(r"simulating.*\b12/12 steps eta", plain(anim.stderr)), plain(anim.stderr)
    assert "3 frames" in anim.stdout


@pytest.mark.slow
def test_pictures_show_no_bar_when_stderr_is_not_a_terminal(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    pytest.importorskip("PIL")
    monkeypatch.setattr(pictures_module, "LONG_RUN", 1)
    snap = invoke("snapshot", str(TINY), "--step", "15", "-o", str(tmp_path / "s.png"))
    assert snap.exit_code == 0, snap.output
    assert snap.stderr == ""


# -- bench ----------------------------------------------------------------------------------------------


@pytest.mark.slow
def test_bench_run_all_reports_each_measured_piece() -> None:
    calls: list[tuple[int, int, str]] = []
    settings = Settings(worlds=2, robots=6, crowd=12, world_steps=QUICK.world_steps, checkpoints=(50, 100),
                        ticks_small=(2, 1), ticks_large=(2, 1), scale=(30, 40), scale_steps=(2, 2))
    swarmbt.bench.run_all(True, settings=settings, progress=lambda d, t, what: calls.append((d, t, what)))
    # two batches × four paper trees × two checkpoints, three world-step figures, the obstacles
    # figure, two scales and the occlusion figure
    total = 2 * 4 * 2 + 3 + 1 + 2 + 1
    assert {t for _, t, _ in calls} == {total}
    done = [d for d, _, _ in calls]
    assert done[0] == 0 and done[-1] == total
    assert all(b - a in (0, 1) for a, b in itertools.pairwise(done))
    assert calls[0][2] == "executors 1 × 6: gradient"
    assert calls[-1][2].startswith("occlusion: one world of 30 robots")
    assert any(what == "scale: one world of 40 robots" for _, _, what in calls)
    assert any(what == "world step 1 × 12" for _, _, what in calls)


def _fake_run_all(quick: bool, *, settings: Any, progress: Any = None) -> dict[str, Any]:
    """A bench run that only reports progress, then fails the command cleanly (no tables needed)."""
    if progress is not None:
        progress(0, 2, "first piece")
        progress(2, 2, "last piece")
    raise swarmbt.errors.SwarmBTError("measured nothing (test double)")


def test_bench_shows_a_bar_on_a_terminal_and_none_with_json(terminal: None, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(swarmbt.bench, "run_all", _fake_run_all)
    shown = invoke("bench")
    assert shown.exit_code == 1
    err = plain(shown.stderr)
    assert re.search(r"last piece.*\b2/2 pieces eta", err), err
    quiet = invoke("bench", "--json")
    assert quiet.exit_code == 1
    assert "piece" not in plain(quiet.stderr)
    assert quiet.stdout == ""
