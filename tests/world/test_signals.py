"""Gradients are hop counts, fade to zero when their source goes, and floods spread a hop a step."""

from __future__ import annotations

from collections import deque

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmbt import pmath
from swarmbt.bt.context import Blackboard, Senses
from swarmbt.scenario.model import Scenario
from swarmbt.sim import builtin_keys
from swarmbt.world.neighbours import find_neighbours
from swarmbt.world.radio import hear
from swarmbt.world.signals import SignalLayer
from tests.world import all_pairs


class StaticSwarm:
    """Robots fixed in place; only the signal stage runs. Sources are robots flagged ``puller``, and
    for ``h`` robots that hear a beacon (role 1)."""

    def __init__(self, pos: np.ndarray, *, max_hops: int = 40, loss: float = 0.0, comm: float = 1.0) -> None:
        self.pos = np.asarray(pos, dtype=float)[None]
        self.n = self.pos.shape[1]
        self.scenario = Scenario.model_validate(
            {
                "name": "s",
                "swarm": {"robots": self.n, "pullers": 0, "comm_range": comm, "message_loss": loss},
                "signals": {
                    "g": {"gradient": {"source": "puller", "max_hops": max_hops}},
                    "f": {"flood": {}},
                    "h": {"gradient": {"source": "hears_beacon", "relay": "walker", "sources_relay_only": False}},
                },
                "phases": {"initial": "p", "p": {"tree": "t"}},
            }
        )
        self.layer = SignalLayer(self.scenario)
        self.bb = Blackboard(self.n)
        for k, spec in (builtin_keys() | self.layer.keys()).items():
            self.bb.declare(k, spec)
        self.messages: dict[str, np.ndarray] = {}
        self.layer.compose(self.bb, self.messages, 1, self.n)
        z = np.zeros(self.n, dtype=bool)
        self.senses = Senses(z, z, z, np.full(self.n, np.nan))
        self.t = 0
        self.loss = loss
        self.comm = comm

    def step(self) -> None:
        self.t += 1
        seeds, world_of = np.zeros(1, np.uint64), np.zeros(self.n, dtype=np.intp)
        sin, cos = pmath.sincos(np.zeros(self.n))
        radio = hear(find_neighbours(self.pos, self.comm), comm_range=self.comm, message_loss=self.loss,
                     seeds=seeds, step=self.t, messages=self.messages, world_of=world_of, cos=cos, sin=sin)
        self.layer.update(self.bb, self.senses, radio, np.ones(self.n, dtype=bool))
        self.layer.compose(self.bb, self.messages, 1, self.n)


def hops(pos: np.ndarray, sources: list[int], comm: float = 1.0) -> np.ndarray:
    """Breadth-first hop distance from the nearest source on the unit-disc graph (-1 unreachable)."""
    d = np.sqrt(((pos[:, None] - pos[None]) ** 2).sum(-1))
    adj = (d <= comm) & ~np.eye(len(pos), dtype=bool)
    out = np.full(len(pos), -1)
    q: deque[int] = deque()
    for s in sources:
        out[s] = 0
        q.append(s)
    while q:
        i = q.popleft()
        for j in np.flatnonzero(adj[i]):
            if out[j] < 0:
                out[j] = out[i] + 1
                q.append(int(j))
    return out


layouts = st.integers(4, 24).flatmap(
    lambda n: st.tuples(
        st.lists(st.tuples(st.floats(0, 3), st.floats(0, 3)), min_size=n, max_size=n),
        st.lists(st.integers(0, n - 1), min_size=1, max_size=3, unique=True),
    )
)


@settings(max_examples=60, deadline=None)
@given(layouts)
def test_gradient_equals_hop_distance_on_any_layout(layout) -> None:
    pts, sources = layout
    pos = np.asarray(pts)
    swarm = StaticSwarm(pos)
    swarm.bb["puller"][sources] = True
    h = hops(pos, sources)
    diameter = int(h.max()) + 1
    for _ in range(diameter + 1):
        swarm.step()
    expected = np.where(h >= 0, h + 1, 0)
    assert np.array_equal(swarm.bb["g"], expected)


@settings(max_examples=30, deadline=None)
@given(layouts, st.integers(3, 30))
def test_gradient_fades_to_zero_within_max_hops_plus_diameter(layout, max_hops) -> None:
    pts, sources = layout
    pos = np.asarray(pts)
    swarm = StaticSwarm(pos, max_hops=max_hops)
    swarm.bb["puller"][sources] = True
    h = hops(pos, sources)
    for _ in range(int(h.max()) + 2):
        swarm.step()
    swarm.bb["puller"][:] = False
    diameter = max(int(max(hops(pos, [i]).max() for i in range(len(pos)))), 1)
    for _ in range(max_hops + diameter):
        swarm.step()
    assert not swarm.bb["g"].any()


