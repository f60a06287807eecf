"""Writing the viewer: one HTML file with its data, script and style inlined.

The page is ``page.html`` with ``viewer.css``, ``viewer.js`` and the data document
(:func:`swarmbt.viewer.encode.encode`) put in place: nothing in it refers to another file or to the
network, so it opens from a disk, an e-mail or a CI artefact alike. The three files are package
data of ``swarmbt.viewer`` (pyproject's ``package-data``).
"""

from __future__ import annotations

import html
import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from swarmbt.errors import ScenarioError
from swarmbt.viewer.encode import encode
from swarmbt.viewer.record import Progress, record_world
from swarmbt.viz import colors

if TYPE_CHECKING:
    from swarmbt.scenario.loader import LoadedScenario


MAX_FRAMES = 10_000
"""Frames a page holds by default: 20 robots × 10,000 frames is about 3 MB (docs/decisions.md)."""


def default_every(steps: int) -> int:
    """The stride ``swarmbt view`` uses when not told: 1, or the least that keeps ``steps`` to
    :data:`MAX_FRAMES` frames (2 for the paper's 17,000 steps)."""
    return max(1, -(-steps // MAX_FRAMES))


def _asset(name: str) -> str:
    return resources.files("swarmbt.viewer").joinpath(name).read_text(encoding="utf-8")


def palette(roles: tuple[str, ...], phases: tuple[str, ...]) -> dict[str, Any]:
    """The pictures' colours (:mod:`swarmbt.viz.colors`), so the page and the snapshots agree."""
    return {
        "role": colors.role_palette(roles), "phase": colors.phase_palette(phases), "outside": colors.OUTSIDE,
        "arena": colors.ARENA, "wall": colors.WALL, "nest": colors.NEST, "nest_edge": colors.NEST_EDGE,
        "food": colors.FOOD, "food_edge": colors.FOOD_EDGE, "link": colors.LINK, "obstacle": colors.OBSTACLE,
        "puller": colors.PULLER, "heading": colors.HEADING, "label": colors.LABEL,
    }


def render_page(document: dict[str, Any]) -> str:
    """The HTML text of a page showing ``document``."""
    data = json.dumps(document, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    title = html.escape(f"{document['scenario']} · seed {document['seed']} · swarmbt view")
    page = _asset("page.html")
    for token, value in (("@TITLE@", title), ("@CSS@", _asset("viewer.css")), ("@JS@", _asset("viewer.js")),
                         ("@DATA@", data)):
        page = page.replace(token, value, 1)
    return page


@dataclass(frozen=True)
class ViewInfo:
    """What ``swarmbt view`` wrote: the file, its size, the frames and their stride, the last step."""

    path: Path
    size: int
    frames: int
    every: int
    last_step: int


def write_view(loaded: LoadedScenario, out: str | Path, *, seed: int | None = None, steps: int | None = None,
               every: int = 1, executor: str = "batched", progress: Progress | None = None) -> ViewInfo:
    """Run one world of ``loaded`` and write its viewer to ``out`` (an ``.html`` file)."""
    path = Path(out)
    if path.suffix.lower() not in (".html", ".htm"):
        raise ScenarioError(f"{path}: the viewer is an HTML page; name the file .html")
    if not path.parent.is_dir():
        raise ScenarioError(f"{path}: cannot write: the folder {path.parent} does not exist")
    rec = record_world(loaded, seed=seed, steps=steps, every=every, executor=executor, progress=progress)
    text = render_page(encode(rec, colors=palette(rec.roles, rec.phases)))
    path.write_text(text, encoding="utf-8")
    return ViewInfo(path, path.stat().st_size, len(rec.steps), every, int(rec.steps[-1]))
