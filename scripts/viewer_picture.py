"""Make docs/img/viewer.png: the viewer of docs/debugging.md's example, robot 3 selected at the
food (headless Chromium; needs the test extra and a Chromium, as the browser tests do).

    python scripts/viewer_picture.py [--out docs/img/viewer.png]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import swarmbt
from swarmbt.viewer.browser import LAUNCH_ARGS, chromium_path, missing
from swarmbt.viewer.page import write_view

ROOT = Path(__file__).parent.parent
SCENARIO = ROOT / "scenarios" / "gallery" / "recruit_when_carrying.yaml"
STEP, ROBOT = 243, 3  # the step robot 3 touches the food (seed 0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "img" / "viewer.png")
    args = parser.parse_args()
    why = missing()
    if why:
        raise SystemExit(f"cannot make the picture: {why}")
    from playwright.sync_api import sync_playwright

    page_file = Path(tempfile.mkdtemp()) / "recruit.html"
    write_view(swarmbt.load(SCENARIO), page_file, steps=400)
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium_path(), args=list(LAUNCH_ARGS))
        tab = browser.new_page(viewport={"width": 1240, "height": 880}, device_scale_factor=1)
        tab.goto(page_file.as_uri())
        tab.wait_for_selector("body[data-ready=true]")
        tab.locator("#frame").fill(str(STEP))
        tab.locator("#frame").dispatch_event("input")
        x, y = tab.evaluate(f"swarmbtViewer.toCanvas(...swarmbtViewer.position({STEP}, {ROBOT}))")
        box = tab.locator("#arena").bounding_box()
        tab.mouse.click(box["x"] + x, box["y"] + y)
        tab.screenshot(path=str(args.out))
        browser.close()
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
