"""Interruption: SIGINT or SIGTERM during ``swarmbt run`` reports the worlds that had finished.

Worlds of one batch run together until the slowest stops, so "finished" means "stopped": step
cap or stop condition reached. A stopped world is frozen, so what is reported for it is bit for
bit what an uninterrupted run reports. The library side is tested with a ``stop`` hook that
answers after a counted number of steps; the command side with real signals sent to a real
``swarmbt run`` process, once the process has shown (on stderr, or with a marker file) that it
has got far enough. Nothing here waits on the clock; the timeouts only keep a broken run from
hanging the suite.
"""

from __future__ import annotations

import functools
import json
import os
import re
import select
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

import swarmbt.sim
from swarmbt.cli.app import app
from swarmbt.cli.common import stop_on_signals
from swarmbt.errors import ScenarioWarning
from swarmbt.results import RunReport, RunResult
from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import RunInterrupted, Simulation, run_scenario, run_seeds

TINY = Path(__file__).parent / "malformed" / "base" / "tiny.yaml"
STAGGERED = ["stop.after_found=0", "world.food.bearing=random", "world.food.distance=0.5", "steps=300"]
"""Tiny worlds that stop when the food is found, each at its own step (seeds 0-7: step 9 to the cap)."""
CUT = 50
SEEDS = list(range(8))
TIMEOUT = 120.0
"""Seconds after which a test gives up on a child process (it has failed, not been slow)."""

STANDING = """\
name: standing
description: robots that never move; a world stops at step 1 if its food touches a robot, else never
steps: 10000000
stop: {after_found: 0}
world:
  arena_radius: 2.0
  food: {distance: DISTANCE, bearing: random, radius: 0.1}
swarm: {robots: 6, pullers: 1}
phases:
  initial: stand
  stand: {tree: stand}
trees:
  stand: hold_position
  spare: hold_position   # unused: its load warning on stderr says the handlers are in place
"""


def standing(tmp_path: Path, distance: float) -> Path:
    path = tmp_path / f"standing-{distance}.yaml"
    path.write_text(STANDING.replace("DISTANCE", str(distance)))
    return path


# -- the library: a stop hook, counted in steps ------------------------------------------------------


@functools.cache
def full_run() -> dict[int, RunResult]:
    """The uninterrupted run of the staggered worlds, by seed (computed once: results are frozen)."""
    loaded = load_scenario(TINY, STAGGERED)
    return {r.seed: r for r in run_seeds(loaded.model, loaded.trees, SEEDS)}


def test_the_staggered_worlds_stop_on_both_sides_of_the_cut() -> None:
    ends = [r.steps_run for r in full_run().values()]
    assert sum(end <= CUT for end in ends) >= 2 and sum(end > CUT for end in ends) >= 2  # or nothing is proved


def test_a_stopped_simulation_reports_exactly_the_stopped_worlds_bit_for_bit() -> None:
    reference = full_run()
    loaded = load_scenario(TINY, STAGGERED)
    sim = Simulation(loaded.model, loaded.trees, SEEDS)
    with pytest.raises(RunInterrupted) as stopped:
        sim.run(stop=lambda: sim.step_count >= CUT)
    assert sim.step_count == CUT
    expected = [reference[s] for s in SEEDS if reference[s].steps_run <= CUT]
    assert stopped.value.results == expected  # every field, the state digest included
    assert stopped.value.requested == len(SEEDS)
    assert isinstance(stopped.value, KeyboardInterrupt)


def test_a_ctrl_c_inside_a_step_still_reports_the_stopped_worlds() -> None:
    reference = full_run()
    loaded = load_scenario(TINY, STAGGERED)

    def ctrl_c_at_the_cut(step: int, cap: int) -> None:
        if step == CUT:
            raise KeyboardInterrupt

    with pytest.raises(RunInterrupted) as stopped:
        Simulation(loaded.model, loaded.trees, SEEDS).run(ctrl_c_at_the_cut)
    assert stopped.value.results == [reference[s] for s in SEEDS if reference[s].steps_run <= CUT]


def test_run_seeds_keeps_every_batch_that_had_ended(monkeypatch: pytest.MonkeyPatch) -> None:
    reference = full_run()
    monkeypatch.setattr(swarmbt.sim, "MAX_BATCH", 3)  # batches: seeds 0-2, 3-5, 6-7
    loaded = load_scenario(TINY, STAGGERED)
    seen = {"batches": 0, "step": 0}

    def progress(step: int, cap: int) -> None:
        seen["batches"] += step == 0
        seen["step"] = step

    def stop() -> bool:
        return seen["batches"] == 2 and seen["step"] >= CUT

    with pytest.raises(RunInterrupted) as stopped:
        run_seeds(loaded.model, loaded.trees, SEEDS, progress=progress, stop=stop)
    second = [s for s in (3, 4, 5) if reference[s].steps_run <= CUT]
    assert [r.seed for r in stopped.value.results] == [0, 1, 2, *second]
    assert stopped.value.results == [reference[s] for s in (0, 1, 2, *second)]
    assert stopped.value.requested == 8


