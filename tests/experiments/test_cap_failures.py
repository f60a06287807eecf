"""The share of failures that ended on the step cap, from a results database (scripts/cap_failures.py)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

from swarmbt.experiments.caps import cap_shares
from swarmbt.experiments.executors import InProcessExecutor
from swarmbt.experiments.runner import run_sweep
from swarmbt.experiments.store import ResultsStore
from swarmbt.experiments.sweepfile import load_sweep

from .conftest import REPO
from .test_sweep_per_scenario import sweep_file

# the random walk's roles never change, so quiet_for stops its worlds; the other scenario's run
# to the cap; food 3 m out in 40 steps is found by neither
QUIET = """name: caps
scenarios: [random_walk.yaml, slower.yaml]
seeds: 3
grids:
  - swarm.robots: [6]
    world.food.distance: [3.0]
    per_scenario:
      random_walk.yaml: {steps: 40, stop.quiet_for: 5}
      slower.yaml: {steps: 30}
"""


def test_failures_stopped_by_the_cap_are_told_from_those_a_quiet_rule_stopped(tmp_path: Path) -> None:
    sweep = load_sweep(sweep_file(tmp_path, QUIET))
    db = tmp_path / "caps.sqlite"
    with ResultsStore.open(db, create=True) as store:
        run_sweep(sweep, store, InProcessExecutor())
        rows = store.rows()
    assert {(r.scenario, r.stopped_by) for r in rows} == {("random_walk", "quiet_for"), ("slower", "steps")}
    shares = cap_shares(rows)
    assert [(s.scenario, s.robots, s.runs, s.failures, s.failures_on_cap, s.share) for s in shares] == [
        ("random_walk", 6, 3, 3, 0, 0.0), ("slower", 6, 3, 3, 3, 1.0),
    ]
    spec = importlib.util.spec_from_file_location("cap_failures", REPO / "scripts" / "cap_failures.py")
    assert spec is not None and spec.loader is not None
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    text = script.table(str(db))
    assert "| random_walk | 6 | 3 | 3 | 0 | 0 % |" in text and "| slower | 6 | 3 | 3 | 3 | 100 % |" in text
