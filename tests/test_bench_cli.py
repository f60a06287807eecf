"""``swarmbt bench``: the command runs end to end and its JSON carries the contract keys.

Tiny sizes keep it to a few seconds; the figures themselves are not asserted (benchmarks report,
they do not pass or fail), only that every one of them was measured.
"""

from __future__ import annotations

import json
import math
from typing import Any

import pytest
import typer
from typer.testing import CliRunner

from swarmbt.cli.bench import bench

TINY = ["--json", "--quick", "--worlds", "2", "--robots", "6", "--crowd", "12", "--scale", "30", "40"]


def _app() -> typer.Typer:
    app = typer.Typer()
    app.command("bench")(bench)
    app.command("unused")(lambda: None)  # two commands: typer then dispatches by name
    return app


def _run(*args: str) -> Any:
    result = CliRunner().invoke(_app(), ["bench", *args], env={"COLUMNS": "200"})
    assert result.exit_code == 0, (result.output, result.exception)
    return result


def _positive(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value) and value > 0


@pytest.mark.slow
def test_json_has_the_contract_keys_as_positive_numbers() -> None:
    doc = json.loads(_run(*TINY).stdout)
    for key in ("executor_speedup_1x20", "executor_speedup_100x20", "world_step_ratio_100x20",
                "occlusion_ratio_1x1000"):
        assert _positive(doc[key]), (key, doc[key])
    assert doc["quick"] is True
    assert doc["sizes"]["100x20"] == {"worlds": 2, "robots": 6}
    assert doc["sizes"]["1x1000"] == {"worlds": 1, "robots": 12}
    for label in ("1x20", "100x20"):
        batch = doc["executor"][label]
        assert set(batch["trees"]) == {"gradient", "sweeper", "adaptive_sweeper", "random_walk"}
        for tree in batch["trees"].values():
            assert _positive(tree["batched_ms"]) and _positive(tree["py_trees_ms"])
            assert tree["speedup"] == tree["py_trees_ms"] / tree["batched_ms"]
        total_b = sum(t["batched_ms"] for t in batch["trees"].values())
        total_p = sum(t["py_trees_ms"] for t in batch["trees"].values())
        assert math.isclose(doc[f"executor_speedup_{label}"], total_p / total_b)
    for step in doc["world_step"].values():
        assert _positive(step["step_ms"]) and _positive(step["floor_ms"]) and _positive(step["ratio"])
    assert doc["sizes"]["scale"] == {"1x1000": {"worlds": 1, "robots": 30}, "1x10000": {"worlds": 1, "robots": 40}}
    for label, robots in (("1x1000", 30), ("1x10000", 40)):
        case = doc["scale"][label]
        assert case["robots"] == robots and _positive(case["peak_rss_mb"])
        for tree in ("gradient", "sweeper"):
            assert _positive(case[tree]["step_ms"]) and _positive(case[tree]["floor_ms"])
            assert case[tree]["step_ms"] >= case[tree]["floor_ms"]
    assert doc["sizes"]["occlusion"] == {"worlds": 1, "robots": 30, "segments": 100}
    occlusion = doc["occlusion"]
    assert occlusion["ratio"] == occlusion["on_ms"] / occlusion["off_ms"]
    assert occlusion["links_heard"]["on"] < occlusion["links_heard"]["off"]  # the walls stopped some
    assert doc["machine"]["cpus"] >= 1


@pytest.mark.slow
def test_table_names_every_tree_and_the_targets() -> None:
    out = _run(*TINY[1:]).stdout
    for name in ("gradient", "sweeper", "adaptive_sweeper", "random_walk", "executor_speedup_100x20", "≥ 300×",
                 "world_step_ratio_1x20", "≤ 10", "world_step_ratio_100x20", "≤ 1.6",
                 "scale 1x1000 sweeper: step / floor", "≤ 2.5", "scale 1x10000 gradient: step / floor",
                 "1 × 30", "1 × 40", "scale 1x10000: peak MiB", "≤ 1024", "occlusion_ratio_1x1000"):
        assert name in out


