"""A user's own node, defined in a module outside the package, runs from YAML in both executors."""

from __future__ import annotations

import importlib.metadata
import textwrap
from pathlib import Path

import numpy as np
import pytest

from swarmbt.bt.node import Registry
from swarmbt.errors import ScenarioError
from swarmbt.scenario.loader import load_scenario_text
from swarmbt.sim import run_seeds

MODULE = '''
import numpy as np
from pydantic import Field
from swarmbt.bt import status
from swarmbt.bt.node import Node, NodeParams


class Circle(Node):
    """Drive in a circle, turning left by a random amount each step."""

    name = "circle"

    class Params(NodeParams):
        speed: float = Field(default=0.5, gt=0, le=1, description="fraction of max_speed")

    def update(self, ctx, idx):
        turn = 0.5 * ctx.uniform(self.stream, idx)
        v = self.params.speed * ctx.hardware.max_speed
        ctx.set_motion(idx, v * np.cos(turn), v * np.sin(turn))
        return np.full(len(idx), status.RUNNING, dtype=np.int8)
'''

SCENARIO = """
name: user-node
steps: 80
swarm: {robots: 6, pullers: 0}
phases: {initial: go, go: {tree: go}}
trees:
  go:
    selector:
      - sequence: [at_food, pick_up_food]
      - "my_circle_nodes:Circle": {speed: 0.8}
"""


@pytest.fixture()
def user_module(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    (tmp_path / "my_circle_nodes.py").write_text(textwrap.dedent(MODULE))
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path


def test_user_node_by_import_path_runs_identically_in_both_executors(user_module: Path) -> None:
    sc = load_scenario_text(SCENARIO)
    batched = run_seeds(sc.model, sc.trees, [1, 2], executor="batched")
    oracle = run_seeds(sc.model, sc.trees, [1, 2], executor="py_trees")
    assert [r.state_digest for r in batched] == [r.state_digest for r in oracle]
    assert batched[0].state_digest != batched[1].state_digest


def test_user_node_moves_the_robots(user_module: Path) -> None:
    from swarmbt.sim import Simulation

    sc = load_scenario_text(SCENARIO)
    sim = Simulation(sc.model, sc.trees, [3])
    start = sim.pos.copy()
    sim.run()
    moved = np.hypot(*(sim.pos - start)[0].T)
    assert (moved > 0.1).all()


def test_user_node_parameters_are_checked_like_any_other(user_module: Path) -> None:
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(SCENARIO.replace("{speed: 0.8}", "{sped: 0.8}"))
    assert "sped" in str(err.value)
    assert err.value.location.line is not None


def test_a_module_that_does_not_exist_is_a_clear_error() -> None:
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(SCENARIO.replace("my_circle_nodes:Circle", "no_such_module_xyz:Circle"))
    assert "no_such_module_xyz" in str(err.value)


def test_entry_point_group_registers_user_nodes(user_module: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    ep = importlib.metadata.EntryPoint(name="circle", value="my_circle_nodes:Circle", group="swarmbt.behaviors")

    def fake_entry_points(*, group: str):
        return [ep] if group == "swarmbt.behaviors" else []

    monkeypatch.setattr("swarmbt.bt.node.importlib.metadata.entry_points", fake_entry_points)
    registry = Registry()
    assert "circle" in registry.names()
    assert registry.get("circle").__name__ == "Circle"


@pytest.mark.parametrize("ref", [":", "pkg:", ":Node", "a b:C", "pkg:not-a-name"])
def test_malformed_node_references_are_scenario_errors(ref: str) -> None:
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(SCENARIO.replace('"my_circle_nodes:Circle"', f'"{ref}"'))
    assert "package.module:Class" in str(err.value)
