"""The switches that turn each addition to the paper off (docs/ablation.md), the literal set and the
ablation sweep.

Each switch is run off and on, in both executors, for a few steps of a small world: on and off give
other worlds (the switch does something), and the batched and py_trees executors give the same
bits either way. With every switch on a tree is today's tree (the golden digests say so); the
literal scenarios load, run and have every switch off; the ablation sweep expands to its variants.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

from swarmbt.experiments.reproduce import experiment, experiment_sweep
from swarmbt.experiments.sweepfile import load_sweep
from swarmbt.scenario.loader import LoadedScenario, load_scenario, load_scenario_text
from swarmbt.sim import run_seeds
from tests.shipped import SCENARIOS

GRADIENT_SWITCHES = ("nest_anchor", "food_anchor", "walker_join_rule", "nest_beacons")
SWEEP_SWITCHES = ("relative_springs", "pullers_apart", "line_stalled", "nest_coin", "clock_waits_for_nest")
ADAPTIVE_SWITCHES = ("sweeping_flood", "give_up_by_line", "lost_puller_walk")
SCENARIO_KEYS = ("nest_gradient_guard", "walker_gradient_max_hops")
SMALL = ("swarm.robots=10",)


# switch -> (scenario file, phase, overrides that make it act within the steps, steps, seed)
CASES: dict[str, tuple[str, str, tuple[str, ...], int, int]] = {
    # every robot a beacon at once (the literal join rule): the nest's beacons are crowded at once
    "nest_anchor": ("literal/gradient.yaml", "gradient", (), 60, 0),
    "food_anchor": ("gradient.yaml", "gradient", ("world.food.distance=1.0",), 120, 0),
    "walker_join_rule": ("gradient.yaml", "gradient", ("world.food.distance=1.0",), 120, 0),
    "nest_beacons": ("gradient.yaml", "gradient", ("world.food.distance=1.0",), 120, 0),
    "relative_springs": ("sweeper.yaml", "sweeper", (), 60, 0),
    "pullers_apart": ("sweeper.yaml", "sweeper", (), 60, 0),
    "line_stalled": ("sweeper.yaml", "sweeper", ("phases.sweeper.tree.with.stall_turns=0.005",), 60, 0),
    "nest_coin": ("sweeper.yaml", "sweeper", (), 60, 0),
    # a nest gradient of one hop: the pullers at the edge of the start cluster know none
    "clock_waits_for_nest": ("sweeper.yaml", "sweeper", ("signals.nest_gradient.gradient.max_hops=1",), 60, 0),
}


def _load(path: Path, *overrides: str) -> LoadedScenario:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_scenario(path, overrides)


def _digests(loaded: LoadedScenario, seed: int, steps: int) -> tuple[str, str]:
    """The final state digest of one world in each executor."""
    got = [
        run_seeds(loaded.model, loaded.trees, [seed], executor=executor, steps=steps)[0].state_digest
        for executor in ("batched", "py_trees")
    ]
    return got[0], got[1]


@pytest.mark.parametrize("switch", list(CASES))
def test_a_switch_off_changes_the_world_the_same_way_in_both_executors(switch: str) -> None:
    file, phase, overrides, steps, seed = CASES[switch]
    key = f"phases.{phase}.tree.with.{switch}"
    on = _digests(_load(SCENARIOS / file, *SMALL, *overrides, f"{key}=true"), seed, steps)
    off = _digests(_load(SCENARIOS / file, *SMALL, *overrides, f"{key}=false"), seed, steps)
    assert on[0] == on[1] and off[0] == off[1]
    assert on[0] != off[0]


# the adaptive algorithm's sweeper phase from the first step, the give-up within a few steps
SWEEPER_PHASE = """
name: sweeper-phase
extends: include/paper.yaml
steps: 60
swarm: {robots: 10, initial_role: beacon}
signals:
  walker_gradient: {gradient: {source: hears_walker, relay: beacon, max_hops: 8}}
  sweeping: {flood: {}}
  give_up: {flood: {}}
  puller_gradient: {gradient: {source: puller, relay: all}}
phases:
  initial: sweeper
  sweeper:
    tree: {name: adaptive_sweeper, with: {give_up_turns: 0.005, lost_steps: 1}}
    switch: [{to: random_walk, when: {flood: give_up}}]
  random_walk: {tree: random_walk}
