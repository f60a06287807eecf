"""One picture of one world at one step: the arena to scale, nest, food, robots, links, a signal.

The picture (see docs/pictures.md for what every colour means):

* the arena is drawn to scale: the wall is the arena's circle, rectangle or polygon
  (:mod:`swarmbt.viz.scene`), obstacles are dark grey shapes edged like the wall, the nest a grey
  disc where ``world.nest.at`` puts it, every food source a yellow disc (dashed, unfilled, before
  the step it ``appears`` at); outside the wall is light grey;
* each robot is a disc of its true ``body_radius`` -- or of :data:`MIN_ROBOT_PX` pixels when
  that is larger, so robots stay visible in a 10 m arena -- filled with its role colour
  (``color_by="role"``), or with a core in its phase colour and a ring in its role colour
  (``color_by="phase"``);
  a short dark tick points where it is heading, a yellow dot at its front means it carries food,
  and a black ring around it marks a puller;
* beacons that heard each other at the step are joined by light blue links (the relay network a
  gradient travels over); a view that does not say what was heard (one made by hand) links the
  beacons within ``comm_range``;
* with ``signal``, every robot's value of that blackboard key is written beside it, and with
  ``contours`` the values are also interpolated between robots that can hear each other;
* the caption gives the scenario, seed, step and the robots per role and per phase.

Layout is fixed (figure size, axes position), so the world-to-pixel mapping is known exactly:
:class:`Rendered` carries it, and the tests use it to check robot colours pixel by pixel.
matplotlib is imported only when a picture is drawn (:mod:`swarmbt.viz.deps`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from swarmbt.scenario.loader import LoadedScenario
from swarmbt.scenario.model import Scenario

from . import colors
from .deps import MatplotlibParts, matplotlib_parts, pil_image
from .frame import (
    Bounds,
    ColorBy,
    Extent,
    Frame,
    PictureError,
    bounds_for,
    caption,
    check_signal,
    drawn_links,
    format_value,
    is_gradient,
    model_of,
)
from .scene import Scene, scene_of

if TYPE_CHECKING:
    from PIL.Image import Image

FIG_SIZE = (9.6, 8.6)
"""Figure size in inches; at ``dpi=100`` a picture is 960 × 860 pixels."""
AXES_RECT = (0.55, 1.35, 6.8, 6.8)
"""The world's square axes: left, bottom, width, height in inches."""
LEGEND_AT = (7.55, 8.15)
"""Top-left corner of the legend, inches."""
COLORBAR_RECT = (7.7, 1.35, 0.22, 3.0)
MIN_ROBOT_PX = 5.5
"""Smallest robot radius drawn, in pixels at 100 dpi (scaled with dpi)."""
PHASE_CORE = 0.6
"""With ``color_by="phase"``: radius of the phase-coloured core as a fraction of the disc; the rest
of the disc is a ring in the role colour."""
PULLER_RING = 1.6
"""A puller's ring radius as a multiple of its drawn radius."""
SNAPSHOT_SUFFIXES = (".png", ".svg", ".pdf")
DEFAULT_DPI = 100


@dataclass(frozen=True)
class Rendered:
    """A drawn picture and the exact mapping from world metres to its pixels."""

    image: Image
    matrix: NDArray[np.float64]
    """3 × 3 affine from world (x, y, 1) to display pixels (origin bottom-left)."""
    robot_radius_px: float
    """Radius each robot is drawn with, in pixels."""

    def world_to_pixel(self, points: NDArray[np.float64] | Sequence[float]) -> NDArray[np.float64]:
        """Image coordinates ``(column, row)`` of world points ``(k, 2)`` (or one point ``(2,)``).

        Rows count down from the top, as in the image array; ``int(np.floor(...))`` of a result
        is the index of the pixel that contains the point.
        """
        pts = np.asarray(points, dtype=np.float64)
        flat = pts.reshape(-1, 2)
        disp = flat @ self.matrix[:2, :2].T + self.matrix[:2, 2]
        out = np.stack([disp[:, 0], self.image.height - disp[:, 1]], axis=1)
        return out.reshape(pts.shape)


def _pt(px: float, dpi: float) -> float:
    """A length in pixels as points (matplotlib's unit for line widths and fonts)."""
    return px * 72.0 / dpi


def robot_radius(scenario: Scenario, bounds: Bounds, dpi: float) -> float:
    """The radius robots are drawn with, metres: the true body radius or the minimum visible size."""
    px_per_m = AXES_RECT[2] * dpi / (2.0 * bounds.half)
    return max(scenario.swarm.body_radius, MIN_ROBOT_PX * dpi / DEFAULT_DPI / px_per_m)


