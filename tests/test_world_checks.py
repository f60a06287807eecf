"""The world's geometry is checked when a scenario loads: each mistake is reported at its own key."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from swarmbt.errors import ScenarioError
from swarmbt.scenario.explain import ScenarioErrors
from swarmbt.scenario.loader import load_scenario_text
from swarmbt.world.arena import disc_problem
from swarmbt.world.layout import scatter, start_poses

HEAD = """\
name: room
phases:
  initial: only
  only:
    tree: still
trees:
  still: hold_position
"""


def _text(world: str, swarm: str = "", robots: int = 7) -> str:
    """A scenario: HEAD, then ``swarm:`` (line 9 on) with ``swarm`` lines, then ``world:`` lines."""
    return HEAD + f"swarm:\n  robots: {robots}\n  pullers: 0\n" + swarm + "world:\n" + world


def _error(world: str, swarm: str = "", robots: int = 7) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(_text(world, swarm, robots), filename="room.yaml")
    err = info.value
    return err.errors[0] if isinstance(err, ScenarioErrors) else err


def test_a_self_intersecting_arena_is_reported_at_its_polygon() -> None:
    err = _error("  arena: {polygon: [[-2, -2], [2, 2], [2, -2], [-2, 2]]}\n")
    assert "crosses itself" in err.message and "edge 0" in err.message
    assert tuple(err.path) == ("world", "arena", "polygon")
    assert err.location.file == "room.yaml" and err.location.line == 12


def test_a_self_intersecting_obstacle_is_reported_at_its_polygon() -> None:
    err = _error("  obstacles:\n    - {circle: {at: [2, 2], radius: 0.2}}\n"
                 "    - {polygon: [[1, 1], [2, 1], [1, 2], [2, 2]]}\n")
    assert "crosses itself" in err.message
    assert tuple(err.path) == ("world", "obstacles", 1, "polygon")
    assert err.location.line == 14


def test_an_obstacle_outside_the_arena_is_refused() -> None:
    err = _error("  arena: {rectangle: {width: 4, height: 3}}\n"
                 "  obstacles:\n    - {segment: [[0, 0], [2.5, 0]]}\n")
    assert "obstacle 0" in err.message and "outside the arena" in err.message
    assert tuple(err.path) == ("world", "obstacles", 0)


def test_a_divider_touching_the_wall_is_inside() -> None:
    text = _text("  arena: {rectangle: {width: 4, height: 3}}\n  food: {at: [-1, -1]}\n"
                 "  obstacles:\n    - {segment: [[1, -1.5], [1, 0.5]]}\n")
    assert load_scenario_text(text).model.world.obstacles[0].kind == "segment"


def test_a_nest_inside_an_obstacle_or_outside_the_arena_is_refused() -> None:
    err = _error("  nest: {at: [1, 1]}\n  obstacles:\n    - {circle: {at: [1.1, 1], radius: 0.3}}\n")
    assert "inside obstacle 0" in err.message
    assert tuple(err.path) == ("world", "nest", "at")
    err = _error("  arena: {rectangle: {width: 4, height: 3}}\n  nest: {at: [1, 1.7]}\n")
    assert "outside the arena" in err.message and err.location.line == 13


def test_a_start_cluster_that_meets_an_obstacle_does_not_fit() -> None:
    err = _error("  obstacles:\n    - {segment: [[0.1, -1], [0.1, 1]]}\n")
    assert "start cluster of 7 robots" in err.message and "obstacle 0" in err.message
    assert tuple(err.path) == ("world", "nest", "at")


def test_a_start_cluster_moved_into_the_wall_is_reported_at_start_at() -> None:
    err = _error("  arena: {rectangle: {width: 4, height: 3}}\n", "  start: {at: [1.9, 0]}\n")
    assert "crosses the arena's wall" in err.message
    assert tuple(err.path) == ("swarm", "start", "at")


def test_a_scatter_disc_too_small_for_the_robots_is_refused() -> None:
    err = _error("  arena_radius: 3.0\n", "  start: {scatter: {at: [0, 0], radius: 0.2}}\n", robots=50)
    assert "too small for 50 robots" in err.message
    assert tuple(err.path) == ("swarm", "start", "scatter", "radius")


def test_the_cli_reports_a_bad_world_with_exit_code_2(tmp_path: Path) -> None:
    path = tmp_path / "room.yaml"
    path.write_text(_text("  nest: {at: [9, 0]}\n"))
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert "room.yaml:12" in result.output and "outside the arena" in result.output
    assert "Traceback" not in result.output


def test_disc_problem_names_what_a_disc_meets() -> None:
    world = load_scenario_text(_text("  arena: {rectangle: {width: 4, height: 3}}\n  food: {at: [-1, -1]}\n"
                                     "  obstacles:\n"
                               "    - {polygon: [[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1]]}\n")).model.world
    assert disc_problem(world, (-1.0, -1.0), 0.2) is None
    assert "obstacle 0" in (disc_problem(world, (1.0, 0.5), 0.1) or "")  # inside the polygon
    assert "obstacle 0" in (disc_problem(world, (0.45, 0.5), 0.1) or "")  # touching its edge
    assert "wall" in (disc_problem(world, (1.9, 0.0), 0.2) or "")


def test_a_scattered_start_is_free_apart_and_its_own_world_s() -> None:
    loaded = load_scenario_text(_text("  obstacles:\n    - {circle: {at: [1, 1], radius: 0.2}}\n",
                                      "  start: {scatter: {at: [1, 1], radius: 0.8}}\n", robots=40))
    sc = loaded.model
    pos, _ = start_poses(sc, np.arange(4, dtype=np.uint64))
    r = sc.swarm.body_radius
    d = np.hypot(pos[..., 0] - 1.0, pos[..., 1] - 1.0)
    assert (d <= 0.8).all() and (d >= 0.2 + r).all()
    gaps = np.hypot(pos[:, :, None, 0] - pos[:, None, :, 0], pos[:, :, None, 1] - pos[:, None, :, 1])
    gaps[:, np.arange(40), np.arange(40)] = np.inf
    assert gaps.min() >= 2.0 * r
    alone = scatter(sc, np.asarray([2], dtype=np.uint64))
    assert np.array_equal(alone[0], pos[2])  # the batch around a world does not move its robots
    assert not np.array_equal(pos[0], pos[1])
