"""Fault injection, mode by mode, with scripted stand-ins for the trees.

Each test runs a small batch through :class:`swarmbt.sim.Simulation` and checks what the fault does
to the robots it strikes -- and that it does nothing to the others, nothing before it strikes, and
nothing at all when a scenario has no faults.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from swarmbt.bt.context import TickContext
from swarmbt.scenario.model import Scenario
from swarmbt.sim import Simulation
from swarmbt.world.faults import failed_by_mode, struck_count
from tests.world.helpers import factory, scenario, wander

N = 10


class Log:
    """A tree stand-in that wanders and records, per step, who was ticked and what each heard."""

    def __init__(self) -> None:
        self.ticked: dict[int, set[int]] = {}
        self.heard: dict[int, np.ndarray] = {}
        self.senders: dict[int, list[set[int]]] = {}
        self.at_nest: dict[int, np.ndarray] = {}
        self.range: dict[int, np.ndarray] = {}

    def __call__(self, ctx: TickContext, idx: np.ndarray) -> None:
        wander(ctx, idx)
        heard = ctx.heard(idx)
        self.ticked.setdefault(ctx.step, set()).update(int(i) for i in idx)
        self.heard[ctx.step] = np.diff(heard.indptr)
        self.senders[ctx.step] = [
            set(heard.sender[heard.indptr[k] : heard.indptr[k + 1]].tolist()) for k in range(len(idx))
        ]
        self.at_nest[ctx.step] = ctx.senses.at_nest[idx].copy()
        self.range[ctx.step] = heard.range.copy()


def _run(
    faults: list[dict[str, Any]], seeds: list[int] | None = None, steps: int = 40, log: Log | None = None, **sc: Any
) -> tuple[Simulation, Log]:
    log = log or Log()
    base: dict[str, Any] = {"swarm": {"robots": N, "pullers": 0, "comm_range": 3.0}, "steps": steps}
    base["swarm"] = {**base["swarm"], **sc.pop("swarm", {})}
    sim = Simulation(scenario(**base, **sc, faults=faults), {"t": None}, seeds or [5], runner_factory=factory(log))
    sim.run()
    return sim, log


def test_round_half_up() -> None:
    assert [struck_count(f, 20) for f in (0.0, 0.05, 0.1, 0.2, 0.4, 1.0)] == [0, 1, 2, 4, 8, 20]
    assert struck_count(0.25, 2) == 1 and struck_count(0.25, 6) == 2  # 0.5 and 1.5 round up


def test_no_faults_no_fault_machinery_and_nothing_reported() -> None:
    sim, _ = _run([])
    assert sim.faults is None and sim.settling is None
    result = sim.results()[0]
    assert result.faults == [] and result.settling == []


def test_a_fault_that_never_strikes_changes_nothing() -> None:
    clean, _ = _run([])
    late, _ = _run([{"mode": "complete", "fraction": 0.5, "at": 1000}])
    assert late.results()[0].state_digest == clean.results()[0].state_digest
    assert late.results()[0].faults == []


@pytest.mark.parametrize("fraction, count", [(0.1, 1), (0.2, 2), (0.4, 4), (0.05, 1), (0.0, 0), (1.0, 10)])
def test_a_fraction_strikes_round_fraction_times_robots(fraction: float, count: int) -> None:
    sim, _ = _run([{"mode": "motor", "fraction": fraction, "at": 3}], steps=5)
    struck = sim.results()[0].faults
    assert len(struck) == count
    assert all(f["mode"] == "motor" and f["step"] == 3 for f in struck)


def test_the_robots_struck_depend_on_the_seed_and_not_on_the_batch() -> None:
    faults = [{"mode": "radio", "fraction": 0.3, "at": 2}]
    batch, _ = _run(faults, seeds=[1, 2, 3, 4], steps=5)
    picks = [tuple(f["robot"] for f in r.faults) for r in batch.results()]
    assert len(set(picks)) > 1, "different seeds strike different robots"
    for w, seed in enumerate([1, 2, 3, 4]):
        alone, _ = _run(faults, seeds=[seed], steps=5)
        assert alone.results()[0].faults == batch.results()[w].faults
        assert alone.results()[0].state_digest == batch.results()[w].state_digest


def test_complete_failure_stops_ticking_moving_talking_and_sensing() -> None:
    sim, log = _run([{"mode": "complete", "robots": [0, 4], "at": 10}], steps=30)
    for t in range(1, 10):
        assert {0, 4} <= log.ticked[t]
    for t in range(10, 31):
        assert not {0, 4} & log.ticked[t], "a dead robot's tree does not tick"
        assert all(not {0, 4} & s for s in log.senders[t]), "nobody hears a dead robot"
    # it stopped where it was, heading and all
    ref = Simulation(sim.scenario, {"t": None}, [5], runner_factory=factory(Log()), steps=9)
    ref.run()
    for robot in (0, 4):
        assert np.array_equal(sim.heading[0, robot], ref.heading[0, robot])
    assert sim.results()[0].faults == [
        {"mode": "complete", "robot": 0, "step": 10},
        {"mode": "complete", "robot": 4, "step": 10},
    ]


def test_motor_failure_keeps_sensing_deciding_and_talking() -> None:
    sim, log = _run([{"mode": "motor", "robots": [2], "at": 5}], steps=25)
    for t in range(5, 26):
        assert 2 in log.ticked[t], "a robot with failed motors still decides"
        assert any(2 in s for s in log.senders[t]), "and still talks"
    ref = Simulation(sim.scenario, {"t": None}, [5], runner_factory=factory(Log()), steps=4)
    ref.run()
    assert sim.heading[0, 2] == ref.heading[0, 2], "it does not turn"
    moved = np.hypot(*(sim.pos[0] - ref.pos[0]).T)
    assert moved[2] < moved[np.arange(N) != 2].min(), "it does not drive (it can only be pushed)"


def test_radio_failure_over_a_window() -> None:
    sim, log = _run([{"mode": "radio", "robots": [3], "from": 5, "until": 15}], steps=25)
    row = 3
    for t in range(1, 26):
        silent = 5 <= t < 15
        assert row in log.ticked[t], "a robot with a failed radio still decides"
        assert (log.heard[t][row] == 0) == silent, f"step {t}: it hears nobody exactly while it fails"
        others = [s for k, s in enumerate(log.senders[t]) if k != row]
        assert any(row in s for s in others) != silent, f"step {t}: nobody hears it while it fails"
    assert sim.results()[0].faults == [{"mode": "radio", "robot": 3, "step": 5}]


def test_sensor_failure_blinds_the_proximity_senses_only() -> None:
    # robot 0 starts on the nest and, wandering slowly, stays on it for the first steps
    _, log = _run([{"mode": "sensors", "robots": [0], "at": 3}], steps=6, swarm={"max_speed": 0.001})
    assert log.at_nest[1][0] and log.at_nest[2][0]
    assert not log.at_nest[3][0] and not log.at_nest[6][0]
    assert any(0 in s for s in log.senders[6][1:]), "it still talks"


def test_message_loss_over_a_window_adds_to_the_swarms_own() -> None:
    _, log = _run([{"mode": "message_loss", "p": 1.0, "from": 4, "until": 8}], steps=12)
    for t in range(1, 13):
        assert (log.heard[t].sum() == 0) == (4 <= t < 8)
    _, plog = _run([{"mode": "message_loss", "p": 0.5, "from": 1}], steps=12)
    _, clean = _run([], steps=12)
    ratio = sum(plog.heard[t].sum() for t in plog.heard) / sum(clean.heard[t].sum() for t in clean.heard)
    assert 0.35 < ratio < 0.65


def test_noise_perturbs_the_heard_ranges_only_while_it_holds() -> None:
    _, clean = _run([], steps=10)
    _, noisy = _run([{"mode": "noise", "range": 0.05, "from": 4, "until": 8}], steps=10)
    for t in range(1, 11):
        same = np.array_equal(clean.range[t], noisy.range[t])
        assert same == (not 4 <= t < 8), f"step {t}"
    errors = np.concatenate([noisy.range[t] - clean.range[t] for t in range(4, 8)])
    assert 0.03 < errors.std() < 0.07 and abs(errors.mean()) < 0.02
    assert all((noisy.range[t] >= 0).all() for t in noisy.range)


def test_noise_is_the_same_in_a_batch_as_in_a_world_alone() -> None:
    faults = [{"mode": "noise", "range": 0.05, "bearing": 0.2}, {"mode": "radio", "fraction": 0.3, "at": 5}]
    sc = scenario(swarm={"robots": N, "pullers": 0, "comm_range": 1.0}, steps=30, faults=faults)
    batch = [r.state_digest for r in Simulation(sc, {"t": None}, [2, 3], runner_factory=factory(wander)).run()]
    alone = [Simulation(sc, {"t": None}, [s], runner_factory=factory(wander)).run()[0].state_digest for s in (2, 3)]
    assert batch == alone


def test_a_hazard_strikes_for_good_at_about_its_rate() -> None:
    sim, log = _run([{"mode": "complete", "hazard": 0.02}], seeds=list(range(10)), steps=100)
    struck = [f for r in sim.results() for f in r.faults]
    # 100 robots, 100 steps: each survives with probability 0.98 ** 100 = 0.13
    assert 75 <= len(struck) <= 95
    assert len({(r.seed, f["robot"]) for r in sim.results() for f in r.faults}) == len(struck)
    first = {f["robot"]: f["step"] for f in sim.results()[0].faults}
    for robot, step in first.items():
        assert all(robot not in log.ticked[t] for t in range(step, 101) if t in log.ticked)


def test_a_fraction_of_a_role_is_taken_among_the_robots_holding_it_then() -> None:
    def become_beacons(ctx: TickContext, idx: np.ndarray) -> None:
        wander(ctx, idx)
        # robots 0-5 are beacons from step 3 on
        ctx.bb["role"][idx] = np.where((ctx.local[idx] < 6) & (ctx.step >= 3), 1, 0)

    sc = scenario(
        swarm={"robots": N, "pullers": 0},
        steps=10,
        faults=[{"mode": "complete", "role": "beacon", "fraction": 0.5, "at": 5}],
    )
    sim = Simulation(sc, {"t": None}, [0, 1, 2], runner_factory=factory(become_beacons))
    for r in sim.run():
        robots = [f["robot"] for f in r.faults]
        assert len(robots) == 3 and all(rb < 6 for rb in robots)


def test_failed_by_mode_counts_each_mode() -> None:
    sim, _ = _run([{"mode": "motor", "fraction": 0.2, "at": 2}, {"mode": "radio", "robots": [1], "at": 3}], steps=4)
    assert failed_by_mode(sim.results()[0].faults) == {"motor": 2, "radio": 1}


def test_fault_keys_are_validated() -> None:
    from pydantic import ValidationError

    base: dict[str, Any] = {"name": "x", "phases": {"initial": "a", "a": {"tree": "t"}}}
    for bad in (
        {"mode": "motor", "fraction": 1.5, "at": 3},
        {"mode": "motor", "fraction": -0.1, "at": 3},
        {"mode": "motor", "fraction": 0.1},  # no time
        {"mode": "motor", "at": 3, "hazard": 0.1},
        {"mode": "motor", "at": 3, "until": 9},
        {"mode": "radio", "robots": [1], "fraction": 0.5, "at": 1},
        {"mode": "radio", "robots": [1, 1], "at": 1},
        {"mode": "message_loss", "from": 3},  # no p
        {"mode": "noise", "from": 3},
        {"mode": "radio", "from": 9, "until": 9},
        {"mode": "sensors", "role": "beacon", "fraction": 0.5, "hazard": 0.01},
    ):
        with pytest.raises(ValidationError):
            Scenario.model_validate({**base, "faults": [bad]})


@pytest.mark.parametrize(
    "fault, key",
    [
        ("{mode: motor, at: 3, p: 0.2}", "p"),
        ("{mode: message_loss, p: 0.1, fraction: 0.5}", "fraction"),
        ("{mode: noise, range: 0.1, hazard: 0.01}", "hazard"),
        ("{mode: radio, at: 3, bearing: 0.1}", "bearing"),
    ],
)
def test_a_key_of_another_mode_is_refused_at_the_key(fault: str, key: str) -> None:
    from swarmbt.errors import ScenarioError
    from swarmbt.scenario.loader import load_scenario_text

    text = "name: x\nphases: {initial: a, a: {tree: t}}\ntrees: {t: hold_position}\nfaults:\n  - " + fault + "\n"
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(text, filename="f.yaml")
    assert tuple(err.value.path) == ("faults", 0, key)
    assert err.value.location.line == 5
    assert "does not apply here" in err.value.message