@dataclass(frozen=True)
class Style:
    """The drawing options of one picture (shared by every frame of an animation)."""

    scenario: Scenario
    signal: str | None = None
    contours: bool = False
    """Contours are drawn only with a ``signal``."""
    color_by: ColorBy = ColorBy.role
    dpi: float = DEFAULT_DPI
    title: str | None = None
    """Replaces the default title, "<scenario> — step <n>"."""

    @classmethod
    def of(
        cls,
        scenario: Scenario,
        *,
        signal: str | None,
        contours: bool,
        color_by: ColorBy | str,
        dpi: float,
        title: str | None,
    ) -> Style:
        """Checked options: ``color_by`` must name a :class:`ColorBy`."""
        return cls(scenario, signal, contours and signal is not None, ColorBy(color_by), dpi, title)


def _inches_to_fig(rect: tuple[float, float, float, float]) -> list[float]:
    w, h = FIG_SIZE
    return [rect[0] / w, rect[1] / h, rect[2] / w, rect[3] / h]


def new_figure(dpi: float = DEFAULT_DPI, parts: MatplotlibParts | None = None) -> Any:
    """An empty figure of the picture's size on an Agg canvas (no pyplot, no global state)."""
    mp = parts or matplotlib_parts()
    fig = mp.Figure(figsize=FIG_SIZE, dpi=dpi, facecolor="white")
    mp.FigureCanvasAgg(fig)
    return fig


def draw(
    fig: Any,
    frame: Frame,
    style: Style,
    bounds: Bounds,
    parts: MatplotlibParts,
) -> Any:
    """Draw ``frame`` onto the (cleared) figure ``fig``; return the world axes."""
    sc = style.scenario
    dpi = style.dpi
    fig.clear()
    ax = fig.add_axes(_inches_to_fig(AXES_RECT))
    ax.set_xlim(*bounds.xlim)
    ax.set_ylim(*bounds.ylim)
    ax.set_facecolor(colors.OUTSIDE)
    ax.tick_params(labelsize=7, length=3)
    ax.set_xlabel("x (m)", fontsize=8, labelpad=1)
    ax.set_ylabel("y (m)", fontsize=8, labelpad=1)
    r = robot_radius(sc, bounds, dpi)
    patches, collections = parts.patches, parts.collections

    scene = scene_of(sc.world, frame.food)
    _arena(ax, scene, dpi, patches)
    if style.contours and style.signal is not None:
        mappable = _contours(ax, frame, style, parts)
        if mappable is not None:
            cax = fig.add_axes(_inches_to_fig(COLORBAR_RECT))
            bar = fig.colorbar(mappable, cax=cax)
            bar.set_label(style.signal, fontsize=8)
            bar.ax.tick_params(labelsize=7)
    for obstacle in scene.obstacles:
        ax.add_patch(patches.Polygon(obstacle.outline(), closed=True, facecolor=colors.OBSTACLE,
                                     edgecolor=colors.WALL, linewidth=_pt(1.0, dpi), zorder=1.5))
    nx, ny, nr = scene.nest
    ax.add_patch(patches.Circle((nx, ny), nr, facecolor=colors.NEST, edgecolor=colors.NEST_EDGE,
                                linewidth=_pt(1.0, dpi), zorder=2))
    for source in scene.sources:
        if source.present(frame.step):
            ax.add_patch(patches.Circle((source.x, source.y), source.radius, facecolor=colors.FOOD,
                                        edgecolor=colors.FOOD_EDGE, linewidth=_pt(1.0, dpi), zorder=2))
        else:  # not there yet: its place, dashed
            ax.add_patch(patches.Circle((source.x, source.y), source.radius, facecolor="none",
                                        edgecolor=colors.FOOD_EDGE, linewidth=_pt(1.0, dpi), linestyle="--",
                                        zorder=2))

    links = drawn_links(frame, sc.swarm.comm_range)
    if len(links):
        ax.add_collection(collections.LineCollection(links, colors=colors.LINK,
                                                     linewidths=_pt(1.2, dpi), zorder=3))

    role_colors = colors.role_palette(frame.roles)
    phase_colors = colors.phase_palette(frame.phases)
    role_of = [role_colors[frame.roles[i]] for i in frame.role]
    discs = [patches.Circle(tuple(p), r) for p in frame.positions]
    ahead = np.stack([np.cos(frame.headings), np.sin(frame.headings)], axis=1)
    if discs:
        # the robot's disc at its drawn radius: role colour (the whole disc when colouring by role)
        ax.add_collection(collections.PatchCollection(discs, facecolors=role_of, edgecolors=colors.ROBOT_EDGE,
                                                      linewidths=_pt(0.8, dpi), zorder=4))
        if style.color_by is ColorBy.phase:
            # ... and a phase-coloured core, so the role stays as a ring of the same disc
            cores = [patches.Circle(tuple(p), PHASE_CORE * r) for p in frame.positions]
            ax.add_collection(collections.PatchCollection(
                cores, facecolors=[phase_colors[frame.phases[i]] for i in frame.phase],
                edgecolors="none", zorder=4.1))
        ticks = np.stack([frame.positions + 0.5 * r * ahead, frame.positions + 1.0 * r * ahead], axis=1)
        ax.add_collection(collections.LineCollection(ticks, colors=colors.HEADING,
                                                     linewidths=_pt(1.0, dpi), zorder=5))
    carry = np.flatnonzero(frame.carrying)
    if len(carry):
        # at the front, clear of the centre (where the role or phase colour is sampled)
        dots = [patches.Circle(tuple(frame.positions[i] + 0.6 * r * ahead[i]), 0.35 * r) for i in carry]
        ax.add_collection(collections.PatchCollection(dots, facecolors=colors.CARRY, edgecolors="none",
                                                      zorder=5.5))
    pullers = np.flatnonzero(frame.puller)
    if len(pullers):
        rings = [patches.Circle(tuple(frame.positions[i]), PULLER_RING * r) for i in pullers]
        ax.add_collection(collections.PatchCollection(rings, facecolors="none", edgecolors=colors.PULLER,
                                                      linewidths=_pt(1.6, dpi), zorder=5))
    if style.signal is not None:
        _labels(ax, frame, style, r, parts)

    _legend(fig, frame, style, scene, role_colors, phase_colors, parts)
    title = style.title if style.title is not None else f"{sc.name} — step {frame.step}"
    fig.text(AXES_RECT[0] / FIG_SIZE[0], (AXES_RECT[1] + AXES_RECT[3] + 0.1) / FIG_SIZE[1], title,
             fontsize=12, fontweight="bold", va="bottom", ha="left")
    lines = caption(frame, sc, signal=style.signal, contours=style.contours)
    fig.text(AXES_RECT[0] / FIG_SIZE[0], (AXES_RECT[1] - 0.45) / FIG_SIZE[1], "\n".join(lines),
             fontsize=8.5, va="top", ha="left", family="monospace", linespacing=1.35)
    return ax


