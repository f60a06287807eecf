"""The gallery's wall between the nest and the food (``scenarios/gallery/wall_between_nest_and_food.yaml``):
with ``swarm.occlusion`` no message crosses the wall, and the beacons' food gradient routes round its
ends, so a beacon behind the wall holds more hops than its straight-line distance to the food needs.

Twelve worlds in one batch, 600 steps: the field has formed by then in most of them (in some no
walker has touched the food yet, or the beacons on the food's side never learnt the way to the nest)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarmbt.scenario.loader import load_scenario
from swarmbt.sim import Simulation
from tests.shipped import SCENARIOS

SCENARIO = SCENARIOS / "gallery" / "wall_between_nest_and_food.yaml"
SEEDS = list(range(12))
STEPS = 600
ROUTED = 2
"""A world's field routes round the wall when some beacon whose straight line to the food's beacon
crosses the wall holds at least this many hops more than ceil(distance / comm_range), the fewest
any chain of links could need. Measured over these twelve worlds: with the wall open to radio
(occlusion off) the largest is 0 or 1 in every world (beacons stand closer than the radio's range,
which costs at most a hop here); with occlusion it is 3 or 4 in six worlds and 2 in one, and the
other five have no field behind the wall yet. Half the worlds must show it."""


def _crosses(p: np.ndarray, q: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Whether each segment p[i]→q[i] (or p[i, j]→q[i, j]) crosses the segment a→b (ends strictly
    on opposite sides of each other's lines), by plain cross products."""
    def side(o: np.ndarray, d: np.ndarray, r: np.ndarray) -> np.ndarray:
        return np.sign(d[..., 0] * (r[..., 1] - o[..., 1]) - d[..., 1] * (r[..., 0] - o[..., 0]))

    apart = side(a, b - a, p) * side(a, b - a, q) < 0
    straddle = side(p, q - p, a) * side(p, q - p, b) < 0
    return np.asarray(apart & straddle)


def _run(occlusion: bool) -> tuple[Simulation, list[int], np.ndarray, np.ndarray]:
    """The scenario's worlds, counting heard links across the wall's line at every step: the links
    of a step were heard at the positions the step started from, kept from the observer's previous
    call."""
    loaded = load_scenario(SCENARIO, [f"swarm.occlusion={str(occlusion).lower()}"])
    (a, b) = loaded.model.world.obstacles[0].segment
    a_, b_ = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    sim = Simulation(loaded.model, loaded.trees, SEEDS, steps=STEPS)
    across: list[int] = []
    before: list[np.ndarray] = []

    def count(s: Simulation) -> None:
        if s.last_ctx is not None:
            heard = s.last_ctx.radio.to_dense("heard").reshape(s.worlds, s.n, s.n)
            pos = before[-1]
            across.append(int((heard & _crosses(pos[:, :, None, :], pos[:, None, :, :], a_, b_)).sum()))
        before.append(s.pos.copy())

    sim.observe(count)
    sim.run()
    return sim, across, a_, b_


def _largest_detour(sim: Simulation, w: int, a: np.ndarray, b: np.ndarray) -> int | None:
    """World ``w``'s largest food-gradient hops - ceil(distance / comm_range) over the beacons whose
    straight line to the food's beacon (the gradient's source, value 1) crosses the wall; ``None``
    when the field has no such beacon yet."""
    view = sim.world_view(w)
    bb, pos = view["blackboard"], view["positions"]
    beacon = bb["role"] == sim.scenario.swarm.roles.index("beacon")
    value = bb["food_gradient"]
    source = np.flatnonzero(beacon & (value == 1))
    if len(source) == 0:
        return None
    s = pos[source[0]]
    behind = np.flatnonzero(beacon & (value > 0) & _crosses(pos, np.broadcast_to(s, pos.shape), a, b))
    if len(behind) == 0:
        return None
    reach = sim.scenario.swarm.comm_range
    detours = [int(value[i]) - 1 - math.ceil(float(np.hypot(*(pos[i] - s))) / reach) for i in behind]
    assert min(detours) >= 0  # no chain of links is shorter than the straight line
    return max(detours)


@pytest.mark.slow
def test_no_message_crosses_the_wall_and_the_food_gradient_routes_round_it() -> None:
    sim, across, a, b = _run(True)
    assert len(across) == STEPS
    assert sum(across) == 0
    detours = [_largest_detour(sim, w, a, b) for w in range(len(SEEDS))]
    routed = [d for d in detours if d is not None and d >= ROUTED]
    assert len(routed) >= len(SEEDS) // 2, detours
