"""SVG input: whole messages, selection rules, strokes and rings with known answers.

The messages are the user interface of a failed read (issue 11: every
message names the file and the fix), so they are checked word for word.
"""

import math
import re

import numpy as np
import pytest
from shapely.geometry import LineString, Point, Polygon

from growmorph import InvalidShapeError, SvgError, UnsupportedShapeError
from growmorph.geometry import signed_area
from growmorph.io.svg_in import list_shapes, parse_source, read_geometry, read_input, read_shape


def svg(body):
    return f'<svg xmlns="http://www.w3.org/2000/svg">{body}</svg>'


def exactly(message):
    return "^" + re.escape(message) + "$"


RECT = '<rect width="1" height="1"/>'


# -- messages ------------------------------------------------------------------------------

def test_unknown_ids_and_indices():
    with pytest.raises(SvgError, match=exactly(
            "no shape with id 'x' (the file has no ids); `growmorph inspect FILE` lists the "
            "shapes")):
        read_geometry(svg(RECT), "x")
    two = svg('<rect id="a" width="1" height="1"/><rect id="b" width="1" height="1"/>')
    with pytest.raises(SvgError, match=exactly(
            "no shape with id '2' (ids in the file: a, b; indices 0..1); `growmorph inspect "
            "FILE` lists the shapes")):
        read_geometry(two, "2")  # one past the last index
    with pytest.raises(SvgError, match=exactly(
            "no shape with id '0' (the file has no ids); `growmorph inspect FILE` lists the "
            "shapes")):
        read_geometry(svg(""), "0")  # no shapes: no indices to offer


def test_shapes_that_draw_nothing():
    with pytest.raises(SvgError, match=exactly(
            "h is not drawn (display: none); make it visible or pick another shape "
            "(`growmorph inspect FILE` lists them)")):
        read_geometry(svg('<rect id="h" display="none" width="1" height="1"/>'), "h")
    with pytest.raises(SvgError, match=exactly(
            "z draws nothing (no area, no stroke); pick another shape")):
        read_geometry(svg('<path id="z" d="M0 0 L1 1"/>'), "z")
    with pytest.raises(SvgError, match=exactly(
            "the SVG holds no drawn shape (a path, polygon, rect, circle or ellipse with a fill "
            "or a stroke that is not hidden); draw one, or make a hidden one visible")):
        read_geometry(svg('<path d="M0 0 L1 1"/>'))


def test_ring_messages():
    two = svg('<path id="p" d="M0 0H10V10H0Z M20 0 L30 0 L30 10"/>')
    with pytest.raises(UnsupportedShapeError, match=exactly(
            "p has 2 subpaths (0: 4 vertices, 1: 3 vertices, open) and draws 2 pieces; one ring "
            "is wanted here: pick a subpath with subpath=K (--source-subpath K / "
            "--target-subpath K on the command line), or read the whole shape with "
            "read_geometry (every method morphs shapes with holes)")):
        read_shape(two, "p")
    with pytest.raises(SvgError, match=exactly("p has no subpath 2 (it has 2)")):
        read_shape(two, "p", subpath=2)
    with pytest.raises(SvgError, match=exactly(
            "p: subpath 1 is not closed; only closed outlines can be morphed: end its path data "
            "with Z")):
        read_shape(two, "p", subpath=1)
    with pytest.raises(InvalidShapeError, match=exactly(
            "bow crosses itself at (1, 1) (SVG coordinates, y down); redraw the outline there "
            "so that it does not cross, or pick another shape with #id")):
        read_shape(svg('<polygon id="bow" points="0,0 2,2 2,0 0,2"/>'), "bow")
    with pytest.raises(InvalidShapeError, match=exactly(
            "p: a polygon needs at least 3 distinct vertices, 2 provided; fix the outline in "
            "the SVG file")):
        read_shape(svg('<path id="p" d="M0 0 L1 0 Z"/>'), "p", subpath=0)


def test_an_outline_touching_itself_is_reported_where_it_touches():
    # GEOS calls this a "Ring Self-intersection": the outline passes (2, 2) twice
    with pytest.raises(InvalidShapeError, match=r"^t crosses itself at \(2, 2\) "):
        read_shape(svg('<polygon id="t" points="0,0 4,0 2,2 4,4 0,4 2,2"/>'), "t")


