"""``swarmbt view``'s file, without a browser: self-contained, decodable, honest about the run."""

from __future__ import annotations

import base64
import json
import re
import zlib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

import swarmbt
from swarmbt.cli.app import app
from swarmbt.viewer.encode import encode
from swarmbt.viewer.page import palette, render_page
from swarmbt.viewer.record import record_world

ROOT = Path(__file__).parent.parent.parent
ADAPTIVE = ROOT / "scenarios" / "adaptive.yaml"


def unpack(packed: dict[str, Any]) -> np.ndarray:
    """The page's decoding (viewer.js ``unpack``), in NumPy: inflate, undo the differences, frames first."""
    raw = np.frombuffer(zlib.decompress(base64.b64decode(packed["data"])), dtype=np.dtype(packed["dtype"]))
    frames, robots = packed["shape"][:2]  # every packed array has frames and robots (steps: one "robot")
    arr = raw.reshape(robots, frames, -1).copy()
    if packed["delta"]:
        arr = np.cumsum(arr, axis=1, dtype=arr.dtype)
    return np.moveaxis(arr, 0, 1).reshape(packed["shape"])


@pytest.fixture(scope="module")
def recording() -> Any:
    return record_world(swarmbt.load(ADAPTIVE), seed=3, steps=120, every=4)


@pytest.mark.slow
def test_the_recording_is_the_run(recording: Any) -> None:
    plain = swarmbt.run(ADAPTIVE, seed=3, steps=120)
    assert recording.stopped == 120 and list(recording.steps) == list(range(0, 121, 4))
    traced = swarmbt.trace(ADAPTIVE, robots=range(20), seed=3, steps="120:120")
    assert traced.result.state_digest == plain.runs[0].state_digest
    last = traced.records
    assert [recording.blackboard["role"][-1, r] for r in range(20)] == [r["blackboard"]["role"] for r in last]
    codes = {"INVALID": 0, "SUCCESS": 1, "FAILURE": 2, "RUNNING": 3}
    for r, record in enumerate(last):
        tree = [codes[n["status"]] for n in record["tree"]]
        assert list(recording.status[-1, r, : len(tree)]) == tree


def test_the_packed_arrays_decode_to_the_recording(recording: Any) -> None:
    doc = encode(recording, colors={})
    unit = doc["position_unit"]
    assert np.abs(unpack(doc["x"]) * unit - recording.x).max() <= unit / 2 + 1e-12
    assert np.abs(unpack(doc["y"]) * unit - recording.y).max() <= unit / 2 + 1e-12
    assert (unpack(doc["status"]) == recording.status).all()
    assert (unpack(doc["steps"])[:, 0] == recording.steps).all()
    for key, values in recording.blackboard.items():
        decoded = unpack(doc["blackboard"][key])
        if np.issubdtype(values.dtype, np.floating):
            np.testing.assert_allclose(decoded, values.astype(np.float32), equal_nan=True)
        else:
            assert (decoded == values).all(), key
    turn = unpack(doc["heading"]).astype(float) / 256 * 2 * np.pi
    assert np.abs(np.angle(np.exp(1j * (turn - recording.heading)))).max() <= np.pi / 256 + 1e-9


def test_the_page_is_self_contained(recording: Any) -> None:
    page = render_page(encode(recording, colors=palette(recording.roles, recording.phases)))
    assert "@DATA@" not in page and "@JS@" not in page and "@CSS@" not in page
    assert not re.search(r"""(src|href)\s*=|https?://|@import|fetch\(|XMLHttpRequest""", page)
    data = re.search(r'<script id="swarmbt-data" type="application/json">(.*?)</script>', page, re.S)
    assert data is not None
    document = json.loads(data.group(1))
    assert document["scenario"] == "adaptive" and document["robots"] == 20
    assert [t["name"] for t in document["trees"]] == ["gradient", "adaptive_sweeper", "random_walk"]


def test_the_command_writes_the_page(tmp_path: Path) -> None:
    out = tmp_path / "v.html"
    result = CliRunner().invoke(app, ["view", str(ADAPTIVE), "-o", str(out), "--steps", "30", "--every", "3",
                                      "--seed", "2", "--set", "swarm.robots=8"])
    assert result.exit_code == 0, result.output
    assert f"wrote {out}" in result.stdout and "11 frames, steps 0–30, one every 3" in result.stdout
    assert '"robots":8' in out.read_text(encoding="utf-8")


@pytest.mark.parametrize(("args", "message"), [
    (["-o", "{tmp}/v.png"], "the viewer is an HTML page; name the file .html"),
    (["-o", "{tmp}/nowhere/v.html"], "does not exist"),
    (["-o", "{tmp}/v.html", "--every", "0"], "--every: must be at least 1, got 0"),
])
def test_bad_input_exits_2(tmp_path: Path, args: list[str], message: str) -> None:
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    result = CliRunner().invoke(app, ["view", str(ADAPTIVE), "--steps", "5", *args])
    assert result.exit_code == 2, result.output
    assert message in result.stderr