"""
# switch -> extra overrides (no pullers: nobody hears of one, so the lost walk starts at once)
ADAPTIVE_CASES = {"sweeping_flood": (), "give_up_by_line": (), "lost_puller_walk": ("swarm.pullers=0",)}


@pytest.mark.parametrize("switch", ADAPTIVE_SWITCHES)
def test_a_sweeper_phase_switch_off_changes_the_world_the_same_way_in_both_executors(switch: str) -> None:
    def load(value: str) -> LoadedScenario:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return load_scenario_text(SWEEPER_PHASE, filename="s.yaml", base_dir=SCENARIOS,
                                      overrides=(*ADAPTIVE_CASES[switch], f"phases.sweeper.tree.with.{switch}={value}"))
    on, off = _digests(load("true"), 1, 60), _digests(load("false"), 1, 60)
    assert on[0] == on[1] and off[0] == off[1]
    assert on[0] != off[0]


def test_every_switch_is_a_boolean_tree_parameter_on_by_default_with_what_the_paper_does() -> None:
    from swarmbt.scenario.library import describe_tree

    params = describe_tree("adaptive_sweeper")["params"]
    for switch in (*GRADIENT_SWITCHES, *SWEEP_SWITCHES, *ADAPTIVE_SWITCHES):
        assert params[switch]["type"] == "bool" and params[switch]["default"] is True
        assert "paper" in params[switch]["description"]


def test_the_literal_set_loads_with_every_switch_off_and_runs_alike_in_both_executors() -> None:
    switches = {"gradient": GRADIENT_SWITCHES, "sweeper": GRADIENT_SWITCHES + SWEEP_SWITCHES,
                "adaptive": GRADIENT_SWITCHES + SWEEP_SWITCHES + ADAPTIVE_SWITCHES}
    for name, expected in switches.items():
        loaded = _load(SCENARIOS / "literal" / f"{name}.yaml")
        assert loaded.model.name == f"literal-{name}"
        settings = {k: v for phase in loaded.model.phases.phases.values() for k, v in phase.tree_with.items()}
        assert {k for k, v in settings.items() if v is False} == set(expected)
    adaptive = _load(SCENARIOS / "literal" / "adaptive.yaml", *SMALL)
    batched, py_trees = _digests(adaptive, 2, 40)
    assert batched == py_trees


def test_reproduce_literal_is_the_literal_sweep_beside_the_papers_table() -> None:
    exp = experiment("hoff2010", "literal")
    sweep = experiment_sweep(exp, runs=1, distances=[2.0])
    assert {c.scenario for c in sweep.cells} == {"literal-gradient", "literal-sweeper", "literal-adaptive"}
    assert exp.table["literal-adaptive"] == experiment("hoff2010").table["adaptive"]


@pytest.mark.slow
def test_the_ablation_sweep_expands_to_every_variant() -> None:
    sweep = load_sweep(SCENARIOS / "ablation-sweep.yaml", seed_count=1, only={"world.food.distance": [2.0]})
    names = {c.scenario for c in sweep.cells}
    tree_switches = {"gradient": GRADIENT_SWITCHES, "sweeper": GRADIENT_SWITCHES + SWEEP_SWITCHES,
                     "adaptive": GRADIENT_SWITCHES + SWEEP_SWITCHES + ADAPTIVE_SWITCHES + SCENARIO_KEYS}
    expected = set()
    for algorithm, switches in tree_switches.items():
        expected |= {algorithm, f"literal-{algorithm}", f"{algorithm}-switches-off"}
        expected |= {f"{algorithm}-minus-{s}" for s in switches}
        expected |= {f"literal-{algorithm}-plus-{s}" for s in switches}
    assert names == expected and len(sweep.cells) == len(expected) == 63
    # shipped minus a tree switch is the shipped scenario with that one parameter set
    cell = next(c for c in sweep.cells if c.scenario == "gradient-minus-walker_join_rule")
    assert cell.loaded.model.phases.phases["gradient"].tree_with == {"walker_join_rule": False}


# scenario-key switch -> (its key, the value that turns it off, a value that binds in a small world)
KEY_CASES = {
    "nest_gradient_guard": ("phases.gradient.switch.0.when.any.0.all.1.above", "-1", "-1"),
    "walker_gradient_max_hops": ("signals.walker_gradient.gradient.max_hops", "40", "2"),
}


@pytest.mark.slow
@pytest.mark.parametrize("switch", SCENARIO_KEYS)
def test_a_scenario_key_switch_changes_the_world_the_same_way_in_both_executors(switch: str) -> None:
    """Adaptive, 10 robots, food out of reach: seed 1 switches to the sweeper at step 106 without the
    nest-gradient guard and not by step 150 with it; the walker gradient's hop cap of 8 cannot bind
    in a field of 10 robots, so a cap of 2 shows the key acting. Both executors agree every way."""
    key, off, binding = KEY_CASES[switch]
    base = (*SMALL, "world.food.distance=4.5")
    on = _digests(_load(SCENARIOS / "adaptive.yaml", *base), 1, 150)
    unset = _digests(_load(SCENARIOS / "adaptive.yaml", *base, f"{key}={off}"), 1, 150)
    bound = unset if binding == off else _digests(_load(SCENARIOS / "adaptive.yaml", *base, f"{key}={binding}"), 1, 150)
    assert on[0] == on[1] and unset[0] == unset[1] and bound[0] == bound[1]
    assert bound[0] != on[0]


def test_with_give_up_by_line_off_a_puller_gives_up_on_its_clock_even_where_it_cannot_track_the_line() -> None:
    """A nest gradient of one hop: the pullers on the start cluster's rim know no hop count, so
    ``track_line`` fails for them, while their clocks turn from the first step (as in the literal set);
    the paper's give-up, counted on the clock, must not wait for the line to be tracked."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        loaded = load_scenario_text(SWEEPER_PHASE, filename="s.yaml", base_dir=SCENARIOS,
                                    overrides=("phases.sweeper.tree.with.give_up_by_line=false",
                                               "phases.sweeper.tree.with.clock_waits_for_nest=false",
                                               "signals.nest_gradient.gradient.max_hops=1"))
    for executor in ("batched", "py_trees"):
        result = run_seeds(loaded.model, loaded.trees, [1], executor=executor, steps=60)[0]
        assert [(s["from"], s["to"]) for s in result.switches or []] == [("sweeper", "random_walk")], executor
