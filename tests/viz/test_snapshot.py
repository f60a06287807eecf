"""Snapshots, headless: sizes, and pixels -- each robot is drawn in its legend colour at its position."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from swarmbt.scenario.loader import LoadedScenario
from swarmbt.viz import colors, simulate
from swarmbt.viz.frame import PictureError
from swarmbt.viz.snapshot import PULLER_RING, render, render_frame, save_snapshot

from .helpers import close, pixel, placed

pytest.importorskip("matplotlib")
pytest.importorskip("PIL")

ROLE_RGB = {name: colors.hex_to_rgb(c) for name, c in colors.ROLE_COLORS.items()}
PHASE_RGB = {name: colors.hex_to_rgb(c) for name, c in colors.PHASE_COLORS.items()}

# six robots well apart: walkers and beacons, two phases, one puller; beacons 0, 1 and 3 in range
POSITIONS = [(0.5, 0.5), (1.0, 0.5), (-0.8, 0.6), (0.75, 0.1), (-0.5, -1.0), (-1.2, -0.3)]
ROLE = [1, 1, 0, 1, 0, 0]
PHASE = [0, 1, 0, 1, 1, 0]
PULLER = [False, False, False, False, True, False]
GRADIENT = [2, 3, 0, 3, 0, 0]


@pytest.fixture(scope="module")
def hand_view(start_view: dict[str, Any]) -> dict[str, Any]:
    return placed(start_view, POSITIONS, role=ROLE, phase=PHASE, puller=PULLER,
                  values={"nest_gradient": GRADIENT})


@pytest.fixture(scope="module")
def by_role(hand_view: dict[str, Any], small: LoadedScenario) -> Any:
    return render_frame(hand_view, small, seed=5)


def test_size_is_fixed_by_dpi(by_role: Any, hand_view: dict[str, Any], small: LoadedScenario) -> None:
    assert by_role.image.size == (960, 860)
    assert render(hand_view, small, dpi=50).size == (480, 430)


def test_robots_appear_in_their_role_colour(by_role: Any, hand_view: dict[str, Any]) -> None:
    centres = by_role.world_to_pixel(hand_view["positions"])
    for xy, role in zip(centres, ROLE, strict=True):
        name = hand_view["roles"][role]
        assert close(pixel(by_role.image, xy), ROLE_RGB[name]), (name, xy)


def test_robots_are_drawn_to_scale(by_role: Any, small: LoadedScenario) -> None:
    # the arena's 2 m radius over 6.8 inches of 100 dpi axes: a 3.5 cm robot is 5.7 px across its radius
    px_per_m = by_role.world_to_pixel([1.0, 0.0])[0] - by_role.world_to_pixel([0.0, 0.0])[0]
    assert by_role.robot_radius_px == pytest.approx(small.model.swarm.body_radius * px_per_m)
    assert by_role.robot_radius_px >= 5.5


def test_disc_edges_and_surroundings(by_role: Any, hand_view: dict[str, Any], small: LoadedScenario) -> None:
    image, r_px = by_role.image, by_role.robot_radius_px
    walker = by_role.world_to_pixel(POSITIONS[2])
    below = walker + np.array([0.0, 2.2 * r_px])  # just outside the walker's disc
    assert close(pixel(image, below), colors.hex_to_rgb(colors.ARENA))
    nest = by_role.world_to_pixel([0.0, 0.0])
    assert close(pixel(image, nest), colors.hex_to_rgb(colors.NEST))
    food = by_role.world_to_pixel(hand_view["food"])
    assert close(pixel(image, food), colors.hex_to_rgb(colors.FOOD))
    corner = by_role.world_to_pixel([-small.model.world.arena_radius * 1.02] * 2)
    assert close(pixel(image, corner), colors.hex_to_rgb(colors.OUTSIDE))  # beyond the wall


def test_pullers_are_ringed(by_role: Any) -> None:
    puller = by_role.world_to_pixel(POSITIONS[4])
    other = by_role.world_to_pixel(POSITIONS[5])
    offset = np.array([PULLER_RING * by_role.robot_radius_px, 0.0])
    assert sum(pixel(by_role.image, puller + offset)) < 200  # dark ring
    assert close(pixel(by_role.image, other + offset), colors.hex_to_rgb(colors.ARENA))


def test_beacons_in_range_are_linked(by_role: Any) -> None:
    a, b, far = (by_role.world_to_pixel(POSITIONS[i]) for i in (0, 1, 2))
    link = colors.hex_to_rgb(colors.LINK)
    assert close(pixel(by_role.image, (a + b) / 2.0), link, tol=40)
    arena = colors.hex_to_rgb(colors.ARENA)
    assert close(pixel(by_role.image, (a + far) / 2.0), arena)  # beacon to walker: no link


def test_colour_by_phase_fills_with_phase_and_rings_with_role(
    hand_view: dict[str, Any], small: LoadedScenario
) -> None:
    shot = render_frame(hand_view, small, color_by="phase")
    centres = shot.world_to_pixel(hand_view["positions"])
    ring = np.array([0.0, -0.78 * shot.robot_radius_px])  # above the centre: clear of the heading tick
    for xy, role, phase in zip(centres, ROLE, PHASE, strict=True):
        assert close(pixel(shot.image, xy), PHASE_RGB[hand_view["phases"][phase]])
        assert close(pixel(shot.image, xy + ring), ROLE_RGB[hand_view["roles"][role]], tol=30)


def test_signal_labels_and_contours(hand_view: dict[str, Any], small: LoadedScenario, by_role: Any) -> None:
    labelled = render_frame(hand_view, small, signal="nest_gradient", seed=5)
    contoured = render_frame(hand_view, small, signal="nest_gradient", contours=True, seed=5)
    plain = np.asarray(by_role.image, dtype=np.int16)
    # labels sit up and to the right of the labelled robots; a robot with 0 (unknown) gets none
    r = by_role.robot_radius_px
    for i, value in enumerate(GRADIENT):
        c, row = by_role.world_to_pixel(POSITIONS[i]).astype(int)
        box = (slice(int(row - r * 4), int(row - r)), slice(int(c + r), int(c + r * 4)))
        changed = np.abs(np.asarray(labelled.image, dtype=np.int16)[box] - plain[box]).sum()
        assert (changed > 0) == (value != 0), i
    # the three linked beacons span a triangle inside radio range: filled with the field's colours
    inside = contoured.world_to_pixel(np.mean([POSITIONS[0], POSITIONS[1], POSITIONS[3]], axis=0))
    assert not close(pixel(contoured.image, inside), colors.hex_to_rgb(colors.ARENA), tol=10)
    assert close(pixel(labelled.image, inside), colors.hex_to_rgb(colors.ARENA))
    # robots stay in their role colours over the contours
    for i in (0, 1, 3):
        assert close(pixel(contoured.image, contoured.world_to_pixel(POSITIONS[i])), ROLE_RGB["beacon"])


def test_a_real_run_draws_every_robot_in_its_role_colour(small: LoadedScenario) -> None:
    sim = simulate.start(small, steps=4)
    view = simulate.run_to(sim, 4)
    roles = view["blackboard"]["role"]
    assert len(set(roles.tolist())) == 2, "the small scenario has walkers and beacons at step 4"
    shot = render_frame(view, small)
    centres = shot.world_to_pixel(view["positions"])
    gap = np.linalg.norm(centres[:, None] - centres[None, :], axis=2) + np.eye(len(centres)) * 1e9
    clear = gap.min(axis=1) > 2.0 * PULLER_RING * shot.robot_radius_px
    assert clear.sum() >= 4
    for xy, role, ok in zip(centres, roles, clear, strict=True):
        if ok:
            assert close(pixel(shot.image, xy), ROLE_RGB[view["roles"][role]])


def test_save_snapshot_writes_png_and_svg(tmp_path: Path, hand_view: dict[str, Any], small: LoadedScenario,
                                          by_role: Any) -> None:
    from PIL import Image

    png = save_snapshot(tmp_path / "deep" / "shot.png", hand_view, small, seed=5)
    with Image.open(png) as saved:
        assert saved.size == (960, 860)
        assert np.array_equal(np.asarray(saved.convert("RGB")), np.asarray(by_role.image))
    svg = save_snapshot(tmp_path / "shot.svg", hand_view, small)
    assert svg.read_text().lstrip().startswith("<?xml")


def test_bad_suffix_and_bad_signal_are_rejected(tmp_path: Path, hand_view: dict[str, Any],
                                                small: LoadedScenario) -> None:
    with pytest.raises(PictureError, match=r"\.bmp"):
        save_snapshot(tmp_path / "shot.bmp", hand_view, small)
    with pytest.raises(PictureError, match="food_gradinet"):
        render(hand_view, small, signal="food_gradinet")


def test_food_carriers_show_a_food_dot_at_their_front(
    start_view: dict[str, Any], small: LoadedScenario
) -> None:
    view = placed(start_view, POSITIONS[:2], role=[0, 0], carrying=[True, False])
    view["headings"] = np.array([np.pi / 2, np.pi / 2])  # both face +y: the front is up in the image
    shot = render_frame(view, small)
    front = np.array([0.0, -0.6 * shot.robot_radius_px])
    carrier, other = shot.world_to_pixel(np.asarray(POSITIONS[:2]))
    assert close(pixel(shot.image, carrier + front), colors.hex_to_rgb(colors.CARRY), tol=20)
    assert close(pixel(shot.image, other + front), colors.hex_to_rgb(colors.HEADING), tol=40)  # its tick
    assert close(pixel(shot.image, carrier), ROLE_RGB["walker"])  # the centre keeps the role colour
