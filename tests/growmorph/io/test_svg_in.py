import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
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


def test_lists_all_shapes_and_unites_what_the_file_draws():
    text = svg('<rect width="1" height="1"/><circle r="3"/>'
               '<polyline points="0,0 5,0 5,5" fill="none"/>'
               '<defs><rect width="99" height="99"/></defs>')
    shapes = list_shapes(text)
    assert [s.tag for s in shapes] == ["rect", "circle", "polyline"]
    assert [s.closed for s in shapes] == [(True,), (True,), (False,)]
    assert [s.drawn for s in shapes] == [True, True, False]  # no fill and no stroke
    # the rect lies inside the circle: the union is the circle
    assert Polygon(read_shape(text)).area == pytest.approx(np.pi * 9, rel=4e-3)


def test_an_open_filled_subpath_is_filled_as_if_closed():
    # browsers fill an open polyline (its default fill is black) as if it were closed
    ring = read_shape(svg('<polyline points="0,0 5,0 5,5"/>'))
    assert Polygon(ring).area == pytest.approx(12.5)


def test_closed_polyline_counts():
    ring = read_shape(svg('<polyline points="0,0 4,0 4,4 0,0"/>'))
    assert Polygon(ring).area == pytest.approx(8.0)


def test_subpaths_with_a_hole_are_refused_as_a_ring_unless_one_is_chosen():
    text = svg('<path id="o" fill-rule="evenodd" d="M0 0H10V10H0Z M2 2H4V4H2Z"/>')
    with pytest.raises(UnsupportedShapeError, match="2 subpaths .* draws 1 piece with 1 hole"):
        read_shape(text, "o")
    assert Polygon(read_shape(text, "o", subpath=1)).area == pytest.approx(4.0)
    with pytest.raises(SvgError, match="no subpath 5"):
        read_shape(text, "o", subpath=5)
    # nonzero (the default): both squares run the same way, so the inner one is filled too
    full = read_shape(text.replace(' fill-rule="evenodd"', ""), "o")
    assert Polygon(full).area == pytest.approx(100.0)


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
    (svg('<polyline points="0,0 1,0 1,1" fill="none"/>'), "no drawn shape"),
    (svg(""), "no drawn shape"),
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
    f.write_text(svg('<path d="M0 0H10V10H0Z M2 2H4V4H2Z" fill-rule="evenodd"/>'))
    with pytest.raises(UnsupportedShapeError, match=r"^.*holes\.svg: path\[0\] has 2 subpaths"):
        read_shape(f)
    f.write_text(svg('<path id="p" d="M0 0 L 1 1 Q"/>'))
    with pytest.raises(SvgError, match=r"holes\.svg: p: bad path data"):
        read_shape(f)
    f.write_text(svg('<rect id="p" width="1" height="1"/>'))
    with pytest.raises(SvgError, match=r"holes\.svg: no shape with id 'x' \(ids in the file: p\)"):
        read_shape(f"{f}#x")


# -- fill rules, visibility, strokes, selectors (shapes with holes and pieces) ---------------

from pathlib import Path  # noqa: E402

from shapely.geometry import MultiPolygon  # noqa: E402

from growmorph.io.svg_in import read_geometry  # noqa: E402
from growmorph.shapes import describe  # noqa: E402

DATA = Path(__file__).resolve().parents[2] / "data"
SAME_WAY = "M0 0H10V10H0Z M2 2H6V6H2Z"  # both squares clockwise on screen
OTHER_WAY = "M0 0H10V10H0Z M2 2V6H6V2Z"  # the inner one the other way round
PENTAGRAM = "M50 0 L79 90 L2 35 L98 35 L21 90 Z"


@pytest.mark.parametrize("d, rule, area, holes", [
    (SAME_WAY, "nonzero", 100, 0),
    (SAME_WAY, "evenodd", 84, 1),
    (OTHER_WAY, "nonzero", 84, 1),
    (OTHER_WAY, "evenodd", 84, 1),
])
def test_subpaths_fill_by_their_fill_rule(d, rule, area, holes):
    g = read_geometry(svg(f'<path d="{d}" fill-rule="{rule}"/>'))
    assert g.area == pytest.approx(area) and len(g.interiors) == holes and g.is_valid


def test_a_self_crossing_outline_fills_as_a_browser_fills_it():
    star5 = read_geometry(svg(f'<path d="{PENTAGRAM}"/>'))  # nonzero: the centre is filled
    points = read_geometry(svg(f'<path d="{PENTAGRAM}" fill-rule="evenodd"/>'))
    assert star5.geom_type == "Polygon" and not star5.interiors
    # evenodd: the pentagon in the middle is empty; the five points touch at corners only
    assert points.geom_type == "MultiPolygon" and len(points.geoms) == 5 and points.is_valid
    assert star5.difference(points).geom_type == "Polygon"  # the pentagon
    assert len(star5.difference(points).exterior.coords) == 6