def test_a_stroked_ring_is_not_one_ring():
    with pytest.raises(UnsupportedShapeError, match=exactly(
            "circle[0] draws 1 piece with 1 hole; one ring is wanted here: pick one shape with "
            "#id or #index, or read the whole with read_geometry (every method morphs "
            "shapes with holes and several pieces)")):
        read_shape(svg('<circle r="5" fill="none" stroke="red"/>'))


def test_no_closed_shape_for_a_subpath():
    with pytest.raises(SvgError, match=exactly(
            "the SVG holds no closed shape (path, polygon, rect, circle, ellipse); draw one, or "
            "close an open path with Z")):
        read_shape(svg('<polyline points="0,0 5,0 5,5"/>'), subpath=0)


def test_svg_text_is_not_named_but_files_are_named_once(tmp_path):
    nothing = "the SVG holds no drawn shape"
    for text in (svg(""), "\n  " + svg(""), svg("").encode()):
        with pytest.raises(SvgError, match="^" + nothing):
            read_geometry(text)
    missing = tmp_path / "missing.svg"
    with pytest.raises(SvgError, match=exactly(
            f"cannot read {missing}: No such file or directory; check the file name")):
        read_shape(missing)
    f = tmp_path / "empty.svg"
    f.write_text(svg(""))
    with pytest.raises(SvgError, match="^" + re.escape(f"{f}: {nothing}")):
        read_geometry(f)


def test_an_empty_hash_selects_nothing(tmp_path):
    assert parse_source("a.svg#") == ("a.svg", None)
    assert parse_source("a.svg#x#y") == ("a.svg", "x#y")
    assert parse_source("a.svg") == ("a.svg", None)
    f = tmp_path / "s.svg"
    f.write_text(svg('<rect width="2" height="2"/><rect x="5" width="1" height="1"/>'))
    assert read_geometry(f"{f}#").area == pytest.approx(5.0)


# -- selection -----------------------------------------------------------------------------

BIG_AND_SMALL = svg('<path id="big" d="M0 0H10V10H0Z M20 0H22V2H20Z"/>'
                    '<rect id="small" x="40" width="1" height="1"/>'
                    '<polyline id="open" points="0,50 100,50 100,100" fill="none" stroke="red"/>')


def test_a_subpath_of_the_largest_closed_shape_or_of_the_one_named():
    # without an id: the shape with the largest closed subpath (the open
    # polyline is larger but has no closed subpath)
    assert Polygon(read_shape(BIG_AND_SMALL, subpath=1)).area == pytest.approx(4.0)
    assert Polygon(read_shape(BIG_AND_SMALL, subpath=0)).area == pytest.approx(100.0)
    assert Polygon(read_shape(BIG_AND_SMALL, "small", subpath=0)).area == pytest.approx(1.0)


def test_a_shape_named_is_read_alone():
    # the stroke of the polyline alone: an L of width 1, 100 + 50 long (the
    # miter's outer corner makes up for the overlap at the inner one)
    ring = read_shape(BIG_AND_SMALL, "open")
    assert Polygon(ring).area == pytest.approx(100 + 50)
    assert Polygon(read_shape(BIG_AND_SMALL, "small")).area == pytest.approx(1.0)
    assert isinstance(read_input(svg('<rect id="r" width="3" height="1"/>')), np.ndarray)


def test_a_closed_filled_shape_named_keeps_its_own_diagnosis():
    # the outline's own check (a spike back along an edge), not "draws nothing"
    with pytest.raises(InvalidShapeError, match=r"^s crosses itself|^s: .*fix the outline"):
        read_shape(svg('<polygon id="s" points="0,0 4,0 4,4 4,0"/>'), "s")
    # an outline with no area fills nothing, but is still diagnosed as an outline
    with pytest.raises(InvalidShapeError, match=r"^f[ :]"):
        read_shape(svg('<polygon id="f" points="0,0 2,0 4,0 3,0"/>'), "f")


# -- rings of the drawn region -------------------------------------------------------------

@pytest.mark.parametrize("d", ["M0 0H10V10H0Z", "M0 0V10H10V0Z", "M0 0H0.5V0.5H0Z",
                               "M0 0V0.5H0.5V0Z"])
