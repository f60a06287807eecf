"""A sweep on a Dask cluster started as clusters start one: ``dask scheduler`` and two ``dask worker``
processes from the command line, on loopback; one worker is killed (SIGKILL) while it runs a unit.

The sweep must end with exactly the rows the same sweep gives on a process pool: none lost to the
dead worker, none written twice by a unit that ran again elsewhere.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from swarmbt.experiments.sweepfile import load_sweep

from .conftest import REPO, SLOW, cli_process, invoke

distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed (swarmbt[dask])")

START_TIMEOUT = 30.0  # seconds for the scheduler file, the workers and the first stored row
SWEEP_TIMEOUT = 90.0  # seconds for the whole sweep after the kill
RESULT_COLUMNS = (
    "sweep", "scenario", "scenario_file", "scenario_hash", "grid", "food_distance", "seed", "steps", "found",
    "time_found", "returned", "return_rate", "found_in_phase", "phases", "state_digest", "steps_run", "switches",
    "faults", "settling", "phase_changes", "stopped_by", "food",
)
"""Every column of the runs table but the row id and the time and version it was written with."""


def dask_command() -> str | None:
    """The ``dask`` program of this interpreter's environment, else the one on PATH."""
    beside = Path(sys.executable).parent / "dask"
    return str(beside) if beside.is_file() else shutil.which("dask")


def result_rows(db: Path) -> list[tuple[object, ...]]:
    """Every run's result columns, sorted: a run stored twice would appear twice."""
    with sqlite3.connect(db) as conn:
        return sorted(conn.execute(f"SELECT {', '.join(RESULT_COLUMNS)} FROM runs").fetchall(), key=repr)


def stored_runs(db: Path) -> int:
    if not db.exists():
        return 0
    try:
        with sqlite3.connect(db, timeout=1.0) as conn:
            return int(conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0])
    except sqlite3.OperationalError:  # the sweep has not created the table yet
        return 0


def wait_for(what: str, ready: object, timeout: float, *watched: subprocess.Popen[str]) -> None:
    deadline = time.monotonic() + timeout
    while not ready():  # type: ignore[operator]
        for proc in watched:
            if proc.poll() is not None:
                raise AssertionError(f"{proc.args} exited ({proc.returncode}) before {what}")
        if time.monotonic() > deadline:
            raise AssertionError(f"no {what} after {timeout:.0f} s")
        time.sleep(0.1)


def stop(proc: subprocess.Popen[str]) -> None:
    """Kill ``proc``'s whole session (it was started in its own) and reap it."""
    if proc.poll() is None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    with contextlib.suppress(subprocess.TimeoutExpired):  # a process SIGKILL did not end: leave it
        proc.communicate(timeout=10)


@pytest.fixture
def cluster(tmp_path: Path) -> Iterator[tuple[str, list[subprocess.Popen[str]]]]:
    """A scheduler and two single-threaded workers (no nanny, so a killed worker stays dead)."""
    dask = dask_command()
    if dask is None:
        pytest.skip("the dask command line (pip install 'swarmbt[dask]') is not installed")
    scheduler_file = tmp_path / "scheduler.json"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]))
    common = {"env": env, "cwd": tmp_path, "stdout": subprocess.PIPE, "stderr": subprocess.STDOUT, "text": True,
              "start_new_session": True}
    started: list[subprocess.Popen[str]] = []
    try:
        scheduler = subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", str(scheduler_file)],
            **common,  # type: ignore[call-overload]
        )
        started.append(scheduler)
        wait_for("scheduler file", scheduler_file.exists, START_TIMEOUT, scheduler)
        wait_for("scheduler address", lambda: json.loads(scheduler_file.read_text() or "{}").get("address"),
                 START_TIMEOUT, scheduler)
        address = json.loads(scheduler_file.read_text())["address"]
        workers = [
            subprocess.Popen(
                [dask, "worker", "--scheduler-file", str(scheduler_file), "--nworkers", "1", "--nthreads", "1",
                 "--no-nanny", "--no-dashboard", "--host", "127.0.0.1", "--name", f"w{i}"],
                **common,  # type: ignore[call-overload]
            )
            for i in range(2)
        ]
        started.extend(workers)
        with distributed.Client(address, timeout=START_TIMEOUT) as client:
            client.wait_for_workers(2, timeout=START_TIMEOUT)
        yield address, workers
    finally:
        for proc in reversed(started):
            stop(proc)


@pytest.mark.slow
def test_a_command_line_cluster_loses_no_runs_to_a_killed_worker(
    tmp_path: Path, cluster: tuple[str, list[subprocess.Popen[str]]]
) -> None:
    address, workers = cluster
    sweep = load_sweep(SLOW)
    db = tmp_path / "dask.sqlite"
    run = cli_process("sweep", str(SLOW), "--db", str(db), "--dask", address, "--chunk", "1", cwd=tmp_path)
    try:
        wait_for("stored run", lambda: stored_runs(db) > 0, START_TIMEOUT, run)
        with distributed.Client(address, timeout=START_TIMEOUT) as client:
            pids = client.run(os.getpid)
            busy = [w for w, keys in client.processing().items() if keys]
        ours = {p.pid: p for p in workers}
        target = next((pids[w] for w in busy if pids.get(w) in ours), None)
        assert target is not None, f"no worker was running a unit (busy: {busy}, pids: {pids})"
        assert stored_runs(db) < sweep.runs, "the sweep ended before a worker could be killed"
        os.kill(target, signal.SIGKILL)
        ours[target].wait(timeout=10)
        out, err = run.communicate(timeout=SWEEP_TIMEOUT)
    finally:
        stop(run)
    assert run.returncode == 0, (out, err)
    pool_db = tmp_path / "pool.sqlite"
    result = invoke("sweep", str(SLOW), "--db", str(pool_db), "--workers", "2", "--chunk", "1")
    assert result.exit_code == 0, result.stderr
    rows = result_rows(db)
    assert len(rows) == sweep.runs
    assert rows == result_rows(pool_db)
