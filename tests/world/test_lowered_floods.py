"""Floods that can be lowered: the newest version reaches every connected robot, a lowered flood is
never raised again by an old copy, a raise and a lower made together resolve alike everywhere, loss
only delays, and any starting state of the keys recovers (docs/trees.md, "Floods that can be lowered")."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from swarmbt.bt.context import Blackboard, Radio, Senses
from swarmbt.scenario.loader import load_scenario_text
from swarmbt.scenario.model import Scenario
from swarmbt.sim import Simulation, builtin_keys
from swarmbt.world.neighbours import find_neighbours
from swarmbt.world.radio import hear
from swarmbt.world.signals import EPOCHS, MAX_AGE, WINDOW, SignalLayer, flood_version_keys
from tests.world import all_pairs

SPACING = 0.8  # robots on a line this far apart, with a 1 m radio: each hears its two neighbours


class Line:
    """Robots fixed in place, only the signal stage running, flood ``f`` lowerable. ``plain`` hears
    through a radio made from the plain all-pairs mask (:mod:`tests.world.all_pairs`) instead of the
    world's pair lists; ``cut`` drops links."""

    def __init__(self, n: int = 10, *, loss: float = 0.0, plain: bool = False, seed: int = 0) -> None:
        self.n = n
        self.pos = np.asarray([[(SPACING * i, 0.0) for i in range(n)]])
        scenario = Scenario.model_validate({
            "name": "s", "swarm": {"robots": n, "pullers": 0, "comm_range": 1.0, "message_loss": loss},
            "signals": {"f": {"flood": {}}}, "phases": {"initial": "p", "p": {"tree": "t"}},
        })
        self.layer = SignalLayer(scenario)
        self.bb = Blackboard(n)
        for k, spec in (builtin_keys() | self.layer.keys() | flood_version_keys("f")).items():
            self.bb.declare(k, spec)
        self.layer.use_versions(self.bb)
        self.messages: dict[str, np.ndarray] = {}
        self.layer.compose(self.bb, self.messages, 1, n)
        z = np.zeros(n, dtype=bool)
        self.senses = Senses(z, z, z, np.full(n, np.nan))
        self.loss, self.plain, self.seed = loss, plain, seed
        self.t = 0
        self.cut: set[tuple[int, int]] = set()  # links (i, i + 1) that are down

    def _positions(self) -> np.ndarray:
        # a cut link is made by moving everything past it out of range
        pos = self.pos.copy()
        for i, _ in sorted(self.cut):
            pos[0, i + 1 :, 0] += 5.0
        return pos

    def raise_(self, i: int) -> None:
        if not self.bb["f"][i]:
            self.bb["f"][i] = True
            self.bb["f.age"][i] = 0

    def lower(self, i: int) -> None:
        if self.bb["f"][i]:
            self.bb["f"][i] = False
            self.bb["f.epoch"][i] = (int(self.bb["f.epoch"][i]) % EPOCHS + 1) % EPOCHS
            self.bb["f.age"][i] = 0

    def step(self) -> None:
        self.t += 1
        self.layer.compose(self.bb, self.messages, 1, self.n)
        pos = self._positions()
        seeds, world_of = np.asarray([self.seed], np.uint64), np.zeros(self.n, dtype=np.intp)
        if self.plain:
            every = all_pairs.all_pairs(pos)
            heard = all_pairs.heard(pos, 1.0, self.loss, seeds, self.t)
            radio = Radio.from_matrices(heard, every.rows("dist"), every.rows("bearing"), every.rows("rel_x"),
                                        every.rows("rel_y"), self.messages, world_of)
        else:
            ones, zeros = np.ones(self.n), np.zeros(self.n)
            radio = hear(find_neighbours(pos, 1.0), comm_range=1.0, message_loss=self.loss, seeds=seeds,
                         step=self.t, messages=self.messages, world_of=world_of, cos=ones, sin=zeros)
        self.layer.update(self.bb, self.senses, radio, np.ones(self.n, dtype=bool))

    def state(self) -> list[tuple[int, bool]]:
        return [(int(e), bool(r)) for e, r in zip(self.bb["f.epoch"], self.bb["f"], strict=True)]

    def keys(self) -> tuple[np.ndarray, ...]:
        return tuple(self.bb[k].copy() for k in ("f", "f.epoch", "f.age", "f.heals"))


