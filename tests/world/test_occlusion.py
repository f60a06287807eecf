"""Occlusion (``swarm.occlusion``): the geometry of a blocked link, the grid index against the
plain all-pairs test, and worlds whose walls stop messages."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmbt.scenario.loader import load_scenario
from swarmbt.scenario.model import ArenaSpec, WorldSpec
from swarmbt.sim import Simulation, run_seeds
from swarmbt.world.neighbours import Neighbours, from_candidates
from swarmbt.world.occlusion import Occluders, Occlusion, blocked_plain, occluders_of, wall_edges
from tests.shipped import ROOT
from tests.world import all_pairs


def _links(points: list[tuple[float, float]]) -> tuple[Neighbours, np.ndarray, np.ndarray]:
    """Every ordered pair of ``points`` (one world), with the positions."""
    xy = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    n = len(xy)
    x, y = xy[:, 0].copy(), xy[:, 1].copy()
    a, b = np.triu_indices(n, k=1)
    return from_candidates(1, n, np.inf, x, y, a, b), x, y


def _world(data: dict[str, Any]) -> WorldSpec:
    """A world from plain data, validated as the loader validates (JSON: lists are points)."""
    return WorldSpec.model_validate_json(json.dumps(data))


def _blocked(world: dict[str, Any], p: tuple[float, float], q: tuple[float, float]) -> bool:
    """Whether the line from ``p`` to ``q`` is blocked in ``world``, by the index and by the plain
    test (which must agree), in both directions (which must agree)."""
    occ = occluders_of(_world(world))
    links, x, y = _links([p, q])
    fast = Occlusion(occ, 1.0).blocked(links, x, y)
    plain = blocked_plain(links, x, y, occ)
    assert fast.tolist() == plain.tolist()
    assert fast[0] == fast[1]
    return bool(fast[0])


WALL = {"obstacles": [{"segment": [[0.0, -1.0], [0.0, 1.0]], "thickness": 0.1}]}


def test_a_wall_between_two_robots_blocks_and_one_beside_them_does_not() -> None:
    assert _blocked(WALL, (-0.5, 0.0), (0.5, 0.0))
    assert _blocked(WALL, (-0.5, -0.9), (0.5, 0.9))  # slanted, still across
    assert not _blocked(WALL, (-0.5, 0.0), (-0.1, 0.0))  # both on one side
    assert not _blocked(WALL, (-0.5, 1.5), (0.5, 1.5))  # past its end


def test_a_wall_blocks_within_half_its_thickness_of_its_line_and_around_its_ends() -> None:
    assert _blocked(WALL, (-0.5, 0.0), (-0.04, 0.0))  # ends inside the capsule (half-width 0.05)
    assert not _blocked(WALL, (-0.5, 0.0), (-0.06, 0.0))
    assert _blocked(WALL, (-0.5, 1.04), (0.5, 1.04))  # round end cap
    assert not _blocked(WALL, (-0.5, 1.06), (0.5, 1.06))
    thin = {"obstacles": [{"segment": [[0.0, -1.0], [0.0, 1.0]]}]}  # the default 0.02 m
    assert not _blocked(thin, (-0.5, 0.0), (-0.02, 0.0))


def test_a_polygon_blocks_a_line_that_meets_an_edge_or_a_corner() -> None:
    square = {"obstacles": [{"polygon": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]}]}
    assert _blocked(square, (-1.0, 0.0), (1.0, 0.0))
    assert _blocked(square, (-1.0, 0.0), (0.0, 0.0))  # into it
    assert _blocked(square, (-1.0, -0.5), (1.0, -0.5))  # along an edge: collinear overlap
    assert _blocked(square, (0.0, -1.0), (1.0, 0.0))  # through the corner (0.5, -0.5) only
    assert not _blocked(square, (0.0, -1.01), (1.01, 0.0))  # just beside the corner
    assert not _blocked(square, (-1.0, 0.6), (1.0, 0.6))
    assert not _blocked(square, (-0.2, 0.0), (0.2, 0.1))  # both inside: no edge between them


def test_a_circle_blocks_a_line_passing_within_its_radius() -> None:
    pillar = {"obstacles": [{"circle": {"at": [1.0, 1.0], "radius": 0.25}}]}
    assert _blocked(pillar, (0.0, 1.2), (2.0, 1.2))
    assert not _blocked(pillar, (0.0, 1.3), (2.0, 1.3))
    assert not _blocked(pillar, (0.0, 1.0), (0.7, 1.0))  # stops short of it


def test_a_non_convex_arena_wall_blocks_the_line_across_its_notch() -> None:
    ell = [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [2.0, 2.0], [2.0, 4.0], [0.0, 4.0]]
    world = {"arena": {"polygon": ell}}
    assert _blocked(world, (3.0, 1.0), (1.0, 3.0))  # across the missing corner
    assert not _blocked(world, (3.0, 1.0), (1.0, 1.0))
    assert len(occluders_of(_world(world))) == len(ell)


def test_convex_arenas_are_left_out_their_walls_still_block_lines_across_them() -> None:
    box = ArenaSpec.model_validate_json('{"rectangle": {"width": 4.0, "height": 2.0}}')
    triangle = {"arena": {"polygon": [[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]]}}
    assert len(occluders_of(_world({"arena": {"rectangle": {"width": 4.0, "height": 2.0}}}))) == 0
    assert len(occluders_of(_world(triangle))) == 0
    assert len(occluders_of(_world({"arena_radius": 3.0}))) == 0
    hexagon = [[2.0, 0.0], [1.0, 1.7], [-1.0, 1.7], [-2.0, 0.0], [-1.0, -1.7], [1.0, -1.7]]
    assert len(occluders_of(_world({"arena": {"polygon": hexagon}}))) == 0
    star = [[2.0, 0.0], [-1.6, 1.2], [0.6, -1.9], [0.6, 1.9], [-1.6, -1.2]]
    assert len(occluders_of(_world({"arena": {"polygon": star}}))) == 5  # one way, round twice
    # the rectangle's own edges, as capsules of width 0, block what crosses them
    edges = wall_edges(box)
    occ = _edge_occluders(edges)
    links, x, y = _links([(0.0, 0.0), (3.0, 0.0), (1.0, 0.5)])
    got = Occlusion(occ, 1.0).blocked(links, x, y)
    pairs = list(zip(links.receivers.tolist(), links.senders.tolist(), strict=True))
    assert {p for p, b in zip(pairs, got.tolist(), strict=True) if b} == {(0, 1), (1, 0), (1, 2), (2, 1)}
    assert got.tolist() == blocked_plain(links, x, y, occ).tolist()


def _edge_occluders(edges: list[tuple[tuple[float, float], tuple[float, float]]]) -> Occluders:
    e = np.asarray(edges, dtype=np.float64).reshape(-1, 4)
    z = np.zeros(0)
    return Occluders(e[:, 0].copy(), e[:, 1].copy(), e[:, 2].copy(), e[:, 3].copy(), np.zeros(len(e)), z, z, z)


# -- the index against the plain test --------------------------------------------------------------------

_coord = st.floats(-6.0, 6.0, allow_nan=False)
_point = st.tuples(_coord, _coord)


@st.composite
def _scene(draw: st.DrawFn) -> tuple[Occluders, list[tuple[float, float]]]:
    """Random capsules and discs, and robots among them; some robots placed exactly on, or a hair
    off, an occluder's line, end or corner (the touching and collinear cases)."""
    segs = draw(st.lists(st.tuples(_point, _point, st.sampled_from([0.0, 0.0, 0.01, 0.1, 0.5])), max_size=8))
    segs = [(a, b, h) for a, b, h in segs if a != b]
    discs = draw(st.lists(st.tuples(_point, st.floats(0.01, 1.0)), max_size=3))
    robots = draw(st.lists(_point, min_size=2, max_size=12))
    for a, b, _h in segs[:3]:
        t = draw(st.sampled_from([0.0, 0.5, 1.0, 2.0, -1.0]))
        nudge = draw(st.sampled_from([0.0, 1e-12, -1e-9, 1e-6]))
        robots.append((a[0] + t * (b[0] - a[0]) + nudge, a[1] + t * (b[1] - a[1])))
    s = np.asarray([(*a, *b, h) for a, b, h in segs], dtype=np.float64).reshape(-1, 5)
    d = np.asarray([(*c, r) for c, r in discs], dtype=np.float64).reshape(-1, 3)
    occ = Occluders(*(s[:, k].copy() for k in range(5)), *(d[:, k].copy() for k in range(3)))
    return occ, robots


