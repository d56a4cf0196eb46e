"""The animated SVG in a real browser: headless Chromium plays it as we render it.

Skipped when no Chromium is installed, unless GROWMORPH_REQUIRE_BROWSER is
set (CI sets it, and installs Chromium).
"""

import os
import shutil
import subprocess

import numpy as np
import pytest
from PIL import Image

import growmorph
from growmorph.io.raster import render_frames
from growmorph.io.svg_out import animated_svg

from ...conftest import circle, star

BROWSER = next((shutil.which(b) for b in ("chromium", "chromium-browser", "google-chrome")
                if shutil.which(b)), None)
pytestmark = pytest.mark.skipif(
    BROWSER is None and not os.environ.get("GROWMORPH_REQUIRE_BROWSER"),
    reason="no headless Chromium (apt-get install chromium)")

SIZE = 300


def screenshot(svg_text, t, tmp_path):
    """Screenshot of the SVG with its animation paused at ``t`` seconds."""
    page = tmp_path / f"page-{t}.html"
    page.write_text(
        f'<!doctype html><html><body style="margin:0;background:white">{svg_text}'
        f"<script>const s = document.querySelector('svg'); s.pauseAnimations(); "
        f"s.setCurrentTime({t});</script></body></html>")
    out = tmp_path / f"shot-{t}.png"
    subprocess.run([BROWSER, "--headless", "--no-sandbox", "--disable-gpu",
                    "--disable-background-networking", "--disable-component-update",
                    "--disable-sync", "--no-first-run", f"--user-data-dir={tmp_path / 'profile'}",
                    "--hide-scrollbars", f"--window-size={SIZE},{SIZE}",
                    f"--screenshot={out}", page.as_uri()],
                   check=True, capture_output=True, timeout=120)
    return np.asarray(Image.open(out).convert("RGB").crop((0, 0, SIZE, SIZE)))


def mask(rgb):
    """Pixels of the fill colour (blue): the shape."""
    r, b = rgb[..., 0].astype(int), rgb[..., 2].astype(int)
    return (b > 150) & (r < 150)


def test_browser_plays_the_animation_like_our_raster(tmp_path):
    m = growmorph.morph(circle(40, 1.0), star(5, 0.7, 2.0, 0.3, 0.1), method="projection")
    frames = 11
    svg_text = animated_svg(m, frames=frames, duration=2.0, size=SIZE, stroke=None,
                            background="white")
    shots = {k: screenshot(svg_text, 2.0 * k / (frames - 1), tmp_path) for k in (1, 8)}
    ours = render_frames(m, np.linspace(0, 1, frames)[[1, 8]], size=SIZE, stroke=None,
                         progress=False)
    masks = {k: mask(shots[k]) for k in shots}
    assert (masks[1] != masks[8]).mean() > 0.02  # the two moments differ
    for k, img in zip((1, 8), ours):
        mine = mask(np.asarray(img))
        union = (mine | masks[k]).sum()
        iou = (mine & masks[k]).sum() / union
        assert iou > 0.97, (k, iou)


@pytest.mark.parametrize("method", ["linear", "auto"])
def test_browser_shows_the_holes_of_an_animation(tmp_path, method):
    from growmorph.io.svg_out import fit_morph

    from ..baselines.holes import glyph

    m = growmorph.morph(glyph("o", size=10), glyph("B", size=10, x=0.5), method=method)
    assert len(m.rings) == 3
    frames = 11
    svg_text = animated_svg(m, frames=frames, duration=2.0, size=SIZE, stroke=None,
                            background="white")
    moments = (2, 9)
    shots = {k: mask(screenshot(svg_text, 2.0 * k / (frames - 1), tmp_path)) for k in moments}
    ours = render_frames(m, np.linspace(0, 1, frames)[list(moments)], size=SIZE, stroke=None,
                         progress=False)
    fit = fit_morph(m, SIZE)
    for k, img in zip(moments, ours):
        mine = mask(np.asarray(img))
        iou = (mine & shots[k]).sum() / (mine | shots[k]).sum()
        assert iou > 0.97, (k, iou)
        g = m.geometry(k / (frames - 1))
        assert len(g.interiors) >= 1
        for hole in g.interiors:  # the browser leaves every hole open
            from shapely.geometry import Polygon

            inner = Polygon(hole).buffer(-0.05)
            if inner.is_empty:  # a hole just born: thinner than the margin
                continue
            p = inner.representative_point()
            x, y = fit(np.array([p.x, p.y])).astype(int)
            assert not shots[k][y, x] and not mine[y, x], (k, x, y)
        assert shots[k].sum() > 0.05 * SIZE * SIZE
