"""Slivers of no width that a file's union leaves are not shapes (svg_in.read_geometry)."""

import numpy as np
import pytest

import growmorph
from growmorph.errors import SvgError
from growmorph.io.svg_in import read_geometry

SVG = '<svg xmlns="http://www.w3.org/2000/svg"><path d="{}" fill-rule="evenodd"/></svg>'
SQUARE = "M0 0H4V4H0Z"
SLIVER = "M6 0L9 0L9 1e-13L6 1e-13Z"  # a piece far thinner than the tolerance of zero area
HOLE_SLIVER = "M1 2L3 2L3 2.0000000000001L1 2.0000000000001Z"


def test_a_sliver_piece_is_dropped_and_the_shape_morphs():
    g = read_geometry(SVG.format(SQUARE + " " + SLIVER))
    assert g.geom_type == "Polygon" and g.area == pytest.approx(16.0)
    m = growmorph.morph(g, read_geometry(SVG.format("M1 1H5V5H1Z")))
    assert len(m.rings) == 1


def test_a_sliver_hole_is_dropped():
    g = read_geometry(SVG.format(SQUARE + " " + HOLE_SLIVER))
    assert g.geom_type == "Polygon" and len(g.interiors) == 0


def test_a_file_of_slivers_only_says_so():
    with pytest.raises(SvgError, match="slivers"):
        read_geometry(SVG.format(SLIVER))


def test_a_thin_but_real_piece_is_kept():
    g = read_geometry(SVG.format(SQUARE + " M6 0L9 0L9 0.01L6 0.01Z"))
    assert g.geom_type == "MultiPolygon" and len(g.geoms) == 2


def test_an_outline_on_a_line_is_zero_area_not_a_crossing():
    from growmorph.errors import InvalidShapeError
    from growmorph.io.svg_in import read_shape

    svg = '<svg xmlns="http://www.w3.org/2000/svg"><polygon points="0,0 1,1 2,2"/></svg>'
    with pytest.raises((InvalidShapeError, SvgError), match="zero area|no drawn shape") as err:
        read_shape(svg)  # it fills nothing
    assert "crosses itself" not in str(err.value)
    from growmorph.io.svg_in import _crossing_point

    assert _crossing_point(np.array([[0, 0], [1, -1], [2, -2]], float)) is None
    assert _crossing_point(np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float)) == (1.0, 1.0)