def test_a_raise_then_a_lower_reach_each_robot_of_a_line_after_its_hop_distance() -> None:
    line = Line()
    line.raise_(0)
    arrival = np.full(10, -1)
    for t in range(1, 12):
        line.step()
        arrival[(arrival < 0) & line.bb["f"]] = t
    assert arrival[1:].tolist() == list(range(1, 10))  # robot i holds it i steps after the raise
    line.lower(9)
    lowered = np.full(10, -1)
    history = []
    for t in range(1, 12):
        line.step()
        history.append(line.bb["f"].copy())
        lowered[(lowered < 0) & ~line.bb["f"]] = t
    assert lowered[:9].tolist() == [9 - i for i in range(9)]
    assert not np.asarray(history)[-1].any()
    # no robot was raised again once it had taken the lower, though its neighbour still sent the old copy
    h = np.asarray(history)
    for i in range(10):
        after = h[lowered[i] - 1 :, i] if i < 9 else h[:, i]
        assert not after.any()
    assert line.state() == [(1, False)] * 10


def test_the_pairs_give_the_keys_of_the_plain_all_pairs_radio_step_by_step() -> None:
    plain, pairs = Line(loss=0.3, seed=4, plain=True), Line(loss=0.3, seed=4)
    for t in range(60):
        for line in (plain, pairs):
            if t % 13 == 0:
                line.raise_(t % 10)
            if t % 17 == 5:
                line.lower((3 * t) % 10)
            line.step()
        for a, b in zip(plain.keys(), pairs.keys(), strict=True):
            assert np.array_equal(a, b)


def test_a_split_line_rejoins_and_the_part_cut_off_takes_the_latest_version() -> None:
    line = Line()
    line.raise_(0)
    for _ in range(10):
        line.step()
    assert line.bb["f"].all()
    line.cut = {(4, 5)}
    line.lower(0)
    for _ in range(8):
        line.step()
    assert line.state() == [(1, False)] * 5 + [(0, True)] * 5  # the far part cannot know
    line.cut = set()
    for _ in range(6):
        line.step()
    assert line.state() == [(1, False)] * 10  # the lower reached the part that came back
    line.cut = {(4, 5)}
    line.raise_(1)  # raised again in the near part only: epoch 1, raised
    for _ in range(6):
        line.step()
    assert line.state() == [(1, True)] * 5 + [(1, False)] * 5
    line.cut = set()
    for _ in range(6):
        line.step()
    assert line.state() == [(1, True)] * 10


def test_after_a_long_split_the_old_part_heals_through_the_window() -> None:
    line = Line()
    line.raise_(0)
    for _ in range(10):
        line.step()
    line.cut = {(4, 5)}
    line.lower(0)
    for _ in range(MAX_AGE + 10):  # every version is old by the time the parts meet again
        line.step()
    assert (line.bb["f.age"] == MAX_AGE).all()
    line.cut = set()
    for _ in range(6):
        line.step()
    assert line.state() == [(1, False)] * 10  # the old raised copy was not raised again: it took the lower


@pytest.mark.parametrize("first", ["raise", "lower"])
def test_a_raise_and_a_lower_made_at_the_same_step_resolve_alike_everywhere(first: str) -> None:
    line = Line()
    line.raise_(9)
    for _ in range(3):
        line.step()  # robots 6-9 hold it raised, 0-5 lowered
    assert line.bb["f"].tolist() == [False] * 6 + [True] * 4
    ops = [lambda: line.raise_(0), lambda: line.lower(9)]
    for op in ops if first == "raise" else ops[::-1]:
        op()
    for _ in range(12):
        line.step()
    assert line.state() == [(1, False)] * 10  # the lower wins (the tie rule), in every robot


