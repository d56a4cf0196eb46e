import re

import numpy as np
import pytest
from shapely.geometry import Polygon

from growmorph import InvalidShapeError, SvgError, UnsupportedShapeError, as_ring
from growmorph.io import svg_in
from growmorph.io.svg_in import list_shapes, read_shape
from growmorph.io.svg_out import static_svg

from ...conftest import star


def svg(body, extra=""):
    return f'<svg xmlns="http://www.w3.org/2000/svg" {extra}>{body}</svg>'


def test_round_trip_keeps_the_ring():
    ring = as_ring(star(7, 0.4, 1.3, 0.2, -0.1))
    back = read_shape(static_svg([ring], fit=False))
    np.testing.assert_allclose(back, ring, atol=1e-6)


def test_y_is_flipped_and_transforms_apply():
    text = svg('<g transform="translate(10 20) rotate(90)">'
               '<rect id="r" x="0" y="0" width="4" height="2"/></g>')
    ring = read_shape(text, "r")
    # rotate(90) maps (x, y) to (-y, x); then translate; then y-up negates y
    expect = as_ring([[10, -20], [10, -24], [8, -24], [8, -20]])
    assert Polygon(ring).symmetric_difference(Polygon(expect)).area < 1e-12


def test_nested_scale_and_matrix():
    text = svg('<g transform="scale(2)"><polygon id="t" transform="matrix(1 0 0 1 5 0)" '
               'points="0,0 3,0 0,3"/></g>')
    ring = read_shape(text, "t")
    assert Polygon(ring).area == pytest.approx(18.0)
    assert ring[:, 0].min() == pytest.approx(10.0)


@pytest.mark.parametrize("tol", [1e-2, 1e-3, 1e-4])
def test_circle_is_flattened_within_tolerance(tol):
    ring = read_shape(svg('<circle cx="5" cy="-5" r="10"/>'), tolerance=tol)
    r = np.hypot(ring[:, 0] - 5, ring[:, 1] - 5)
    np.testing.assert_allclose(r, 10, atol=1e-9)  # vertices on the circle
    # chords: the sagitta r (1 - cos(pi / n)) stays within tol * diameter
    n = len(ring)
    assert 10 * (1 - np.cos(np.pi / n)) <= tol * 20 * 2 ** 0.5 + 1e-12
    assert Polygon(ring).area == pytest.approx(np.pi * 100, rel=10 * tol)


def test_arcs_and_relative_commands_and_ellipse():
    # a 10 x 10 square whose top edge is a half circle bulging up (y-down file)
    d = "M0 0 a5 5 0 0 1 10 0 v10 h-10 z"
    ring = read_shape(svg(f'<path id="p" d="{d}"/>'), "p")
    assert Polygon(ring).area == pytest.approx(100 + np.pi * 25 / 2, rel=1e-3)
    # Chords within 1e-3 of the diagonal lose at most 2/3 sagitta x perimeter: 0.4 %.
    ell = read_shape(svg('<ellipse cx="0" cy="0" rx="4" ry="2"/>'))
    assert Polygon(ell).area == pytest.approx(np.pi * 8, rel=4e-3)


def test_picks_the_largest_closed_shape_and_lists_all():
    text = svg('<rect width="1" height="1"/><circle r="3"/>'
               '<polyline points="0,0 5,0 5,5"/><defs><rect width="99" height="99"/></defs>')
    shapes = list_shapes(text)
    assert [s.tag for s in shapes] == ["rect", "circle", "polyline"]
    assert [s.closed for s in shapes] == [(True,), (True,), (False,)]
    assert Polygon(read_shape(text)).area == pytest.approx(np.pi * 9, rel=4e-3)


def test_closed_polyline_counts():
    ring = read_shape(svg('<polyline points="0,0 4,0 4,4 0,0"/>'))
    assert Polygon(ring).area == pytest.approx(8.0)


def test_subpaths_are_refused_unless_one_is_chosen():
    text = svg('<path id="o" d="M0 0H10V10H0Z M2 2H4V4H2Z"/>')
    with pytest.raises(UnsupportedShapeError, match="2 subpaths"):
        read_shape(text, "o")
    assert Polygon(read_shape(text, "o", subpath=1)).area == pytest.approx(4.0)
    with pytest.raises(SvgError, match="no subpath 5"):
        read_shape(text, "o", subpath=5)


BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;">
<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">]>
<svg xmlns="http://www.w3.org/2000/svg"><text>&lol3;</text></svg>"""

EXTERNAL = """<?xml version="1.0"?>
<!DOCTYPE svg [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>
<svg xmlns="http://www.w3.org/2000/svg"><path id="p" d="&xxe;"/></svg>"""


@pytest.mark.parametrize("text, match", [
    (BILLION_LAUGHS, "unsafe"),
    (EXTERNAL, "unsafe"),
    ("<svg><path d='M0 0'", "malformed"),
    (svg('<path d="M 0 0 L 1 x Z"/>'), "unknown path command 'x'"),
    (svg('<path d="M 0 0 L 1"/>'), "bad path data"),
    (svg('<path d="M nan 0 L 1 1 L 0 1 Z"/>'), "non-finite|bad path|unknown path command"),
    (svg('<polyline points="0,0 1,0 1,1"/>'), "no closed shape"),
    (svg(""), "no closed shape"),
    ("<html xmlns='http://www.w3.org/1999/xhtml'></html>", "not an SVG"),
    (svg('<rect width="ten" height="2"/>'), "expected a number"),
    (svg('<g transform="rotate(x)"><rect width="1" height="1"/></g>'), "transform"),
])
def test_bad_files_raise_svg_error(text, match):
    with pytest.raises(SvgError, match=match):
        read_shape(text)


def test_unknown_id_lists_the_known_ones():
    with pytest.raises(SvgError, match="ids in the file: a"):
        read_shape(svg('<rect id="a" width="1" height="1"/>'), "b")


def test_size_limit_and_missing_file(tmp_path, monkeypatch):
    big = tmp_path / "big.svg"
    big.write_text(svg('<rect width="1" height="1"/>'))
    monkeypatch.setattr(svg_in, "MAX_BYTES", 10)
    with pytest.raises(SvgError, match="limit"):
        read_shape(big)
    with pytest.raises(SvgError, match="cannot read"):
        read_shape(tmp_path / "missing.svg")


def test_file_hash_id_and_self_intersecting_outline(tmp_path):
    f = tmp_path / "s.svg"
    f.write_text(svg('<polygon id="bow" points="0,0 2,2 2,0 0,2 -1,1"/>'
                     '<rect id="ok" width="2" height="1"/>'))
    assert len(read_shape(f"{f}#ok")) == 4
    with pytest.raises(InvalidShapeError, match=r"s\.svg: bow crosses itself at \(1, 1\)"):
        read_shape(f"{f}#bow")


@pytest.mark.parametrize("points, at", [
    ("0,0 2,2 2,0 0,2", "(1, 1)"),  # a symmetric bow tie: zero signed area, still a crossing
    ("0,0 4,0 4,4 2,-2", "(2.66667, 0)"),
])
def test_bow_ties_are_reported_as_crossing_where_they_cross(points, at):
    with pytest.raises(InvalidShapeError, match="crosses itself at " + re.escape(at)):
        read_shape(svg(f'<polygon id="bow" points="{points}"/>'))


@pytest.mark.parametrize("d, command", [
    ("M0 0 L10 0 K 10 10 Z", "K"),
    ("M0 0 L10 0 L10 10 Z junk", "j"),
    ("M0 0 L10 0 L 10 10 # Z", "#"),
])
def test_an_unknown_path_command_is_an_error(d, command):
    with pytest.raises(SvgError, match=f"unknown path command '{re.escape(command)}'"):
        read_shape(svg(f'<path id="p" d="{d}"/>'))
    # numbers with exponents and every real command still parse
    ring = read_shape(svg('<path d="M0 0 L1e1 0 l0 1E1 H0 v-5 q0 -2 0 -5 z"/>'))
    assert Polygon(ring).area == pytest.approx(100.0)


def test_messages_name_the_file(tmp_path):
    f = tmp_path / "holes.svg"
    f.write_text(svg('<path d="M0 0H10V10H0Z M2 2H4V4H2Z"/>'))
    with pytest.raises(UnsupportedShapeError, match=r"^.*holes\.svg: path\[0\] has 2 subpaths"):
        read_shape(f)
    f.write_text(svg('<path id="p" d="M0 0 L 1 1 Q"/>'))
    with pytest.raises(SvgError, match=r"holes\.svg: p: bad path data"):
        read_shape(f)
    f.write_text(svg('<rect id="p" width="1" height="1"/>'))
    with pytest.raises(SvgError, match=r"holes\.svg: no shape with id 'x' \(ids in the file: p\)"):
        read_shape(f"{f}#x")