@pytest.mark.parametrize("where", [
    'fill-rule="evenodd"',
    'style="fill-rule: evenodd"',
    'class="eo"',
])
def test_the_fill_rule_comes_from_attributes_style_or_css(where):
    css = "<style>.eo { fill-rule: evenodd }</style>"
    g = read_geometry(svg(f'{css}<path {where} d="{SAME_WAY}"/>'))
    assert len(g.interiors) == 1


def test_style_beats_css_beats_attributes_and_groups_pass_properties_down():
    css = "<style>#p { fill-rule: nonzero } path { fill-rule: evenodd }</style>"
    # the id rule is more specific than the tag rule; the style attribute beats both
    assert not read_geometry(svg(f'{css}<path id="p" d="{SAME_WAY}"/>')).interiors
    assert read_geometry(svg(f'{css}<path id="p" style="fill-rule:evenodd" d="{SAME_WAY}"/>'
                             )).interiors
    assert read_geometry(svg(f'<g fill-rule="evenodd"><path d="{SAME_WAY}"/></g>')).interiors
    assert not read_geometry(svg(f'<g fill-rule="evenodd"><path fill-rule="nonzero" '
                                 f'd="{SAME_WAY}"/></g>')).interiors


@pytest.mark.parametrize("hide, why", [
    ('style="display:none"', "display: none"),
    ('visibility="hidden"', "visibility: hidden"),
    ('opacity="0"', "opacity: 0"),
    ('fill="none"', "no fill and no stroke"),
    ('fill-opacity="0"', "no fill and no stroke"),
    ('fill="none" stroke="red" stroke-width="0"', "no fill and no stroke"),
    ('class="gone"', "display: none"),
])
def test_shapes_that_are_not_drawn_are_skipped(hide, why):
    text = svg(f'<style>.gone {{ display: none }}</style><rect id="big" {hide} width="50" '
               'height="50"/><rect id="small" width="2" height="2"/>')
    assert read_geometry(text).area == pytest.approx(4.0)
    big = list_shapes(text)[0]
    assert not big.drawn and big.paint.why == why
    with pytest.raises(SvgError, match=f"big is not drawn \\({why}\\)"):
        read_geometry(text, "big")


def test_groups_hide_their_children_unless_visibility_is_set_again():
    text = svg('<g style="display:none"><rect width="9" height="9"/></g>'
               '<g opacity="0.5"><g opacity="0"><rect width="8" height="8"/></g></g>'
               '<g visibility="hidden"><rect visibility="visible" width="3" height="3"/>'
               '<rect width="7" height="7"/></g>')
    assert [s.drawn for s in list_shapes(text)] == [False, False, True, False]
    assert read_geometry(text).area == pytest.approx(9.0)


def test_without_a_selector_the_drawn_shapes_are_united():
    text = svg('<rect width="4" height="4"/><rect x="2" width="4" height="4"/>'
               '<rect x="10" width="1" height="1"/>')
    g = read_geometry(text)
    assert isinstance(g, MultiPolygon) and g.area == pytest.approx(25.0)
    with pytest.raises(UnsupportedShapeError, match="the 3 drawn shapes draw 2 pieces"):
        read_shape(text)


def test_hash_index_selects_as_inspect_numbers_and_an_id_wins(tmp_path):
    f = tmp_path / "s.svg"
    f.write_text(svg('<rect id="1" width="5" height="5"/><rect width="2" height="1"/>'
                     '<rect style="display:none" width="3" height="3"/>'))
    assert read_geometry(f"{f}#1").area == pytest.approx(25.0)  # the id "1"
    assert read_geometry(f"{f}#0").area == pytest.approx(25.0)
    with pytest.raises(SvgError, match=r"s\.svg: rect\[2\] is not drawn"):
        read_geometry(f"{f}#2")
    with pytest.raises(SvgError,
                       match=r"no shape with id '7' \(ids in the file: 1; indices 0\.\.2\)"):
        read_geometry(f"{f}#7")


def test_a_stroke_only_shape_is_the_outline_of_its_stroke():
    circle_ = read_geometry(svg('<circle r="10" fill="none" stroke="black" stroke-width="2"/>'),
                            tolerance=1e-4)
    assert len(circle_.interiors) == 1
    assert circle_.area == pytest.approx(np.pi * (11 ** 2 - 9 ** 2), rel=1e-3)
    # caps: a 10-long line of width 2: butt 20, square 24, round 20 + pi
    for cap, area in (("butt", 20), ("square", 24), ("round", 20 + np.pi)):
        g = read_geometry(svg(f'<line x1="0" y1="0" x2="10" y2="0" stroke="red" '
                              f'stroke-width="2" stroke-linecap="{cap}"/>'), tolerance=1e-5)
        assert g.area == pytest.approx(area, rel=1e-3), cap
    # joins: a right-angle corner; the miter adds the full square corner, bevel half of it
    areas = {}
    for join in ("miter", "bevel", "round"):
        areas[join] = read_geometry(svg(
            f'<polyline points="0,0 10,0 10,10" fill="none" stroke="red" stroke-width="2" '
            f'stroke-linejoin="{join}"/>'), tolerance=1e-5).area
    assert areas["miter"] == pytest.approx(40.0) and areas["bevel"] == pytest.approx(39.5)
    assert areas["round"] == pytest.approx(39 + np.pi / 4, rel=1e-3)