def test_rings_run_counter_clockwise_whichever_way_the_file_draws(d):
    (kind, ring), = list_shapes(svg(f'<path d="{d}"/>'))[0].rings
    assert kind == "exterior" and len(ring) == 4 and signed_area(ring) > 0


def test_rings_of_several_pieces_and_a_hole():
    shape = list_shapes(svg('<path fill-rule="evenodd" d="M0 0H10V10H0Z M2 2H4V4H2Z '
                            'M20 0H22V2H20Z"/>'))[0]
    kinds = [k for k, _ in shape.rings]
    assert sorted(kinds) == ["exterior", "exterior", "hole"]
    for kind, ring in shape.rings:
        assert len(ring) == 4 and (signed_area(ring) > 0) == (kind == "exterior")


@pytest.mark.parametrize("square", ["M0 0 H2 V2 H0 Z", "M0 0 V2 H2 V0 Z"])
@pytest.mark.parametrize("diamond", ["M5 0 L6 1 L5 2 L4 1 Z", "M5 0 L4 1 L5 2 L6 1 Z"])
def test_winding_through_a_vertex_of_another_subpath(square, diamond):
    # The square's inner point (1, 1) sees the diamond's corners (4, 1) and
    # (6, 1) straight to its right: the diamond's crossings there cancel, so
    # the square is filled whichever way either runs.
    g = read_geometry(svg(f'<path d="{square} {diamond}"/>'))
    assert g.area == pytest.approx(6.0) and g.geom_type == "MultiPolygon"


# -- strokes -------------------------------------------------------------------------------

def test_a_zero_length_subpath_with_round_caps_is_a_dot():
    dot = read_geometry(svg('<path d="M5 5 L5 5" fill="none" stroke="red" stroke-width="4" '
                            'stroke-linecap="round"/>'), tolerance=1e-4)
    assert dot.area == pytest.approx(4 * math.pi, rel=1e-3)
    assert dot.centroid.distance(Point(5, -5)) < 1e-9
    # butt caps draw nothing there, and the next subpath is still drawn
    line = read_geometry(svg('<path d="M5 5 L5 5 M10 0 L20 0" fill="none" stroke="red" '
                             'stroke-width="4"/>'))
    assert line.area == pytest.approx(40.0)
    with pytest.raises(SvgError, match="no drawn shape"):
        read_geometry(svg('<path d="M5 5 L5 5" fill="none" stroke="red" stroke-width="4"/>'))


@pytest.mark.parametrize("width, tolerance", [(4, 1e-3), (2, 1e-4), (8, 3e-3)])
def test_round_caps_and_joins_are_flattened_to_the_tolerance(width, tolerance):
    # a round dot of radius r: its chords' sagitta r (1 - cos(pi / (4 q))) is
    # within the tolerance (times the stroke's size, here 1), but not far below
    r = width / 2
    dot = read_geometry(svg(f'<path d="M0 0 L0 0" fill="none" stroke="red" '
                            f'stroke-width="{width}" stroke-linecap="round"/>'),
                        tolerance=tolerance)
    q = (len(dot.exterior.coords) - 1) / 4  # segments per quarter circle
    sagitta = r * (1 - math.cos(math.pi / (4 * q)))
    tol = tolerance * 1.0  # a zero-length path has size 0: its tolerance is relative to 1
    assert sagitta <= tol * (1 + 1e-9)
    assert sagitta > tol / 4


def test_round_pieces_have_between_2_and_64_segments_a_quarter():
    dot = '<path d="M0 0 L0 0" fill="none" stroke="red" stroke-width="4" stroke-linecap="round"/>'
    assert len(read_geometry(svg(dot), tolerance=0.9).exterior.coords) == 2 * 4 + 1
    assert len(read_geometry(svg(dot), tolerance=1e-12).exterior.coords) == 64 * 4 + 1


def test_a_miter_beyond_the_limit_is_cut():
    corner = ('<polyline points="0,0 10,0 10,10" fill="none" stroke="red" stroke-width="2" '
              'stroke-miterlimit="{}"/>')
    # a right angle's miter is sqrt(2) stroke widths: kept with the default 4, cut with 1
    assert read_geometry(svg(corner.format(4))).area == pytest.approx(40.0)
    cut = read_geometry(svg(corner.format(1))).area
    assert 39.5 - 1e-9 <= cut < 40.0 - 0.1