def _arena(ax: Any, scene: Scene, dpi: float, patches: Any) -> None:
    """The arena's floor and wall: a circle of its radius, or the polygon of its corners."""
    style = {"facecolor": colors.ARENA, "edgecolor": colors.WALL, "linewidth": _pt(2.0, dpi), "zorder": 0.5}
    if scene.arena_kind == "circle":
        ax.add_patch(patches.Circle((0.0, 0.0), scene.arena_radius, **style))
    else:
        ax.add_patch(patches.Polygon(np.asarray(scene.corners), closed=True, **style))


def _signal_values(frame: Frame, name: str) -> NDArray[np.float64]:
    return np.asarray(frame.blackboard[name], dtype=np.float64).reshape(frame.n)


def _labels(ax: Any, frame: Frame, style: Style, r: float, parts: MatplotlibParts) -> None:
    assert style.signal is not None
    raw = np.asarray(frame.blackboard[style.signal])
    skip_zero = is_gradient(style.scenario, style.signal)
    halo = [parts.patheffects.withStroke(linewidth=2.0, foreground="white")]
    for i in range(frame.n):
        if skip_zero and raw[i] == 0:
            continue
        x, y = frame.positions[i]
        ax.text(x + 1.25 * r, y + 1.25 * r, format_value(raw[i]), fontsize=7, color=colors.LABEL,
                ha="left", va="bottom", zorder=6, path_effects=halo)