def test_a_sourceless_cluster_never_counts_to_infinity() -> None:
    pos = np.asarray([(0.8 * i, 0.0) for i in range(6)])
    swarm = StaticSwarm(pos, max_hops=10)
    swarm.bb["puller"][0] = True
    for _ in range(8):
        swarm.step()
    assert swarm.bb["g"].tolist() == [1, 2, 3, 4, 5, 6]
    swarm.bb["puller"][0] = False
    seen_max = 0
    for _ in range(10 + 6):
        swarm.step()
        seen_max = max(seen_max, int(swarm.bb["g"].max()))
    assert not swarm.bb["g"].any()
    assert seen_max <= 10
    assert swarm.bb["g.zero_for"].min() >= 1


@settings(max_examples=40, deadline=None)
@given(layouts)
def test_flood_reaches_each_robot_after_exactly_its_hop_distance(layout) -> None:
    pts, sources = layout
    pos = np.asarray(pts)
    swarm = StaticSwarm(pos)
    origin = sources[0]
    swarm.bb["f"][origin] = True
    swarm.layer.compose(swarm.bb, swarm.messages, 1, swarm.n)
    h = hops(pos, [origin])
    arrival = np.full(len(pos), -1)
    arrival[origin] = 0
    for t in range(1, int(h.max()) + 3):
        swarm.step()
        newly = swarm.bb["f"] & (arrival < 0)
        arrival[newly] = t
    assert np.array_equal(arrival, h)  # unreachable robots never get it (-1 == -1)


def test_gradient_converges_under_twenty_percent_message_loss() -> None:
    rng = np.random.default_rng(2)
    pos = rng.uniform(0, 2.5, size=(40, 2))
    h = hops(pos, [0])
    assert h.min() >= 0, "layout must be connected"
    swarm = StaticSwarm(pos, loss=0.2)
    swarm.bb["puller"][0] = True
    for _ in range(30):
        swarm.step()
    history = []
    for _ in range(200):
        swarm.step()
        history.append(swarm.bb["g"].copy())
    values = np.asarray(history)
    expected = h + 1
    exact = (values == expected[None]).mean()
    assert exact > 0.8  # most robots hold the exact hop count at most steps
    modes = np.asarray([np.bincount(values[:, i]).argmax() for i in range(len(pos))])
    assert np.array_equal(modes, expected)  # and every robot's usual value is the true one
    assert (values[:, h >= 0] > 0).mean() > 0.99  # connected robots almost never lose the field


def _plain_signals(swarm: StaticSwarm, heard: np.ndarray) -> dict[str, np.ndarray]:
    """What the signal stage should write for ``g``, ``h`` and ``f``, from the (n, n) mask of who
    heard whom and the messages of the step, over every pair."""
    m, out = swarm.messages, {}
    for g in swarm.layer.gradients:
        sent = m[g.name][0][None, :]
        usable = heard & (sent > 0) & (sent < g.max_hops)
        least = np.where(usable, sent, g.max_hops).min(axis=1)
        out[g.name] = np.where(least < g.max_hops, least + 1, 0)
    out["g"][swarm.bb["puller"].astype(bool)] = 1
    out["h"][(heard & (m["role"][0] == 1)[None, :]).any(axis=1)] = 1
    out["f"] = swarm.bb["f"] | (heard & m["f"][0][None, :]).any(axis=1)
    return out


@settings(max_examples=25, deadline=None)
@given(layouts, st.sampled_from([0.0, 0.3]), st.integers(0, 2**32 - 1))
def test_the_signals_are_the_plain_all_pairs_computation_step_by_step(layout, loss, seed) -> None:
    pts, sources = layout
    pos = np.asarray(pts)
    rng = np.random.default_rng(seed)
    swarm = StaticSwarm(pos, loss=loss, max_hops=6)
    swarm.bb["puller"][sources] = True
    swarm.bb["role"][:] = rng.integers(0, 2, len(pos)).astype(np.int8)
    swarm.bb["f"][sources[0]] = True
    swarm.layer.compose(swarm.bb, swarm.messages, 1, swarm.n)
    for t in range(1, 13):
        if t == 7:  # the sources go: the gradient fades
            swarm.bb["puller"][:] = False
        heard = all_pairs.heard(swarm.pos, swarm.comm, loss, np.zeros(1, np.uint64), t)
        want = _plain_signals(swarm, heard)
        swarm.step()
        for key, values in want.items():
            assert np.array_equal(swarm.bb[key], values.astype(swarm.bb[key].dtype)), (t, key)
