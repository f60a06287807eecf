"""Collisions, the wall and the unicycle: bodies never overlap and never leave the arena."""

from __future__ import annotations

import numpy as np

from swarmbt.sim import Simulation
from tests.world.helpers import factory, scenario, wander


def _pair_min(pos: np.ndarray) -> float:
    d = np.sqrt(((pos[:, :, None, :] - pos[:, None, :, :]) ** 2).sum(-1))
    d += np.eye(pos.shape[1])[None] * 1e9
    return float(d.min())


def test_fifty_packed_robots_at_top_speed_never_overlap() -> None:
    sc = scenario(swarm={"robots": 50, "start_spacing": 0.072, "pullers": 0})
    sim = Simulation(sc, {"t": None}, [1, 2], runner_factory=factory(wander))
    r = sc.swarm.body_radius
    for _ in range(200):
        sim.step()
        assert _pair_min(sim.pos) >= 1.9 * r


def test_robots_driving_outward_stay_inside_the_arena() -> None:
    def outward(ctx, idx):  # top speed straight ahead, whatever is there
        ctx.set_motion(idx, ctx.hardware.max_speed, 0.0)

    sc = scenario(world={"arena_radius": 0.6, "food": {"distance": 0.3}}, swarm={"pullers": 0})
    sim = Simulation(sc, {"t": None}, [3], runner_factory=factory(outward))
    # contact slop lets a body touch the wall by a few hundredths of its radius, never more
    limit = sc.world.arena_radius - 0.9 * sc.swarm.body_radius
    for _ in range(150):
        sim.step()
        assert np.hypot(sim.pos[..., 0], sim.pos[..., 1]).max() <= limit
        assert _pair_min(sim.pos) >= 1.9 * sc.swarm.body_radius


def test_speed_and_turn_are_bounded() -> None:
    def fast_sideways(ctx, idx):  # asks for ten times top speed, straight left
        ctx.set_motion(idx, 0.0, 10 * ctx.hardware.max_speed)

    sc = scenario(swarm={"robots": 1, "pullers": 0})
    sim = Simulation(sc, {"t": None}, [0], runner_factory=factory(fast_sideways))
    for _ in range(10):
        before, h0 = sim.pos.copy(), sim.heading.copy()
        sim.step()
        moved = float(np.hypot(*(sim.pos - before)[0, 0]))
        turned = abs((sim.heading - h0 + np.pi) % (2 * np.pi) - np.pi)[0, 0]
        assert moved <= sc.swarm.max_speed + 1e-12
        assert turned <= sc.swarm.max_turn + 1e-12


def test_zero_command_means_standing_still() -> None:
    sc = scenario(swarm={"pullers": 0})
    sim = Simulation(sc, {"t": None}, [5], runner_factory=factory(None))
    start = sim.pos.copy()
    for _ in range(5):
        sim.step()
    assert np.array_equal(start, sim.pos)
