"""Every world hears through the pair lists, whatever its size, and the built-in nodes read only them.

The paper's scenarios run with every ``DeprecationWarning`` an error: no built-in node or world
stage reads the deprecated (rows, n) matrices of ``ctx.radio``. Worlds of a few hundred robots
freeze when stopped and give the same digests alone and on both executors; the CLI runs a
1,000-robot and a 10,000-robot world for a few steps.
"""

from __future__ import annotations

import json
import warnings
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from swarmbt.bt import context
from swarmbt.cli.app import app
from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import Simulation, run_seeds
from tests.shipped import ROOT

ROBOTS = 260


def _scaled(robots: int) -> list[str]:
    """Overrides for a swarm of ``robots``: the start cluster at 0.3 m, the arena grown with it."""
    return [f"swarm.robots={robots}", "swarm.start_spacing=0.3", f"world.arena_radius={5.0 * (robots / 20) ** 0.5:.1f}"]


def _loaded(name: str, *extra: str) -> Any:
    return load_scenario(ROOT / "scenarios" / f"{name}.yaml", [*_scaled(ROBOTS), *extra])


def _digests(loaded: Any, seeds: list[int], steps: int, executor: str = "batched") -> list[str]:
    results = run_seeds(loaded.model, loaded.trees, seeds, steps=steps, executor=executor)
    return [r.state_digest for r in results]


@pytest.mark.parametrize(("name", "executor", "steps"), [("gradient", "batched", 60), ("sweeper", "batched", 60),
                                                         ("adaptive", "batched", 60), ("adaptive", "py_trees", 8)])
def test_the_paper_scenarios_read_no_deprecated_radio_matrix(
    name: str, executor: str, steps: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(context, "_WARNED", set())  # every attribute would warn afresh
    loaded = load_scenario(ROOT / "scenarios" / f"{name}.yaml", ["swarm.message_loss=0.1"])
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        results = run_seeds(loaded.model, loaded.trees, [0, 1], steps=steps, executor=executor)
    assert [r.steps_run for r in results] == [steps, steps]


def test_the_trees_do_something_in_those_steps() -> None:
    loaded = _loaded("gradient")
    sim = Simulation(loaded.model, loaded.trees, [0], steps=40)
    sim.run()
    roles = np.bincount(sim.bb["role"], minlength=2)
    assert roles[0] > 0 and roles[1] > 0  # walkers became beacons (or beacons walkers)
    assert (sim.bb["nest_gradient"] > 1).any()  # the gradient spread over more than one hop
    moved = np.hypot(*(sim.pos[0] - Simulation(loaded.model, loaded.trees, [0]).pos[0]).T)
    assert (moved > 0.1).sum() > ROBOTS // 4


@pytest.mark.slow
def test_a_world_stopped_mid_run_is_frozen_and_the_others_are_as_alone() -> None:
    loaded = _loaded("gradient", "swarm.message_loss=0.2")
    sim = Simulation(loaded.model, loaded.trees, [3, 4, 5], steps=30)
    for t in range(30):
        if t == 10:
            sim.active[1] = False
            frozen = sim.pos[1].copy()
        sim.step()
    assert np.array_equal(sim.pos[1], frozen)
    alone = Simulation(loaded.model, loaded.trees, [5], steps=30)
    alone.run()
    assert alone.digest(0) == sim.digest(2)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["gradient", "sweeper"])
def test_the_executors_agree_on_a_world_of_a_few_hundred_robots(name: str) -> None:
    loaded = _loaded(name)
    batched = _digests(loaded, [2], 8)
    assert _digests(loaded, [2], 8, executor="py_trees") == batched


def _cli_run(robots: int, steps: int) -> dict[str, Any]:
    args = ["run", str(ROOT / "scenarios" / "gradient.yaml"), "--steps", str(steps), "--json"]
    for item in _scaled(robots):
        args += ["--set", item]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    doc: dict[str, Any] = json.loads(result.stdout)
    return doc


def test_the_cli_runs_a_thousand_robot_world() -> None:
    doc = _cli_run(1000, 3)
    (run,) = doc["runs"]
    assert run["steps_run"] == 3
    assert len(run["state_digest"]) == 64


@pytest.mark.slow
def test_the_cli_runs_a_ten_thousand_robot_world() -> None:
    doc = _cli_run(10_000, 3)
    (run,) = doc["runs"]
    assert run["steps_run"] == 3
    assert len(run["state_digest"]) == 64
    assert doc["scenario"] == "gradient"
