"""Running one world of a scenario to the steps a picture shows.

Pictures show one world (one seed). A *view* is the dict of
:meth:`swarmbt.sim.Simulation.world_view` plus keys added here: ``links`` (the pairs of robots
that heard each other at the step), ``seed`` (the world's seed) and ``stopped`` (True once the
world stopped before its step cap, ``stop.after_found`` steps after the food was found; its
``step`` is then the step it stopped at). The view is the
global, omniscient state of the world, for pictures only -- robots never see it.

This module needs no plotting library.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmbt.scenario.loader import LoadedScenario
from swarmbt.sim import Simulation

from .frame import PictureError

View = dict[str, Any]
Progress = Callable[[int, int], None]


def start(
    loaded: LoadedScenario, *, seed: int | None = None, steps: int, executor: str = "batched"
) -> Simulation:
    """A one-world simulation of ``loaded`` with the given seed (default: the scenario's) and cap."""
    first = loaded.model.seed if seed is None else seed
    return Simulation(loaded.model, loaded.trees, [first], executor=executor, steps=max(1, steps))


def heard_links(sim: Simulation, w: int = 0) -> NDArray[np.intp]:
    """``(k, 2)`` robot pairs ``(i, j)``, ``i < j``, of world ``w`` where one heard the other at the
    last step taken: the links a message crossed (radio range, loss, faults and, where the world
    has it, occlusion all applied), read from the step's radio's links (``sim.last_ctx.radio``).
    Empty before the first step."""
    ctx = sim.last_ctx
    if ctx is None:
        return np.zeros((0, 2), dtype=np.intp)
    links = ctx.radio.neighbourhood.links
    lo, hi = int(links.indptr[w * sim.n]), int(links.indptr[(w + 1) * sim.n])
    a = links.receivers[lo:hi] - w * sim.n
    b = links.senders[lo:hi] - w * sim.n
    pairs = np.unique(np.minimum(a, b) * sim.n + np.maximum(a, b))
    return np.stack([pairs // sim.n, pairs % sim.n], axis=1).astype(np.intp)


def view_of(sim: Simulation) -> View:
    """The current view of the simulation's first world, with ``seed``, ``stopped`` and ``links``
    (:func:`heard_links`) added."""
    view = sim.world_view(0)
    view["links"] = heard_links(sim)
    end = int(sim.end_step[0])
    view["seed"] = int(sim.seeds[0])
    view["stopped"] = bool(sim.done and end < sim.cap)
    if sim.done:
        view["step"] = end  # a stopped world's clock stands still
    return view


def run_to(sim: Simulation, step: int, progress: Progress | None = None) -> View:
    """Step until ``step`` (or until the world stops) and return the view there."""
    while sim.step_count < step and not sim.done:
        sim.step()
        if progress is not None:
            progress(sim.step_count, step)
    return view_of(sim)


def frame_steps(steps: int, every: int) -> list[int]:
    """The steps an animation shows: 0, every, 2·every, … and always ``steps`` itself."""
    if every < 1:
        raise PictureError(f"--every {every}: one frame every K steps needs K of at least 1")
    shown = list(range(0, steps + 1, every))
    if shown[-1] != steps:
        shown.append(steps)
    return shown


def views(sim: Simulation, steps: int, every: int = 1, progress: Progress | None = None) -> Iterator[View]:
    """The views at :func:`frame_steps` ``(steps, every)``; the last one is where the world stopped.

    When the world stops before ``steps`` (``stop.after_found``), one last view at the stop
    step ends the sequence: an animation should not show a frozen world for the rest.
    """
    overall: Progress | None = None
    if progress is not None:
        report = progress

        def overall(done: int, _target: int) -> None:
            report(done, steps)

    for step in frame_steps(steps, every):
        view = run_to(sim, step, overall)
        yield view
        if view["step"] < step or (sim.done and step < steps):
            return
