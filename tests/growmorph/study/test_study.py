import csv
import io
import json

import numpy as np
import pytest

import growmorph
from growmorph import PathMorph, UnsupportedShapeError, VertexPaths
from growmorph.cli import main
from growmorph.study import metrics as M
from growmorph.study.compare import compare
from growmorph.study.datasets import glyph, glyph_pairs, load_pairs, save_pairs

from ...conftest import circle, square, star


def straight(start, end, source=None, target=None):
    start, end = np.asarray(start, float), np.asarray(end, float)
    vp = VertexPaths(np.tile([0.0, 1.0], (len(start), 1)), np.stack([start, end], axis=1))
    return PathMorph(start if source is None else source, end if target is None else target,
                     vp, "test")


def test_figure_eight_crosses_and_a_shrinking_square_does_not():
    sq = square()
    # vertex 1 moves from (2, 0) to (-2, 1): the outline twists into a figure eight
    end = sq.copy()
    end[1] = [-2, 1]
    frames, share = M.crossing_share(straight(sq, end), 21)
    assert frames > 0 and share > 0
    shrink = straight(sq, sq * 0.3 + 0.7)
    assert M.crossing_share(shrink, 21) == (0, 0.0)
    assert M.first_crossing_time(shrink) is None


def test_first_crossing_time_in_closed_form():
    sq = square()
    end = sq.copy()
    end[1] = [-2, 1]  # x = 2 - 4t meets the left edge x = 0 at t = 1/2, at y = t
    assert M.first_crossing_time(straight(sq, end)) == pytest.approx(0.5, abs=1e-12)
    # the same with a path of two knots: nothing moves until 0.4, then twice as fast
    vp = VertexPaths.from_lists([[0, 1]] * 4, [[p, p] for p in sq])
    vp = VertexPaths.from_lists([[0.0, 1.0], [0.4, 0.9], [0.0, 1.0], [0.0, 1.0]],
                                [[sq[0], sq[0]], [sq[1], end[1]], [sq[2], sq[2]],
                                 [sq[3], sq[3]]])
    m = PathMorph(sq, sq, vp, "test")
    assert M.first_crossing_time(m) == pytest.approx(0.65, abs=1e-12)


def test_a_crossing_between_two_frames_is_still_found():
    # a vertex darts through the opposite edge and back between frames 0.50 and 0.55
    sq = square()
    out = [2, 0.0]
    through = [-1.0, 1.0]
    vp = VertexPaths.from_lists([[0, 1], [0.51, 0.52, 0.53], [0, 1], [0, 1]],
                                [[sq[0], sq[0]], [out, through, out], [sq[2], sq[2]],
                                 [sq[3], sq[3]]])
    m = PathMorph(sq, sq, vp, "test")
    assert M.crossing_share(m, 21)[0] == 0  # 21 frames miss it
    t = M.first_crossing_time(m)
    # x = 2 - 300 (t - 0.51) reaches 0 at t = 0.51 + 2 / 300
    assert t == pytest.approx(0.51 + 2 / 300, abs=1e-9)


def test_area_travel_turning_endpoint():
    m = straight(square(), square() * 0.5)
    a = M.area_curve(m, 11)
    assert a["monotonic"] and a["min_area_ratio"] == pytest.approx(1.0)
    np.testing.assert_allclose(a["areas"][[0, -1]], [4.0, 1.0])
    size = np.hypot(2, 2)
    assert M.travel(m) == pytest.approx((0 + 1 + np.sqrt(2) + 1) / size)
    assert M.turning_distortion(m) == pytest.approx(0.0)
    assert M.edge_length_distortion(m) == pytest.approx(0.0, abs=1e-12)  # uniform scaling
    stretch = straight(square(), square() * [2.0, 1.0])  # edges change length linearly
    assert M.edge_length_distortion(stretch) == pytest.approx(0.0, abs=1e-12)
    # a square turned a quarter by straight paths: its edges shrink to 1/sqrt(2) half-way
    turn = straight(square() - 1, np.roll(square() - 1, -1, axis=0))
    assert M.edge_length_distortion(turn, 3) == pytest.approx((1 - 0.5 ** 0.5) / 3)
    ea = growmorph.morph(square() - 1, np.roll(square() - 1, -1, axis=0) @ [[0, 1], [-1, 0]],
                         method="edge-angle")
    assert M.edge_length_distortion(ea) < 1e-9
    assert M.endpoint_error(growmorph.morph(star(5), circle(20))) < 1e-12


def test_growth_containment_of_a_sequential_morph():
    m = growmorph.morph(square(), square(1, 1), method="projection", schedule="sequential")
    c = M.growth_containment(m, 11)
    assert c["core_covered"] == pytest.approx(1.0)
    assert c["vanish_monotonic"] and c["grow_monotonic"]
    # Perimeter paths slide along the core's outline; the chord between the two
    # sliding fronts cuts the core's corner for a while (the thesis's "straight top").
    c = M.growth_containment(growmorph.morph(square(), square(1, 1), method="perimeter",
                                             schedule="sequential"), 11)
    assert c["core_covered"] < 0.95
    assert M.growth_containment(growmorph.morph(square(), square(1, 1), method="linear")) == {}


