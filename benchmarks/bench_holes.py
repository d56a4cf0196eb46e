"""Shapes with holes and several pieces (issue 10): the targets table, every method.

Prints:

1. quality and speed per pair set and method (the default first): pairs
   that crashed (an exception other than a refusal), were refused
   (``UnsupportedShapeError``), have inexact endpoints (area of the
   symmetric difference between the even-odd region of the rings at t = 0
   or t = 1 and the input > 1e-9 of the input's area), and have a frame of
   201 that is invalid: a ring crosses or touches itself, or the even-odd
   region of the rings is invalid for GEOS (rings crossing each other or
   sharing a stretch of outline; meeting in single points is valid, as for
   GEOS and in some inputs); a ring collapsed to a point or a segment is
   absent (:func:`growmorph.certificate.ring_frame_problems`); the share
   certified by ``growmorph.validity`` where it takes the morph; and the
   median ms per morphed pair of ``morph()`` + ``frames(21)`` (median of
   ``--runs`` runs per pair). The issue's targets for the default are
   printed beside it;
2. flubber 0.4.2 side by side on the one-piece pairs, their exteriors only
   (flubber morphs one ring): the same quality columns (one ring:
   ``growmorph.invalid_frames``) and speed, when ``node`` and ``npm`` are
   present;
3. Bootstrap Icons (npm ``bootstrap-icons``, installed into the peers'
   cache outside the repository): the share of its SVG files that
   ``growmorph.io.svg_in.read_geometry`` loads, and of random pairs of the
   loaded ones (fixed seed, superimposed at their centres) the share that
   the default method morphs without error, with the errors by kind.

Pair sets: the dev corpus of shapes with holes (GeoJSON geometries, read by
``shapely.geometry.shape``) and glyph pairs made here with matplotlib's
``TextPath`` from the fonts it ships: glyphs with holes or several pieces
(even-odd fill, as fonts are drawn), two different glyphs of one font per
pair, fonts in turn, pairs overlapping by >= 5 % of the smaller glyph. Every
pair is superimposed at its centres (each shape's centroid moved to the
origin).

Usage: ``python benchmarks/bench_holes.py [PAIRS.json] [--glyphs N] [--icons N] [--quick]``
"""

import argparse
import glob
import inspect
import json
import os
import subprocess
import sys
import tempfile
import time
import warnings
from collections import Counter
from pathlib import Path

import numpy as np
import shapely
from bench_crossing_free import linear_frames, score
from peers.flubber import CACHE, flubber_results
from shapely import affinity
from shapely.geometry import MultiPolygon, Polygon, shape

import growmorph
from growmorph.baselines.rings import collapsed
from growmorph.certificate import ring_frame_problems

HERE = Path(__file__).resolve().parent
DEFAULT_PAIRS = HERE.parent.parent / "shared" / "corpus" / "dev_pairs_holes.json"
DEFAULT = inspect.signature(growmorph.morph).parameters["method"].default
FONTS = "DejaVu Sans,DejaVu Serif,DejaVu Sans Mono,STIXGeneral"
#: Characters whose glyphs have holes or several pieces in most fonts (others are dropped).
HOLE_CHARS = "ABDOPQRabdegopq04689%&@#$ij!?;:=\"äöüÄÖÜéèàçÆŒß"
ICONS_PACKAGE = "bootstrap-icons@1.13.2"
FRAMES = 201
EXACT = 1e-9
QUICK_METHODS = [DEFAULT, "linear", "merging", "sederberg", "edge-angle"]
TARGET_MS = 60.0


# ---------------------------------------------------------------- pair sets

def centred(geom):
    c = geom.centroid
    return affinity.translate(geom, -c.x, -c.y)


def load_hole_pairs(path):
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    return [{"name": p["name"], "source": centred(shape(p["source"])),
             "target": centred(shape(p["target"]))} for p in data["pairs"]]


