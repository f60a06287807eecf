"""validate warns about two switch rules, A → B and B → A, that can hold at once with nothing to
stop a robot switching back and forth; an ``in_phase_for`` guard on either silences it."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

import pytest
import yaml

from swarmbt.errors import ScenarioWarning
from swarmbt.scenario.loader import load_scenario, load_scenario_text

ROOT = Path(__file__).resolve().parents[1]
_FILES = sorted((ROOT / "scenarios").glob("*.yaml")) + sorted((ROOT / "scenarios" / "gallery").glob("*.yaml"))
SHIPPED = [p for p in _FILES if not p.name.endswith("-sweep.yaml")]  # sweep files are not scenarios


def _notes(there: Any, back: Any) -> list[str]:
    data = {
        "name": "two",
        "signals": {"g": {"gradient": {"source": "at_nest"}}, "f": {"flood": {}}},
        "phases": {
            "initial": "a",
            "a": {"tree": "random_walk", "switch": [{"to": "b", "when": there}]},
            "b": {"tree": "random_walk", "switch": [{"to": "a", "when": back}]},
        },
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ScenarioWarning)
        return [n for n in load_scenario_text(yaml.safe_dump(data)).warnings if "back and forth" in n]


def test_the_users_ping_pong_scenario_warns() -> None:
    with pytest.warns(ScenarioWarning, match="gradient → search .* search → gradient .* back and forth"):
        load_scenario(ROOT / "tests" / "scenarios" / "ping_pong.yaml")


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_no_shipped_scenario_warns(path: Path) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ScenarioWarning)
        loaded = load_scenario(path)
    assert not [n for n in loaded.warnings if "back and forth" in n]


@pytest.mark.parametrize(("there", "back"), [
    ({"signal": "g", "zero_for": 20}, {"flood": "f"}),
    ({"flood": "f"}, {"signal": "g", "above": 2}),
    ({"any": [{"flood": "f"}, {"in_phase_for": 30}]}, {"flood": "f"}),  # one branch unguarded
    ({"not": {"in_phase_for": 30}}, {"flood": "f"}),  # holds on entry
    ({"flood": "f"}, {"all": [{"flood": "f"}, {"in_phase_for": 0}]}),  # 0 steps is no guard
])
def test_rules_that_can_both_hold_warn(there: Any, back: Any) -> None:
    assert len(_notes(there, back)) == 1


@pytest.mark.parametrize(("there", "back"), [
    ({"all": [{"signal": "g", "zero_for": 20}, {"in_phase_for": 50}]}, {"flood": "f"}),  # guarded there
    ({"flood": "f"}, {"in_phase_for": 10}),  # guarded back
    ({"any": [{"all": [{"flood": "f"}, {"in_phase_for": 5}]}, {"in_phase_for": 30}]}, {"flood": "f"}),
    ({"flood": "f"}, {"not": {"flood": "f"}}),  # cannot hold at once
    ({"signal": "g", "zero_for": 3}, {"signal": "g", "nonzero_for": 3}),
    ({"signal": "g", "above": 4}, {"signal": "g", "below": 5}),
    ({"all": [{"flood": "f"}, {"signal": "g", "above": 1}]}, {"not": {"flood": "f"}}),
])
def test_guarded_or_exclusive_rules_do_not_warn(there: Any, back: Any) -> None:
    assert _notes(there, back) == []
