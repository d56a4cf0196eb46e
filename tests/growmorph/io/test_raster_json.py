import json

import numpy as np
import pytest
from PIL import Image
from shapely.geometry import Polygon

import growmorph
from growmorph import GrowmorphError, InvalidOptionError
from growmorph.errors import WriteError
from growmorph.io import morph_json
from growmorph.io.raster import filmstrip_png, render_frames, write_gif

from ...conftest import circle, square, star


def a_morph(**opts):
    return growmorph.morph(circle(30), star(6, 0.6, 1.6, 0.2), **opts)


def test_gif_frames_size_loop_and_pixels(tmp_path):
    m = a_morph()
    path = write_gif(m, tmp_path / "m.gif", frames=12, size=120, fill="#ff0000",
                     background="#ffffff", progress=False)
    im = Image.open(path)
    assert im.n_frames == 12 and im.size == (120, 120) and im.info.get("loop") == 0
    for k in (0, 6, 11):
        im.seek(k)
        rgb = im.convert("RGB")
        assert rgb.getpixel((60, 60))[0] > 200 and rgb.getpixel((60, 60))[1] < 60  # the core
        assert rgb.getpixel((1, 1)) == (255, 255, 255)  # background


def test_rendered_frames_grow_the_star():
    m = a_morph()
    first, last = render_frames(m, 2, size=100, stroke=None, progress=False)
    filled = [np.sum(np.asarray(im)[:, :, 0] < 128) for im in (first, last)]
    assert filled[0] != filled[1]


def test_filmstrip_png(tmp_path):
    path = filmstrip_png(a_morph(), tmp_path / "f.png", n=4)
    im = Image.open(path)
    assert im.size[0] > 3 * im.size[1]


@pytest.mark.parametrize("opts", [{}, {"interpolation": "cubic"}, {"method": "projection"}])
def test_json_round_trip_gives_the_same_frames(tmp_path, opts):
    m = a_morph(**opts)
    back = morph_json.load(morph_json.save(m, tmp_path / "m.json"))
    np.testing.assert_array_equal(back.frames(37), m.frames(37))
    assert back.method == m.method and back.interpolation == m.interpolation
    data = json.loads((tmp_path / "m.json").read_text())
    assert data["format"] == "growmorph-morph" and data["version"] == 1
    assert len(data["paths"]) == m.n_vertices


def test_json_errors(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(GrowmorphError, match="cannot read"):
        morph_json.load(bad)
    data = morph_json.to_dict(growmorph.morph(square(), square(1, 1)))
    data["version"] = 99
    with pytest.raises(GrowmorphError, match="version 99"):
        morph_json.from_dict(data)


@pytest.mark.parametrize("options, message", [
    ({"frames": 1}, "frames: expected a whole number >= 2, got 1"),
    ({"colours": 1}, "colours: expected a whole number from 2 to 256, got 1"),
    ({"size": 0}, "size: expected a whole number from 1 to 8192, got 0"),
    ({"duration": -1}, "duration: expected a number > 0, got -1"),
    ({"fps": 0}, "fps: expected a number > 0"),
    ({"fill": "notacolour"}, "fill: 'notacolour' is not a colour"),
    ({"background": "none"}, "background: a colour is needed here"),
])
def test_gif_options_are_growmorph_errors_and_nothing_is_written(tmp_path, options, message):
    with pytest.raises(InvalidOptionError, match=message):
        write_gif(a_morph(), tmp_path / "m.gif", **{"frames": 3, **options}, progress=False)
    assert list(tmp_path.iterdir()) == []


def test_png_options_and_targets(tmp_path):
    with pytest.raises(InvalidOptionError, match="n: expected a whole number from 1 to 100"):
        filmstrip_png(a_morph(), tmp_path / "f.png", n=0)
    with pytest.raises(InvalidOptionError, match="fill"):
        filmstrip_png(a_morph(), tmp_path / "f.png", fill="nope")
    with pytest.raises(WriteError, match="the folder .*missing does not exist"):
        filmstrip_png(a_morph(), tmp_path / "missing" / "f.png")
    assert list(tmp_path.iterdir()) == []


def test_gif_png_and_json_to_standard_output(capsysbinary):
    m = a_morph()
    assert write_gif(m, "-", frames=2, size=20, progress=False) == "-"
    assert capsysbinary.readouterr().out.startswith(b"GIF89a")
    filmstrip_png(m, "-", n=2)
    assert capsysbinary.readouterr().out.startswith(b"\x89PNG")
    morph_json.save(m, "-")
    assert json.loads(capsysbinary.readouterr().out)["format"] == "growmorph-morph"


def test_json_errors_name_the_file(tmp_path):
    bad = tmp_path / "m.json"
    bad.write_text('{"format": "growmorph-morph", "version": 1}')
    with pytest.raises(GrowmorphError, match=r"m\.json: cannot read the morph description") as err:
        morph_json.load(bad)
    assert isinstance(err.value.__cause__, GrowmorphError)
    with pytest.raises(GrowmorphError, match=r"cannot read .*nothere\.json: No such file"):
        morph_json.load(tmp_path / "nothere.json")


def holey_morph():
    from ..baselines.holes import glyph

    return growmorph.morph(glyph("o"), glyph("o", x=1.0), method="linear")


def test_gif_and_png_leave_holes_open(tmp_path):
    m = holey_morph()
    from growmorph.io.svg_out import fit_morph

    fit = fit_morph(m, 100)
    for k, img in enumerate(render_frames(m, 3, size=100, stroke=None, fill="#ff0000",
                                          background="#ffffff", progress=False)):
        t = k / 2
        g = m.geometry(t)
        hole = g.interiors[0]
        inside = Polygon(hole).representative_point()
        x, y = fit(np.array([inside.x, inside.y]))
        assert img.getpixel((int(x), int(y))) == (255, 255, 255), t  # the hole
        solid = g.buffer(-0.05 * g.length / 10).representative_point()  # in the material
        x, y = fit(np.array([solid.x, solid.y]))
        assert img.getpixel((int(x), int(y)))[1] < 60, t
    path = filmstrip_png(m, tmp_path / "f.png", n=3)
    assert Image.open(path).size[0] > 2 * Image.open(path).size[1]


def test_json_round_trip_keeps_the_rings(tmp_path):
    from ..baselines.holes import glyph

    m = growmorph.morph(glyph("%"), glyph("B"), method="linear")
    back = morph_json.load(morph_json.save(m, tmp_path / "m.json"))
    assert back.rings == m.rings and len(m.rings) > 1
    np.testing.assert_array_equal(back.frames(11), m.frames(11))
    assert back.meta["source_rings"] == m.meta["source_rings"]
    assert back.meta["target_rings"] == m.meta["target_rings"]
    # several rings are certified like one, and the file gives the same answer
    assert back.meta["certified"] == m.meta["certified"] is not None
    assert back.geometry(1.0).symmetric_difference(glyph("B")).area < 1e-9
    data = json.loads((tmp_path / "m.json").read_text())
    assert data["rings"] == [list(r) for r in m.rings]
    # a file without "rings" (written before) is one ring
    one = morph_json.to_dict(a_morph())
    del one["rings"]
    assert morph_json.from_dict(one).rings == ((0, len(one["paths"])),)
    one["rings"] = [[0, 2]]
    with pytest.raises(GrowmorphError, match="rings: expected consecutive"):
        morph_json.from_dict(one)
