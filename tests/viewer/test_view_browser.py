"""The viewer in headless Chromium: it loads cleanly, plays, shows a robot's tree with names, has a
legend, draws the robots where the simulation put them and only the links heard at the step, and
draws a walled world's arena, obstacles, nest and food. Skipped, with the reason, where there is no
Chromium."""

from __future__ import annotations

import io
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import swarmbt
from swarmbt.viewer.browser import LAUNCH_ARGS, chromium_path, missing
from swarmbt.viewer.page import write_view
from swarmbt.viz import colors
from swarmbt.viz.simulate import run_to, start

pytestmark = [pytest.mark.slow, pytest.mark.skipif(missing() is not None, reason=str(missing()))]

ROOT = Path(__file__).parent.parent.parent
ADAPTIVE = ROOT / "scenarios" / "adaptive.yaml"
SEED, STEPS, EVERY = 1, 200, 2
SIZE, MARGIN = 720, 1.04  # the canvas side and the arena's margin (viewer.js)


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    out = tmp_path_factory.mktemp("view") / "adaptive.html"
    write_view(swarmbt.load(ADAPTIVE), out, seed=SEED, steps=STEPS, every=EVERY)
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium_path(), args=list(LAUNCH_ARGS))
        tab = browser.new_page(viewport={"width": 1300, "height": 900}, device_scale_factor=1)
        problems: list[str] = []
        tab.on("console", lambda m: problems.append(f"{m.type}: {m.text}") if m.type in ("error", "warning") else None)
        tab.on("pageerror", lambda e: problems.append(f"page error: {e}"))
        tab.on("request", lambda r: problems.append(f"request: {r.url}") if not r.url.startswith("file:") else None)
        tab.goto(out.as_uri())
        tab.wait_for_selector("body[data-ready=true]", timeout=20_000)
        tab.problems = problems
        yield tab
        browser.close()


def go_to(tab: Any, frame: int) -> None:
    tab.locator("#frame").fill(str(frame))
    tab.locator("#frame").dispatch_event("input")


def canvas_pixels(tab: Any) -> np.ndarray:
    from PIL import Image

    png = tab.locator("#arena").screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def positions_at(step: int) -> np.ndarray:
    sim = start(swarmbt.load(ADAPTIVE), seed=SEED, steps=STEPS)
    return np.asarray(run_to(sim, step)["positions"])


def to_canvas(xy: np.ndarray) -> np.ndarray:
    scale = SIZE / 2 / (5.0 * MARGIN)  # adaptive's arena radius is 5 m
    return np.stack([SIZE / 2 + xy[:, 0] * scale, SIZE / 2 - xy[:, 1] * scale], axis=1)