@pytest.mark.slow
def test_batched_ticks_script_times_every_tree_at_every_checkpoint() -> None:
    import importlib.util
    from pathlib import Path

    from swarmbt.bench import CHECKPOINTS

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "batched_ticks.py"
    spec = importlib.util.spec_from_file_location("batched_ticks", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    trees = module.batched_ticks(worlds=1, ticks=2, robots=6)
    assert set(trees) == {"gradient", "sweeper", "adaptive_sweeper", "random_walk"}
    assert all(len(v) == len(CHECKPOINTS) and all(_positive(x) for x in v) for v in trees.values())


def test_executor_benchmark_is_void_when_the_executors_disagree(monkeypatch: Any) -> None:
    import numpy as np
    import pytest

    from swarmbt import bench
    from swarmbt.errors import SwarmBTError

    real = bench.build_runner

    class Wrong:
        """A py_trees runner that reports every robot's status one off."""

        def __init__(self, inner: Any) -> None:
            self.inner = inner

        def tick(self, ctx: Any, idx: Any) -> Any:
            return np.asarray(self.inner.tick(ctx, idx)) % 3 + 1

    def build(kind: str, *args: Any, **kwargs: Any) -> Any:
        runner = real(kind, *args, **kwargs)
        return Wrong(runner) if kind == "py_trees" else runner

    case = next(c for c in bench.paper_tree_cases(robots=6) if c.tree == "random_walk")
    assert bench.executor_tree(case, 1, checkpoints=(2,), ticks_batched=3, ticks_py_trees=2)["speedup"] > 0
    monkeypatch.setattr(bench, "build_runner", build)
    with pytest.raises(SwarmBTError, match="disagree"):
        bench.executor_tree(case, 1, checkpoints=(2,), ticks_batched=3, ticks_py_trees=2)


def test_only_the_compared_ticks_are_kept() -> None:
    import numpy as np

    from swarmbt import bench
    from swarmbt.bt.runner import build_runner
    from swarmbt.sim import Simulation

    case = next(c for c in bench.paper_tree_cases(robots=6) if c.tree == "random_walk")
    loaded = case.scenario
    sim = Simulation(loaded.model, loaded.trees, [0], steps=10**9)
    sim.step()
    assert sim.last_ctx is not None
    runners = {kind: build_runner(kind, loaded.trees[case.tree], rows=sim.rows, tree_name=case.tree,
                                  world=sim.world_info) for kind in ("batched", "py_trees")}
    saved = bench._snapshot(sim.bb)
    seconds, seen = bench._time_ticks(runners, {"batched": 7, "py_trees": 3}, sim.last_ctx,
                                      np.arange(sim.rows), saved, rounds=3)
    assert [len(seconds[k]) for k in ("batched", "py_trees")] == [7, 3]
    assert [len(seen[k]) for k in ("batched", "py_trees")] == [3, 3]
    assert seen["batched"] == seen["py_trees"]


def test_large_worlds_space_their_start_cluster_by_the_radio_range() -> None:
    # a robot of the start cluster hears about as many neighbours whatever the range: the spacing
    # is a fixed share of it, and the shipped scenarios' range is the one the bench reads
    from swarmbt.bench import scaled, scenarios_dir
    from swarmbt.scenario.loader import load_scenario

    assert "swarm.start_spacing=0.3" in scaled(1000, 1.0)
    assert "swarm.start_spacing=0.45" in scaled(1000, 1.5)
    shipped = load_scenario(scenarios_dir() / "gradient.yaml", []).model.swarm.comm_range
    loaded = load_scenario(scenarios_dir() / "gradient.yaml", scaled(1000, shipped))
    assert loaded.model.swarm.start_spacing == pytest.approx(0.3 * shipped)
    assert loaded.model.swarm.robots == 1000


def test_large_is_opt_in_and_asks_for_the_largest_world() -> None:
    from swarmbt.bench import LARGE_ROBOTS
    from swarmbt.cli.bench import _settings
    from swarmbt.scenario.model import MAX_ROBOTS

    assert LARGE_ROBOTS == MAX_ROBOTS == 100_000
    assert _settings(False, 100, 20, 1000, (1000, 10000)).large == 0
    assert _settings(True, 100, 20, 1000, (1000, 10000), large=True).large == LARGE_ROBOTS


def test_the_large_world_loads_with_its_start_cluster_inside_the_arena() -> None:
    from swarmbt.bench import LARGE_ROBOTS, SCALE_TREES, scaled, scenarios_dir
    from swarmbt.scenario.loader import load_scenario

    for tree in SCALE_TREES:
        loaded = load_scenario(scenarios_dir() / f"{tree}.yaml", scaled(LARGE_ROBOTS, 1.5))
        assert loaded.model.swarm.robots == LARGE_ROBOTS


def test_a_scale_step_is_timed_after_its_warm_up() -> None:
    from swarmbt.bench import scale_step

    figures = scale_step("gradient", 30, steps=2, warmup=4)
    assert figures["warmup"] == 4 and figures["steps"] == 2 and _positive(figures["steps_per_s"])
