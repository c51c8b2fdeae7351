"""The exported page in a real browser: headless Chromium renders the motion.

Chromium comes from Debian (``apt-get install -y chromium``; .ci/run installs it).
Without it these tests skip with one line saying how to run them, unless
UVMS_REQUIRE_BROWSER=1 is set (.ci/run sets it): then they FAIL.
The page is opened with the fragment ``#t=SECONDS``, which the exported page
understands (seek and pause), at two times of the motion; the screenshots are
kept in pytest's tmp folder (path printed on failure).
"""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest
from viz_browser_rule import browser_or_skip
from viz_support import bundled_with_current, simulated_trajectory

from uvms_pin.viz import export_html

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.xdist_group("browser")]

browser_or_skip(module=True)  # one skip line for the whole module without Chromium

WIDTH, HEIGHT = 800, 600
PANEL = 260  # meshcat's control panel (dat.GUI, 245 px wide) at the top right
CAPTION = 80  # the caption line and the two overlay lines above it, at the bottom left
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--no-first-run",
    # WebGL without a GPU runs on SwiftShader; Chromium asks for this opt-in for
    # trusted content (its automatic fallback is deprecated). Not --use-gl=swiftshader.
    "--enable-unsafe-swiftshader",
    "--hide-scrollbars",
    "--mute-audio",
    f"--window-size={WIDTH},{HEIGHT}",
    "--virtual-time-budget=3000",
)


def find_browser() -> str:
    """The browser (the module is skipped, or fails, without one: see browser_rule)."""
    return browser_or_skip()


def screenshot(browser: str, url: str, out: Path) -> np.ndarray:
    with tempfile.TemporaryDirectory(prefix="uvms-chromium-") as profile:
        result = subprocess.run(
            [browser, *FLAGS, f"--user-data-dir={profile}", f"--screenshot={out}", url],
            capture_output=True, text=True, timeout=60,
        )
    assert result.returncode == 0 and out.is_file(), (
        f"chromium failed ({result.returncode}): {result.stderr[-2000:]}")
    from PIL import Image

    with Image.open(out) as image:
        return np.asarray(image.convert("RGB"), dtype=np.int16)


def scene_mask(pixels: np.ndarray) -> np.ndarray:
    """Pixels that differ from the background, in the part of the view not covered
    by the control panel or the caption. The background is a vertical gradient, so
    each row's color is taken from the left edge of that row."""
    view = pixels[:HEIGHT - CAPTION, : WIDTH - PANEL]
    background = np.median(view[:, :12], axis=1, keepdims=True)
    return np.abs(view - background).max(axis=2) > 40


@pytest.fixture(scope="module")
def shots(tmp_path_factory):
    browser = find_browser()
    folder = tmp_path_factory.mktemp("browser")
    page = export_html(bundled_with_current(), simulated_trajectory(), folder / "motion.html")
    url = page.resolve().as_uri()
    return {t: screenshot(browser, f"{url}#t={t}", folder / f"t{t}.png") for t in (0.2, 1.4)}


@pytest.mark.slow
def test_background_is_dark_blue(shots):
    for pixels in shots.values():
        corner = pixels[HEIGHT // 2, :12].mean(axis=0)
        r, g, b = corner
        assert b > g > r and b < 160, f"background {corner} is not dark blue"


def test_vehicle_and_arm_are_drawn(shots):
    for t, pixels in shots.items():
        mask = scene_mask(pixels)
        assert mask.sum() > 0.05 * mask.size, f"t={t}: hardly anything drawn (WebGL failed?)"
        view = pixels[:HEIGHT - CAPTION, : WIDTH - PANEL]
        r, g, b = view[..., 0], view[..., 1], view[..., 2]
        yellow = (r > 140) & (g > 90) & (b < 80) & (r > b + 100)
        grey = mask & (np.abs(r - g) < 20) & (np.abs(g - b) < 25) & (r > 70)
        assert yellow.sum() > 20000, f"t={t}: the yellow vehicle is not visible"
        assert grey.sum() > 500, f"t={t}: the grey arm is not visible"


def test_two_times_show_different_poses(shots):
    a, b = (shots[t][:HEIGHT - CAPTION, : WIDTH - PANEL] for t in (0.2, 1.4))
    changed = np.abs(a - b).max(axis=2) > 40
    assert changed.sum() > 2000, "the frames at 0.2 s and 1.4 s look the same"


def rendered_dom(browser: str, url: str) -> str:
    """The page's DOM after its scripts ran (Chromium's --dump-dom)."""
    with tempfile.TemporaryDirectory(prefix="uvms-chromium-") as profile:
        result = subprocess.run([browser, *FLAGS, f"--user-data-dir={profile}", "--dump-dom", url],
                                capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, f"chromium failed: {result.stderr[-2000:]}"
    return result.stdout


@pytest.mark.slow
def test_overlay_prints_time_attitude_depth_and_joints(tmp_path):
    """Issue 18: the page prints the numbers of the frame it shows (a 1 deg change is
    invisible on the 700 mm vehicle)."""
    import re

    from uvms_pin.viz.overlay import overlay_table  # noqa: F401 - the module under test

    browser = find_browser()
    page = export_html(bundled_with_current(), simulated_trajectory(), tmp_path / "m.html")
    dom = rendered_dom(browser, f"{page.resolve().as_uri()}#t=1.4")
    match = re.search(r'<div id="uvms-overlay">([^<]*)</div>', dom)
    assert match, "no overlay element in the rendered page"
    text = match.group(1)
    assert re.search(r"t = 1\.40 s\s+roll [+-]\d+\.\d\d deg\s+pitch [+-]\d+\.\d\d deg\s+"
                     r"depth [+-]\d+\.\d{3} m", text), text
    for name in ("shoulder_rotate", "upper_arm_lift", "elbow_rotate", "wrist_rotate"):
        assert re.search(rf"{name} [+-]\d+\.\d deg", text), (name, text)


@pytest.mark.slow
def test_a_page_with_hostile_names_still_draws(tmp_path):
    """A joint named ``<!--<script>`` blanked the page (tests/viz/test_viz_escaping.py)."""
    import html

    from viz_support import kinematic_trajectory

    from uvms_pin import UVMS

    from helpers import box, joint, link, robot

    browser = find_browser()
    name = html.escape("<!--<script>", quote=True)
    uvms = UVMS.from_urdf_text(robot(link("base", box("0.6 0.5 0.4")),
                                     link("arm", box("0.1 0.1 0.1")),
                                     joint(name, "base", "arm"), name=name))
    t = np.linspace(0.0, 1.0, 3)
    page = export_html(uvms, kinematic_trajectory(uvms, t, np.zeros((3, 1))),
                       tmp_path / "names.html")
    mask = scene_mask(screenshot(browser, page.resolve().as_uri(), tmp_path / "names.png"))
    assert mask.sum() > 0.01 * mask.size, "the page with hostile names is blank"