def test_twenty_percent_message_loss_only_delays_the_lower() -> None:
    reached = []
    for seed in range(20):
        line = Line(loss=0.2, seed=seed)
        line.raise_(0)
        for _ in range(40):
            line.step()
        assert line.bb["f"].all()
        line.lower(0)
        for t in range(1, 80):
            line.step()
            if not line.bb["f"].any():
                reached.append(t)
                break
        else:
            pytest.fail(f"seed {seed}: the lower had not reached every robot after 80 steps")
        for _ in range(20):
            line.step()
            assert not line.bb["f"].any()  # and nothing raised it again
    # a hop is crossed with probability 0.8 a step, so 9 hops take 9 / 0.8 ~ 11 steps on average
    assert min(reached) >= 9 and np.mean(reached) < 20


@pytest.mark.parametrize("seed", range(6))
def test_any_starting_state_of_the_keys_settles_and_the_next_operation_reaches_everyone(seed: int) -> None:
    rng = np.random.default_rng(seed)
    line = Line()
    line.bb["f"][:] = rng.integers(0, 2, 10).astype(bool)
    line.bb["f.epoch"][:] = rng.integers(-128, 128, 10)
    line.bb["f.age"][:] = rng.integers(-128, 128, 10)
    line.bb["f.heals"][:] = rng.integers(-128, 128, 10)
    # within MAX_AGE steps every version is old, and within WINDOW heals a robot more the keys stand still
    for _ in range(MAX_AGE + WINDOW * 10 + 1):
        line.step()
    still = line.keys()
    for _ in range(20):
        line.step()
    for a, b in zip(still, line.keys(), strict=True):
        assert np.array_equal(a, b)
    assert (line.bb["f.age"] == MAX_AGE).all()
    # the next raise or lower anywhere brings every robot to one state, within its hop distance
    origin = int(rng.integers(0, 10))
    if line.bb["f"][origin]:
        line.lower(origin)
    else:
        line.raise_(origin)
    want = line.state()[origin]
    for _ in range(9):
        line.step()
    assert line.state() == [want] * 10




# -- in whole simulations, both executors -------------------------------------------------------

ALARM = {
    "name": "alarm_and_calm",
    "steps": 150,
    # robots never move (no tree drives them); at 0.5 m spacing and a 0.6 m radio, a hop a ring
    "swarm": {"robots": 12, "pullers": 0, "comm_range": 0.6, "start_spacing": 0.5, "message_loss": 0.1},
    "world": {"nest": {"radius": 0.1}},
    "signals": {"alarm": {"flood": {}}},
    "phases": {
        "initial": "calm",
        "calm": {"tree": "calm", "switch": [{"to": "alert", "when": {"flood": "alarm"}}]},
        "alert": {"tree": "alert", "switch": [{"to": "calm", "when": {"not": {"flood": "alarm"}}}]},
    },
    "trees": {
        "calm": {"sequence": [{"steps_in_phase_at_least": 10}, "at_nest", {"emit_flood": "alarm"}]},
        "alert": {"sequence": [{"steps_in_phase_at_least": 15}, "at_nest", {"lower_flood": "alarm"}]},
    },
}


def _alarm_sim(executor: str) -> Simulation:
    loaded = load_scenario_text(yaml.safe_dump(ALARM))
    sim = Simulation(loaded.model, loaded.trees, [5, 6], executor=executor)
    sim.run()
    return sim


def test_a_colony_raised_and_lowered_again_and_again_gives_equal_digests_in_both_executors() -> None:
    sims = [_alarm_sim(e) for e in ("batched", "py_trees")]
    digests = [[s.digest(w) for w in range(2)] for s in sims]
    assert digests[0] == digests[1]
    at_nest = sims[0].results()[0]
    switches = at_nest.switches
    assert [(s["from"], s["occurrence"]) for s in switches[:4]] == [
        ("calm", 0), ("alert", 0), ("calm", 1), ("alert", 1)]
    assert at_nest.phase_changes["max"] >= 4
    assert "alarm.epoch" in sims[0].bb and int(sims[0].bb["alarm.epoch"].max()) >= 2