def glyph_geometry(char, font, size=100.0):
    """The glyph's even-odd region as a valid Polygon or MultiPolygon, or None."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath

    path = TextPath((0, 0), char, size=size, prop=FontProperties(family=font))
    region = Polygon()
    for ring in path.to_polygons(closed_only=True):
        if len(ring) >= 4:
            region = region.symmetric_difference(shapely.make_valid(Polygon(ring)))
    polys = [g for g in shapely.get_parts(shapely.make_valid(region))
             if g.geom_type == "Polygon" and g.area > 1e-9 * size * size]
    if not polys:
        return None
    geom = polys[0] if len(polys) == 1 else MultiPolygon(polys)
    return geom if geom.is_valid else None


def rings_of(geom):
    return [r for p in getattr(geom, "geoms", [geom]) for r in (p.exterior, *p.interiors)]


def hole_glyph_pairs(n, fonts, seed, seen=()):
    """``n`` pairs of glyphs with holes or several pieces, fonts in turn (see the notes)."""
    rng = np.random.default_rng(seed)
    per_font = []
    for font in fonts:
        glyphs = {}
        for c in HOLE_CHARS:
            g = glyph_geometry(c, font)
            if g is not None and len(rings_of(g)) > 1:
                glyphs[c] = centred(g)
        combos = [(a, b) for a in glyphs for b in glyphs if a != b]
        rng.shuffle(combos)
        per_font.append((font, glyphs, combos))
    out, k = [], 0
    while len(out) < n and any(k < len(c) for _, _, c in per_font):
        for font, glyphs, combos in per_font:
            if k >= len(combos) or len(out) >= n:
                continue
            a, b = combos[k]
            name = f"{font}:{a} -> {font}:{b}"
            ga, gb = glyphs[a], glyphs[b]
            if name in seen or ga.intersection(gb).area < 0.05 * min(ga.area, gb.area):
                continue
            out.append({"name": name, "source": ga, "target": gb})
        k += 1
    return out


# ---------------------------------------------------------------- scoring

def even_odd(frame, rings):
    """The even-odd region of a frame's rings (collapsed rings are absent)."""
    region = Polygon()
    for lo, hi in rings:
        r = frame[lo:hi]
        if not collapsed(r):
            region = region.symmetric_difference(shapely.make_valid(Polygon(r)))
    return region


def end_error(m, source, target):
    f = m.frames(np.array([0.0, 1.0]))
    return max(even_odd(f[0], m.rings).symmetric_difference(source).area / source.area,
               even_odd(f[1], m.rings).symmetric_difference(target).area / target.area)


def first_bad_time(m):
    """The first of FRAMES sampled times with an invalid frame (see the notes), or None."""
    ts = np.linspace(0.0, 1.0, FRAMES)
    bad = [t for t, why in zip(ts, ring_frame_problems(m, ts)) if why]
    return float(bad[0]) if bad else None


def certified(m):
    """``growmorph.validity(m).certified``, or None where it does not take the morph."""
    try:
        return bool(growmorph.validity(m).certified)
    except growmorph.UnsupportedShapeError:
        return None


def timed(p, method, runs):
    """(morph, median ms of morph() + frames(21)) over ``runs`` runs."""
    ts, m = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        m = growmorph.morph(p["source"], p["target"], method=method)
        m.frames(21)
        ts.append(time.perf_counter() - t0)
    return m, 1e3 * float(np.median(ts))


def run_method(pairs, method, runs):
    rows = []
    for p in pairs:
        try:
            m, ms = timed(p, method, runs)
        except growmorph.UnsupportedShapeError as err:
            rows.append({"status": "refused", "error": str(err)})
            continue
        except Exception as err:  # noqa: BLE001 - counted and listed
            rows.append({"status": "crash", "error": f"{type(err).__name__}: {err}",
                         "bug": not isinstance(err, growmorph.GrowmorphError)})
            continue
        err = end_error(m, p["source"], p["target"])
        rows.append({"status": "ok", "ms": ms, "end_error": err, "exact": err <= EXACT,
                     "bad_t": first_bad_time(m), "certified": certified(m),
                     "vertices": m.n_vertices, "rings": len(m.rings)})
    return rows