def test_a_closed_outline_is_stroked_all_round():
    tri = read_geometry(svg('<path d="M0 0 L10 0 L0 10 Z" fill="none" stroke="red" '
                            'stroke-width="1"/>'))
    assert tri.covers(Point(0, -5))  # on the closing edge (y-up)
    assert len(tri.interiors) == 1


def test_strokes_follow_rotations_and_skews():
    # the line (0, 0)-(10, 0) of width 2, turned to run down from (5, 7): x in [4, 6]
    g = read_geometry(svg('<line x2="10" stroke="red" stroke-width="2" '
                          'transform="translate(5 7) rotate(90)"/>'))
    assert g.bounds == pytest.approx((4, -17, 6, -7)) and g.area == pytest.approx(20.0)
    # the line (0, 0)-(0, 10) skewed by x += y / 2, then moved by (3, 4)
    g = read_geometry(svg('<line y2="10" stroke="red" stroke-width="2" '
                          'transform="matrix(1 0 0.5 1 3 4)"/>'))
    assert g.bounds == pytest.approx((2, -14, 9, -4)) and g.area == pytest.approx(20.0)
    assert g.covers(LineString([(3, -4), (8, -14)]))


def test_a_stroke_in_two_pieces():
    g = read_geometry(svg('<path d="M0 0 L10 0 M0 20 L10 20" fill="none" stroke="red" '
                          'stroke-width="2"/>'))
    assert g.geom_type == "MultiPolygon" and len(g.geoms) == 2
    assert g.area == pytest.approx(40.0)


# -- elements and their attributes ----------------------------------------------------------

SAME_WAY = "M0 0H10V10H0Z M2 2H6V6H2Z"  # both squares the same way round: a hole by evenodd


def holes(body):
    return len(read_geometry(svg(body)).interiors)


def test_elements_without_their_geometry_draw_nothing():
    shapes = list_shapes(svg('<path id="e"/><polygon/><polyline points=""/><circle/>'
                             '<ellipse rx="2"/><ellipse ry="2"/><rect width="0" height="5"/>'
                             '<rect width="5" height="0"/><circle r="0"/>'
                             '<ellipse rx="0" ry="3"/><ellipse rx="3" ry="0"/>'))
    assert [s.subpaths for s in shapes] == [()] * 11
    assert [s.closed for s in shapes] == [()] * 11
    first = shapes[0]
    assert (first.id, first.tag, first.index, first.paint.kind) == ("e", "path", 0, "fill")
    assert [s.index for s in shapes] == list(range(11))
    assert [s.tag for s in shapes[1:4]] == ["polygon", "polyline", "circle"]


def test_small_circles_and_ellipses_are_drawn():
    assert read_geometry(svg('<circle r="0.5"/>')).area == pytest.approx(np.pi / 4, rel=4e-3)
    assert read_geometry(svg('<ellipse rx="0.5" ry="0.5"/>')).area == pytest.approx(
        np.pi / 4, rel=4e-3)
    # the centre defaults to the origin
    assert read_geometry(svg('<circle r="2"/>')).bounds == pytest.approx((-2, -2, 2, 2))


def test_line_and_rect_attributes():
    g = read_geometry(svg('<line x1="1" y1="2" x2="5" y2="8" stroke="red" stroke-width="0.5" '
                          'stroke-linecap="square"/>'))
    length = np.hypot(4, 6)
    assert g.area == pytest.approx(0.5 * (length + 0.5))
    assert g.covers(Point(1, -2)) and g.covers(Point(5, -8))
    assert read_geometry(svg('<rect x="1" y="2" width="3" height="4"/>')).bounds == \
        pytest.approx((1, -6, 4, -2))
    corner = 4 - np.pi  # a 2 x 2 corner square less its quarter circle
    for radius in ('rx="2"', 'ry="2"', 'rx="2" ry="2"'):
        g = read_geometry(svg(f'<rect width="10" height="10" {radius}/>'), tolerance=1e-5)
        assert g.area == pytest.approx(100 - 4 * corner, rel=1e-5), radius