def test_a_stroke_scales_with_its_transform():
    g = read_geometry(svg('<g transform="scale(3)"><line x2="10" stroke="red" stroke-width="2"/>'
                          '</g>'))
    assert g.area == pytest.approx(30 * 6) and g.bounds == pytest.approx((0, -3, 30, 3))


def test_the_files_in_tests_data():
    b = read_geometry(DATA / "glyph-b.svg")
    assert describe(b) == "1 piece with 2 holes"
    assert describe(read_geometry(DATA / "glyph-o.svg")) == "1 piece with 1 hole"
    assert describe(read_geometry(DATA / "glyph-8.svg")) == "1 piece with 2 holes"
    icon = read_geometry(DATA / "feather-aperture.svg")  # fill="none", stroke only
    assert icon.is_valid and len(icon.interiors) >= 1 and icon.area < np.pi * 11 ** 2
    styled = DATA / "styled.svg"
    shapes = list_shapes(styled)
    assert [s.name for s in shapes if s.drawn] == ["ring", "solid"]
    assert describe(read_geometry(styled)) == "2 pieces with 1 hole"
    assert describe(read_geometry(f"{styled}#ring")) == "1 piece with 1 hole"
    assert [k for k, _ in shapes[0].rings] == ["exterior", "hole"]
    assert signed_area_of(shapes[0].rings[0][1]) > 0 > signed_area_of(shapes[0].rings[1][1])


def signed_area_of(ring):
    from growmorph.geometry import signed_area

    return signed_area(ring)


def test_safety_checks_hold_for_styles_too(tmp_path, monkeypatch):
    # CSS comes from the same defused parse: entities in a <style> are refused
    text = ('<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY e "fill-rule: evenodd">]>'
            '<svg xmlns="http://www.w3.org/2000/svg"><style>path { &e; }</style>'
            f'<path d="{SAME_WAY}"/></svg>')
    with pytest.raises(SvgError, match="unsafe"):
        read_geometry(text)
    f = tmp_path / "big.svg"
    f.write_text(svg(f'<path d="{SAME_WAY}" fill-rule="evenodd"/>'))
    monkeypatch.setattr(svg_in, "MAX_BYTES", 10)
    with pytest.raises(SvgError, match=r"big\.svg is \d+ bytes; the limit is 10 bytes"):
        read_geometry(f)


@pytest.mark.parametrize("attr, message", [
    ('stroke-width="thick"', "stroke-width: expected a number"),
    ('opacity="half"', "opacity: expected a number or a percentage"),
])
def test_bad_style_values_name_the_shape(attr, message):
    with pytest.raises(SvgError, match=f"p: {message}"):
        read_geometry(svg(f'<path id="p" {attr} d="{SAME_WAY}"/>'))


@st.composite
def rect_subpaths(draw):
    """A few axis-aligned rectangles (they may overlap), each drawn either way round."""
    rects = []
    for _ in range(draw(st.integers(1, 4))):
        x, y = draw(st.integers(0, 20)), draw(st.integers(0, 20))
        w, h = draw(st.integers(1, 12)), draw(st.integers(1, 12))
        rects.append((x, y, w, h, draw(st.booleans())))
    return rects


@settings(max_examples=40, deadline=None)
@given(rect_subpaths())
def test_fill_rules_agree_with_shapely(rects):
    from shapely.geometry import box

    def sub(x, y, w, h, ccw):
        return (f"M{x} {y}h{w}v{h}h{-w}Z" if ccw else f"M{x} {y}v{h}h{w}v{-h}Z")

    d = " ".join(sub(*r) for r in rects)
    boxes = [box(x, -y - h, x + w, -y) for x, y, w, h, _ in rects]  # y-up
    parity = Polygon()
    for b in boxes:
        parity = parity.symmetric_difference(b)
    if parity.area == 0:  # the rectangles cancel out: nothing is drawn
        with pytest.raises(SvgError, match="no drawn shape"):
            read_geometry(svg(f'<path d="{d}" fill-rule="evenodd"/>'))
        return
    evenodd = read_geometry(svg(f'<path d="{d}" fill-rule="evenodd"/>'))
    assert evenodd.is_valid and evenodd.symmetric_difference(parity).area < 1e-9
    if len({r[4] for r in rects}) == 1:  # all one way round: nonzero fills the union
        from shapely import union_all

        nonzero = read_geometry(svg(f'<path d="{d}"/>'))
        assert nonzero.symmetric_difference(union_all(boxes)).area < 1e-9


def test_svg_text_over_the_size_limit_is_refused(monkeypatch):
    # the file-size check is tested above; text never goes through it
    text = svg('<rect width="1" height="1"/>')
    monkeypatch.setattr(svg_in, "MAX_BYTES", 10)
    with pytest.raises(SvgError, match="the SVG is .* bytes; the limit is 10"):
        read_shape(text)
