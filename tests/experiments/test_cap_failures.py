"""The share of failures that ended on the step cap, from a results database (scripts/cap_failures.py)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

from swarmbt.experiments.caps import cap_points, cap_shares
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


LONGER = QUIET.replace("name: caps", "name: longer").replace("{steps: 30}", "{steps: 400}")


def test_a_longer_cap_counts_the_worlds_it_turned_into_finds_seed_for_seed(tmp_path: Path) -> None:
    # the slower random walk finds food 3 m out in none of 3 worlds by step 30, in some by step 400
    short_db, long_db = tmp_path / "short.sqlite", tmp_path / "long.sqlite"
    for text, db in ((QUIET, short_db), (LONGER, long_db)):
        with ResultsStore.open(db, create=True) as store:
            run_sweep(load_sweep(sweep_file(tmp_path, text)), store, InProcessExecutor())
    with ResultsStore.open(short_db) as a, ResultsStore.open(long_db) as b:
        short, longer = a.rows(), b.rows()
    points = {p.scenario: p for p in cap_points(short, longer)}
    slower = points["slower"]
    assert (slower.robots, slower.distance, slower.seeds) == (6, 3.0, 3)
    assert (slower.cap, slower.found, slower.longer) == (30, 0, 400)
    found_late = sum(r.found for r in longer if r.scenario == "slower")
    assert slower.found_longer == found_late and slower.late == found_late
    assert found_late > 0, "the test needs a world the longer cap lets find the food"
    # the quiet rule stopped the random walk's worlds alike under both files: nothing changes
    walk = points["random_walk"]
    assert (walk.found, walk.found_longer, walk.late) == (0, 0, 0)
