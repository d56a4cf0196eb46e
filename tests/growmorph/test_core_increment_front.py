"""``core_increment``'s own work: option checks and their messages, what it passes on to the
decomposition, the growth and ``auto``, and what it records in ``meta``."""

import re

import numpy as np
import pytest
from shapely.geometry import Polygon

import growmorph
import growmorph.certificate as certificate
from growmorph import InvalidOptionError, InvalidShapeError
from growmorph.certificate import Validity
from growmorph.core_increment import _method_name, core_increment, default_schedule

from ..conftest import square, star


def test_two_step_projection_is_named_only_for_projection():
    assert _method_name("projection", 2) == "projection-2"
    assert _method_name("projection", 1) == "projection"
    assert _method_name("half-line", 2) == "half-line"
    assert _method_name("perimeter", 1) == "perimeter"


@pytest.mark.parametrize("method, schedule", [
    ("geodesic", "sequential"), ("auto", "sequential"), ("perimeter", "simultaneous"),
    ("half-line", "simultaneous"), ("projection", "simultaneous")])
def test_default_schedule_of_each_method(method, schedule):
    assert default_schedule(method) == schedule
    m = core_increment(square(), square(1, 1), method)
    assert m.meta["schedule"] == schedule


@pytest.mark.parametrize("option, value, name", [
    ({"method": "projection-2"}, "projection-2", "method"),
    ({"method": "flubber"}, "flubber", "method"),
    ({"projection_steps": 3}, 3, "projection_steps"),
    ({"timing": "fast"}, "fast", "timing"),
    ({"schedule": "later"}, "later", "schedule"),
])
def test_a_bad_option_is_named_in_the_message(option, value, name):
    with pytest.raises(InvalidOptionError, match=rf"^{name}: expected one of .*, got {value!r}$"):
        core_increment(square(), square(1, 1), **option)


def test_the_method_names_it_takes():
    with pytest.raises(InvalidOptionError) as err:
        core_increment(square(), square(1, 1), "nope")
    assert str(err.value) == ("method: expected one of ('perimeter', 'half-line', 'projection', "
                              "'geodesic', 'auto'), got 'nope'")


@pytest.mark.parametrize("which", ["source", "target"])
def test_a_bad_shape_is_named(which):
    bad = [[0, 0], [1, 1], [1, 0], [0, 1]]  # a bow tie
    shapes = {"source": square(), "target": square(1, 1)}
    shapes[which] = bad
    with pytest.raises(InvalidShapeError, match=rf"^{which}: the outline is not simple"):
        core_increment(shapes["source"], shapes["target"])


def test_core_and_part_methods_are_refused_for_shapes_with_holes():
    holed = Polygon(square(0, 0, 4), [square(1, 1, 2)[::-1]])
    want = ("core and part_methods apply to two simple polygons; shapes with holes or several "
            "pieces pair their rings themselves (core_increment_rings)")
    for option in ({"core": 0}, {"part_methods": {0: "perimeter"}}):
        with pytest.raises(InvalidOptionError, match=f"^{re.escape(want)}$"):
            core_increment(holed, square(1, 1, 4), **option)


def test_shapes_with_holes_get_the_schedule_asked_for():
    holed = Polygon(square(0, 0, 4), [square(1, 1, 2)[::-1]])
    with pytest.raises(InvalidOptionError, match="^schedule: shapes with holes or several "
                       "pieces always run vanishing first"):
        core_increment(holed, square(1, 1, 4), "perimeter", schedule="simultaneous")
    asked = core_increment(holed, square(1, 1, 4), "perimeter", schedule="sequential")
    assert asked.meta["options"]["schedule"] == "sequential"


def test_the_core_asked_for_is_the_core():
    # the intersection has two pieces: the default core is the larger one
    a = np.array([[0, 0], [10, 0], [10, 1], [0, 1]], float)
    b = np.array([[1, -1], [2, -1], [2, 3], [8, 3], [8, -1], [9.5, -1], [9.5, 4], [1, 4]], float)
    largest = core_increment(a, b).meta["decomposition"]
    other = core_increment(a, b, core=(1.5, 0.5)).meta["decomposition"]
    assert Polygon(largest.core).area > Polygon(other.core).area
    assert Polygon(other.core).contains(Polygon([[1.2, 0.2], [1.8, 0.2], [1.8, 0.8]]))


def test_meta_records_the_options_as_given():
    m = core_increment(square(), square(1, 1), "projection")
    assert m.meta["options"] == {"method": "projection", "core": None, "projection_steps": 1,
                                 "resample": None, "timing": "steps",
                                 "interpolation": "linear", "schedule": None}
    assert set(m.meta["part_methods"].values()) == {"projection"}
    assert m.meta["schedule"] == "simultaneous"
    assert "certified" not in m.meta or m.meta["certified"] is not None  # filled lazily


class _NeverCertified:
    """A stand-in certificate: every try is invalid from t = 0.25 + 0.1 k (the k-th try)."""

    def __init__(self):
        self.seen = 0

    def __call__(self, morph, frames=201):
        self.seen += 1
        return Validity(False, 0.25 + 0.1 * self.seen, None, "test")


def test_auto_records_its_certificate(monkeypatch):
    a, b = star(5, 0.3, 1.0), star(5, 0.3, 1.0, x=0.6, phase=0.3)
    m = core_increment(a, b, "auto")
    assert m.meta["certified"] is True and m.meta["first_invalid_t"] is None
    assert m.meta["validity"] == Validity(True, None, None, "")
    monkeypatch.setattr(certificate, "validity", lambda morph, frames=201: Validity(
        True, None, None, ""))
    m = core_increment(a, b, "auto", schedule="simultaneous")
    assert m.meta["schedule"] == "simultaneous"  # the first try, with the schedule asked for
    fake = _NeverCertified()
    monkeypatch.setattr(certificate, "validity", fake)
    m = core_increment(a, b, "auto")
    assert m.meta["certified"] is False
    assert m.meta["validity"].first_invalid_t == m.meta["first_invalid_t"]
    assert 0.25 < m.meta["first_invalid_t"] < 0.25 + 0.1 * fake.seen + 1e-12


def test_morph_goes_through_core_increment_with_its_defaults():
    m = growmorph.morph(square(), square(1, 1), method="projection")
    assert m.meta["options"]["projection_steps"] == 1
    assert m.meta["part_methods"] == {p: "projection" for p in m.meta["part_methods"]}
