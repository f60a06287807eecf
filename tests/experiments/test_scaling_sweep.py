"""``scenarios/scaling-sweep.yaml``: six swarm sizes × the paper's three algorithms, each size with
its food distances, arena and hop limits, and each algorithm its own step cap and size-dependent
keys (``per_scenario``), by the size rules of docs/scaling.md; and every cell loads."""

from __future__ import annotations

import math
from collections import Counter

import pytest

from swarmbt.experiments.sweepfile import SweepFile, load_sweep
from swarmbt.scenario.yamlsafe import load_yaml_file
from tests.shipped import SCENARIOS

SCALING = SCENARIOS / "scaling-sweep.yaml"
SIZES = [20, 50, 100, 200, 500, 1000]
FOOD_RADIUS = 0.1
PAPER_MAX_HOPS = 40
SPEED = 0.05  # m/step, the paper's top speed


def turn(robots: int) -> float:
    """Steps a turn of the line takes with its pullers about robots/5 hops from the nest."""
    return 1000 + 1000 * robots / 5


def up(value: float, unit: int) -> int:
    return unit * math.ceil(value / unit - 1e-9)


def field_radius(robots: int) -> float:
    """F(N): the disc a settled gradient field of ``robots`` beacons covers, at a 1.5 m radio range."""
    return 1.5 * math.sqrt(robots / 5)


def spec() -> SweepFile:
    data, _ = load_yaml_file(SCALING)
    return SweepFile.model_validate(data)


def test_six_sizes_each_with_its_own_grid_for_the_three_algorithms() -> None:
    s = spec()
    assert s.scenarios == ["gradient.yaml", "sweeper.yaml", "adaptive.yaml"]
    assert s.seeds == 20 and s.steps is None and s.grids is not None
    assert [g["swarm.robots"] for g in s.grids] == [[n] for n in SIZES]
    for n, grid in zip(SIZES, s.grids, strict=True):
        distances = grid["world.food.distance"]
        assert distances == sorted(distances) and len(distances) >= 10
        # the gradient's √N reach and the sweeper's line are both bracketed
        g, line = 1.75 * math.sqrt(n / 20), 0.17 * n
        assert distances[0] <= 0.65 * g and any(0.75 * g <= d <= 1.25 * g for d in distances)
        assert sum(0.55 * line <= d <= line for d in distances) >= 3 and distances[-1] >= 1.1 * line
        # every food disc inside the arena, the arena 1.47 × the line as in the paper's world
        (arena,) = grid["world.arena_radius"]
        assert arena == n / 4 and distances[-1] + FOOD_RADIUS <= arena
        assert "steps" not in grid
        per = grid["per_scenario"]
        assert isinstance(per, dict) and set(per) == set(s.scenarios)
        assert per["gradient.yaml"] == {"steps": up(2500 * math.sqrt(n / 20), 500),
                                        "stop.quiet_for": max(500, up(4 * field_radius(n) / SPEED, 100))}
        assert per["sweeper.yaml"] == {"steps": up(13_000 * turn(n) / turn(20), 1000)}
        assert per["adaptive.yaml"] == {"steps": up(17_000 * turn(n) / turn(20), 1000),
                                        "signals.walker_gradient.gradient.max_hops": math.ceil(8 * math.sqrt(n / 20))}
        for signal in ("nest_gradient", "food_gradient"):
            (hops,) = grid.get(f"signals.{signal}.gradient.max_hops", [PAPER_MAX_HOPS])
            assert hops >= 2 * n / 5 and hops == max(PAPER_MAX_HOPS, n // 2)


def test_the_largest_grid_builds_into_worlds_of_a_thousand_robots() -> None:
    sweep = load_sweep(SCALING, seed_count=1, only={"swarm.robots": [1000]})
    assert Counter(c.scenario for c in sweep.cells) == {"gradient": 11, "sweeper": 11, "adaptive": 11}
    for cell in sweep.cells:
        model = cell.loaded.model
        assert model.swarm.robots == 1000 and model.world.arena_radius == 250.0
        assert model.steps == {"gradient": 18_000, "sweeper": 523_000, "adaptive": 684_000}[cell.scenario]
        assert model.signals["nest_gradient"].gradient is not None
        assert model.signals["nest_gradient"].gradient.max_hops == 500
        if cell.scenario == "gradient":
            assert model.stop.quiet_for == 1700 and model.stop.after_found == 1000
        if cell.scenario == "adaptive":
            walker = model.signals["walker_gradient"].gradient
            assert walker is not None and walker.max_hops == 57
    assert max(c.food_distance for c in sweep.cells) == 200.0


@pytest.mark.slow
def test_every_cell_of_the_study_loads() -> None:
    sweep = load_sweep(SCALING)
    pairs = Counter((c.scenario, c.loaded.model.swarm.robots) for c in sweep.cells)
    assert set(pairs) == {(a, n) for a in ("gradient", "sweeper", "adaptive") for n in SIZES}
    assert all(k == 11 for k in pairs.values())
    assert sweep.runs == 3960 and sweep.seeds == tuple(range(20))


def test_the_cap_points_are_study_cells_with_the_cap_doubled() -> None:
    caps = load_sweep(SCENARIOS / "scaling-caps-sweep.yaml", seed_count=1)
    study = load_sweep(SCALING, seed_count=1, only={"swarm.robots": [20, 50, 100, 200]})
    by_point = {(c.scenario, c.loaded.model.swarm.robots, c.food_distance): c for c in study.cells}
    assert Counter(c.scenario for c in caps.cells) == {"gradient": 4, "sweeper": 4, "adaptive": 4}
    for cell in caps.cells:
        model = cell.loaded.model
        twin = by_point[(cell.scenario, model.swarm.robots, cell.food_distance)].loaded.model
        assert model.steps == 2 * twin.steps
        assert model.model_copy(update={"steps": twin.steps}) == twin
    assert caps.seeds == study.seeds


def test_study_settings_are_the_sweep_files_own_for_one_scenario_and_size() -> None:
    from swarmbt.experiments.scaling import study_settings

    sweep = SCALING
    assert study_settings(sweep, 100, "gradient.yaml") == {
        "swarm.robots": 100, "world.arena_radius": 25.0, "signals.nest_gradient.gradient.max_hops": 50,
        "signals.food_gradient.gradient.max_hops": 50, "steps": 6000, "stop.quiet_for": 600,
    }
    assert study_settings(sweep, 20, "adaptive.yaml")["signals.walker_gradient.gradient.max_hops"] == 8
    with pytest.raises(KeyError, match=r"no cell of random_walk\.yaml at 20 robots"):
        study_settings(sweep, 20, "random_walk.yaml")
