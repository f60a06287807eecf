"""``Simulation.step`` is the stages docs/architecture.md "One step" lists, as methods, in order."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from swarmbt.sim import Simulation
from tests.world.helpers import factory, scenario, wander

ARCHITECTURE = Path(__file__).resolve().parents[2] / "docs" / "architecture.md"


def _documented_stages() -> list[str]:
    text = ARCHITECTURE.read_text(encoding="utf-8")
    section = text.split("## One step", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"^\d+\. \*\*(\w+)\*\*", section, flags=re.MULTILINE)


def test_a_step_runs_each_documented_stage_once_in_the_documented_order(monkeypatch: pytest.MonkeyPatch) -> None:
    stages = _documented_stages()
    assert stages[0] == "faults" and stages[-1] == "record" and len(stages) == 9
    called: list[str] = []
    for name in stages:
        method = getattr(Simulation, f"_stage_{name}")
        assert method.__doc__, f"stage {name} has no docstring"

        def spy(self: Simulation, s: object, _name: str = name, _method: object = method) -> None:
            called.append(_name)
            _method(self, s)  # type: ignore[operator]

        monkeypatch.setattr(Simulation, f"_stage_{name}", spy)
    sim = Simulation(scenario(steps=2), {"t": None}, [0, 1], runner_factory=factory(wander))
    sim.step()
    assert called == stages
    assert sim.step_count == 1
