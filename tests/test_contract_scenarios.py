"""Every shipped scenario loads, validates, shows its trees, and runs a few steps on both executors
with identical results."""

from __future__ import annotations

from pathlib import Path

import pytest

from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import run_seeds
from tests.shipped import scenario_files


# every shipped scenario runs in the slow tier (the fast one only loads them: tests/test_doc_links.py
# validates each, and the paper's four are checked for their phase names below)
@pytest.mark.slow
@pytest.mark.parametrize("path", scenario_files(), ids=lambda p: p.stem)
def test_scenario_runs_identically_on_both_executors(path: Path) -> None:
    sc = load_scenario(path)
    batched = run_seeds(sc.model, sc.trees, [3, 4], executor="batched", steps=60)
    oracle = run_seeds(sc.model, sc.trees, [3, 4], executor="py_trees", steps=60)
    assert [r.state_digest for r in batched] == [r.state_digest for r in oracle]
    assert all(r.steps_run == 60 or r.found for r in batched)


def test_the_paper_scenarios_are_shipped_with_the_paper_phase_names() -> None:
    names = {p.stem: p for p in scenario_files()}
    for stem in ("gradient", "sweeper", "random_walk", "adaptive"):
        assert stem in names
    adaptive = load_scenario(names["adaptive"])
    assert list(adaptive.model.phases.phases) == ["gradient", "sweeper", "random_walk"]
    assert adaptive.model.phases.initial == "gradient"
