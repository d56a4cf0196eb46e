import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import growmorph
from growmorph.errors import GrowmorphError, InvalidOptionError
from growmorph.io.svg_out import animated_svg, decomposition_svg, fit_morph, static_svg

from ...conftest import circle, star

NS = {"s": "http://www.w3.org/2000/svg"}


def a_morph():
    return growmorph.morph(circle(30), star(6, 0.6, 1.6, 0.2))


def test_animated_svg_values_share_one_command_structure():
    m = a_morph()
    root = ET.fromstring(animated_svg(m, frames=24, duration=3, precision=1))
    anim = root.find(".//s:animate", NS)
    values = anim.get("values").split(";")
    assert len(values) == 24
    assert len(anim.get("keyTimes").split(";")) == 24
    assert anim.get("dur") == "3s" and anim.get("repeatCount") == "indefinite"
    shapes = {re.sub(r"-?\d+(\.\d+)?", "#", v) for v in values}
    assert len(shapes) == 1  # same commands, only the numbers change
    numbers = re.findall(r"-?\d+(?:\.(\d+))?", values[5])
    assert len(numbers) == 2 * m.n_vertices
    assert max(len(frac) for frac in numbers) <= 1  # precision 1


def test_animated_svg_frames_match_the_morph():
    m = a_morph()
    text = animated_svg(m, frames=5, precision=3, size=300)
    values = ET.fromstring(text).find(".//s:animate", NS).get("values").split(";")
    fit = fit_morph(m, 300)
    for k, t in enumerate(np.linspace(0, 1, 5)):
        xy = np.array(re.findall(r"-?\d+(?:\.\d+)?", values[k]), float).reshape(-1, 2)
        np.testing.assert_allclose(xy, fit(m.at(t)), atol=6e-4)


def test_pingpong_and_play_once():
    m = a_morph()
    anim = ET.fromstring(animated_svg(m, frames=10, pingpong=True, loop=False)).find(
        ".//s:animate", NS)
    values = anim.get("values").split(";")
    assert len(values) == 19 and values[0] == values[-1] and values[1] == values[-2]
    assert anim.get("fill") == "freeze" and anim.get("repeatCount") == "1"


def test_decomposition_svg_colours_each_part():
    m = a_morph()
    dec = m.meta["decomposition"]
    root = ET.fromstring(decomposition_svg(dec))
    titles = [t.text for t in root.iter("{http://www.w3.org/2000/svg}title")]
    assert titles.count("core") == 1
    assert len([t for t in titles if t.startswith("part")]) == len(dec.parts)


def test_static_svg_fit_scales_into_the_square():
    root = ET.fromstring(static_svg([circle(20, 1000.0)], size=200))
    assert root.get("viewBox") == "0 0 200 200"
    d = root.find("s:path", NS).get("d")
    coords = np.array(re.findall(r"-?\d+(?:\.\d+)?", d), float)
    assert coords.min() >= 0 and coords.max() <= 200
    # the bounding box fills the square but a 5 % margin, centred
    xy = coords.reshape(-1, 2)
    np.testing.assert_allclose([xy[:, 0].min(), xy[:, 0].max()], [10, 190], atol=0.01)
    np.testing.assert_allclose([xy[:, 1].min(), xy[:, 1].max()], [10, 190], atol=0.01)


def test_static_svg_unfitted_view_is_the_bounding_box_with_a_margin():
    ring = np.array([[10.0, -5.0], [30.0, -5.0], [30.0, 3.0], [10.0, 3.0]])
    root = ET.fromstring(static_svg([ring], size=200, fit=False))
    x, y, w, h = (float(v) for v in root.get("viewBox").split())
    pad = 0.05 * 20  # of the longer side
    # y down: the view starts at the top, -max(y)
    np.testing.assert_allclose([x, y, w, h], [10 - pad, -3 - pad, 20 + 2 * pad, 8 + 2 * pad])
    assert float(root.get("width")) == 200
    assert float(root.get("height")) == pytest.approx(200 * h / w, rel=1e-5)


@pytest.mark.parametrize("options, message", [
    ({"frames": 1}, "frames: expected a whole number >= 2, got 1"),
    ({"frames": 2.5}, "frames: expected a whole number"),
    ({"precision": -3}, "precision: expected a whole number from 0 to 12, got -3"),
    ({"duration": 0}, "duration: expected a number > 0, got 0"),
    ({"duration": float("inf")}, "duration: expected a number > 0"),
    ({"size": 0}, "size: expected a number > 0, got 0"),
    ({"fill": "notacolour"}, "fill: 'notacolour' is not a colour"),
    ({"fill": '"/><script>'}, "is not a colour"),  # nothing reaches the XML unchecked
    ({"stroke": (1, 2, 300)}, "stroke: .* is not a colour"),
    ({"background": "#ff000080"}, "background: '#ff000080' is translucent"),
])
def test_bad_options_are_growmorph_errors(options, message):
    with pytest.raises(InvalidOptionError, match=message) as err:
        animated_svg(a_morph(), **options)
    assert isinstance(err.value, GrowmorphError)


def test_colours_are_written_as_hex_and_none_means_none():
    root = ET.fromstring(animated_svg(a_morph(), frames=2, fill="steelblue", stroke="none",
                                      background=(255, 255, 0)))
    path = root.find("s:path", NS)
    assert path.get("fill") == "#4682b4" and path.get("stroke") == "none"
    assert root.find("s:rect", NS).get("fill") == "#ffff00"
    root = ET.fromstring(static_svg([circle(8)], fill=["red"], stroke=None))
    assert root.find("s:path", NS).get("fill") == "#ff0000"
    with pytest.raises(InvalidOptionError, match="size"):
        static_svg([circle(8)], size=-1)
    with pytest.raises(InvalidOptionError, match="background"):
        decomposition_svg(a_morph().meta["decomposition"], background="nope")


def test_a_morph_with_holes_is_one_evenodd_path_with_a_subpath_per_ring():
    from ..baselines.holes import glyph

    m = growmorph.morph(glyph("o"), glyph("B"), method="linear")
    assert len(m.rings) == 3
    root = ET.fromstring(animated_svg(m, frames=12, precision=2))
    paths = root.findall(".//s:path", NS)
    assert len(paths) == 1 and paths[0].get("fill-rule") == "evenodd"
    values = paths[0].find("s:animate", NS).get("values").split(";")
    assert len(values) == 12
    assert {re.sub(r"-?\d+(\.\d+)?", "#", v) for v in values} == {
        re.sub(r"-?\d+(\.\d+)?", "#", values[0])}  # one command structure for SMIL
    assert all(v.count("M") == 3 and v.count("Z") == 3 for v in values)
    # each subpath holds its ring's vertices, in ring order
    fit = fit_morph(m, 400)
    for k, t in ((0, 0.0), (11, 1.0)):
        subs = [s for s in values[k].split("Z") if s]
        frame = fit(m.at(t))
        for sub, (lo, hi) in zip(subs, m.rings):
            xy = np.array(re.findall(r"-?\d+(?:\.\d+)?", sub), float).reshape(-1, 2)
            np.testing.assert_allclose(xy, frame[lo:hi], atol=6e-3)
    assert ET.fromstring(animated_svg(a_morph(), frames=2)).find(
        "s:path", NS).get("fill-rule") == "nonzero"  # one ring: as before
    # the notebook filmstrip fills holes too
    strip = ET.fromstring(m._repr_svg_())
    assert all(p.get("d").count("M") == 3 for p in strip.findall("s:path", NS))
