"""``swarmbt bench``: the command runs end to end and its JSON carries the contract keys.

Tiny sizes keep it to a few seconds; the figures themselves are not asserted (benchmarks report,
they do not pass or fail), only that every one of them was measured.
"""

from __future__ import annotations

import json
import math
from typing import Any

import typer
from typer.testing import CliRunner

from swarmbt.cli.bench import bench

TINY = ["--json", "--quick", "--worlds", "2", "--robots", "6", "--crowd", "12"]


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


def test_json_has_the_contract_keys_as_positive_numbers() -> None:
    doc = json.loads(_run(*TINY).stdout)
    for key in ("executor_speedup_1x20", "executor_speedup_100x20", "world_step_ratio_100x20"):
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
    assert doc["machine"]["cpus"] >= 1


def test_table_names_every_tree_and_the_targets() -> None:
    out = _run(*TINY[1:]).stdout
    for name in ("gradient", "sweeper", "adaptive_sweeper", "random_walk", "executor_speedup_100x20", "≥ 200×"):
        assert name in out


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
