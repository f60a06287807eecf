"""Pictures of a walled world: a rectangle arena, a polygon, a segment and a circle obstacle, the nest
off the centre and two food sources (one still to come) -- checked on artists and on pixels."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from swarmbt.scenario.loader import LoadedScenario, load_scenario
from swarmbt.sim import Simulation
from swarmbt.viz import animate, colors, simulate
from swarmbt.viz.deps import matplotlib_parts
from swarmbt.viz.frame import Extent, Frame, bounds_for
from swarmbt.viz.scene import scene_of, source_positions
from swarmbt.viz.snapshot import Style, draw, new_figure, render_frame

from .helpers import SMALL, close, pixel, placed

pytest.importorskip("matplotlib")
Image = pytest.importorskip("PIL.Image")

WALLED = Path(__file__).parent / "walled.yaml"
POSITIONS = [(0.8, -0.2), (1.3, -0.6), (0.6, 0.3), (-0.5, -0.3), (2.0, 0.9), (-2.6, -1.6)]
ROLE = [1, 1, 1, 0, 0, 0]
FOOD = (2.2, 0.4)  # source 0, where the simulation would report it
OBSTACLE_CENTRES = [(-2.0, 1.0), (1.5, 1.5), (-1.5, -1.2)]  # polygon, segment, circle
RGB = {name: colors.hex_to_rgb(getattr(colors, name)) for name in ("OBSTACLE", "NEST", "FOOD", "ARENA", "OUTSIDE")}


@pytest.fixture(scope="module")
def walled() -> LoadedScenario:
    return load_scenario(WALLED)


@pytest.fixture(scope="module")
def walled_view(start_view: dict[str, Any]) -> dict[str, Any]:
    view = placed(start_view, POSITIONS, role=ROLE)
    view["food"] = np.asarray(FOOD)
    view["food_sources"] = np.asarray(FOOD, dtype=np.float64).reshape(-1, 2)  # as a simulation of it gives
    return view


@pytest.fixture(scope="module")
def shot(walled_view: dict[str, Any], walled: LoadedScenario) -> Any:
    return render_frame(walled_view, walled)


def test_the_scene_has_every_shape_and_both_sources(walled: LoadedScenario) -> None:
    scene = scene_of(walled.model.world, FOOD)
    assert scene.arena_kind == "rectangle" and scene.box() == (-3.0, -2.0, 3.0, 2.0)
    assert scene.reach() == 3.0
    assert [o.kind for o in scene.obstacles] == ["polygon", "segment", "circle"]
    np.testing.assert_allclose([o.centre() for o in scene.obstacles], OBSTACLE_CENTRES)
    assert scene.nest == (1.0, -0.5, 0.2)
    assert [(s.x, s.y, s.appears) for s in scene.sources] == [(2.2, 0.4, 0), (-0.6, 1.5, 50)]


def test_food_positions_come_from_the_simulation_first(walled: LoadedScenario) -> None:
    world = walled.model.world
    # the simulation places source 0 (today it places only that one): its position wins over the file
    assert source_positions(world, [9.0, 9.0]) == [(9.0, 9.0), (-0.6, 1.5)]
    assert source_positions(world, [[9.0, 9.0], [8.0, 8.0]]) == [(9.0, 9.0), (8.0, 8.0)]
    small = load_scenario(SMALL).model.world  # distance 1.2 at bearing 0.8 from the nest
    assert source_positions(small, np.zeros((0, 2))) == [pytest.approx((1.2 * np.cos(0.8), 1.2 * np.sin(0.8)))]


def test_the_picture_follows_the_arena_box(walled_view: dict[str, Any], walled: LoadedScenario) -> None:
    b = bounds_for([Frame.from_view(walled_view)], walled.model, Extent.arena)
    assert (b.cx, b.cy) == (0.0, 0.0) and b.half == pytest.approx(3.0 * 1.04)


def test_obstacles_nest_food_and_wall_are_drawn_where_they_are(shot: Any) -> None:
    at = lambda xy: pixel(shot.image, shot.world_to_pixel(xy))  # noqa: E731
    for centre in OBSTACLE_CENTRES:
        assert close(at(centre), RGB["OBSTACLE"]), centre
    assert close(at((1.0, -0.45)), RGB["NEST"])  # the nest off the centre (clear of robot 1's disc)
    assert close(at((0.0, 0.0)), RGB["ARENA"])  # nothing at the origin
    assert close(at(FOOD), RGB["FOOD"])
    assert close(at((-0.6, 1.5)), RGB["ARENA"])  # source 1 appears at step 50: only its dashed rim
    assert close(at((2.9, 0.0)), RGB["ARENA"]) and close(at((3.05, 0.0)), RGB["OUTSIDE"])
    assert close(at((0.0, 1.9)), RGB["ARENA"]) and close(at((0.0, 2.1)), RGB["OUTSIDE"])


def test_a_source_is_filled_once_it_appears(walled_view: dict[str, Any], walled: LoadedScenario) -> None:
    later = dict(walled_view, step=50)
    shot = render_frame(later, walled)
    assert close(pixel(shot.image, shot.world_to_pixel((-0.6, 1.5))), RGB["FOOD"])


def test_the_artists_are_the_scene(walled_view: dict[str, Any], walled: LoadedScenario) -> None:
    parts = matplotlib_parts()
    fig = new_figure(100, parts)
    style = Style.of(walled.model, signal=None, contours=False, color_by="role", dpi=100, title=None)
    bounds = bounds_for([Frame.from_view(walled_view)], walled.model, Extent.arena)
    ax = draw(fig, Frame.from_view(walled_view), style, bounds, parts)
    polygons = [p for p in ax.patches if isinstance(p, parts.patches.Polygon)]
    arena = [p for p in polygons if p.get_facecolor()[:3] == pytest.approx([1.0, 1.0, 1.0])]
    assert len(arena) == 1
    assert sorted(map(tuple, arena[0].get_xy()[:4].tolist())) == [(-3.0, -2.0), (-3.0, 2.0), (3.0, -2.0), (3.0, 2.0)]
    obstacle_rgb = [c / 255 for c in RGB["OBSTACLE"]]
    assert sum(p.get_facecolor()[:3] == pytest.approx(obstacle_rgb) for p in polygons) == 3
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "obstacle" in labels and "food to come (dashed)" in labels


def test_a_gif_of_the_walled_world_keeps_the_obstacle_colour(
    tmp_path: Path, walled_view: dict[str, Any], walled: LoadedScenario
) -> None:
    views = [walled_view, dict(walled_view, step=60)]
    info = animate.save_animation(tmp_path / "walled.gif", views, walled, dpi=50)
    shot = render_frame(walled_view, walled, dpi=50)
    with Image.open(info.path) as gif:
        for k in range(2):
            gif.seek(k)
            frame = gif.convert("RGB")
            for centre in OBSTACLE_CENTRES:
                assert close(pixel(frame, shot.world_to_pixel(centre)), RGB["OBSTACLE"], tol=0)
            pending = pixel(frame, shot.world_to_pixel((-0.6, 1.5)))
            assert close(pending, RGB["FOOD" if k else "ARENA"], tol=0)


def test_links_drawn_are_the_heard_ones(start_view: dict[str, Any], small: LoadedScenario) -> None:
    # beacons 0, 1 and 3 are all within range; only 0-1 is said to be heard
    positions = [(0.5, 0.5), (1.0, 0.5), (-0.8, 0.6), (0.75, 0.1)]
    view = placed(start_view, positions, role=[1, 1, 0, 1])
    view["links"] = np.array([[0, 1], [0, 2]])  # 0-2: a beacon and a walker, not a beacon link
    shot = render_frame(view, small)
    a, b, c, d = (shot.world_to_pixel(p) for p in positions)
    link = colors.hex_to_rgb(colors.LINK)
    assert close(pixel(shot.image, (a + b) / 2.0), link, tol=40)
    for gap in ((a + d) / 2.0, (b + d) / 2.0, (a + c) / 2.0):
        assert close(pixel(shot.image, gap), RGB["ARENA"])


def test_heard_links_are_the_radios(small: LoadedScenario) -> None:
    sim = Simulation(small.model, small.trees, [4], steps=6)
    assert len(simulate.heard_links(sim)) == 0  # nothing heard before the first step
    total = 0
    for _ in range(6):
        sim.step()
        assert sim.last_ctx is not None
        heard = sim.last_ctx.radio.to_dense("heard")[: sim.n]
        pairs = {(min(i, j), max(i, j)) for i, j in zip(*np.nonzero(heard), strict=True)}
        got = simulate.heard_links(sim)
        assert {tuple(p) for p in got.tolist()} == pairs
        total += len(got)
    assert total > 0