@settings(max_examples=150, deadline=None)
@given(_scene(), st.sampled_from([0.3, 1.0, 4.0]))
def test_the_grid_blocks_exactly_what_the_plain_test_blocks(scene: Any, cell: float) -> None:
    occ, robots = scene
    links, x, y = _links(robots)
    fast = Occlusion(occ, cell).blocked(links, x, y)
    assert fast.tolist() == blocked_plain(links, x, y, occ).tolist()
    reverse = {(int(r), int(s)): bool(b) for r, s, b in zip(links.receivers, links.senders, fast, strict=True)}
    assert all(reverse[(s, r)] == b for (r, s), b in reverse.items())


# -- worlds ---------------------------------------------------------------------------------------------

_SEED = 3
_OPEN = ["swarm.start={scatter: {at: [0.0, 0.0], radius: 1.0}}"]
"""Robots scattered over a disc the wall cuts: they start on both sides of it and none on it."""
_A, _B = np.array([0.4, -1.5]), np.array([0.4, 1.5])
_WALL = f"world.obstacles=[{{segment: [{_A.tolist()}, {_B.tolist()}], thickness: 0.02}}]"
_WALLED = [*_OPEN, "swarm.occlusion=true", _WALL]


def _gradient(*extra: str) -> Any:
    return load_scenario(ROOT / "scenarios" / "gradient.yaml", [*_WALLED, *extra])