@pytest.mark.parametrize("element, message", [
    ('<line id="l" x1="a"/>', "l: x1: expected a number (user units or px), got 'a'"),
    ('<rect id="r" width="1" height="w"/>', "r: height: expected a number (user units or px), "
                                           "got 'w'"),
    ('<rect id="r" width="1" height="1" rx="big"/>', "r: rx: expected a number (user units or "
                                                    "px), got 'big'"),
    ('<circle id="c" r="1" cx="x"/>', "c: cx: expected a number (user units or px), got 'x'"),
    ('<circle id="c" r="one"/>', "c: r: expected a number (user units or px), got 'one'"),
    ('<ellipse id="e" rx="1" ry="?"/>', "e: ry: expected a number (user units or px), got '?'"),
    ('<ellipse id="e" rx="?" ry="1"/>', "e: rx: expected a number (user units or px), got '?'"),
    ('<polygon id="p" points="0,0 1"/>', "p: odd number of coordinates in points"),
    ('<path id="p" d="M0 0 L10 0 K 10 10 Z"/>', "p: unknown path command 'K' in d; SVG path "
                                               "data has only the commands M Z L H V C S Q T A "
                                               "(and lower case)"),
    ('<path id="p" d="M 0 0 L 1"/>', "p: bad path data (ValueError: Invalid path string: "
                                     "command 'L' expects 2 values but only 1 remain in "
                                     "'M 0 0 L 1')"),
    ('<path id="p" d="M 1e999 0 L 1 1 L 0 1 Z"/>', "p: path data has a non-finite number"),
    ('<g id="g" transform="matrix(1e308 0 0 1e308 0 0) scale(10)"><rect width="1" '
     'height="1"/></g>', "g: bad transform 'matrix(1e308 0 0 1e308 0 0) scale(10)'"),
    ('<path id="p" fill-opacity="x" d="M0 0H1V1Z"/>', "p: fill-opacity: expected a number or a "
                                                     "percentage, got 'x'"),
    ('<path id="p" stroke="red" stroke-opacity="x" d="M0 0H1V1Z"/>',
     "p: stroke-opacity: expected a number or a percentage, got 'x'"),
    ('<path id="p" stroke-miterlimit="x" d="M0 0H1V1Z"/>',
     "p: stroke-miterlimit: expected a number (user units or px), got 'x'"),
    ('<path id="p" opacity="inf" d="M0 0H1V1Z"/>',
     "p: opacity: expected a number or a percentage, got 'inf'"),
])
def test_bad_attributes_name_the_element_and_the_attribute(element, message):
    with np.errstate(over="ignore"), pytest.raises(SvgError, match=exactly(message)):
        list_shapes(svg(element))


def test_a_transform_that_overflows_the_coordinates():
    with np.errstate(over="ignore", invalid="ignore"):
        with pytest.raises(SvgError, match=exactly("p: path data has a non-finite number")):
            list_shapes(svg('<g transform="scale(1e300)"><path id="p" d="M 1e10 0 L 1 1 L 0 1 '
                            'Z"/></g>'))


def test_curves_are_flattened_relative_to_their_own_size_not_their_place():
    # a circle of radius 10 far from the origin: every chord's sagitta is within
    # the tolerance times the diameter's diagonal, and not much finer
    tol = 1e-3
    ring = read_shape(svg('<circle cx="300" cy="200" r="10"/>'), tolerance=tol)
    chord = np.linalg.norm(np.roll(ring, -1, axis=0) - ring, axis=1)
    sagitta = 10 - np.sqrt(100 - (chord / 2) ** 2)
    size = 20 * np.sqrt(2)
    assert sagitta.max() <= tol * size * (1 + 1e-9)
    assert sagitta.min() > tol * size / 4.5


def test_a_subpath_closed_by_relative_moves_is_closed():
    # back to the start by relative moves, off by rounding (about 2e-12 here)
    shape = list_shapes(svg('<path d="M10000.1 0 l0.3 0 l-0.1 0.2 l-0.2 -0.2"/>'))[0]
    assert shape.closed == (True,) and len(shape.subpaths[0]) == 3


# -- styles and CSS ------------------------------------------------------------------------

