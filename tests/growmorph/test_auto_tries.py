"""``method="auto"``: the tries in their documented order, and the per-part choice against a
brute-force reading of its rule (growmorph.core_increment.auto's module notes)."""

import numpy as np
import pytest

import growmorph
import growmorph.certificate as certificate
from growmorph.certificate import Validity
from growmorph.core_increment.auto import AUTO_CANDIDATES, AUTO_FRAMES, _per_part, _score
from growmorph.core_increment.decomposition import decompose_rings
from growmorph.core_increment.geodesic import geodesic
from growmorph.core_increment.growing import grow
from growmorph.core_increment.merger import merge
from growmorph.geometry import as_ring, crossing_frames

from ..conftest import square, star


def decomposed(a, b):
    return decompose_rings(as_ring(a), as_ring(b))


def options_of(dec):
    """Every candidate growth of every part, built from the growing methods themselves."""
    return {p.id: {name: geodesic(p.c1, p.c0, closed=p.contact == "cut") if name == "geodesic"
                   else grow(name, p.c1, p.c0, p.contact == "cut")
                   for name in AUTO_CANDIDATES} for p in dec.parts}


def brute_score(dec, growth, schedule):
    """(inner frames of 21 with a proper crossing, total travel), computed from scratch."""
    paths = merge(dec, growth, "steps", schedule)
    counts = [growmorph.geometry.proper_crossings(f) for f in paths.evaluate(np.linspace(0, 1, 21))]
    return sum(1 for c in counts[1:-1] if c > 0), float(paths.travel().sum())


def brute_choice(dec, options, schedule):
    """The per-part rule of the notes, read literally: each part alone, then one greedy pass."""
    chosen = {}
    for p in dec.parts:
        scores = [brute_score(dec, {p.id: options[p.id][n]}, schedule) for n in AUTO_CANDIDATES]
        chosen[p.id] = AUTO_CANDIDATES[scores.index(min(scores))]
    first = dict(chosen)
    growth = {pid: options[pid][n] for pid, n in chosen.items()}
    score = brute_score(dec, growth, schedule)
    if len(dec.parts) >= 2:
        for p in sorted(dec.parts, key=lambda q: -q.area):
            if score[0] == 0:
                break
            for n in AUTO_CANDIDATES:
                if n == chosen[p.id]:
                    continue
                s = brute_score(dec, {**growth, p.id: options[p.id][n]}, schedule)
                if s < score:
                    score, growth[p.id], chosen[p.id] = s, options[p.id][n], n
    return first, chosen, score


def test_score_counts_inner_crossing_frames_and_travel():
    # three stars shifted: perimeter growth crosses, in frames with one crossing and with three
    dec = decomposed(star(3, 0.3, 1.0), star(3, 0.3, 1.0, x=0.6))
    growth = {p.id: grow("perimeter", p.c1, p.c0, p.contact == "cut") for p in dec.parts}
    paths = merge(dec, growth, "steps", "simultaneous")
    per_frame = crossing_frames(paths.evaluate(np.linspace(0, 1, AUTO_FRAMES)))
    assert (per_frame == 1).any() and (per_frame > 1).any()  # the case is a real test
    got = _score(dec, growth, "steps", "simultaneous", "linear")
    want = brute_score(dec, growth, "simultaneous")
    assert got[0] == want[0] > 0
    assert got[1] == pytest.approx(want[1], rel=1e-12)
    assert _score(dec, growth, "steps", "sequential", "linear") != got  # the schedule counts


def test_score_of_a_crossing_free_growth_is_zero_crossings():
    dec = decomposed(square(0, 0, 2), square(1, 1, 2))
    growth = {p.id: geodesic(p.c1, p.c0) for p in dec.parts}
    crossings, travel = _score(dec, growth, "steps", "sequential", "linear")
    assert crossings == 0 and travel > 0


def test_each_part_alone_takes_the_first_least_crossing_least_travel_method():
    # a rectangle grown on a straight chain: several methods travel alike, the first wins
    dec = decomposed(square(0, 0, 2), [[0, 0], [2, 0], [2, 5], [0, 5]])
    options = options_of(dec)
    growth, chosen = {}, {}
    _per_part(dec, [p.id for p in dec.parts], growth, chosen, options, "steps", "sequential",
              "linear")
    first, want, _ = brute_choice(dec, options, "sequential")
    assert chosen == want == first
    assert chosen[0] != "geodesic"  # an earlier candidate ties with it: the order decides
    assert growth == {pid: options[pid][name] for pid, name in chosen.items()}


@pytest.mark.parametrize("name", ["DejaVu Sans:v -> DejaVu Sans:C",
                                  "DejaVu Sans:F -> DejaVu Sans:Y",
                                  "DejaVu Sans:s -> DejaVu Sans:v"])  # two parts
def test_the_greedy_pass_over_the_whole_morph_follows_its_rule(glyph_pair_list, name):
    pair = next(p for p in glyph_pair_list if p["name"] == name)
    dec = decomposed(pair["source"], pair["target"])
    options = options_of(dec)
    first, want, score = brute_choice(dec, options, "simultaneous")
    assert first != want  # parts alone were not enough: the pass changed something
    growth, chosen = {}, {}
    _per_part(dec, [p.id for p in dec.parts], growth, chosen, options, "steps",
              "simultaneous", "linear")
    assert chosen == want
    assert _score(dec, growth, "steps", "simultaneous", "linear") == pytest.approx(score)


