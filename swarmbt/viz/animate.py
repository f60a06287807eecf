"""The snapshot view over time: an animated GIF (pillow) or an MP4 (ffmpeg, when present).

Every frame is drawn exactly as :mod:`swarmbt.viz.snapshot` draws a snapshot, on one reused
figure, and one square of the world is shown for the whole animation (the box around everything
any frame shows, for ``extent="swarm"``), so robots move and nothing else jumps. Phase switches
show as the caption's phase counts changing and, with ``color_by="phase"``, as robots changing
colour.

GIF frames share one fixed palette that contains every colour of :mod:`swarmbt.viz.colors`
exactly (plus a colour cube and greys for text and antialiasing), so a robot keeps its legend
colour in every frame and colours do not flicker between frames. MP4 needs the ffmpeg encoder;
:func:`check_animation_path` says how to get it before any simulation is run.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from swarmbt.errors import MissingExtraError
from swarmbt.scenario.loader import LoadedScenario
from swarmbt.scenario.model import Scenario

from . import colors
from .deps import ffmpeg_available, matplotlib_parts, pil_image
from .frame import ColorBy, Extent, Frame, PictureError, bounds_for, check_signal, model_of
from .snapshot import DEFAULT_DPI, Style, draw, new_figure, robot_radius, to_image

if TYPE_CHECKING:
    from PIL.Image import Image

ANIMATION_SUFFIXES = (".gif", ".mp4")
DEFAULT_FPS = 10
FFMPEG_HINT = (
    "writing .mp4 needs the ffmpeg encoder, which matplotlib cannot find: install ffmpeg "
    "(e.g. `apt-get install ffmpeg`, `brew install ffmpeg` or `conda install ffmpeg`) and make sure "
    "it is on PATH, or write a .gif instead"
)


@dataclass(frozen=True)
class AnimationInfo:
    """What :func:`save_animation` wrote."""

    path: Path
    frames: int
    size: tuple[int, int]
    """(width, height) in pixels."""
    steps: tuple[int, ...]
    """The simulation step each frame shows."""


def check_animation_path(path: Path | str) -> Path:
    """``path`` if an animation can be written there, else an error saying what to do instead.

    :class:`PictureError` for a suffix other than .gif/.mp4; :class:`MissingExtraError` for .mp4
    when ffmpeg is missing (and for any suffix when matplotlib or pillow is missing).
    """
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix not in ANIMATION_SUFFIXES:
        raise PictureError(
            f"-o {out}: an animation is written as {' or '.join(ANIMATION_SUFFIXES)}, not "
            f"'{out.suffix or out.name}'"
        )
    matplotlib_parts("drawing an animation")
    pil_image("drawing an animation")
    if suffix == ".mp4" and not ffmpeg_available():
        raise MissingExtraError(f"-o {out}: {FFMPEG_HINT}")
    return out


def gif_palette() -> Any:
    """A pillow ``P`` image holding the fixed 256-colour palette every GIF frame is mapped to."""
    Image = pil_image("writing a GIF")
    entries: list[tuple[int, int, int]] = [colors.hex_to_rgb(c) for c in colors.fixed_colors()]
    for g in range(0, 256, 17):  # 16 greys, for text and antialiased edges
        entries.append((g, g, g))
    levels = (0, 51, 102, 153, 204, 255)
    entries += [(r, g, b) for r in levels for g in levels for b in levels]
    entries = list(dict.fromkeys(entries))[:256]
    entries += [(0, 0, 0)] * (256 - len(entries))
    flat = [channel for rgb in entries for channel in rgb]
    palette = Image.new("P", (1, 1))
    palette.putpalette(flat)
    return palette


def to_gif_frame(image: Image, palette: Any) -> Image:
    """``image`` mapped to the fixed palette, without dithering (exact colours stay exact)."""
    Image = pil_image("writing a GIF")
    return image.convert("RGB").quantize(palette=palette, dither=Image.Dither.NONE)


def save_animation(
    path: Path | str,
    views: Iterable[Mapping[str, Any]],
    scenario: Scenario | LoadedScenario,
    *,
    fps: float = DEFAULT_FPS,
    signal: str | None = None,
    contours: bool = False,
    color_by: ColorBy | str = ColorBy.role,
    extent: Extent | str = Extent.arena,
    dpi: float = DEFAULT_DPI,
    title: str | None = None,
) -> AnimationInfo:
    """Write one frame per view to ``path`` (.gif via pillow, .mp4 via ffmpeg); parents are created.

    ``views`` are :func:`swarmbt.viz.simulate.views` (or any world views); they are collected
    first so one square of the world can be chosen for every frame. Raises
    :class:`PictureError` for an empty ``views``, an unknown ``signal`` or a bad suffix, and
    :class:`MissingExtraError` for a missing matplotlib, pillow or (for .mp4) ffmpeg.
    """
    out = check_animation_path(path)
    model = model_of(scenario)
    frames = [Frame.from_view(v) for v in views]
    if not frames:
        raise PictureError(f"-o {out}: no frames to write")
    check_signal(signal, frames[0].blackboard)
    parts = matplotlib_parts("drawing an animation")
    style = Style.of(model, signal=signal, contours=contours, color_by=color_by, dpi=dpi, title=title)
    bounds = bounds_for(frames, model, extent)
    fig = new_figure(dpi, parts)
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix.lower() == ".mp4":
        size = _write_mp4(out, fig, frames, style, bounds, parts, fps)
    else:
        size = _write_gif(out, fig, frames, style, bounds, parts, fps)
    return AnimationInfo(path=out, frames=len(frames), size=size, steps=tuple(f.step for f in frames))


def _write_gif(out: Path, fig: Any, frames: list[Frame], style: Style, bounds: Any, parts: Any,
               fps: float) -> tuple[int, int]:
    palette = gif_palette()
    r = robot_radius(style.scenario, bounds, style.dpi)
    images = []
    for frame in frames:
        ax = draw(fig, frame, style, bounds, parts)
        images.append(to_gif_frame(to_image(fig, ax, r, bounds).image, palette))
    duration = max(20, round(1000.0 / fps))
    images[0].save(out, format="GIF", save_all=True, append_images=images[1:], duration=duration,
                   loop=0, optimize=False, disposal=1)
    return images[0].width, images[0].height


def _write_mp4(out: Path, fig: Any, frames: list[Frame], style: Style, bounds: Any, parts: Any,
               fps: float) -> tuple[int, int]:
    import importlib

    animation = importlib.import_module("matplotlib.animation")
    writer = animation.FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    with writer.saving(fig, str(out), style.dpi):
        for frame in frames:
            draw(fig, frame, style, bounds, parts)
            writer.grab_frame()
    width, height = (np.asarray(fig.get_size_inches()) * style.dpi).round().astype(int)
    return int(width), int(height)


__all__ = [
    "ANIMATION_SUFFIXES",
    "DEFAULT_FPS",
    "FFMPEG_HINT",
    "AnimationInfo",
    "check_animation_path",
    "save_animation",
]