@pytest.mark.parametrize("css, hole", [
    ("path { fill-rule: evenodd }", 1),
    ("* { fill-rule: evenodd }", 1),
    ("rect { fill-rule: evenodd }", 0),  # another tag
    ("g path { fill-rule: evenodd }", 0),  # descendant selectors are not applied
    ("g path, .eo { fill-rule: evenodd }", 1),  # ... but the rest of the list is
    ("rect, path { fill-rule: evenodd }", 1),
    ("rect { color: red } path { fill-rule: evenodd }", 1),  # nothing known in the first
    ("/* path {\n fill-rule: evenodd } */", 0),  # a comment over several lines
    ("path { fill-rule: nonzero } * { fill-rule: evenodd }", 0),  # a tag beats *
    ("path.b { fill-rule: nonzero } .a { fill-rule: evenodd }", 0),  # tag + class beats class
    (".b { fill-rule: evenodd } .a { fill-rule: nonzero }", 0),  # the same: the later wins
    (".a { fill-rule: nonzero } .b { fill-rule: evenodd }", 1),
    ("path { fill-rule: evenodd !important }", 1),
])
def test_css_rules(css, hole):
    assert holes(f'<style>{css}</style><path class="a b eo" d="{SAME_WAY}"/>') == hole


def test_css_in_several_style_elements():
    assert holes(f'<style/><style>path {{ fill: red }}</style><style>.eo {{ fill-rule: '
                 f'evenodd }}</style><path class="eo" d="{SAME_WAY}"/>') == 1


@pytest.mark.parametrize("style, hole", [
    ("fill-rule: evenodd !important", 1),
    ("fill-rule:EVENODD", 1),
    ("fill-rule: bogus", 0),
])
def test_style_attribute_values(style, hole):
    assert holes(f'<path style="{style}" d="{SAME_WAY}"/>') == hole


def test_paint_falls_back_on_unknown_values():
    shape = list_shapes(svg(f'<path fill-rule="bogus" stroke="red" stroke-linecap="bogus" '
                            f'stroke-linejoin="bogus" d="{SAME_WAY}"/>'))[0]
    p = shape.paint
    assert (p.fill_rule, p.linecap, p.linejoin, p.kind, p.stroked) == (
        "nonzero", "butt", "miter", "fill", True)
    stroke = list_shapes(svg('<path fill="none" stroke="red" stroke-linecap="bogus" '
                             'stroke-linejoin="bogus" d="M0 0 L10 0 L10 10"/>'))[0]
    assert stroke.region.area == pytest.approx(20)  # butt ends, a miter corner
    hidden = list_shapes(svg('<rect fill="none" stroke-width="3" stroke-linecap="round" '
                             'width="1" height="1"/>'))[0].paint
    assert (hidden.kind, hidden.why, hidden.stroke_width, hidden.linecap) == (
        None, "no fill and no stroke", 3.0, "round")


def test_a_paint_server_fill_is_a_fill_and_an_empty_one_is_no_value():
    # url(#...) holds a colon; an empty declaration is ignored
    assert read_geometry(svg('<rect fill="none" style="fill: url(#g:1)" width="2" '
                             'height="2"/><rect x="5" width="1" height="1"/>')).area == 5.0
    shapes = list_shapes(svg('<rect fill="none" style="fill:" width="2" height="2"/>'))
    assert shapes[0].paint.why == "no fill and no stroke"


@pytest.mark.parametrize("attrs, why", [
    ('visibility="collapse"', "visibility: collapse"),
    ('stroke-opacity="0" fill="none" stroke="red"', "no fill and no stroke"),
    ('fill-opacity="0%"', "no fill and no stroke"),
    ('opacity="0%"', "opacity: 0"),
    ('style="display:none" opacity="0"', "display: none"),  # the first reason stays
])
def test_why_a_shape_is_not_drawn(attrs, why):
    shape = list_shapes(svg(f'<rect {attrs} width="1" height="1"/>'))[0]
    assert not shape.drawn and shape.paint.why == why


@pytest.mark.parametrize("attrs", ['opacity="0.5"', 'opacity="0.5%"', 'fill-opacity="50%"',
                                   'stroke="red" stroke-width="0.5" fill="none"',
                                   'stroke="red" stroke-opacity="0.5%" fill="none"'])
def test_faint_and_thin_shapes_are_drawn(attrs):
    assert list_shapes(svg(f'<rect {attrs} width="1" height="1"/>'))[0].drawn


def test_groups_say_which_group_hides_a_shape():
    shapes = list_shapes(svg('<g id="g1" display="none"><rect width="1" height="1"/></g>'
                             '<g opacity="0"><rect width="1" height="1"/></g>'))
    assert [s.paint.why for s in shapes] == ["display: none on g1", "opacity: 0 on <g>"]