def test_a_stop_before_the_first_step_reports_no_world() -> None:
    loaded = load_scenario(TINY, STAGGERED)
    with pytest.raises(RunInterrupted) as stopped:
        run_scenario(loaded, runs=3, stop=lambda: True)
    assert stopped.value.results == [] and stopped.value.requested == 3


def test_the_first_signal_asks_to_stop_and_the_second_stops_at_once() -> None:
    before = signal.getsignal(signal.SIGTERM)
    with stop_on_signals() as stop:
        assert not stop()
        signal.raise_signal(signal.SIGTERM)
        assert stop() and stop.name == "SIGTERM"
        with pytest.raises(KeyboardInterrupt):
            signal.raise_signal(signal.SIGINT)
        assert stop.name == "SIGTERM"  # the first signal is the one reported
    assert signal.getsignal(signal.SIGTERM) is before


# -- the command, with the simulation replaced ---------------------------------------------------------

runner = CliRunner()


def invoke(*args: str) -> Any:
    result = runner.invoke(app, list(args), env={"COLUMNS": "200"})
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result


@pytest.fixture
def interrupted_after(monkeypatch: pytest.MonkeyPatch) -> list[RunResult]:
    """``run_scenario`` raises RunInterrupted with the results put in this list, of 3 worlds."""
    finished: list[RunResult] = []

    def fake(scenario: Any, **kwargs: Any) -> RunReport:
        raise RunInterrupted(finished, 3)

    monkeypatch.setattr(swarmbt.sim, "run_scenario", fake)
    return finished


def a_result(seed: int) -> RunResult:
    return RunResult(seed=seed, found=True, time_found=5, returned=2, return_rate=0.25, found_in_phase="search",
                     phases={"search": {"first": 0, "last": 0, "spread": 0, "robots": 4}},
                     state_digest="cd" * 32, steps_run=13)


def test_interrupted_json_is_the_usual_document_marked_interrupted(interrupted_after: list[RunResult]) -> None:
    interrupted_after.append(a_result(7))
    result = invoke("run", str(TINY), "--runs", "3", "--json")
    assert result.exit_code == 130
    document = json.loads(result.stdout)
    assert {"scenario", "runs", "summary", "provenance"} <= set(document)
    assert document["interrupted"] is True
    assert document["runs"] == [a_result(7).to_json()]
    assert document["summary"]["runs"] == 1
    assert "interrupted: 1 of 3 worlds had finished" in result.stderr


def test_interrupted_table_shows_the_finished_worlds(interrupted_after: list[RunResult]) -> None:
    interrupted_after.extend([a_result(7), a_result(9)])
    result = invoke("run", str(TINY), "--runs", "3")
    assert result.exit_code == 130
    assert "tiny: 2 worlds" in result.stdout
    assert len([line for line in result.stdout.splitlines() if re.match(r"^\W*[79]\W", line)]) == 2
    assert "interrupted: 2 of 3 worlds had finished and are shown" in result.stderr


def test_with_no_world_finished_the_document_is_still_whole(interrupted_after: list[RunResult]) -> None:
    result = invoke("run", str(TINY), "--runs", "3", "--json")
    assert result.exit_code == 130
    document = json.loads(result.stdout)
    assert document["runs"] == [] and document["interrupted"] is True
    assert document["summary"]["runs"] == 0 and document["summary"]["success_rate"] is None
    table = invoke("run", str(TINY), "--runs", "3")
    assert table.exit_code == 130 and table.stdout == ""
    assert "interrupted: 0 of 3 worlds had finished" in table.stderr


def test_a_run_that_was_not_interrupted_has_no_interrupted_key() -> None:
    result = invoke("run", str(TINY), "--steps", "3", "--json")
    assert result.exit_code == 0
    assert "interrupted" not in json.loads(result.stdout)


# -- the command, with real signals ---------------------------------------------------------------------

CHILD = """\
import sys
from pathlib import Path

import swarmbt.sim

marker = Path(sys.argv.pop(1))
step = swarmbt.sim.Simulation.step


def counted(self):
    step(self)
    if self.step_count == 2:
        marker.touch()


swarmbt.sim.Simulation.step = counted
from swarmbt.cli.app import main

sys.argv[0] = "swarmbt"
main()
"""
"""``swarmbt`` whose simulation creates a marker file after step 2, when step-1 worlds have stopped."""

SWARMBT = [sys.executable, "-m", "swarmbt.cli.app"]