def _contours(ax: Any, frame: Frame, style: Style, parts: MatplotlibParts) -> Any:
    """Filled contours of the signal, interpolated over triangles whose sides are all within radio
    range (the field exists only where robots hear each other); ``None`` when there is too little
    to interpolate (fewer than three robots with a known value, or all on a line)."""
    assert style.signal is not None
    values = _signal_values(frame, style.signal)
    known = values != 0 if is_gradient(style.scenario, style.signal) else np.ones(frame.n, dtype=bool)
    pts = frame.positions[known]
    vals = values[known]
    if len(pts) < 3:
        return None
    tri = parts.tri
    try:
        mesh = tri.Triangulation(pts[:, 0], pts[:, 1])
    except (RuntimeError, ValueError):  # collinear or duplicate points: nothing to interpolate
        return None
    corners = pts[mesh.triangles]
    sides = np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2)
    mask = (sides > style.scenario.swarm.comm_range).any(axis=1)
    if mask.all():
        return None
    mesh.set_mask(mask)
    lo, hi = float(vals.min()), float(vals.max())
    integral = np.allclose(vals, np.round(vals))
    if integral:
        levels = np.arange(np.floor(lo) - 0.5, np.ceil(hi) + 1.0, 1.0)
    else:
        levels = np.linspace(lo, hi if hi > lo else lo + 1.0, 11)
    if len(levels) < 2:
        levels = np.array([lo - 0.5, lo + 0.5])
    return ax.tricontourf(mesh, vals, levels=levels, cmap=colors.CONTOUR_CMAP, alpha=0.55, zorder=1,
                          antialiased=True)


def _legend(
    fig: Any,
    frame: Frame,
    style: Style,
    scene: Scene,
    role_colors: Mapping[str, str],
    phase_colors: Mapping[str, str],
    parts: MatplotlibParts,
) -> None:
    Line2D = parts.lines.Line2D

    def dot(label: str, face: str, edge: str = colors.ROBOT_EDGE, width: float = 0.8, size: float = 9) -> Any:
        return Line2D([], [], linestyle="none", marker="o", markersize=size, markerfacecolor=face,
                      markeredgecolor=edge, markeredgewidth=width, label=label)

    handles: list[Any] = []
    if style.color_by is ColorBy.role:
        handles += [dot(f"role: {name}", color) for name, color in role_colors.items()]
    else:
        handles += [dot(f"phase: {name}", color) for name, color in phase_colors.items()]
        handles += [dot(f"role ring: {name}", "white", color, 2.5) for name, color in role_colors.items()]
    handles.append(dot("puller (black ring)", "none", colors.PULLER, 1.6, 13))
    handles.append(dot("carrying food (dot)", colors.CARRY, colors.CARRY, 0.5, 5))
    heard = "heard" if frame.links is not None else "in range"
    handles.append(Line2D([], [], color=colors.LINK, linewidth=1.5, label=f"beacon link ({heard})"))
    handles.append(dot("nest", colors.NEST, colors.NEST_EDGE, 1.0, 11))
    handles.append(dot("food", colors.FOOD, colors.FOOD_EDGE, 1.0, 11))
    if any(not s.present(frame.step) for s in scene.sources):
        handles.append(Line2D([], [], linestyle="none", marker="o", markersize=11, markerfacecolor="none",
                              markeredgecolor=colors.FOOD_EDGE, markeredgewidth=1.0, label="food to come (dashed)"))
    handles.append(Line2D([], [], color=colors.WALL, linewidth=2.0, label="arena wall"))
    if style.scenario.world.obstacles:
        handles.append(Line2D([], [], linestyle="none", marker="s", markersize=9, markerfacecolor=colors.OBSTACLE,
                              markeredgecolor=colors.WALL, markeredgewidth=1.0, label="obstacle"))
    fig.legend(handles=handles, loc="upper left",
               bbox_to_anchor=(LEGEND_AT[0] / FIG_SIZE[0], LEGEND_AT[1] / FIG_SIZE[1]),
               fontsize=8, frameon=False, handletextpad=0.4, labelspacing=0.7, borderaxespad=0.0)


def to_image(fig: Any, ax: Any, r: float, bounds: Bounds) -> Rendered:
    """Rasterise ``fig`` (Agg) into a pillow RGB image with its world-to-pixel mapping."""
    Image = pil_image()
    canvas = fig.canvas
    canvas.draw()
    rgba = np.asarray(canvas.buffer_rgba())
    image = Image.fromarray(np.ascontiguousarray(rgba[..., :3]), mode="RGB")
    matrix = np.asarray(ax.transData.get_matrix(), dtype=np.float64).copy()
    px_per_m = AXES_RECT[2] * fig.dpi / (2.0 * bounds.half)
    return Rendered(image=image, matrix=matrix, robot_radius_px=r * px_per_m)


