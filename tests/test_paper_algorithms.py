"""The paper's algorithms as shipped: individual switches, colony switches and each scenario's
behaviour at one near and one far food distance (section 3 and 4 of Hoff, Wood & Nagpal 2010).

Few seeds, short caps. The runs that need thousands of steps (two sweeps, far food) are marked
slow; several have a shorter share in the fast tier. The calibration table in docs/calibration.md is
the place for statistics; these tests check the mechanisms.
"""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.bt.context import TickContext
from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import Simulation, run_seeds
from tests.shipped import SCENARIOS


def _load(name: str, *sets: str):
    return load_scenario(SCENARIOS / f"{name}.yaml", overrides=list(sets))


def _sim(name: str, seeds: list[int], *sets: str, steps: int = 10**9) -> Simulation:
    sc = _load(name, *sets)
    return Simulation(sc.model, sc.trees, seeds, steps=steps)


# -- individual-level switches ---------------------------------------------------------------


@pytest.mark.slow
def test_gradient_walkers_become_beacons_and_crowded_beacons_become_walkers() -> None:
    sim = _sim("gradient", [0, 1, 2], "world.food.distance=4.0")
    beacon = sim.scenario.swarm.roles.index("beacon")
    became_beacon = became_walker = 0
    prev = sim.bb["role"].copy()
    for _ in range(300):
        sim.step()
        role = sim.bb["role"]
        became_beacon += int(((prev != beacon) & (role == beacon)).sum())
        became_walker += int(((prev == beacon) & (role != beacon)).sum())
        prev = role.copy()
    assert became_beacon > 20 and became_walker > 5
    # the field expands away from the nest: beacons end up spread over more than a metre
    r = np.hypot(sim.pos[..., 0], sim.pos[..., 1])
    assert (np.where(sim.bb["role"].reshape(3, -1) == beacon, r, 0).max(axis=1) > 1.0).all()


def test_beacon_to_walker_needs_more_than_four_beacons_heard() -> None:
    sim = _sim("gradient", [5], "world.food.distance=4.0")
    beacon = sim.scenario.swarm.roles.index("beacon")
    for _ in range(200):
        before = sim.bb["role"].copy()
        sent = sim.messages["role"].copy()  # what the robots hear during this step
        sim.step()
        ctx = sim.last_ctx
        assert ctx is not None
        heard_beacons = (ctx.radio.to_dense("heard") & (sent[ctx.radio.world_of] == beacon)).sum(1)
        left = (before == beacon) & (sim.bb["role"] != beacon)
        assert (heard_beacons[left] > 4).all()


# -- colony-level switches -------------------------------------------------------------------


def _run_until(sim: Simulation, done, limit: int) -> int:
    for _ in range(limit):
        sim.step()
        if done(sim):
            return sim.step_count
    raise AssertionError(f"condition not reached in {limit} steps")


@pytest.mark.slow
def test_adaptive_switches_every_robot_to_sweeper_together_when_no_walkers_are_left() -> None:
    sim = _sim("adaptive", [0, 1, 2, 3, 4, 5], "world.food.distance=4.5")
    sweeper = sim.machine.names.index("sweeper")
    walker = sim.scenario.swarm.roles.index("walker")
    n = sim.n
    starters: list[tuple[int, int]] = []  # (world, walkers that world's starters could have heard of)

    def all_switched(s: Simulation) -> bool:
        phase = s.bb["phase"]
        just = (phase == sweeper) & (s.bb["phase_since"] == s.step_count)
        for w in np.unique(s.world_of[just]):
            rows = slice(w * n, (w + 1) * n)
            if int((phase[rows] == sweeper).sum()) == int(just[rows].sum()):  # the world's first switch
                # a starter knew the nest gradient and had heard of no walker for 20 steps
                starts = np.flatnonzero(just[rows])
                assert (s.bb["nest_gradient"][rows][starts] > 0).all()
                assert (s.bb["walker_gradient.zero_for"][rows][starts] >= 20).all()
                starters.append((int(w), int((s.bb["role"][rows] == walker).sum())))
        return bool((phase == sweeper).all())

    _run_until(sim, all_switched, 4000)
    assert sorted(w for w, _ in starters) == list(range(6))
    for r in sim.results():
        (switch,) = [x for x in r.switches if x["from"] == "gradient"]
        assert switch["to"] == "sweeper" and switch["robots"] == 20 and switch["left_behind"] == 0
        if switch["components"] == 1:  # one radio network: the news reaches everyone in a few hops
            assert switch["spread"] <= 20