def summary(rows):
    ok = [r for r in rows if r["status"] == "ok"]
    cert = [r["certified"] for r in ok if r["certified"] is not None]
    return {"crash": sum(r["status"] == "crash" for r in rows),
            "refused": sum(r["status"] == "refused" for r in rows),
            "inexact": sum(not r["exact"] for r in ok),
            "invalid": sum(r["bad_t"] is not None for r in ok),
            "certified": f"{sum(cert)}/{len(cert)}" if cert else "-",
            "ms": float(np.median([r["ms"] for r in ok])) if ok else float("nan"),
            "M": int(np.median([r["vertices"] for r in ok])) if ok else 0}


def print_quality(label, pairs, results):
    print(f"\n{label} ({len(pairs)} pairs)")
    print(f"{'method':<22} {'crashes':>7} {'refused':>7} {'inexact':>7} {'cross/touch':>11} "
          f"{'certified':>9} {'ms/pair':>8} {'M median':>8}")
    for method, rows in results.items():
        s = summary(rows)
        name = f"{method} (default)" if method == DEFAULT else method
        print(f"{name:<22} {s['crash']:>7} {s['refused']:>7} {s['inexact']:>7} "
              f"{s['invalid']:>11} {s['certified']:>9} {s['ms']:>8.2f} {s['M']:>8}")
    print(f"{'target (default)':<22} {0:>7} {0:>7} {0:>7} {0:>11} {'':>9} "
          f"{'<=' + format(TARGET_MS, 'g'):>8}")


def print_failures(label, pairs, results, most):
    for method, rows in results.items():
        bad = [(p, r) for p, r in zip(pairs, rows)
               if r["status"] != "ok" or not r["exact"] or r["bad_t"] is not None]
        if not bad:
            continue
        kinds = Counter(r["status"] if r["status"] != "ok" else
                        ("inexact" if not r["exact"] else "cross/touch") for _, r in bad)
        print(f"   {label} | {method}: " + ", ".join(f"{v} {k}" for k, v in kinds.items()))
        for p, r in bad[:most]:
            if r["status"] != "ok":
                what = r["error"].splitlines()[0][:140]
            else:
                what = "; ".join(x for x in (
                    f"endpoint error {r['end_error']:.1e}" if not r["exact"] else "",
                    f"rings cross or touch at t = {r['bad_t']:.3f}"
                    if r["bad_t"] is not None else "") if x)
            print(f"      {p['name']}: {what}")


# ---------------------------------------------------------------- flubber

def exterior_pairs(pairs):
    """The one-piece pairs, exteriors only (holes dropped), as rings."""
    out = []
    for p in pairs:
        a, b = p["source"], p["target"]
        if a.geom_type == "Polygon" and b.geom_type == "Polygon":
            ra = np.asarray(a.exterior.coords)[:-1]
            rb = np.asarray(b.exterior.coords)[:-1]
            ca, cb = Polygon(ra).centroid, Polygon(rb).centroid
            out.append({"name": p["name"], "source": ra - [ca.x, ca.y],
                        "target": rb - [cb.x, cb.y]})
    return out


def flubber_side_by_side(pairs, runs, methods):
    sub = exterior_pairs(pairs)
    if not sub:
        print("(no one-piece pairs)")
        return
    with tempfile.TemporaryDirectory(prefix="bench-holes-") as tmp:
        path = Path(tmp) / "exteriors.json"
        path.write_text(json.dumps({"pairs": [
            {"name": p["name"], "source": p["source"].tolist(), "target": p["target"].tolist()}
            for p in sub]}))
        try:
            fl = flubber_results(path, max(runs, 3))
        except (OSError, subprocess.CalledProcessError) as err:
            print(f"(flubber failed: {err})")
            fl = None
    rows = {}
    for method in methods:
        out = []
        for p in sub:
            try:
                t0 = time.perf_counter()
                for _ in range(runs):
                    m = growmorph.morph(p["source"], p["target"], method=method)
                    m.frames(21)
                ms = 1e3 * (time.perf_counter() - t0) / runs
                out.append({**score(m.frames(FRAMES), p["source"], p["target"]), "ms": ms,
                            "error": None})
            except Exception as err:  # noqa: BLE001 - counted
                out.append({"error": f"{type(err).__name__}: {err}"})
        rows[method] = out
    if fl:
        rows["flubber 0.4.2"] = [
            {**score(linear_frames(np.asarray(r["frames"])[0], np.asarray(r["frames"])[-1]),
                     p["source"], p["target"]), "ms": r["array"], "error": None}
            for p, r in zip(sub, fl)]
    print(f"{'method':<22} {'errors':>7} {'inexact':>7} {'crossing':>8} {'invalid':>7} "
          f"{'ms/pair':>8}")
    for name, out in rows.items():
        ok = [r for r in out if r["error"] is None]
        ms = float(np.median([r["ms"] for r in ok])) if ok else float("nan")
        label = f"{name} (default)" if name == DEFAULT else name
        print(f"{label:<22} {len(out) - len(ok):>7} {sum(not r['exact'] for r in ok):>7} "
              f"{sum(r['crossing'] for r in ok):>8} {sum(r['invalid'] for r in ok):>7} "
              f"{ms:>8.2f}")
    print(f"   {len(sub)} one-piece pairs, exteriors only; flubber: interpolate() + 21 frames "
          "(array output), its 201 frames as straight paths between its ends (as "
          "bench_crossing_free checks them)" if fl else "   (flubber not run)")