def test_the_page_loads_with_no_errors_and_fetches_nothing(page: Any) -> None:
    assert page.problems == []
    assert page.locator("#frame").get_attribute("max") == str(STEPS // EVERY)
    assert "adaptive · seed 1 · step 0" in page.locator("#caption").text_content()


def test_the_slider_moves_the_robots(page: Any) -> None:
    go_to(page, 0)
    before = canvas_pixels(page)
    go_to(page, 60)
    after = canvas_pixels(page)
    assert "step 120" in page.locator("#caption").text_content()
    assert (np.abs(before - after).sum(axis=2) > 0).sum() > 200
    page.locator("#forward").click()
    assert "step 122" in page.locator("#caption").text_content()
    assert page.problems == []


def test_clicking_a_robot_shows_its_tree(page: Any) -> None:
    go_to(page, 50)
    robot = 7
    x, y = to_canvas(positions_at(100))[robot]
    box = page.locator("#arena").bounding_box()
    page.mouse.click(box["x"] + x, box["y"] + y)
    heading = page.locator("#robot h2").text_content()
    assert heading.startswith(f"robot {robot} · step 100 · gradient")
    record = swarmbt.trace(ADAPTIVE, robots=robot, seed=SEED, steps="100:100").records[0]
    lines = page.locator("#robot pre.tree span").all_text_contents()
    symbols = {"SUCCESS": "✓", "FAILURE": "✕", "RUNNING": "*", "INVALID": "-"}
    assert [line.strip() for line in lines] == [f"{n['name']} [{symbols[n['status']]}]" for n in record["tree"]]
    cells = page.locator("#robot table.blackboard td").all_text_contents()
    shown = dict(zip(cells[::2], cells[1::2], strict=True))
    roles = swarmbt.load(ADAPTIVE).model.swarm.roles
    assert shown["role"] == roles[record["blackboard"]["role"]]  # names where the blackboard holds codes
    assert shown["phase"] == "gradient"
    assert shown["sweeping"] == ("raised" if record["blackboard"]["sweeping"] else "clear")
    assert shown["give_up"] == ("raised" if record["blackboard"]["give_up"] else "clear")
    assert shown["nest_gradient"] == str(record["blackboard"]["nest_gradient"])


def test_the_legend_names_what_the_canvas_draws(page: Any) -> None:
    labels = page.locator("#legend li").evaluate_all("items => items.map(i => i.dataset.label)")
    for label in ("phase: gradient", "phase: sweeper", "phase: random_walk", "role: walker (ring)",
                  "role: beacon (ring)", "puller (black ring)", "carrying food (dot)", "link heard this step",
                  "nest", "food", "arena wall"):
        assert label in labels
    assert "obstacle" not in labels  # the adaptive world has none
    swatch = page.locator('#legend li[data-label="phase: gradient"] .swatch').evaluate(
        "s => getComputedStyle(s).backgroundColor")
    assert swatch == "rgb({}, {}, {})".format(*colors.hex_to_rgb(colors.PHASE_COLORS["gradient"]))


def test_the_links_drawn_are_the_links_heard(page: Any) -> None:
    sim = start(swarmbt.load(ADAPTIVE), seed=SEED, steps=STEPS)
    roles = swarmbt.load(ADAPTIVE).model.swarm.roles
    page.locator("#links").select_option("all")
    checked = 0
    for step in (2, 40, 120):
        view = run_to(sim, step)
        heard = {tuple(p) for p in view["links"].tolist()}
        go_to(page, step // EVERY)
        drawn = {tuple(p) for p in page.evaluate("window.swarmbtViewer.drawnLinks")}
        assert drawn == heard, step
        # "beacons": the heard pairs of two beacons, not every beacon pair in range
        page.locator("#links").select_option("beacons")
        beacon = roles.index("beacon")
        role = view["blackboard"]["role"]
        drawn = {tuple(p) for p in page.evaluate("window.swarmbtViewer.drawnLinks")}
        assert drawn == {(i, j) for i, j in heard if role[i] == beacon and role[j] == beacon}, step
        page.locator("#links").select_option("all")
        checked += len(heard)
    assert checked > 0


def test_the_robots_are_drawn_where_the_simulation_put_them(page: Any) -> None:
    step = 160
    go_to(page, step // EVERY)
    page.locator("#links").select_option("none")
    pixels = canvas_pixels(page)
    fill = np.array(colors.hex_to_rgb(colors.PHASE_COLORS["gradient"]))
    expected = to_canvas(positions_at(step))
    checked = 0
    for i, (cx, cy) in enumerate(expected):
        others = np.delete(expected, i, axis=0)
        if np.hypot(*(others - (cx, cy)).T).min() < 14:
            continue  # a robot touching another: its disc is not its own to measure
        lo_x, lo_y = int(cx) - 8, int(cy) - 8
        patch = pixels[lo_y : lo_y + 17, lo_x : lo_x + 17]
        ys, xs = np.nonzero(np.abs(patch - fill).sum(axis=2) < 40)
        assert len(xs) >= 4, f"robot {i}: no phase-coloured disc near ({cx:.1f}, {cy:.1f})"
        assert abs(xs.mean() + lo_x + 0.5 - cx) <= 1.5 and abs(ys.mean() + lo_y + 0.5 - cy) <= 1.5, i
        checked += 1
    assert checked >= 8
    page.locator("#links").select_option("beacons")


def test_a_walled_world_is_drawn_with_its_arena_obstacles_nest_and_food(tmp_path: Path, page: Any) -> None:
    from swarmbt.viewer.encode import encode
    from swarmbt.viewer.page import palette, render_page

    from .test_view_page import walled_recording

    rec = walled_recording()
    out = tmp_path / "walled.html"
    out.write_text(render_page(encode(rec, colors=palette(rec.roles, rec.phases))), encoding="utf-8")
    tab = page.context.browser.new_page(viewport={"width": 1300, "height": 900}, device_scale_factor=1)
    errors: list[str] = []
    tab.on("pageerror", lambda e: errors.append(str(e)))
    tab.goto(out.as_uri())
    tab.wait_for_selector("body[data-ready=true]", timeout=20_000)
    tab.locator("#links").select_option("none")
    pixels = canvas_pixels(tab)
    labels = tab.locator("#legend li").evaluate_all("items => items.map(i => i.dataset.label)")
    tab.close()
    assert errors == []
    assert "obstacle" in labels and "food to come (dashed)" in labels
    scale = SIZE / 2 / (3.0 * 1.04)  # the rectangle's longer half-side, plus the margin

    def at(x: float, y: float) -> tuple[int, ...]:
        col, row = int(SIZE / 2 + x * scale), int(SIZE / 2 - y * scale)
        return tuple(int(v) for v in pixels[row, col])

    rgb = {name: colors.hex_to_rgb(getattr(colors, name)) for name in ("OBSTACLE", "NEST", "FOOD", "ARENA", "OUTSIDE")}
    for centre in [(-2.0, 1.0), (1.5, 1.5), (-1.5, -1.2)]:  # polygon, segment, circle
        assert at(*centre) == rgb["OBSTACLE"], centre
    assert at(1.0, -0.62) == rgb["NEST"]  # the nest, off the centre
    assert at(2.2, 0.4) == rgb["FOOD"] and at(-0.6, 1.5) == rgb["ARENA"]  # source 1 comes at step 50
    assert at(2.9, -1.9) == rgb["ARENA"] and at(3.07, 0.0) == rgb["OUTSIDE"] and at(0.0, 2.07) == rgb["OUTSIDE"]


def test_the_address_opens_the_page_at_a_step_with_a_robot_chosen(page: Any) -> None:
    url = page.url.split("#")[0]
    page.goto(f"{url}#step=101&robot=4")
    page.wait_for_selector("body[data-ready=true]", timeout=20_000)
    page.wait_for_function("document.querySelector('#robot h2') !== null")
    assert "step 100" in page.locator("#caption").text_content()  # the last frame at or before it
    assert page.locator("#robot h2").text_content().startswith("robot 4 · step 100")
    page.evaluate("window.location.hash = '#step=20'")
    page.wait_for_function("document.querySelector('#caption').textContent.includes('step 20 ')")
    assert page.locator("#robot h2").text_content().startswith("robot 4 · step 20")
    assert page.problems == []