def test_the_greedy_pass_only_runs_for_the_parts_left_to_auto(glyph_pair_list):
    pair = next(p for p in glyph_pair_list if p["name"] == "DejaVu Sans:v -> DejaVu Sans:C")
    dec = decomposed(pair["source"], pair["target"])
    options = options_of(dec)
    growth, chosen = {}, {}
    _per_part(dec, [], growth, chosen, options, "steps", "simultaneous", "linear")
    assert growth == {} and chosen == {}


class Certifier:
    """A stand-in certificate: certifies the try numbered ``winner`` (none: -1) and records
    every morph it is shown; an uncertified try is invalid from ``late[k]`` on."""

    def __init__(self, winner, late=None):
        self.winner, self.late, self.seen = winner, late, []

    def __call__(self, morph, frames=201):
        k = len(self.seen)
        self.seen.append(morph)
        if k == self.winner:
            return Validity(True, None, None, "")
        t = 0.5 if self.late is None else self.late[k]
        return Validity(False, t, None, "test")


TWO_PARTS = (star(5, 0.3, 1.0), star(5, 0.3, 1.0, x=0.6, phase=0.3))
#: (schedule asked for, the schedule of every try in order, geodesic everywhere?)
TRIES = {
    None: [("sequential", True), ("sequential", True), ("sequential", False)],
    "sequential": [("sequential", True), ("sequential", True), ("sequential", False)],
    "simultaneous": [("simultaneous", True), ("sequential", True), ("sequential", True),
                     ("sequential", False), ("simultaneous", False)],
}


@pytest.mark.parametrize("schedule", list(TRIES))
def test_the_tries_come_in_order_and_the_first_certified_wins(monkeypatch, schedule):
    tries = TRIES[schedule]
    dec = decomposed(*TWO_PARTS)
    for winner, (sched, all_geodesic) in enumerate(tries):
        fake = Certifier(winner)
        monkeypatch.setattr(certificate, "validity", fake)
        m = growmorph.morph(*TWO_PARTS, method="auto", schedule=schedule)
        assert len(fake.seen) == winner + 1  # stops at the first certified try
        assert m.meta["certified"] and m.meta["schedule"] == sched
        methods = set(m.meta["part_methods"].values())
        assert (methods == {"geodesic"}) == all_geodesic
        assert methods <= set(AUTO_CANDIDATES)
        np.testing.assert_array_equal(m.paths.points, fake.seen[-1].paths.points)
    # the geodesic tries: density 1 first, then a C1 twice as dense
    fake = Certifier(-1)
    monkeypatch.setattr(certificate, "validity", fake)
    growmorph.morph(*TWO_PARTS, method="auto", schedule=schedule)
    dense = 3 if schedule == "simultaneous" else 2
    for k, density in ((dense - 2, 1.0), (dense - 1, 2.0)):
        growth = {p.id: geodesic(p.c1, p.c0, closed=p.contact == "cut", density=density)
                  for p in dec.parts}
        want = merge(dec, growth, "steps", "sequential")
        np.testing.assert_array_equal(fake.seen[k].paths.points, want.points)


def test_the_per_part_try_grows_every_part_with_its_chosen_method(monkeypatch):
    # containment: the part's contact is a cut, which the growing methods must be told
    inner, outer = square(1, 1, 1), star(6, 1.2, 2.0, x=1.5, y=1.5)
    dec = decomposed(inner, outer)
    assert dec.parts[0].contact == "cut"
    fake = Certifier(2)
    monkeypatch.setattr(certificate, "validity", fake)
    m = growmorph.morph(inner, outer, method="auto")
    options = options_of(dec)
    chosen = m.meta["part_methods"]
    want = merge(dec, {pid: options[pid][n] for pid, n in chosen.items()}, "steps", "sequential")
    np.testing.assert_array_equal(m.paths.points, want.points)
    _, brute, _ = brute_choice(dec, options, "sequential")
    assert chosen == brute


def test_when_no_try_is_certified_the_one_valid_longest_wins_the_first_on_ties(monkeypatch):
    late = [0.1, 0.5, 0.3, 0.5, 0.2]
    fake = Certifier(-1, late)
    monkeypatch.setattr(certificate, "validity", fake)
    m = growmorph.morph(*TWO_PARTS, method="auto", schedule="simultaneous")
    assert len(fake.seen) == 5
    assert not m.meta["certified"] and m.meta["first_invalid_t"] == 0.5
    assert m.meta["schedule"] == "sequential"
    np.testing.assert_array_equal(m.paths.points, fake.seen[1].paths.points)


def test_every_try_is_certified_with_the_interpolation_asked_for(monkeypatch):
    fake = Certifier(-1)
    monkeypatch.setattr(certificate, "validity", fake)
    m = growmorph.morph(*TWO_PARTS, method="auto", interpolation="cubic")
    assert m.interpolation == "cubic" and len(fake.seen) == 3
    assert all(s.interpolation == "cubic" and s.method == "auto" for s in fake.seen)


def test_the_per_part_score_uses_the_interpolation(glyph_pair_list):
    pair = next(p for p in glyph_pair_list if p["name"] == "DejaVu Sans:v -> DejaVu Sans:C")
    dec = decomposed(pair["source"], pair["target"])
    growth = {p.id: grow("perimeter", p.c1, p.c0, p.contact == "cut") for p in dec.parts}
    paths = merge(dec, growth, "steps", "simultaneous")
    frames = paths.evaluate(np.linspace(0, 1, AUTO_FRAMES), "cubic")
    want = int((crossing_frames(frames) > 0).sum())
    assert _score(dec, growth, "steps", "simultaneous", "cubic")[0] == want
