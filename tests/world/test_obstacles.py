"""Obstacles and non-circular walls: found through the index as by brute force, sensed ahead,
never driven into, the same on both executors and both geometry paths; the corner-nest gallery."""

from __future__ import annotations

import numpy as np
import pytest

from swarmbt.scenario.loader import load_scenario, load_scenario_text
from swarmbt.sim import Simulation, run_seeds
from swarmbt.world.arena import Arena, capsules_of, nearest_offsets
from swarmbt.world.motion import governor
from swarmbt.world.neighbours import find_neighbours
from swarmbt.world.senses import obstacles_ahead
from tests.shipped import ROOT

ROOM = """\
name: room
seed: 0
steps: 40
world:
  arena: {rectangle: {width: 4.0, height: 3.0}}
  nest: {at: [-1.0, -0.6], radius: 0.15}
  food: {at: [0.8, 0.5], radius: 0.1}
  obstacles:
    - {segment: [[-0.4, -1.5], [-0.4, 0.3]], thickness: 0.04}
    - {circle: {at: [-1.0, 0.2], radius: 0.15}}
    - {polygon: [[0.3, -0.9], [1.1, -0.9], [0.7, -0.3]]}
swarm:
  robots: 20
  comm_range: 1.5
  pullers: 2
signals:
  nest_gradient: {gradient: {source: at_nest, relay: beacon}}
  food_gradient: {gradient: {source: at_food, relay: beacon}}
phases:
  initial: gradient
  gradient:
    tree: gradient
"""


def test_the_index_finds_exactly_the_pairs_brute_force_finds() -> None:
    world = load_scenario_text(ROOM).model.world
    arena = Arena(world, 0.085)
    pts = np.random.default_rng(1).uniform([-2.1, -1.6], [2.1, 1.6], size=(3, 500, 2))
    fast, slow = arena.contacts(pts), arena.contacts_brute(pts)
    assert len(fast) > 20  # the sample does reach obstacles and walls
    for name in ("w", "i", "k", "dx", "dy", "norm", "surface"):
        assert np.array_equal(getattr(fast, name), getattr(slow, name)), name


def test_capsule_distances_are_exact_on_simple_shapes() -> None:
    world = load_scenario_text(ROOM).model.world
    caps = capsules_of(world)
    k = np.asarray([0, 0, 1], dtype=np.intp)
    dx, _, norm, surface = nearest_offsets(np.asarray([0.0, -0.4, -1.0]), np.asarray([0.0, 0.5, -0.3]), caps, k)
    assert surface[0] == 0.4 - 0.02 and dx[0] == -0.4  # beside the wall
    assert np.isclose(norm[1], 0.2) and np.isclose(surface[1], 0.18)  # past its end: the round cap
    assert np.isclose(surface[2], 0.5 - 0.15)  # the pillar's rim


def test_a_robot_senses_a_wall_ahead_and_the_governor_stops_it_short() -> None:
    world = load_scenario_text(ROOM).model.world
    r, v = 0.035, 0.05
    arena = Arena(world, max(2 * r, r + v))
    # three robots facing the segment x = -0.4 (surface at -0.42) from 0.06 m away; one facing away
    pos = np.asarray([[[-0.48, -1.0], [-0.48, -0.9], [-0.48, -0.8]]])
    heading = np.asarray([[0.0, 0.3, np.pi]])
    cos, sin = np.cos(heading), np.sin(heading)
    contacts = arena.contacts(pos)
    ahead = obstacles_ahead(contacts, cos, sin, r, (1, 3))
    assert ahead.tolist() == [[True, True, False]]
    pairs = find_neighbours(pos, 3.5 * r + 2 * v).near_pairs(3.5 * r + 2 * v)
    capped = governor(np.full((1, 3), v), (cos, sin), pos, pairs, body_radius=r, arena_radius=None,
                      max_speed=v, contacts=contacts)
    gap = 0.06 - r
    assert np.isclose(capped[0, 0], gap) and capped[0, 1] > gap and capped[0, 2] == v


def test_a_world_with_obstacles_is_the_same_on_both_executors_and_alone() -> None:
    sc = load_scenario_text(ROOM)
    digests = {}
    for executor in ("batched", "py_trees"):
        res = run_seeds(sc.model, sc.trees, [0, 1], executor=executor, steps=20)
        digests[executor] = [r.state_digest for r in res]
    assert len({tuple(d) for d in digests.values()}) == 1
    alone = run_seeds(sc.model, sc.trees, [1], steps=20)
    assert alone[0].state_digest == digests["batched"][1]


@pytest.mark.slow
def test_the_corner_nest_gallery_stays_in_its_room_and_carries_food_home() -> None:
    sc = load_scenario(ROOT / "scenarios" / "gallery" / "rectangle_corner_nest.yaml")
    sim = Simulation(sc.model, sc.trees, list(range(10)))
    arena = Arena(sc.model.world, 0.0)
    r = sc.model.swarm.body_radius
    worst = {"wall": 0.0, "obstacle": 0.0}

    def look(s: Simulation) -> None:
        brute = Arena(sc.model.world, r).contacts_brute(s.pos)
        owner = arena.caps.owner[brute.k]
        for name, which in (("wall", owner < 0), ("obstacle", owner >= 0)):
            if which.any():
                worst[name] = max(worst[name], float((r - brute.surface[which]).max()))

    sim.observe(look)
    results = sim.run()
    hw, hh = 2.0, 1.5
    assert (np.abs(sim.pos[..., 0]) <= hw).all() and (np.abs(sim.pos[..., 1]) <= hh).all()
    assert worst["wall"] < 0.1 * r and worst["obstacle"] < 0.1 * r  # overlaps of a few millimetres at most
    assert sum(res.found for res in results) >= 9
    assert sum(res.returned > 0 for res in results) >= 8
