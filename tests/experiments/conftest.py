"""Shared pieces of the experiment tests: the small sweep files, a CLI runner, reference rows."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from swarmbt.experiments.executors import InProcessExecutor
from swarmbt.experiments.runner import run_sweep
from swarmbt.experiments.store import ResultsStore
from swarmbt.experiments.sweepfile import load_sweep

from .driver import build

HERE = Path(__file__).parent
DATA = HERE / "data"
TINY = DATA / "tiny.yaml"
SLOW = DATA / "slow.yaml"
DRIVER = HERE / "driver.py"
REPO = HERE.parent.parent

Key = tuple[str, int, str]


def invoke(*args: str) -> Any:
    """Run the experiment commands in this process; the result has exit_code, stdout, stderr."""
    result = CliRunner().invoke(build(), list(args), env={"COLUMNS": "200"})
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    return result


def cli_process(*args: str, **popen: Any) -> subprocess.Popen[str]:
    """The experiment commands in a child process (its own session, so it can be killed whole)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]))
    return subprocess.Popen(
        [sys.executable, str(DRIVER), *args],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        **popen,
    )


def digests(db: Path) -> set[Key]:
    """(scenario hash, seed, state digest) of every run in ``db``: what must match across executors."""
    with ResultsStore.open(db) as store:
        return {(r.scenario_hash, r.seed, r.state_digest) for r in store.rows()}


@pytest.fixture(scope="session")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Callable[[Path], set[Key]]:
    """The rows of an uninterrupted, in-process run of a sweep file (computed once per file)."""
    cache: dict[Path, set[Key]] = {}

    def rows(sweep_file: Path) -> set[Key]:
        if sweep_file not in cache:
            db = tmp_path_factory.mktemp("reference") / "ref.sqlite"
            sweep = load_sweep(sweep_file)
            with ResultsStore.open(db, create=True) as store:
                outcome = run_sweep(sweep, store, InProcessExecutor())
            assert outcome.done == sweep.runs
            cache[sweep_file] = digests(db)
        return cache[sweep_file]

    return rows