def _crossing(pos: np.ndarray) -> np.ndarray:
    """(n, n): whether the segment between robots i and j crosses the wall's segment (ends strictly
    on opposite sides of each other's lines), by plain cross products."""
    def side(o: np.ndarray, d: np.ndarray, p: np.ndarray) -> np.ndarray:
        return np.sign(d[..., 0] * (p[..., 1] - o[..., 1]) - d[..., 1] * (p[..., 0] - o[..., 0]))

    p, q = pos[:, None, :], pos[None, :, :]
    wall = _B - _A
    apart = side(_A, wall, p) * side(_A, wall, q) < 0
    straddle = side(p, q - p, _A) * side(p, q - p, _B) < 0
    return np.asarray(apart & straddle)


def _crossings(occlusion: bool) -> list[int]:
    """Heard links across the wall, at every step of a short run.

    An observer (:meth:`Simulation.observe`) runs after each step, when ``last_ctx.radio`` holds the
    step's links; they were heard at the positions the step started from, which the observer kept
    from its previous call."""
    loaded = _gradient(f"swarm.occlusion={str(occlusion).lower()}")
    sim = Simulation(loaded.model, loaded.trees, [_SEED], steps=25)
    found: list[int] = []
    before: list[np.ndarray] = []

    def check(s: Simulation) -> None:
        if s.last_ctx is not None:
            heard = s.last_ctx.radio.to_dense("heard").reshape(s.n, s.n)
            found.append(int((heard & _crossing(before[-1][0])).sum()))
        before.append(s.pos.copy())

    sim.observe(check)
    sim.run()
    return found


def test_no_heard_link_crosses_the_wall_at_any_step() -> None:
    blocked = _crossings(True)
    assert len(blocked) == 25
    assert sum(blocked) == 0
    assert sum(_crossings(False)) > 0  # without occlusion, robots on either side hear each other


def _digests(loaded: Any, executor: str = "batched") -> list[str]:
    results = run_seeds(loaded.model, loaded.trees, [0, 1], steps=25, executor=executor)
    return [r.state_digest for r in results]


def test_both_executors_drop_the_same_links_and_a_world_alone_too() -> None:
    loaded = _gradient("swarm.message_loss=0.2")
    batched = _digests(loaded)
    assert _digests(loaded, "py_trees") == batched
    open_air = load_scenario(ROOT / "scenarios" / "gradient.yaml", [*_OPEN, "swarm.message_loss=0.2"])
    assert _digests(open_air) != batched  # the wall changed what was heard
    alone = run_seeds(loaded.model, loaded.trees, [1], steps=25)
    assert alone[0].state_digest == batched[1]  # a world's run does not depend on its batch


def test_the_links_heard_each_step_are_every_pair_in_range_the_plain_test_leaves_open() -> None:
    loaded = _gradient()
    comm = loaded.model.swarm.comm_range
    occ = occluders_of(loaded.model.world)
    steps: list[int] = []

    def check(s: Simulation) -> None:  # after decide: the positions are still those heard at
        assert s.last_ctx is not None
        x, y = s.pos[:, :, 0].reshape(-1), s.pos[:, :, 1].reshape(-1)
        i, j = np.nonzero(all_pairs.within(s.pos, comm))
        every = from_candidates(1, s.n, comm, x, y, i[i < j], j[i < j])
        want = every.where(~blocked_plain(every, x, y, occ))
        got = s.last_ctx.radio.links
        assert np.array_equal(got.receivers, want.receivers) and np.array_equal(got.senders, want.senders)
        assert len(want) < len(every)  # the wall blocked some
        steps.append(s.step_count)

    sim = Simulation(loaded.model, loaded.trees, [5], steps=10)
    sim.observe_decisions(check)
    sim.run()
    assert len(steps) == 10


def test_without_occlusion_no_occlusion_code_runs() -> None:
    walled = load_scenario(ROOT / "scenarios" / "gradient.yaml", [*_OPEN, _WALL])
    assert Simulation(walled.model, walled.trees, [0], steps=1).occlusion is None
    assert Simulation(_gradient().model, _gradient().trees, [0], steps=1).occlusion is not None


def test_links_from_candidates_are_tested_like_any_other() -> None:
    # a structure built by another index (the benchmark's k-d tree path) gets the same answer
    xy = np.array([[-0.5, 0.0], [0.5, 0.0], [-0.5, 0.5]])
    x, y = xy[:, 0].copy(), xy[:, 1].copy()
    links = from_candidates(1, 3, 2.0, x, y, np.array([0, 0, 1]), np.array([1, 2, 2]))
    occ = occluders_of(_world(WALL))
    assert Occlusion(occ, 1.0).blocked(links, x, y).tolist() == blocked_plain(links, x, y, occ).tolist()
    assert blocked_plain(links, x, y, occ).sum() == 4  # 0-1 and 2-1, both ways
