"""The gallery's colonies that switch back: each takes its news back with ``lower_flood`` and so
switches phase a few times per robot, not every step. Every check runs over ten seeds in one batch
and counts worlds, since a single world may stall (the gradient algorithm's all-beacon field)."""

from __future__ import annotations

from pathlib import Path

import pytest

from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import run_seeds

GALLERY = Path(__file__).resolve().parents[1] / "scenarios" / "gallery"
SEEDS = list(range(10))


def _occurrences(switches: list[dict[str, object]], src: str, dst: str) -> int:
    return sum(1 for s in switches if s["from"] == src and s["to"] == dst)


@pytest.mark.slow
def test_the_colony_exploits_one_source_searches_again_and_exploits_the_second() -> None:
    sc = load_scenario(GALLERY / "switch_back_when_food_runs_out.yaml")
    runs = run_seeds(sc.model, sc.trees, SEEDS, steps=1400)
    twice = [r.seed for r in runs if _occurrences(r.switches, "search", "exploit") >= 2]
    both = [r.seed for r in runs if all(f["returned"] > 0 for f in r.food)]
    emptied = [r.seed for r in runs if r.stopped_by == "food_gone"]
    assert len(twice) >= 8, twice
    assert len(both) >= 7, both
    assert len(emptied) >= 7, emptied
    # search -> exploit -> search -> exploit (-> search once the second is gone): nobody alternates
    assert max(r.phase_changes["max"] for r in runs) <= 4


@pytest.mark.slow
def test_the_fixed_ping_pong_returns_food_without_switching_every_step() -> None:
    sc = load_scenario(GALLERY / "ping_pong_fixed.yaml")
    runs = run_seeds(sc.model, sc.trees, SEEDS, steps=2000)
    fed = [r.seed for r in runs if r.returned > 0]
    assert len(fed) >= 7, fed
    # each phase lasts at least 100 steps before a robot may leave it: at most 2000 / 300 round trips,
    # and in practice a handful of changes (the user's scenario: hundreds)
    assert max(r.phase_changes["max"] for r in runs) <= 8
    assert sum(r.phase_changes["mean"] for r in runs) / len(runs) <= 4


@pytest.mark.slow
def test_both_executors_agree_across_the_lowered_news() -> None:
    """Seed 1 lowers 'found' at step 309 and the colony is back in search by 310."""
    sc = load_scenario(GALLERY / "switch_back_when_food_runs_out.yaml")
    batched = run_seeds(sc.model, sc.trees, [1], executor="batched", steps=312)
    oracle = run_seeds(sc.model, sc.trees, [1], executor="py_trees", steps=312)
    assert _occurrences(batched[0].switches, "exploit", "search") == 1
    assert [r.state_digest for r in batched] == [r.state_digest for r in oracle]
