"""The viewer page in headless Chromium (Debian's package; skipped where it is not installed):
no console errors, no network, two frames drawn differently, the slider moves the figure."""

from __future__ import annotations

import shutil
from pathlib import Path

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