@pytest.mark.parametrize("tolerance", [0, -1e-3, float("inf"), float("nan"), "abc", None])
def test_the_tolerance_must_be_a_positive_number(tolerance):
    with pytest.raises(SvgError, match=exactly(
            f"tolerance: expected a number > 0, got {tolerance!r}")):
        list_shapes(svg(RECT), tolerance)


# -- the document --------------------------------------------------------------------------

def test_documents_without_a_namespace_or_with_a_doctype_are_read():
    assert read_geometry('<svg><rect width="2" height="3"/></svg>').area == 6.0
    doctype = ('<?xml version="1.0"?><!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" '
               '"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">')
    assert read_geometry(doctype + svg(RECT)).area == 1.0
    # text with a leading line break and a '#' in it is text, not a file name
    assert read_geometry("\n" + svg('<rect fill="#000" width="2" height="1"/>')).area == 2.0


def test_parse_errors_word_for_word():
    with pytest.raises(SvgError, match=exactly(
            "malformed SVG/XML: unclosed token: line 1, column 5; save the file again from a "
            "drawing program")):
        read_geometry(b'<svg><path d="M0 0')
    entity = ('<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY e "x">]>'
              '<svg xmlns="http://www.w3.org/2000/svg"/>')
    with pytest.raises(SvgError, match=exactly(
            "refused an unsafe SVG (EntitiesForbidden: entities, external references and DTD "
            "fetching are not allowed); remove the <!DOCTYPE> and its entities")):
        read_geometry(entity)
    with pytest.raises(SvgError, match=exactly(
            "not an SVG document (the root element is <html>)")):
        read_geometry("<html/>")


def test_the_size_limit_is_inclusive(tmp_path, monkeypatch):
    from growmorph.io import svg_in

    text = svg(RECT)
    f = tmp_path / "s.svg"
    f.write_text(text)
    monkeypatch.setattr(svg_in, "MAX_BYTES", len(text.encode()))
    assert read_geometry(text).area == 1.0 and read_geometry(f).area == 1.0
    monkeypatch.setattr(svg_in, "MAX_BYTES", len(text.encode()) - 1)
    with pytest.raises(SvgError, match="limit"):
        read_geometry(text)
    with pytest.raises(SvgError, match="limit"):
        read_geometry(f)


def test_path_data_without_segments_is_an_empty_shape_with_its_paint():
    shapes = list_shapes(svg('<path id="m" d="M 5 5"/><path d="" display="none"/>'))
    (ident, tag, index, subpaths, closed) = (shapes[0].id, shapes[0].tag, shapes[0].index,
                                             shapes[0].subpaths, shapes[0].closed)
    assert (ident, tag, index, subpaths, closed) == ("m", "path", 0, (), ())
    assert shapes[0].paint.kind == "fill" and not shapes[0].drawn
    assert (shapes[1].index, shapes[1].paint.why) == (1, "display: none")


def test_read_input_gives_rings_for_simple_shapes_and_geometries_for_the_rest(tmp_path):
    f = tmp_path / "s.svg"
    f.write_text(svg('<rect id="a" width="4" height="4"/><rect id="b" x="10" width="1" '
                     'height="1"/><line id="l" x1="0" y1="20" x2="10" y2="20" stroke="red" '
                     'stroke-width="2"/><circle id="c" cx="30" r="5"/>'))
    two = read_input(str(f))
    assert two.geom_type == "MultiPolygon" and len(two.geoms) == 4
    ring = read_input(f"{f}#b")
    assert isinstance(ring, np.ndarray) and Polygon(ring).area == pytest.approx(1.0)
    stroke = read_input(f"{f}#l")  # the outline of the line's stroke, as a ring
    assert isinstance(stroke, np.ndarray) and Polygon(stroke).area == pytest.approx(20.0)
    fine = read_input(f"{f}#c")
    coarse = read_input(f"{f}#c", tolerance=0.05)
    assert len(coarse) < len(fine)
    empty = tmp_path / "empty.svg"
    empty.write_text(svg(""))
    with pytest.raises(SvgError, match="^" + re.escape(f"{empty}: the SVG holds no drawn")):
        read_input(str(empty))