def quick_worlds(scenario: Path) -> list[dict[str, Any]]:
    """What an uninterrupted run reports for the worlds that stop at step 1 (the others never do)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ScenarioWarning)  # the unused tree, there on purpose
        loaded = load_scenario(scenario, [])
    report = run_scenario(loaded, runs=len(SEEDS), seed=0, steps=2)
    quick = [r.to_json() for r in report.runs if r.steps_run == 1]
    assert 0 < len(quick) < len(SEEDS)  # both kinds of world, or the test proves nothing
    return quick


def read_until(fd: int, pattern: str, process: subprocess.Popen[bytes]) -> str:
    """What ``fd`` gives until its text (escape codes removed) matches ``pattern``."""
    text = ""
    deadline = time.monotonic() + TIMEOUT
    while not re.search(pattern, text):
        assert process.poll() is None, f"the run ended early: {text}"
        assert time.monotonic() < deadline, f"no {pattern!r} in: {text}"
        ready, _, _ = select.select([fd], [], [], 1.0)
        if ready:
            text += re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", os.read(fd, 65536).decode(errors="replace"))
    return text


def finish(process: subprocess.Popen[bytes]) -> tuple[int, str, str]:
    """Wait for the process to end: its exit code, stdout and stderr (empty when not a pipe)."""
    try:
        out, err = process.communicate(timeout=TIMEOUT)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    return process.returncode, out.decode(), (err or b"").decode()


def drain(fd: int) -> str:
    """Whatever is left to read on a pseudo-terminal whose process has ended."""
    text = ""
    while select.select([fd], [], [], 1.0)[0]:
        try:
            chunk = os.read(fd, 65536)
        except OSError:  # the other side is closed: nothing more to come
            break
        if not chunk:
            break
        text += chunk.decode(errors="replace")
    return re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", text)


@pytest.mark.slow
def test_sigint_with_json_emits_the_finished_worlds(tmp_path: Path) -> None:
    scenario = standing(tmp_path, 0.2)
    marker = tmp_path / "past-step-2"
    process = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(marker), "run", str(scenario), "--runs", "8", "--seed", "0", "--json"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )
    try:
        deadline = time.monotonic() + TIMEOUT
        while not marker.exists():
            assert process.poll() is None, process.communicate()
            assert time.monotonic() < deadline, "the run never got past step 2"
            time.sleep(0.05)
        process.send_signal(signal.SIGINT)
        code, out, err = finish(process)
    finally:
        if process.poll() is None:
            process.kill()
    assert code == 130
    document = json.loads(out)  # the whole of stdout is one document
    assert document["interrupted"] is True
    assert document["runs"] == quick_worlds(scenario)
    assert document["summary"]["runs"] == len(document["runs"])
    assert f"interrupted by SIGINT: {len(document['runs'])} of 8 worlds had finished" in err


@pytest.mark.slow
def test_sigterm_on_a_terminal_stops_the_bar_and_prints_the_finished_worlds(tmp_path: Path) -> None:
    scenario = standing(tmp_path, 0.2)
    quick = quick_worlds(scenario)
    leader, follower = os.openpty()
    env = {k: v for k, v in os.environ.items() if not k.startswith("TTY_")}  # rich's terminal overrides
    env.update(TERM="xterm", COLUMNS="200")
    process = subprocess.Popen([*SWARMBT, "run", str(scenario), "--runs", "8", "--seed", "0"],
                               stdout=subprocess.PIPE, stderr=follower, env=env)
    os.close(follower)
    try:
        shown = read_until(leader, r"simulating.*\b[1-9]\d*/10000000 steps eta", process)  # past step 1
        process.send_signal(signal.SIGTERM)
        code, out, _ = finish(process)
        rest = drain(leader)
    finally:
        if process.poll() is None:
            process.kill()
        os.close(leader)
    assert "steps eta" in shown
    assert code == 130
    seeds = [int(m) for m in re.findall(r"^\s+(\d+)\s{2,}", out, re.M)]  # a row starts with its seed
    assert seeds == [r["seed"] for r in quick]
    assert f"standing: {len(quick)} worlds" in out
    assert f"interrupted by SIGTERM: {len(quick)} of 8 worlds had finished and are shown" in rest


@pytest.mark.slow
def test_sigint_before_any_world_finished_emits_an_empty_document(tmp_path: Path) -> None:
    scenario = standing(tmp_path, 1.5)  # no food touches a robot: no world ever stops
    process = subprocess.Popen([*SWARMBT, "run", str(scenario), "--runs", "4", "--json"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        assert process.stderr is not None
        read_until(process.stderr.fileno(), r"warning: trees\.spare", process)  # loading: handlers set
        process.send_signal(signal.SIGINT)
        code, out, _ = finish(process)
    finally:
        if process.poll() is None:
            process.kill()
    assert code == 130
    document = json.loads(out)
    assert document["runs"] == [] and document["interrupted"] is True
    assert document["scenario"] == "standing" and document["summary"]["runs"] == 0
