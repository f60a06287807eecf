"""What a picture shows, without drawing: links, extent, caption, signals, frame steps, colours."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from swarmbt.scenario.loader import LoadedScenario
from swarmbt.viz import colors, simulate
from swarmbt.viz.frame import (
    Extent,
    Frame,
    PictureError,
    beacon_links,
    bounds_for,
    caption,
    check_signal,
    format_value,
)

from .helpers import placed


def test_beacon_links_join_each_in_range_beacon_pair_once() -> None:
    pos = np.array([[0.0, 0.0], [0.5, 0.0], [1.2, 0.0], [0.25, 0.1]])
    beacon = np.array([True, True, True, False])
    links = beacon_links(pos, beacon, comm_range=0.8)
    pairs = {tuple(sorted((tuple(a), tuple(b)))) for a, b in links}
    # 0-1 (0.5 m) and 1-2 (0.7 m) are in range; 0-2 (1.2 m) is not; robot 3 is a walker
    assert pairs == {((0.0, 0.0), (0.5, 0.0)), ((0.5, 0.0), (1.2, 0.0))}
    assert links.shape == (2, 2, 2)


def test_beacon_links_need_two_beacons() -> None:
    pos = np.array([[0.0, 0.0], [0.1, 0.0]])
    assert beacon_links(pos, np.array([True, False]), 1.0).shape == (0, 2, 2)


def test_arena_extent_shows_the_whole_wall(small: LoadedScenario, start_view: dict[str, Any]) -> None:
    b = bounds_for([Frame.from_view(start_view)], small.model, Extent.arena)
    assert (b.cx, b.cy) == (0.0, 0.0)
    assert b.half > small.model.world.arena_radius


def test_swarm_extent_holds_robots_nest_and_food_of_every_frame(
    small: LoadedScenario, start_view: dict[str, Any]
) -> None:
    a = placed(start_view, [(0.3, 0.2), (-0.4, 0.1)], role=[0, 1])
    b = placed(start_view, [(0.9, -0.7), (0.1, 0.1)], role=[0, 1])
    frames = [Frame.from_view(a), Frame.from_view(b)]
    box = bounds_for(frames, small.model, Extent.swarm)
    assert box.half < small.model.world.arena_radius  # zoomed in
    x0, x1 = box.xlim
    y0, y1 = box.ylim
    assert x1 - x0 == pytest.approx(y1 - y0)  # square, so metres are equal both ways
    food = frames[0].food[0]
    for p in [*a["positions"], *b["positions"], food, (0.0, 0.0)]:
        assert x0 < p[0] < x1 and y0 < p[1] < y1


def test_caption_counts_robots_per_role_and_phase(small: LoadedScenario, start_view: dict[str, Any]) -> None:
    view = placed(
        start_view,
        [(0.3, 0.0), (0.6, 0.0), (0.9, 0.0)],
        role=[0, 1, 1],
        phase=[0, 1, 1],
        puller=[True, False, False],
        carrying=[False, False, True],
        step=42,
    )
    lines = caption(Frame.from_view(view, seed=9), small.model, signal="nest_gradient", contours=True)
    assert lines[0] == "small · seed 9 · step 42"
    assert "walker 1 · beacon 2" in lines[1] and "pullers 1" in lines[1] and "carrying food 1" in lines[1]
    assert lines[2] == "phases: gradient 1 · sweeper 2"
    assert lines[3].startswith("signal: nest_gradient (value labels + contours)")
    assert "0 = unknown" in lines[3]  # nest_gradient is a gradient: 0 is not a distance


def test_caption_says_when_the_world_stopped(small: LoadedScenario, start_view: dict[str, Any]) -> None:
    view = dict(start_view, stopped=True)
    assert "world stopped" in caption(Frame.from_view(view), small.model)[0]


def test_unknown_signal_is_rejected_with_a_suggestion(start_view: dict[str, Any]) -> None:
    check_signal("nest_gradient", start_view["blackboard"])
    check_signal(None, start_view["blackboard"])
    with pytest.raises(PictureError) as err:
        check_signal("nest_gradinet", start_view["blackboard"])
    assert err.value.hint == "nest_gradient"
    assert "--signal nest_gradinet" in str(err.value)


def test_format_value() -> None:
    assert format_value(np.int32(3)) == "3"
    assert format_value(np.bool_(True)) == "1"
    assert format_value(0.123456) == "0.12"


def test_frame_steps_end_with_the_last_step() -> None:
    assert simulate.frame_steps(10, 5) == [0, 5, 10]
    assert simulate.frame_steps(12, 5) == [0, 5, 10, 12]
    assert simulate.frame_steps(3, 1) == [0, 1, 2, 3]
    with pytest.raises(PictureError, match="--every 0"):
        simulate.frame_steps(10, 0)


def test_views_follow_the_simulation(small: LoadedScenario) -> None:
    sim = simulate.start(small, steps=12)
    shown = list(simulate.views(sim, 12, every=5))
    assert [v["step"] for v in shown] == [0, 5, 10, 12]
    assert all(v["seed"] == small.model.seed for v in shown)
    # the views are copies: the first still holds the start positions
    again = simulate.view_of(simulate.start(small, steps=12))
    assert np.array_equal(shown[0]["positions"], again["positions"])
    assert not np.array_equal(shown[0]["positions"], shown[-1]["positions"])


def test_views_end_where_the_world_stops(small: LoadedScenario) -> None:
    from swarmbt.scenario.loader import load_scenario

    from .helpers import SMALL, SPREAD

    # food on the nest: found at once, so the world stops after_found steps later
    quick = load_scenario(SMALL, [*SPREAD, "world.food.distance=0.0", "stop.after_found=3"])
    sim = simulate.start(quick, steps=50)
    shown = list(simulate.views(sim, 50, every=10))
    last = shown[-1]
    assert last["stopped"] and last["step"] < 50
    assert len(shown) <= 2


def test_colour_tables_are_fixed_and_distinct() -> None:
    roles = colors.role_palette(("walker", "beacon", "scout"))
    phases = colors.phase_palette(("gradient", "sweeper", "random_walk", "search"))
    assert roles["walker"] == colors.ROLE_COLORS["walker"] and roles["beacon"] == colors.ROLE_COLORS["beacon"]
    assert phases["sweeper"] == colors.PHASE_COLORS["sweeper"]
    assert len(set(roles.values()) | set(phases.values())) == len(roles) + len(phases)
    assert colors.hex_to_rgb("#2166ac") == (0x21, 0x66, 0xAC)


def test_docs_colour_table_matches_the_code() -> None:
    from pathlib import Path

    page = (Path(__file__).parents[2] / "docs" / "pictures.md").read_text()
    for name, color in {**colors.ROLE_COLORS, **colors.PHASE_COLORS}.items():
        assert f"| `{name}` | `{color}`" in page, name
    for color in (colors.WALL, colors.NEST, colors.FOOD, colors.LINK, colors.OUTSIDE, colors.CONTOUR_CMAP):
        assert f"`{color}`" in page, color