def _prepare(
    view: Mapping[str, Any],
    scenario: Scenario | LoadedScenario,
    *,
    signal: str | None,
    contours: bool,
    color_by: ColorBy | str,
    extent: Extent | str,
    dpi: float,
    seed: int | None,
    title: str | None,
) -> tuple[Frame, Style, Bounds]:
    model = model_of(scenario)
    frame = Frame.from_view(view, seed=seed)
    check_signal(signal, frame.blackboard)
    style = Style.of(model, signal=signal, contours=contours, color_by=color_by, dpi=dpi, title=title)
    return frame, style, bounds_for([frame], model, extent)


def render_frame(
    view: Mapping[str, Any],
    scenario: Scenario | LoadedScenario,
    *,
    signal: str | None = None,
    contours: bool = False,
    color_by: ColorBy | str = ColorBy.role,
    extent: Extent | str = Extent.arena,
    dpi: float = DEFAULT_DPI,
    seed: int | None = None,
    title: str | None = None,
) -> Rendered:
    """Draw one view (see the module docstring); the image and its world-to-pixel mapping.

    ``view`` is :meth:`Simulation.world_view` or :func:`swarmbt.viz.simulate.view_of`;
    ``seed`` overrides the view's own ``seed`` key in the caption. Raises
    :class:`MissingExtraError` without matplotlib/pillow and :class:`PictureError` for a
    ``signal`` that is not a blackboard key.
    """
    parts = matplotlib_parts("drawing a snapshot")
    pil_image("drawing a snapshot")
    frame, style, bounds = _prepare(view, scenario, signal=signal, contours=contours, color_by=color_by,
                                    extent=extent, dpi=dpi, seed=seed, title=title)
    fig = new_figure(dpi, parts)
    ax = draw(fig, frame, style, bounds, parts)
    return to_image(fig, ax, robot_radius(style.scenario, bounds, dpi), bounds)


def render(
    view: Mapping[str, Any],
    scenario: Scenario | LoadedScenario,
    *,
    signal: str | None = None,
    contours: bool = False,
    color_by: ColorBy | str = ColorBy.role,
    extent: Extent | str = Extent.arena,
    dpi: float = DEFAULT_DPI,
    seed: int | None = None,
    title: str | None = None,
) -> Image:
    """Draw one view as a pillow RGB image (:func:`render_frame` without the pixel mapping)."""
    return render_frame(view, scenario, signal=signal, contours=contours, color_by=color_by,
                        extent=extent, dpi=dpi, seed=seed, title=title).image


def check_snapshot_path(path: Path | str) -> Path:
    """``path`` if its suffix is one a snapshot can be written as, else :class:`PictureError`."""
    out = Path(path)
    if out.suffix.lower() not in SNAPSHOT_SUFFIXES:
        kinds = ", ".join(SNAPSHOT_SUFFIXES)
        raise PictureError(f"-o {out}: a snapshot is written as {kinds}, not '{out.suffix or out.name}'")
    return out


def save_snapshot(
    path: Path | str,
    view: Mapping[str, Any],
    scenario: Scenario | LoadedScenario,
    *,
    signal: str | None = None,
    contours: bool = False,
    color_by: ColorBy | str = ColorBy.role,
    extent: Extent | str = Extent.arena,
    dpi: float = DEFAULT_DPI,
    seed: int | None = None,
    title: str | None = None,
) -> Path:
    """Draw one view and write it to ``path`` (.png via pillow; .svg/.pdf via matplotlib).

    Parent folders are created. Returns the path written.
    """
    out = check_snapshot_path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix.lower() == ".png":
        render(view, scenario, signal=signal, contours=contours, color_by=color_by, extent=extent,
               dpi=dpi, seed=seed, title=title).save(out, format="PNG")
        return out
    parts = matplotlib_parts("drawing a snapshot")
    frame, style, bounds = _prepare(view, scenario, signal=signal, contours=contours, color_by=color_by,
                                    extent=extent, dpi=dpi, seed=seed, title=title)
    fig = new_figure(dpi, parts)
    draw(fig, frame, style, bounds, parts)
    fig.savefig(out, dpi=dpi, format=out.suffix.lower().lstrip("."))
    return out


__all__ = [
    "DEFAULT_DPI",
    "FIG_SIZE",
    "ColorBy",
    "Extent",
    "PictureError",
    "Rendered",
    "check_snapshot_path",
    "render",
    "render_frame",
    "save_snapshot",
]
