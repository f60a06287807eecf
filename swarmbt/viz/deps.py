"""Loading the optional plotting libraries (the ``plot`` extra) only when a picture is drawn.

matplotlib and pillow are not part of the core install. Nothing in ``swarmbt`` imports them at
module import time: each drawing function calls :func:`matplotlib_parts` or :func:`pil_image`,
which import them then and, when they are missing, raise :class:`MissingExtraError` saying how
to install them. Only matplotlib's Agg canvas is used -- never ``pyplot`` -- so drawing works
headless and never changes the backend of a program that uses swarmbt as a library.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from types import ModuleType
from typing import Any

from swarmbt.errors import MissingExtraError

INSTALL_HINT = "pip install 'swarmbt[plot]'"


def missing(package: str, what: str) -> MissingExtraError:
    """The error for ``what`` needing ``package``, which could not be imported."""
    return MissingExtraError(f"{what} needs {package}, which is not installed: {INSTALL_HINT}")


@dataclass(frozen=True)
class MatplotlibParts:
    """The few matplotlib pieces the pictures use, imported together."""

    matplotlib: ModuleType
    Figure: Any
    FigureCanvasAgg: Any
    collections: ModuleType
    patches: ModuleType
    lines: ModuleType
    tri: ModuleType
    patheffects: ModuleType


def matplotlib_parts(what: str = "drawing a picture") -> MatplotlibParts:
    """Import matplotlib (Agg canvas only); raise :class:`MissingExtraError` if it is missing.

    The top-level package is imported first so that a missing (or deliberately hidden)
    matplotlib is detected even when some of its submodules are already loaded.
    """
    try:
        mpl = importlib.import_module("matplotlib")
        figure = importlib.import_module("matplotlib.figure")
        agg = importlib.import_module("matplotlib.backends.backend_agg")
        return MatplotlibParts(
            matplotlib=mpl,
            Figure=figure.Figure,
            FigureCanvasAgg=agg.FigureCanvasAgg,
            collections=importlib.import_module("matplotlib.collections"),
            patches=importlib.import_module("matplotlib.patches"),
            lines=importlib.import_module("matplotlib.lines"),
            tri=importlib.import_module("matplotlib.tri"),
            patheffects=importlib.import_module("matplotlib.patheffects"),
        )
    except ImportError as exc:
        raise missing("matplotlib", what) from exc


def pil_image(what: str = "drawing a picture") -> Any:
    """Import ``PIL.Image`` (pillow); raise :class:`MissingExtraError` if it is missing."""
    try:
        importlib.import_module("PIL")
        return importlib.import_module("PIL.Image")
    except ImportError as exc:
        raise missing("pillow", what) from exc


def ffmpeg_available() -> bool:
    """Whether matplotlib can find the ffmpeg encoder (needed for ``.mp4``; GIFs never need it)."""
    animation = _animation()
    return bool(animation.FFMpegWriter.isAvailable())


def _animation() -> Any:
    matplotlib_parts("writing a video")
    try:
        return importlib.import_module("matplotlib.animation")
    except ImportError as exc:  # pragma: no cover - part of matplotlib itself
        raise missing("matplotlib", "writing a video") from exc