@pytest.mark.slow
def test_adaptive_pullers_flood_random_walk_after_two_sweeps() -> None:
    sim = _sim("adaptive", [2], "world.food.distance=4.9")
    rw = sim.machine.names.index("random_walk")
    _run_until(sim, lambda s: bool((s.bb["phase"] == rw).all()), 40000)
    stats = sim.results()[0].phases
    assert stats["random_walk"]["robots"] == 20
    assert stats["random_walk"]["spread"] <= 40
    pullers = sim.bb["puller"].astype(bool)
    turns = sim.bb["line_angle"][pullers] / (2 * np.pi)
    assert turns.max() >= 2.0  # the puller that raised the flood had seen its line turn twice
    assert sim.bb["give_up"].all()


@pytest.mark.slow
def test_adaptive_switch_still_happens_with_ten_percent_message_loss() -> None:
    base = _sim("adaptive", [3], "world.food.distance=4.5")
    lossy = _sim("adaptive", [3], "world.food.distance=4.5", "swarm.message_loss=0.1")
    sweeper = base.machine.names.index("sweeper")
    t0 = _run_until(base, lambda s: bool((s.bb["phase"] == sweeper).all()), 3000)
    t1 = _run_until(lossy, lambda s: bool((s.bb["phase"] == sweeper).all()), 6000)
    assert t1 > 0 and t0 > 0


# -- each scenario near and far ---------------------------------------------------------------


def _found(name: str, distance: float, seeds: int, steps: int) -> list:
    sc = _load(name, f"world.food.distance={distance}")
    return run_seeds(sc.model, sc.trees, range(seeds), steps=steps)


@pytest.mark.slow
def test_gradient_finds_near_food_fast_and_far_food_only_by_a_stray_walker() -> None:
    near = _found("gradient", 0.75, 6, 1500)
    far = _found("gradient", 4.0, 10, 1500)
    assert sum(r.found for r in near) >= 5
    assert all(r.time_found < 300 for r in near if r.found)
    assert sum(r.returned for r in near) > 50  # walkers carry food home along the field
    # the beacon field never reaches 4 m; a walker that never found a place in it may wander there
    assert sum(r.found for r in far) <= 2
    assert all(r.time_found > 300 for r in far if r.found)


@pytest.mark.slow
def test_gradient_carries_near_food_home_within_a_few_hundred_steps() -> None:
    # the fast tier's share of the test above: the field forms and walkers bring food back along it
    near = _found("gradient", 0.75, 2, 300)
    assert all(r.found and r.time_found < 300 for r in near)
    assert all(r.returned > 10 for r in near)


def test_adaptive_finds_near_food_in_its_gradient_phase() -> None:
    (near,) = _found("adaptive", 0.75, 1, 100)
    assert near.found and near.found_in_phase == "gradient"


@pytest.mark.slow
def test_random_walk_finds_near_food() -> None:
    near = _found("random_walk", 1.0, 4, 6000)
    assert sum(r.found for r in near) >= 3


# -- robots know only what they sense and hear --------------------------------------------------


def test_tick_context_carries_no_global_state() -> None:
    fields = set(TickContext.__dataclass_fields__)
    assert fields == {"step", "n", "seeds", "world_of", "local", "bb", "senses", "radio", "hardware",
                      "roles", "signals"}
    sim = _sim("adaptive", [0], "world.food.distance=2.0")
    sim.step()
    ctx = sim.last_ctx
    assert ctx is not None
    for value in vars(ctx).values():
        assert value is not sim.pos and value is not sim.food and value is not sim.metrics


def _scribble_on_the_metrics(monkeypatch) -> None:
    from swarmbt.world import metrics

    def scribble(self, step, at_food, phase, active):  # the metrics layer records nonsense
        self.time_found[:] = step * 7
        self.found_phase[:] = -3

    monkeypatch.setattr(metrics.Metrics, "observe_food", scribble)


@pytest.mark.slow
def test_garbage_in_the_metrics_changes_nothing_the_robots_do(monkeypatch) -> None:
    clean = run_seeds(_load("adaptive").model, _load("adaptive").trees, [4, 5], steps=400)
    _scribble_on_the_metrics(monkeypatch)
    dirty = run_seeds(_load("adaptive").model, _load("adaptive").trees, [4, 5], steps=400)
    assert [r.state_digest for r in clean] == [r.state_digest for r in dirty]


def test_garbage_in_the_metrics_changes_nothing_the_robots_do_near_the_food(monkeypatch) -> None:
    # the fast tier's share of the test above: food found within the run, so the metrics matter
    sc = _load("adaptive", "world.food.distance=0.75")
    (clean,) = run_seeds(sc.model, sc.trees, [0], steps=60)
    assert clean.found
    _scribble_on_the_metrics(monkeypatch)
    (dirty,) = run_seeds(sc.model, sc.trees, [0], steps=60)
    assert dirty.state_digest == clean.state_digest


