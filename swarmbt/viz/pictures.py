"""Pictures of a scenario in one call: simulate one world, then draw it (what the CLI runs).

Both functions check everything that can be checked before the simulation runs -- the output
suffix, the plotting libraries (and ffmpeg for .mp4), the ``signal`` name against the world's
blackboard -- so a mistake costs no simulated steps.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from swarmbt.scenario.loader import LoadedScenario

from . import simulate
from .animate import DEFAULT_FPS, AnimationInfo, check_animation_path, save_animation
from .deps import matplotlib_parts, pil_image
from .frame import ColorBy, Extent, check_signal
from .snapshot import DEFAULT_DPI, FIG_SIZE, check_snapshot_path, save_snapshot


@dataclass(frozen=True)
class SnapshotInfo:
    """What :func:`snapshot_scenario` wrote."""

    path: Path
    step: int
    """The step shown (the step the world stopped at, if it stopped before the one asked for)."""
    seed: int
    stopped: bool
    """The world stopped (``stop.after_found``) before the step asked for."""
    size: tuple[int, int]
    """(width, height) in pixels."""


def snapshot_scenario(
    loaded: LoadedScenario,
    path: Path | str,
    *,
    step: int,
    seed: int | None = None,
    executor: str = "batched",
    signal: str | None = None,
    contours: bool = False,
    color_by: ColorBy | str = ColorBy.role,
    extent: Extent | str = Extent.arena,
    dpi: float = DEFAULT_DPI,
    progress: simulate.Progress | None = None,
) -> SnapshotInfo:
    """Run one world of ``loaded`` to ``step`` and write its snapshot to ``path``."""
    out = check_snapshot_path(path)
    matplotlib_parts("drawing a snapshot")
    pil_image("drawing a snapshot")
    sim = simulate.start(loaded, seed=seed, steps=step, executor=executor)
    check_signal(signal, list(sim.bb))
    view = simulate.run_to(sim, step, progress)
    save_snapshot(out, view, loaded, signal=signal, contours=contours, color_by=color_by, extent=extent,
                  dpi=dpi)
    size = (round(FIG_SIZE[0] * dpi), round(FIG_SIZE[1] * dpi))
    return SnapshotInfo(path=out, step=int(view["step"]), seed=int(view["seed"]),
                        stopped=bool(view["stopped"] and view["step"] < step), size=size)


def animate_scenario(
    loaded: LoadedScenario,
    path: Path | str,
    *,
    steps: int,
    every: int = 1,
    seed: int | None = None,
    executor: str = "batched",
    fps: float = DEFAULT_FPS,
    signal: str | None = None,
    contours: bool = False,
    color_by: ColorBy | str = ColorBy.role,
    extent: Extent | str = Extent.arena,
    dpi: float = DEFAULT_DPI,
    progress: simulate.Progress | None = None,
) -> AnimationInfo:
    """Run one world of ``loaded`` for ``steps`` steps and write one frame every ``every`` steps.

    Frames show steps 0, every, 2·every, … and ``steps``; the animation ends early, at the
    stop step, when the world stops first (:func:`swarmbt.viz.simulate.views`).
    """
    out = check_animation_path(path)
    simulate.frame_steps(steps, every)  # rejects every < 1 before anything runs
    sim = simulate.start(loaded, seed=seed, steps=steps, executor=executor)
    check_signal(signal, list(sim.bb))
    views = list(simulate.views(sim, steps, every, progress))
    return save_animation(out, views, loaded, fps=fps, signal=signal, contours=contours, color_by=color_by,
                          extent=extent, dpi=dpi)