def test_compare_table_and_exports(tmp_path):
    pairs = [{"name": "ok", "source": square(), "target": square(1, 1)},
             {"name": "apart", "source": square(), "target": square(9, 9)},
             (star(5), circle(20))]
    t = compare(pairs, ["perimeter", ("projection", {"projection_steps": 2}), "linear"],
                progress=False)
    assert len(t) == 9
    status = {(r["pair"], r["method"]): r["status"] for r in t}
    assert status[("apart", "perimeter")] == "NoOverlapError"
    assert status[("apart", "linear")] == "ok"  # correspondence methods need no overlap
    assert "projection(projection_steps=2)" in t.column("method")
    rows = list(csv.DictReader(io.StringIO(t.to_csv(tmp_path / "r.csv"))))
    assert len(rows) == 9 and set(t.columns) == set(rows[0])
    assert json.loads(t.to_json())["rows"][0]["pair"] == "ok"
    md = t.summary().to_markdown()
    assert md.count("\n") == 2 + 3 and "pairs_with_crossings" in md
    parallel = compare(pairs[:1], ["perimeter"], metrics=["crossings"], workers=2,
                       progress=False)
    assert parallel.rows[0]["crossing_frames"] == t.rows[0]["crossing_frames"]


def test_datasets(tmp_path):
    s = glyph("S")
    assert s.shape[1] == 2 and len(s) > 20
    with pytest.raises(UnsupportedShapeError, match="2 contours"):
        glyph("o")
    pairs = glyph_pairs(n=5, seed=1)
    assert len(pairs) == 5 and all(" -> " in p["name"] for p in pairs)
    back = load_pairs(save_pairs(pairs, tmp_path / "p.json"))
    assert [p["name"] for p in back] == [p["name"] for p in pairs]


def test_compare_command(tmp_path, dev_pairs):
    pairs = tmp_path / "pairs.json"
    pairs.write_text(json.dumps({"pairs": dev_pairs[:3]}))
    out = tmp_path / "study"
    assert main(["compare", str(pairs), "--methods", "perimeter,linear", "--out", str(out),
                 "--metrics", "crossings,travel"]) == 0
    for name in ("results.csv", "summary.md", "crossings.png", "travel.png", "filmstrip.png"):
        assert (out / name).stat().st_size > 0
    with pytest.raises(SystemExit) as exit_:  # an unknown method is refused at parse time
        main(["compare", str(pairs), "--methods", "nope", "--out", str(out)])
    assert exit_.value.code == 2


def _random_star(rng, n):
    a = np.sort(rng.uniform(0, 2 * np.pi, n))
    return np.column_stack([np.cos(a), np.sin(a)]) * rng.uniform(0.4, 1.5, n)[:, None]


@pytest.mark.parametrize("seed", range(12))
def test_first_crossing_time_is_never_later_than_sampling_finds(seed):
    rng = np.random.default_rng(seed)
    method = ["perimeter", "projection", "linear", "half-line"][seed % 4]
    for _ in range(100):  # draw until the pair is valid and overlaps: never skip
        a = _random_star(rng, int(rng.integers(5, 14)))
        b = _random_star(rng, int(rng.integers(5, 14))) + rng.uniform(-0.3, 0.3, 2)
        try:
            m = growmorph.morph(a, b, method=method)
            break
        except growmorph.GrowmorphError:
            continue
    else:
        raise AssertionError("no valid random pair in 100 draws")
    ts = np.linspace(0, 1, 801)
    c = growmorph.crossing_frames(m.frames(ts), inner_only=False)
    c[0] = c[-1] = 0
    t = M.first_crossing_time(m)
    if c.any():
        assert t is not None and t <= ts[np.flatnonzero(c)[0]] + 1e-12
    if t is not None:  # just after the reported time the outline does cross
        assert len(growmorph.geometry.crossing_pairs(
            m.at(min(t + 1e-7, 1.0)), growmorph.tolerance.scale_of(m.frames(5).reshape(-1, 2))))\
            or growmorph.crossing_frames(m.frames(np.linspace(t, min(t + 1e-3, 1.0), 50)),
                                         inner_only=False).any()


def test_the_built_in_examples_are_a_study_too():
    from growmorph.study.datasets import example_pairs

    pairs = example_pairs()
    assert {p["name"] for p in pairs} == {"tentacles", "horns", "spiral"}
    table = compare(pairs, ["geodesic", "perimeter"], frames=11, metrics=["crossings"])
    assert len(table) == 6 and set(table.column("status")) == {"ok"}
    assert all(r["crossing_frames"] == 0 for r in table.rows if r["method"] == "geodesic")


def test_metrics_see_what_they_measure():
    sq = square()
    # endpoint error: a morph that ends elsewhere is off
    off = PathMorph(sq, sq, VertexPaths(np.tile([0.0, 1.0], (4, 1)),
                                        np.stack([sq, sq + [0.5, 0.0]], axis=1)), "linear")
    assert M.endpoint_error(off) > 0.1
    # crossing share counts inner frames only: a bow tie at t = 0 alone is not counted
    bow = np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float)
    times = np.tile([0.0, 0.01, 1.0], (4, 1))
    pts = np.stack([bow, sq, sq], axis=1)
    first_only = PathMorph(bow, sq, VertexPaths(times, pts), "linear")
    assert M.crossing_share(first_only, 11) == (0, 0.0)
    # an area curve that grows and shrinks again is not monotonic
    times = np.tile([0.0, 0.5, 1.0], (4, 1))
    bulge = PathMorph(sq, sq, VertexPaths(times, np.stack([sq, 2 * sq, sq], axis=1)), "linear")
    assert not M.area_curve(bulge, 11)["monotonic"]