@pytest.mark.slow
def test_walkers_become_beacons_only_hearing_one_or_two_beacons_or_at_the_nest_or_food() -> None:
    sim = _sim("gradient", [6, 7], "world.food.distance=1.0")
    beacon = sim.scenario.swarm.roles.index("beacon")
    for _ in range(300):
        before = sim.bb["role"].copy()
        sent = sim.messages["role"].copy()
        sent_nest = sim.messages["nest_gradient"].copy()
        sim.step()
        ctx = sim.last_ctx
        assert ctx is not None
        from_beacons = ctx.radio.to_dense("heard") & (sent[ctx.radio.world_of] == beacon)
        heard = from_beacons.sum(1)
        nest_values = sent_nest[ctx.radio.world_of]
        knows_nest = (from_beacons & (nest_values > 0)).any(1)  # a beacon that knows the way home
        nest_beacon = (from_beacons & (nest_values == 1)).any(1)  # a beacon at the nest
        joined = (before != beacon) & (sim.bb["role"] == beacon)
        ok = ((heard >= 1) & (heard <= 2) & knows_nest) | (~nest_beacon & ctx.senses.at_nest) | ctx.senses.at_food
        assert ok[joined].all()


@pytest.mark.slow
def test_sweeper_forages_by_gradient_while_food_is_heard_and_sweeps_again_when_it_fades() -> None:
    # seed 2: a world whose line stays in one piece while the food is carried home (in some worlds
    # the line's tip, pullers and all, is cut off from both gradients meanwhile and drifts to the
    # wall: docs/calibration-sweeper.md, "Finding and returning food")
    sim = _sim("sweeper", [2], "world.food.distance=1.0", "stop.after_found=null")
    walker = sim.scenario.swarm.roles.index("walker")
    t = _run_until(sim, lambda s: bool(s.metrics.time_found[0] >= 0), 8000)
    for _ in range(300):
        sim.step()
    # the food gradient reached the line: some robots turned walker and carry food home
    assert (sim.bb["food_gradient"] > 0).sum() >= 5
    assert (sim.bb["role"] == walker).any()
    assert sim.bb["delivered"].sum() > 0
    # the food disappears (the world changes; no robot is told): its gradient fades, every robot
    # goes back to the line as a beacon, and the line moves again
    sim.food[:] = 1000.0
    for _ in range(150):
        sim.step()
    assert not sim.bb["food_gradient"].any()
    assert (sim.bb["role"] != walker).all()
    before = sim.pos.copy()
    for _ in range(100):
        sim.step()
    assert np.hypot(*(sim.pos - before)[0].T).max() > 0.05
    assert t > 0


def test_sweeper_pullers_draw_a_connected_line_out_of_the_start_cluster() -> None:
    # the fast tier's sweeper: within 300 steps the pullers lead a line nearly 3 m long, every
    # robot a beacon, with no gap along it that the radio cannot bridge
    sim = _sim("sweeper", [0, 1], "world.food.distance=4.5")
    beacon = sim.scenario.swarm.roles.index("beacon")
    for _ in range(300):
        sim.step()
    pos = sim.pos.reshape(2, sim.n, 2)
    r = np.hypot(pos[..., 0], pos[..., 1])
    pullers = sim.bb["puller"].astype(bool).reshape(2, -1)
    assert (sim.bb["role"] == beacon).all()
    assert pullers[np.arange(2), r.argmax(axis=1)].all()  # a puller leads
    assert (np.where(pullers, 0.0, r).max(axis=1) > 2.5).all()  # the others follow, not torn free
    for world in pos:  # one radio network: every robot reached from the one nearest the nest
        near = np.hypot(*(world[:, None, :] - world[None, :, :]).transpose(2, 0, 1)) < sim.scenario.swarm.comm_range
        reached = np.zeros(sim.n, dtype=bool)
        reached[np.hypot(world[:, 0], world[:, 1]).argmin()] = True
        for _ in range(sim.n):
            reached = reached | near[reached].any(axis=0)
        assert reached.all()


@pytest.mark.slow
def test_sweeper_never_reaches_food_beyond_its_line() -> None:
    far = _found("sweeper", 3.9, 3, 7000)
    assert not any(r.found for r in far)


@pytest.mark.slow
def test_adaptive_uses_the_gradient_phase_for_near_food() -> None:
    near = _found("adaptive", 0.75, 4, 1500)
    assert sum(r.found_in_phase == "gradient" for r in near) >= 3


# -- lines that do not form ----------------------------------------------------------------------
#
# Both rules that rescue a line that does not form (line_stalled, lost_puller_walk) were found in
# worlds of a 1 m radio range that no scenario ships; tests/test_line_rescues.py builds each one's
# situation by hand and tests/test_switches_ablation.py runs each switch off and on in a shipped world.
