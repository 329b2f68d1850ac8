"""Playback in a real browser: headless Chromium with software WebGL renders the HTML page."""

from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import exochain
from exochain.output.playback import to_html
from exochain.scenarios.scenario import load_scenario
from exochain.scenarios.scenario_run import run_scenario
from tests.output.test_playback import human_path, swing

SIZE = (800, 600)
SCENE = np.s_[:, :540]  # the 3D pane left of meshcat's control panel (245 px at the right)
PANEL = round(min(0.34 * SIZE[1], 240))  # the height of the page's panel under the 3D view (CSS)


def chromium() -> str:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed; CI needs it: apt-get install chromium")
        pytest.skip("chromium is not installed (CI unset)")
    return found


def shoot(pages: list[str], tmp_path: Path) -> list[np.ndarray]:
    """Screenshot each URL in its own headless Chromium, in parallel; RGB arrays."""
    browser = chromium()

    def one(index: int, url: str) -> np.ndarray:
        png = tmp_path / f"shot{index}.png"
        command = [
            browser,
            "--headless",
            "--no-sandbox",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-quic",
            f"--user-data-dir={tmp_path / f'profile{index}'}",
            f"--window-size={SIZE[0]},{SIZE[1]}",
            "--virtual-time-budget=1000",
            f"--screenshot={png}",
            url,
        ]
        done = subprocess.run(command, capture_output=True, text=True, timeout=180, check=False)
        assert done.returncode == 0 and png.is_file(), f"chromium failed: {done.stderr[-2000:]}"
        return np.asarray(Image.open(png).convert("RGB"), dtype=int)

    with ThreadPoolExecutor(max_workers=len(pages)) as pool:
        return list(pool.map(one, range(len(pages)), pages))


def without_model(page: Path, chain: exochain.Chain) -> Path:
    """The same page (camera, grid, animation) with the model hidden: an empty scene."""
    hide = f'viewer.set_property(["meshcat", "{chain.name}"], "visible", false);\n'
    empty = page.with_name("empty.html")
    html = page.read_text(encoding="utf-8")
    empty.write_text(html.replace("window.exochainReady = true;", hide), encoding="utf-8")
    return empty


def changed(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pixels of the 3D pane that differ clearly between two shots."""
    return np.abs(a[SCENE] - b[SCENE]).max(axis=-1) > 40


def test_model1_is_drawn_in_colour_and_moves(tmp_path: Path) -> None:
    chain = exochain.load_model("model1")
    page = to_html(chain, swing(chain, duration=2.0), tmp_path / "model1.html")
    url = page.as_uri()
    early, late, empty = shoot(
        [f"{url}#t=0.25", f"{url}#t=1.0", f"{without_model(page, chain).as_uri()}#t=0.25"], tmp_path
    )
    drawn = changed(early, empty)
    # The 3D view is the window less the panel under it (PANEL px): a third less height.
    assert drawn.mean() > 0.01, "the model is not drawn"
    rows, cols = np.nonzero(drawn)
    view = SIZE[1] - PANEL
    assert np.ptp(rows) > 0.4 * view, "the hanging legs should fill the profile view's height"
    assert np.ptp(rows) > np.ptp(cols), "a profile view of hanging legs is taller than wide"
    pane = early[SCENE]
    r, g, b = pane[..., 0], pane[..., 1], pane[..., 2]
    assert np.sum((b > r + 60) & (b > g + 20)) > 500, "no blue leg"
    assert np.sum((r > 180) & (g > 70) & (g < 170) & (b < 80)) > 500, "no orange leg"
    assert changed(early, late).mean() > 0.01, "the model did not move between 0.25 s and 1 s"


def test_human_meshes_are_drawn_in_their_colours(tmp_path: Path) -> None:
    chain = exochain.load_model(human_path())  # STL meshes, pure red, green and blue in the URDF
    page = to_html(chain, swing(chain, duration=1.0), tmp_path / "human.html")
    (shot,) = shoot([f"{page.as_uri()}#t=0.5"], tmp_path)
    pane = shot[SCENE]
    for channel, name in enumerate(("red", "green", "blue")):
        others = np.delete(pane, channel, axis=-1).max(axis=-1)
        assert np.sum((pane[..., channel] > 100) & (others < 40)) > 1500, f"no {name} meshes"


def test_a_reproduced_page_has_a_cursor_on_the_clock_a_legend_and_a_clear_model(
    tmp_path: Path,
) -> None:
    """The page of a scenario run (as reproduce and play write it) at 800 x 600, at two times.

    The 3D view sits above the panel: the model is drawn in the view only (nothing of the
    panel changes when it is hidden), the red cursor moves right over the phase plot with the
    time, and the legend's swatches show the legs' colours.
    """
    scenario = dataclasses.replace(load_scenario("fig2"), t_end=10.0)
    run = run_scenario(scenario)
    page = tmp_path / "fig2.html"
    page.write_text(run.page(fps=10.0), encoding="utf-8")
    url = page.as_uri()
    early, late, empty = shoot(
        [f"{url}#t=1", f"{url}#t=8", f"{without_model(page, run.chain).as_uri()}#t=1"], tmp_path
    )
    panel_top = SIZE[1] - PANEL
    drawn = np.abs(early - empty).max(axis=-1) > 40
    rows, _ = np.nonzero(drawn)
    assert drawn.mean() > 0.01, "the model is not drawn"
    assert rows.max() < panel_top - 2, "the model reaches into the panel"
    assert not drawn[panel_top:].any(), "the panel changed with the model: it covers it"

    def cursor(shot: np.ndarray) -> float:
        strip = shot[panel_top:, :540]
        red = (strip[..., 0] > 190) & (strip[..., 1] < 40) & (strip[..., 2] < 40)
        columns = np.nonzero(red.sum(axis=0) > 40)[0]  # a vertical line, not a red dot
        assert columns.size, "no cursor"
        return float(columns.mean())

    at_1, at_8 = cursor(early), cursor(late)
    assert at_8 - at_1 > 150, (at_1, at_8)  # 7 of the plot's 10 s to the right
    side = early[panel_top:, 540:]
    r, g, b = side[..., 0], side[..., 1], side[..., 2]
    assert np.sum((b > r + 60) & (b > g + 20)) > 50, "no blue swatch in the legend"
    assert np.sum((r > 200) & (g > 90) & (g < 160) & (b < 60)) > 50, "no orange swatch"
    assert "<title>Fig. 2 (fig2, model1): " in page.read_text(encoding="utf-8")[:600]
