"""The viewer page in headless Chromium (Debian's package; skipped where it is not installed):
no console errors, no network, two frames drawn differently, the slider moves the figure."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from footfall import bvh
from footfall.view import build_viewer

from conftest import DATA, ROOT

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
playwright = pytest.importorskip("playwright.sync_api")
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="no Chromium here (apt-get install chromium)")
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def _pixels(png: bytes) -> np.ndarray:
    from io import BytesIO

    from PIL import Image

    return np.asarray(Image.open(BytesIO(png)).convert("RGB")).astype(int)


@pytest.fixture(scope="module")
def page_file(tmp_path_factory):
    html = build_viewer(bvh.load(DATA / "sample_walk_in_place.bvh"))
    path = tmp_path_factory.mktemp("viewer") / "view.html"
    path.write_text(html)
    return path


def test_viewer_plays_offline_and_draws(page_file):
    problems, requests = [], []
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        page = browser.new_page(viewport={"width": 1200, "height": 800})
        page.on("console", lambda m: problems.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: problems.append(str(e)))
        page.on("request", lambda r: requests.append(r.url))
        page.goto(page_file.as_uri())
        page.wait_for_function("window.footfallViewer !== undefined")
        first = page.screenshot()
        start = page.evaluate("window.footfallViewer.frame")
        page.evaluate("""() => { const s = document.getElementById('slider');
                                 s.value = Math.floor(s.max * 0.6); s.dispatchEvent(new Event('input')); }""")
        moved = page.evaluate("window.footfallViewer.frame")
        second = page.screenshot()
        page.evaluate("document.getElementById('layout').value = 'overlay';"
                      "document.getElementById('layout').dispatchEvent(new Event('change'))")
        overlay = page.screenshot()
        paused_at = page.evaluate("window.footfallViewer.index")
        page.click("#play")
        page.wait_for_function(f"window.footfallViewer.index !== {paused_at}", timeout=10000)
        playing = page.evaluate("window.footfallViewer")
        browser.close()
    assert problems == []
    assert all(url.startswith("file:") for url in requests), requests
    assert start == 0 and moved > 100
    a, b, c = _pixels(first), _pixels(second), _pixels(overlay)
    for image in (a, b, c):
        assert image.std() > 10 and len(np.unique(image.reshape(-1, 3), axis=0)) > 20  # not blank
    assert np.abs(a - b).sum(axis=2).astype(bool).mean() > 0.005  # the drawn frame changed
    assert playing["playing"]
    screenshots = ROOT / "out"
    screenshots.mkdir(exist_ok=True)
    (screenshots / "viewer_frame0.png").write_bytes(first)
    (screenshots / "viewer_frame_later.png").write_bytes(second)


def test_viewer_zooms_pans_seeks_resizes_and_answers_its_shortcuts(page_file):
    """What users know from Blender's viewport and the three.js BVH example: wheel zoom, right-
    and Shift-drag pan, reset, click-to-seek on the timeline, the views filling a resized window,
    the shortcuts shown on the page and working; the input pane's floor under its feet, not at
    its hips; the airborne badge only on the grounded pane."""
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        page = browser.new_page(viewport={"width": 1200, "height": 800})
        page.goto(page_file.as_uri())
        page.wait_for_function("window.footfallViewer !== undefined")
        state = lambda: page.evaluate("window.footfallViewer")
        box = page.locator("#canvasB").bounding_box()
        centre = (box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
        before = page.screenshot()
        page.mouse.move(*centre)
        page.mouse.wheel(0, -400)
        assert state()["zoom"] > 1.5
        zoomed = page.screenshot()
        page.mouse.move(*centre)
        page.mouse.down(button="right")
        page.mouse.move(centre[0] + 80, centre[1] + 40)
        page.mouse.up(button="right")
        assert state()["pan"] == [80, 40]
        page.keyboard.down("Shift")
        page.mouse.move(*centre)
        page.mouse.down()
        page.mouse.move(centre[0] - 30, centre[1])
        page.mouse.up()
        page.keyboard.up("Shift")
        assert state()["pan"] == [50, 40]
        page.keyboard.press("r")
        assert state()["zoom"] == 1 and state()["pan"] == [0, 0]
        timeline = page.locator("#timeline").bounding_box()
        page.mouse.click(timeline["x"] + timeline["width"] * 0.75, timeline["y"] + timeline["height"] / 2)
        assert abs(state()["index"] - 0.75 * (state()["frames"] - 1)) <= 2
        page.keyboard.press("ArrowLeft")
        index = state()["index"]
        page.keyboard.press("ArrowRight")
        assert state()["index"] == index + 1
        page.keyboard.press("o")
        assert state()["layout"] == "overlay" and page.locator("#viewA").is_hidden()
        page.keyboard.press("f")
        assert state()["follow"] is False
        page.set_viewport_size({"width": 900, "height": 1000})
        page.wait_for_function("window.footfallViewer.viewHeight > 700")
        help_text = page.locator("#help").inner_text()
        floor = page.evaluate("D.floor_before")
        lowest = page.evaluate("Math.min(...D.before[0].map(p => p[1]))")
        airborne_badge = page.evaluate("getComputedStyle(document.getElementById('airA')).display")
        browser.close()
    assert np.abs(_pixels(before) - _pixels(zoomed)).sum(axis=2).astype(bool).mean() > 0.01
    for shortcut in ("Space", "wheel", "right-drag", "R reset", "F camera", "O overlay", "timeline"):
        assert shortcut in help_text, shortcut
    assert abs(floor - lowest) < 0.1  # the in-place input's floor is at its feet, not its hips (~0.9 m up)
    assert airborne_badge == "none"


def test_viewer_draws_footprints_and_footholds():
    """Each planted phase leaves a footprint where the foot stood (the walk: one per stance, on
    the floor); a terrain take's raised footholds reach the page at their heights."""
    from footfall.pipeline import ground_motion
    from footfall.view import viewer_data

    walk = bvh.load(DATA / "sample_walk_in_place.bvh")
    result = ground_motion(walk)
    data = viewer_data(walk, result.motion, result)
    phases = sum(len(v) for v in result.phases.values())
    assert abs(len(data["footprints"]) - phases) <= 2, (len(data["footprints"]), phases)
    assert all(abs(y) < 0.1 for _, y, _, _, _ in data["footprints"])
    terrain = bvh.load(DATA / "cmu_03_01_walk_uneven_terrain.bvh")
    from conftest import stripped
    grounded = ground_motion(stripped(DATA / "cmu_03_01_walk_uneven_terrain.bvh"))
    holds = viewer_data(terrain, grounded.motion, grounded)["footholds"]
    assert holds and max(h[1] for h in holds) > 0.15
