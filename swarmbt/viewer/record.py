"""Running one world and keeping the frames a viewer shows.

A frame is the world at a step: every robot's position, heading, blackboard (every key), the pairs
of robots that heard each other at that step and, for steps after the start, the phase whose tree
it ticked and that tree's node statuses. Frames are
kept at steps 0, K, 2K, … up to the step the world stopped at. Trees and blackboards come from a
:class:`~swarmbt.tracing.record.TraceRecorder` of every robot at the same stride (what each robot
heard is left out), positions and the heard links (:func:`swarmbt.viz.simulate.heard_links`,
from the step's radio) from an observer; both only read, so the world runs as
``swarmbt run --seed S --steps N`` runs it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from swarmbt.tracing.nodes import NodeRow
from swarmbt.tracing.record import TraceRecorder
from swarmbt.viz.scene import Scene, scene_of
from swarmbt.viz.simulate import heard_links

if TYPE_CHECKING:
    from swarmbt.scenario.loader import LoadedScenario
    from swarmbt.sim import Simulation

Progress = Callable[[int, int], None]


@dataclass
class Recording:
    """Frames of one world: arrays with one row per frame (and one column per robot)."""

    scenario: str
    seed: int
    scene: Scene
    """The arena, obstacles, nest and food sources (the food where the simulation put it)."""
    comm_range: float
    body_radius: float
    roles: tuple[str, ...]
    phases: tuple[str, ...]
    trees: list[str]
    """The tree each phase runs, by phase index."""
    tables: list[list[NodeRow]]
    """The nodes of each phase's tree, pre-order."""
    gradients: list[str]
    floods: list[str]
    steps: NDArray[np.int64]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    heading: NDArray[np.float64]
    ticked: NDArray[np.int16]
    """(frames, robots): the phase whose tree ticked at the frame's step; -1 at step 0."""
    status: NDArray[np.int8]
    """(frames, robots, nodes of the largest tree): status codes, INVALID past a smaller tree's end."""
    blackboard: dict[str, np.ndarray] = field(default_factory=dict)
    """Key -> (frames, robots)."""
    links: list[NDArray[np.intp]] = field(default_factory=list)
    """Per frame, the (k, 2) pairs ``i < j`` of robots where one heard the other at the frame's step
    (none at step 0)."""
    stopped: int = 0
    """The step the world stopped at."""


def record_world(loaded: LoadedScenario, *, seed: int | None = None, steps: int | None = None, every: int = 1,
                 executor: str = "batched", progress: Progress | None = None) -> Recording:
    """Run one world of ``loaded`` for ``steps`` steps (default its cap) and keep a frame every ``every``."""
    from swarmbt.sim import Simulation

    if every < 1:
        raise ValueError(f"every must be at least 1, got {every}")
    model = loaded.model
    world_seed = model.seed if seed is None else seed
    cap = model.steps if steps is None else steps
    sim = Simulation(model, loaded.trees, [world_seed], executor=executor, steps=cap)
    n = sim.n
    trace = TraceRecorder(range(n), first=every, last=cap, every=every, heard=False)
    trace.attach(sim)
    poses: list[tuple[NDArray[np.float64], NDArray[np.float64]]] = []
    links: list[NDArray[np.intp]] = []
    start_bb: dict[str, np.ndarray] = {}

    def observe(s: Simulation) -> None:
        t = s.step_count
        if t == 0:
            start_bb.update({k: s.bb[k][:n].copy() for k in s.bb})
        if t % every == 0 and s.end_step[0] == t:
            poses.append((s.pos[0].copy(), s.heading[0].copy()))
            links.append(heard_links(s) if t > 0 else np.zeros((0, 2), dtype=np.intp))
        if progress is not None:
            progress(t, cap)

    sim.observe(observe)
    sim.run()
    return _assemble(sim, trace, poses, links, start_bb, every)


def _assemble(sim: Simulation, trace: TraceRecorder, poses: list[tuple[NDArray[np.float64], NDArray[np.float64]]],
              links: list[NDArray[np.intp]], start_bb: dict[str, np.ndarray], every: int) -> Recording:
    n = sim.n
    frames = len(poses)
    assert len(trace.ticks) == frames - 1, (len(trace.ticks), frames)
    width = max(len(t) for t in trace.tables)
    status = np.zeros((frames, n, width), dtype=np.int8)
    ticked = np.full((frames, n), -1, dtype=np.int16)
    bb = {k: np.empty((frames, n), dtype=v.dtype) for k, v in start_bb.items()}
    for k, v in start_bb.items():
        bb[k][0] = v
    for f, tick in enumerate(trace.ticks, start=1):
        ticked[f] = tick.ticked
        for r, codes in enumerate(tick.statuses):
            status[f, r, : len(codes)] = codes
        for k, v in tick.blackboard.items():
            bb[k][f] = v
    sc = sim.scenario
    return Recording(
        scenario=sc.name, seed=int(sim.seeds[0]), scene=scene_of(sc.world, sim.world_view(0)["food_sources"]),
        comm_range=sc.swarm.comm_range, body_radius=sc.swarm.body_radius, roles=tuple(sc.swarm.roles),
        phases=tuple(sim.machine.names), trees=list(sim.machine.trees), tables=trace.tables,
        gradients=[g.name for g in sim.signals.gradients], floods=[f.name for f in sim.signals.floods],
        steps=np.arange(frames, dtype=np.int64) * every,
        x=np.stack([p[:, 0] for p, _ in poses]), y=np.stack([p[:, 1] for p, _ in poses]),
        heading=np.stack([h for _, h in poses]), ticked=ticked, status=status, blackboard=bb,
        links=links, stopped=int(sim.end_step[0]),
    )