def test_the_page_assets_are_package_data() -> None:
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert '"swarmbt.viewer" = ["*.js", "*.css", "*.html"]' in text and '"swarmbt.viewer",' in text
    assets = {p.name for p in (ROOT / "swarmbt" / "viewer").iterdir()}
    assert {"viewer.js", "viewer.css", "page.html"} <= assets


def test_the_default_stride_keeps_a_page_to_ten_thousand_frames() -> None:
    from swarmbt.viewer.page import default_every

    assert [default_every(s) for s in (1, 600, 10_000, 10_001, 17_000, 40_000)] == [1, 1, 1, 2, 2, 4]


WALLED = ROOT / "tests" / "viz" / "walled.yaml"
SMALL = ROOT / "tests" / "viz" / "small.yaml"


def walled_recording() -> Any:
    """A small world's frames in the walled world's scene (a rectangle arena the robots' 2 m circle
    fits inside, three obstacles, the nest off the centre, two sources), made by hand: the pictures
    need no physics of walls to be checked."""
    from dataclasses import replace

    from swarmbt.viz.scene import scene_of

    rec = record_world(swarmbt.load(SMALL), steps=12, every=3)
    return replace(rec, scene=scene_of(swarmbt.load(WALLED).model.world, (2.2, 0.4)))


def test_the_page_data_carries_the_arena_obstacles_nest_and_food() -> None:
    rec = walled_recording()
    world = encode(rec, colors={})["world"]
    assert world["arena"] == {"kind": "rectangle", "radius": 0.0,
                              "corners": [[-3.0, -2.0], [3.0, -2.0], [3.0, 2.0], [-3.0, 2.0]]}
    assert [o["kind"] for o in world["obstacles"]] == ["polygon", "segment", "circle"]
    assert world["obstacles"][1]["points"] == [[0.5, 1.5], [2.5, 1.5]] and world["obstacles"][1]["thickness"] == 0.12
    assert world["obstacles"][2]["at"] == [-1.5, -1.2] and world["obstacles"][2]["radius"] == 0.3
    assert world["nest"] == {"x": 1.0, "y": -0.5, "radius": 0.2}
    assert [(f["x"], f["y"], f["appears"]) for f in world["food"]] == [(2.2, 0.4, 0), (-0.6, 1.5, 50)]
    assert world["shown"] == {"x": 0.0, "y": 0.0, "half": pytest.approx(3.0 * 1.04)}


def test_positions_are_in_units_of_the_arena_reach_and_round_trip() -> None:
    rec = walled_recording()
    doc = encode(rec, colors={})
    unit = doc["position_unit"]
    assert unit == 3.0 / 32000  # the rectangle reaches 3 m from the origin along x
    assert np.abs(unpack(doc["x"]) * unit - rec.x).max() <= unit / 2 + 1e-12
    assert np.abs(unpack(doc["y"]) * unit - rec.y).max() <= unit / 2 + 1e-12
    circle = encode(record_world(swarmbt.load(SMALL), steps=3), colors={})
    assert circle["position_unit"] == 2.0 / 32000  # a circle: its radius, as before


def test_the_heard_links_decode_frame_by_frame(recording: Any) -> None:
    doc = encode(recording, colors={})
    counts = unpack(doc["links"]["count"])[:, 0]
    a, b = unpack(doc["links"]["a"])[:, 0], unpack(doc["links"]["b"])[:, 0]
    assert list(counts) == [len(f) for f in recording.links] and counts[0] == 0  # nothing heard at step 0
    ends = np.cumsum(counts)
    for f, frame in enumerate(recording.links):
        got = np.stack([a[ends[f] - counts[f]: ends[f]], b[ends[f] - counts[f]: ends[f]]], axis=1)
        assert np.array_equal(got, frame)
    assert counts.sum() > 0 and (a < b).all()


def test_every_food_source_is_drawn_where_the_simulation_put_it() -> None:
    from swarmbt.sim import Simulation
    from swarmbt.viz.frame import Frame

    loaded = swarmbt.load(Path(__file__).parent.parent.parent / "scenarios" / "gallery" / "two_finite_sources.yaml",
                          set={"world.food.1": {"distance": 1.2, "bearing": "random", "units": 3}})
    sim = Simulation(loaded.model, loaded.trees, [4], steps=1)
    placed = sim.world_view(0)["food_sources"]
    assert placed.shape == (2, 2)
    food = encode(record_world(loaded, seed=4, steps=2), colors={})["world"]["food"]
    assert [(s["x"], s["y"]) for s in food] == [tuple(p) for p in placed.tolist()]  # a random bearing too
    assert Frame.from_view(sim.world_view(0)).food.tolist() == placed.tolist()  # snapshots read the same
