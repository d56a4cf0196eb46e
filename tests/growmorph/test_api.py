import numpy as np
import pytest
from shapely.geometry import Polygon

import growmorph
from growmorph import InvalidOptionError

from ..conftest import imports_qt, square


def test_all_is_sorted_and_importable():
    assert list(growmorph.__all__) == sorted(growmorph.__all__)
    for name in growmorph.__all__:
        assert hasattr(growmorph, name), name


def test_library_imports_without_qt():
    assert not imports_qt("growmorph")


def test_unknown_method_lists_the_known_ones():
    with pytest.raises(InvalidOptionError, match="perimeter"):
        growmorph.morph(square(), square(1, 1), method="flubber")


@pytest.mark.parametrize("method, option, takes", [
    ("perimeter", "foo", "it takes core, interpolation, part_methods, projection_steps, "
                         "resample, schedule, timing"),
    ("linear", "steps", "it takes no options"),
])
def test_an_unknown_option_is_named_with_what_the_method_takes(method, option, takes):
    with pytest.raises(InvalidOptionError) as err:
        growmorph.morph(square(), square(1, 1), method=method, **{option: 1})
    assert str(err.value) == f"method {method!r}: unknown option {option!r}; {takes}"


def test_options_a_method_passes_on_are_not_checked_by_name():
    # arap takes **options for its triangulation; a name it passes on is no error here
    m = growmorph.morph(square(), square(1, 1), method="arap", triangulation="delaunay")
    assert m.triangulation.faces.shape[1] == 3
    with pytest.raises(InvalidOptionError, match="triangulation"):
        growmorph.morph(square(), square(1, 1), method="arap", triangulation="nope")


def test_a_type_error_inside_a_method_is_not_an_option_error(monkeypatch):
    import growmorph.api as api

    def broken(source, target, method="linear"):
        raise TypeError("a bug")

    monkeypatch.setitem(api.METHODS, "linear", broken)
    with pytest.raises(TypeError, match="a bug"):
        growmorph.morph(square(), square(1, 1), method="linear")


def test_at_scalar_and_array_and_frames_of_times():
    m = growmorph.morph(square(), square(1, 1))
    assert m.at(0.3).shape == (m.n_vertices, 2)
    ts = np.array([0.1, 0.7])
    np.testing.assert_allclose(m.at(ts), m.frames(ts))
    assert m.frames(1).shape == (1, m.n_vertices, 2)
    np.testing.assert_array_equal(m.topology, np.arange(m.n_vertices))
    with pytest.raises(InvalidOptionError):
        m.at(np.nan)
    with pytest.raises(InvalidOptionError):
        m.frames(0)


def test_repr_svg_is_a_filmstrip():
    m = growmorph.morph(square(), square(1, 1), method="perimeter")
    svg = m._repr_svg_()
    assert svg.startswith("<svg") and svg.count("<path") == 5
    assert "method='perimeter'" in repr(m)


def test_core_increment_is_a_package_with_its_front_function():
    import types

    import growmorph.core_increment.growing as growing
    from growmorph.core_increment import core_increment

    assert isinstance(growmorph.core_increment, types.ModuleType)
    assert not callable(growmorph.core_increment)
    m = core_increment(square(), square(1, 1), method="projection")
    assert m.method == "projection" and "projection" in growing.GROWING_METHODS


def test_a_morph_says_where_its_rings_are_and_gives_shapely_back():
    m = growmorph.morph(square(), square(1, 1), method="geodesic")
    assert m.rings == ((0, m.n_vertices),)
    g = m.geometry(0.25)
    assert g.geom_type == "Polygon" and g.is_valid
    assert g.area == pytest.approx(Polygon(m.at(0.25)).area)
    assert m.geometry(0).equals(Polygon(square()))