# ---------------------------------------------------------------- bootstrap icons

def icon_files():
    """The SVG files of bootstrap-icons, installed with npm into the peers' cache."""
    folder = CACHE / "node_modules" / "bootstrap-icons" / "icons"
    if not folder.is_dir():
        CACHE.mkdir(parents=True, exist_ok=True)
        subprocess.run(["npm", "install", "--silent", "--prefix", str(CACHE), ICONS_PACKAGE],
                       check=True, capture_output=True)
    return sorted(glob.glob(str(folder / "*.svg")))


def icons_table(n_pairs, seed, methods):
    from growmorph.io.svg_in import read_geometry

    try:
        files = icon_files()
    except (OSError, subprocess.CalledProcessError) as err:
        print(f"(bootstrap-icons not installed: {err})")
        return
    loaded, errors, t0 = {}, Counter(), time.perf_counter()
    for f in files:
        try:
            loaded[Path(f).stem] = centred(read_geometry(f))
        except Exception as err:  # noqa: BLE001 - counted by kind
            errors[f"{type(err).__name__}: {str(err).split(': ')[-1][:80]}"] += 1
    load_s = time.perf_counter() - t0
    print(f"{'':<22} {'files':>7} {'loaded':>7} {'share':>7}  (targets: >= 98 % load, >= 95 % "
          "of pairs morph)")
    print(f"{'svg_in.read_geometry':<22} {len(files):>7} {len(loaded):>7} "
          f"{100 * len(loaded) / max(len(files), 1):>6.1f}%  ({1e3 * load_s / len(files):.1f} "
          "ms per file)")
    for what, count in errors.most_common(5):
        print(f"   {count} x {what}")
    names = sorted(loaded)
    rng = np.random.default_rng(seed)
    pairs = []
    while len(pairs) < n_pairs and len(names) > 1:
        a, b = rng.choice(len(names), 2, replace=False)
        pairs.append((names[a], names[b]))
    print(f"\n{len(pairs)} random pairs of loaded icons (seed {seed}), superimposed at their "
          "centres:")
    print(f"{'method':<22} {'morphed':>7} {'share':>7} {'ms/pair':>8}  errors by kind")
    for method in methods:
        kinds, ts = Counter(), []
        for a, b in pairs:
            t0 = time.perf_counter()
            try:
                growmorph.morph(loaded[a], loaded[b], method=method).frames(21)
                ts.append(time.perf_counter() - t0)
            except Exception as err:  # noqa: BLE001 - counted by kind
                kinds[f"{type(err).__name__}: {str(err)[:70]}"] += 1
        done = len(pairs) - sum(kinds.values())
        label = f"{method} (default)" if method == DEFAULT else method
        ms = 1e3 * float(np.median(ts)) if ts else float("nan")
        print(f"{label:<22} {done:>7} {100 * done / max(len(pairs), 1):>6.1f}% {ms:>8.2f}  "
              + "; ".join(f"{v} x {k}" for k, v in kinds.most_common(2)))


# ---------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="?", default=str(DEFAULT_PAIRS))
    ap.add_argument("--glyphs", type=int, default=300, help="glyph pairs with holes to make")
    ap.add_argument("--fonts", default=FONTS, help="comma-separated matplotlib fonts")
    ap.add_argument("--seed", type=int, default=1, help="seed of the glyph and icon pairs")
    ap.add_argument("--icons", type=int, default=200, help="random icon pairs to morph")
    ap.add_argument("--runs", type=int, default=3, help="timed runs per pair (median)")
    ap.add_argument("--failures", type=int, default=5, help="failing pairs listed per method")
    ap.add_argument("--quick", action="store_true",
                    help=f"methods {', '.join(QUICK_METHODS)}, 100 glyph pairs, one run per "
                         "pair, icons by the default only")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore", RuntimeWarning)
    t_start = time.perf_counter()
    print("load average at start: " + " ".join(f"{x:.2f}" for x in os.getloadavg()))
    methods = QUICK_METHODS if args.quick else [DEFAULT] + [m for m in growmorph.METHODS
                                                             if m != DEFAULT]
    runs = 1 if args.quick else args.runs
    n_glyphs = min(args.glyphs, 100) if args.quick else args.glyphs

    dev = load_hole_pairs(args.pairs)
    fonts = [f.strip() for f in args.fonts.split(",") if f.strip()]
    glyphs = hole_glyph_pairs(n_glyphs, fonts, args.seed, {p["name"] for p in dev})
    sets = [("dev corpus with holes", dev), (f"glyphs with holes, seed {args.seed}", glyphs)]
    for label, pairs in sets:
        n_rings = [len(rings_of(p["source"])) + len(rings_of(p["target"])) for p in pairs]
        sizes = [sum(len(r.coords) - 1 for g in (p["source"], p["target"]) for r in rings_of(g))
                 for p in pairs]
        print(f"{label}: {len(pairs)} pairs; rings per pair (source + target) median "
              f"{int(np.median(n_rings))}, max {max(n_rings)}; vertices median "
              f"{int(np.median(sizes))}, max {max(sizes)}")
    print(f"glyph fonts: {', '.join(fonts)}; default method {DEFAULT!r}; {FRAMES} frames "
          f"checked per morph; ms: morph() + frames(21), median of {runs} run(s) per pair, "
          "median over the morphed pairs")

    print("\n1. quality and speed: crashes, refusals (UnsupportedShapeError), inexact endpoints "
          f"(even-odd region off by > {EXACT:g} of the area), pairs whose rings cross or touch "
          f"in one of {FRAMES} frames, certified by growmorph.validity (where it takes the "
          "morph)")
    results = {}
    for label, pairs in sets:
        results[label] = {}
        for method in methods:
            t0 = time.perf_counter()
            results[label][method] = run_method(pairs, method, runs)
            print(f"  ({label}: {method} in {time.perf_counter() - t0:.0f} s)", file=sys.stderr,
                  flush=True)
        print_quality(label, pairs, results[label])
    print("\n   failing pairs (first few per method):")
    for label, pairs in sets:
        print_failures(label, pairs, results[label], args.failures)
    bugs = [(label, m, p["name"], r["error"]) for label, pairs in sets
            for m, rows in results[label].items() for p, r in zip(pairs, rows) if r.get("bug")]
    if bugs:
        print("\n   exceptions that are not GrowmorphError (bugs):")
        for label, m, name, err in bugs:
            print(f"   {label} | {name} | {m} | {err.splitlines()[0][:160]}")

    print("\n2. flubber side by side: one-piece pairs of both sets, exteriors only")
    flubber_side_by_side([p for _, ps in sets for p in ps], runs, [DEFAULT, "linear"])

    print("\n3. Bootstrap Icons " + ICONS_PACKAGE.split("@")[1])
    icons_table(args.icons, args.seed, [DEFAULT] if args.quick else [DEFAULT, "linear"])
    print(f"\n(total {time.perf_counter() - t_start:.0f} s; load average at the end: "
          + " ".join(f"{x:.2f}" for x in os.getloadavg()) + ")")


if __name__ == "__main__":
    sys.exit(main())
