"""Crossing-free growth (issue 9): quality of every method and peer, speed, failing pairs.

Every pair is superimposed at its centres first (the centroid of each shape
moved to the origin), for every method and peer alike. Prints:

1. quality per pair set and method (every growmorph method, the default
   first, then flubber 0.4.2 and GSAP MorphSVG 3 when ``node`` and ``npm``
   are present): pairs with a proper crossing in an inner frame of 201,
   pairs with an inner frame that is not a valid polygon for GEOS (after
   dropping repeated consecutive vertices), pairs whose end frames are not
   the input shapes (area of the symmetric difference between the region of
   frame 0 or frame 200, ``shapely.make_valid``, and the shape > 1e-9 of the
   shape's area), pairs that raised, and for the default the share the
   certificate calls certified. Peers' morphs are straight vertex paths
   between their first and last polygon (checked against flubber's own
   frames), so their 201 frames are scored with the same functions;
2. speed on the dev corpus: median per pair of ``morph()`` + ``frames(21)``
   for the default, geodesic and perimeter next to flubber's
   ``interpolate`` + 21 frames, in alternating rounds of one run, with the
   ratio; and ``growmorph.validity(m)`` on default morphs of about 500
   vertices;
3. the failing pairs of the default and of geodesic (pair, method, first
   bad frame, what GEOS says), and any exception that is not a
   ``GrowmorphError`` for any method.

Pair sets: the dev corpus (a pairs file) and, in the full run, unseen glyph
pairs of matplotlib's fonts (``growmorph.study.datasets.glyph_pairs``,
names of the dev corpus left out), taken in turn from several fonts.

Usage: ``python benchmarks/bench_crossing_free.py [PAIRS.json] [--glyphs N] [--quick]``
"""

import argparse
import inspect
import json
import os
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import shapely
from peers.flubber import flubber_results
from peers.gsap import gsap_results
from shapely.geometry import Polygon
from shapely.validation import explain_validity

import growmorph
from growmorph import crossing_frames
from growmorph.study.datasets import glyph_pairs, load_pairs

HERE = Path(__file__).resolve().parent
DEFAULT_PAIRS = HERE.parent.parent / "shared" / "corpus" / "dev_pairs.json"
DEFAULT = inspect.signature(growmorph.morph).parameters["method"].default
FONTS = "DejaVu Sans,DejaVu Serif,DejaVu Sans Mono,STIXGeneral"
FRAMES = 201
EXACT = 1e-9  # endpoint error allowed, as a share of the shape's area
QUICK_METHODS = [DEFAULT, "geodesic", "perimeter", "linear"]
SPEED_METHODS = [DEFAULT, "geodesic", "perimeter"]


# ---------------------------------------------------------------- pair sets

def centred(ring):
    ring = np.asarray(ring, dtype=np.float64)
    return ring - np.asarray(Polygon(ring).centroid.coords[0])


def centre_pairs(pairs):
    return [{"name": p["name"], "source": centred(p["source"]), "target": centred(p["target"])}
            for p in pairs]


def unseen_glyph_pairs(n, fonts, seed, seen):
    """``n`` glyph pairs, taken in turn from ``fonts``, none named in ``seen``."""
    per_font = [[p for p in glyph_pairs(font=f, n=n + len(seen), seed=seed)
                 if p["name"] not in seen] for f in fonts]
    out = []
    for k in range(max(map(len, per_font), default=0)):
        out += [ps[k] for ps in per_font if k < len(ps)]
    return out[:n]


def write_pairs(pairs, folder, name):
    path = Path(folder) / name
    path.write_text(json.dumps({"pairs": [
        {"name": p["name"], "source": p["source"].tolist(), "target": p["target"].tolist()}
        for p in pairs]}))
    return path


# ---------------------------------------------------------------- scoring

def dedup(ring):
    """The ring without repeated consecutive vertices (as ``invalid_frames`` sees it)."""
    keep = np.any(ring != np.roll(ring, 1, axis=0), axis=1)
    return ring[keep] if keep.any() else ring[:1]


def geos_invalid(frames):
    """The quality standard itself, independent of the certificate's shortcuts: each
    frame with its repeated vertices dropped must be a valid polygon for GEOS."""
    rings = [dedup(f) for f in frames]
    polys = [Polygon(r) if len(r) >= 3 else None for r in rings]
    return np.array([p is None or not p.is_valid for p in polys])


def end_error(ring, shape):
    """Area of the symmetric difference of the frame's region and the shape, over its area."""
    region = shapely.make_valid(Polygon(dedup(ring))) if len(dedup(ring)) >= 3 else Polygon()
    return float(shapely.symmetric_difference(region, shape).area / shape.area)


def score(frames, source, target):
    """Quality of one ``(201, M, 2)`` stack: crossing, invalid, endpoint error, first bad frame."""
    inner_bad = geos_invalid(frames)[1:-1]
    crossing = bool(crossing_frames(frames).any())
    err = max(end_error(frames[0], Polygon(source)), end_error(frames[-1], Polygon(target)))
    row = {"crossing": crossing, "invalid": bool(inner_bad.any()), "end_error": err,
           "exact": err <= EXACT, "bad_frame": None, "reason": ""}
    if inner_bad.any():
        k = int(np.flatnonzero(inner_bad)[0]) + 1
        ring = dedup(frames[k])
        row["bad_frame"] = k
        row["reason"] = explain_validity(Polygon(ring)) if len(ring) >= 3 else "collapsed"
    return row


def linear_frames(start, end, n=FRAMES):
    start, end = np.asarray(start, np.float64), np.asarray(end, np.float64)
    if len(start) > 3 and np.array_equal(start[0], start[-1]) and np.array_equal(end[0], end[-1]):
        start, end = start[:-1], end[:-1]  # a closing vertex
    t = np.linspace(0.0, 1.0, n)[:, None, None]
    return start[None] + t * (end - start)[None]


def run_method(pairs, method):
    rows = []
    for p in pairs:
        t0 = time.perf_counter()
        try:
            m = growmorph.morph(p["source"], p["target"], method=method)
            f = m.frames(FRAMES)
        except Exception as err:  # noqa: BLE001 - counted, and reported when not a user error
            rows.append({"error": f"{type(err).__name__}: {err}",
                         "bug": not isinstance(err, growmorph.GrowmorphError)})
            continue
        row = score(f, p["source"], p["target"])
        row["error"], row["bug"] = None, False
        row["seconds"] = time.perf_counter() - t0
        row["vertices"] = f.shape[1]
        if method == DEFAULT:
            row["certified"] = bool(m.meta["certified"])
            row["first_invalid_t"] = m.meta["first_invalid_t"]
        rows.append(row)
    return rows


def run_peers(pairs, path):
    """Rows for flubber and GSAP on the pairs file ``path`` (None where node is missing)."""
    out, notes = {}, []
    try:
        fl = flubber_results(path, 1)
    except Exception as err:  # noqa: BLE001 - one failure loses the whole set
        fl, _ = None, notes.append(f"flubber failed: {type(err).__name__}: {err}")
    if fl:
        rows, dev = [], 0.0
        for p, r in zip(pairs, fl):
            f21 = np.asarray(r["frames"], np.float64)
            f = linear_frames(f21[0], f21[-1])
            lin = linear_frames(f21[0], f21[-1], 21)
            if lin.shape == f21.shape:
                dev = max(dev, float(np.abs(lin - f21).max() / np.abs(f21).max()))
            rows.append({**score(f, p["source"], p["target"]), "error": None, "bug": False,
                         "vertices": f.shape[1]})
        out["flubber"] = rows
        notes.append(f"flubber's 21 frames differ from straight paths by {dev:.1e} of its size")
    try:
        gs = gsap_results(path, 1)
    except Exception as err:  # noqa: BLE001
        gs, _ = None, notes.append(f"GSAP failed: {type(err).__name__}: {err}")
    if gs:
        out["gsap"] = [{**score(linear_frames(r["start"], r["end"]), p["source"], p["target"]),
                        "error": None, "bug": False, "vertices": len(r["start"])}
                       for p, r in zip(pairs, gs)]
    return out, notes


# ---------------------------------------------------------------- speed

def time_morph(p, method, runs):
    """(wall, cpu) ms of morph() + frames(21), medians of ``runs``."""
    ts, cs = [], []
    for _ in range(runs):
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            growmorph.morph(p["source"], p["target"], method=method).frames(21)
        except growmorph.GrowmorphError:
            return np.nan, np.nan
        ts.append(time.perf_counter() - t0)
        cs.append(time.process_time() - c0)
    return 1e3 * float(np.median(ts)), 1e3 * float(np.median(cs))


def speed(pairs, path, runs, rounds):
    for p in pairs[:5]:  # warm up imports and caches
        for method in SPEED_METHODS:
            time_morph(p, method, 1)
    ours = {m: [] for m in SPEED_METHODS}
    fl = []
    for _ in range(rounds):  # alternate, so that drifts of the machine hit both alike
        for method in SPEED_METHODS:
            ours[method].append([time_morph(p, method, runs) for p in pairs])
        res = flubber_results(path, runs)
        if res:
            fl.append([[r["array"], r["string"]] for r in res])
    ours = {m: np.nanmedian(np.array(v), axis=0) for m, v in ours.items()}  # (pairs, 2)
    fl = np.median(np.array(fl), axis=0) if fl else None
    return ours, fl


def certificate_speed(pairs, rows, runs, lo=400, hi=600, most=10):
    """``validity(m)`` in ms of default morphs of lo..hi vertices, nearest 500 first."""
    cand = [(abs(r["vertices"] - 500), k) for k, r in enumerate(rows)
            if r.get("error") is None and lo <= r["vertices"] <= hi]
    out = []
    for _, k in sorted(cand)[:most]:
        m = growmorph.morph(pairs[k]["source"], pairs[k]["target"], method=DEFAULT)
        growmorph.validity(m)
        ts = []
        for _ in range(runs):
            t0 = time.perf_counter()
            growmorph.validity(m)
            ts.append(time.perf_counter() - t0)
        out.append((pairs[k]["name"], m.n_vertices, m.paths.times.shape[1],
                    1e3 * float(np.median(ts))))
    return sorted(out, key=lambda r: r[1])


# ---------------------------------------------------------------- printing

def counts(rows, n):
    ok = [r for r in rows if r.get("error") is None]
    c = {"cross": sum(r["crossing"] for r in ok), "invalid": sum(r["invalid"] for r in ok),
         "inexact": sum(not r["exact"] for r in ok), "errors": n - len(ok)}
    cert = [r["certified"] for r in ok if "certified" in r]
    c["certified"] = f"{sum(cert)}/{len(cert)}" if cert else ""
    return c


def print_quality(sets, results):
    names = list(results[sets[0][0]])
    w = 12
    head = f"{'method':<16}"
    sub = f"{'':<16}"
    for label, pairs in sets:
        title = f"{label} ({len(pairs)} pairs)"
        head += f" | {title:<{5 * 8 + 4}}"
        sub += f" | {'cross':>7} {'invalid':>7} {'inexact':>7} {'errors':>7} {'certif.':>{w}}"
    print(head)
    print(sub)
    for name in names:
        label = f"{name} (default)" if name == DEFAULT else name
        line = f"{label:<16}"
        for setname, pairs in sets:
            rows = results[setname].get(name)
            if rows is None:
                line += f" | {'(not run)':>7}" + " " * (4 * 8 + w - 7)
                continue
            c = counts(rows, len(pairs))
            line += (f" | {c['cross']:>7} {c['invalid']:>7} {c['inexact']:>7} {c['errors']:>7}"
                     f" {c['certified']:>{w}}")
        print(line)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="?", default=str(DEFAULT_PAIRS))
    ap.add_argument("--glyphs", type=int, default=500, help="unseen glyph pairs (full run)")
    ap.add_argument("--fonts", default=FONTS, help="comma-separated matplotlib fonts for glyphs")
    ap.add_argument("--seed", type=int, default=1, help="seed of the glyph pairs")
    ap.add_argument("--runs", type=int, default=3, help="runs per pair in a speed round")
    ap.add_argument("--rounds", type=int, default=3, help="alternating speed rounds with flubber")
    ap.add_argument("--quick", action="store_true",
                    help=f"dev corpus only, methods {','.join(QUICK_METHODS)} and the peers, "
                         "one speed round")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore", RuntimeWarning)
    t_start = time.perf_counter()
    print("load average at start: " + " ".join(f"{x:.2f}" for x in os.getloadavg()))

    dev = centre_pairs(load_pairs(args.pairs))
    sets = [("dev corpus", dev)]
    if not args.quick and args.glyphs > 0:
        fonts = [f.strip() for f in args.fonts.split(",") if f.strip()]
        glyphs = centre_pairs(unseen_glyph_pairs(args.glyphs, fonts, args.seed,
                                                 {p["name"] for p in dev}))
        sets.append((f"unseen glyphs, seed {args.seed}", glyphs))
    methods = QUICK_METHODS if args.quick else [DEFAULT] + [m for m in growmorph.METHODS
                                                             if m != DEFAULT]
    rounds = 1 if args.quick else args.rounds

    for label, pairs in sets:
        sizes = np.array([len(p["source"]) + len(p["target"]) for p in pairs])
        print(f"{label}: {len(pairs)} pairs; vertices per pair (source + target): median "
              f"{int(np.median(sizes))}, max {sizes.max()}")
    if len(sets) > 1:
        print(f"glyph fonts: {args.fonts}")
    print(f"{FRAMES} frames per morph; pairs superimposed at their centroids; "
          f"default method {DEFAULT!r}\n")

    results, notes = {}, []
    with tempfile.TemporaryDirectory(prefix="bench-crossing-free-") as tmp:
        files = {}
        for k, (label, pairs) in enumerate(sets):
            files[label] = write_pairs(pairs, tmp, f"pairs{k}.json")
            results[label] = {}
            for method in methods:
                t0 = time.perf_counter()
                results[label][method] = run_method(pairs, method)
                print(f"  ({label}: {method} in {time.perf_counter() - t0:.0f} s)",
                      file=sys.stderr, flush=True)
            peers, pn = run_peers(pairs, files[label])
            results[label].update(peers)
            notes += [f"{label}: {n}" for n in pn]
        print(f"1. quality: pairs with a proper crossing in an inner frame (cross), with an "
              f"inner frame invalid for GEOS (invalid), endpoints off by > {EXACT:g} of the "
              f"area (inexact), errors; certified by growmorph.validity")
        print_quality(sets, results)
        for label, _ in sets:
            for name, rows in results[label].items():
                errs = [r["end_error"] for r in rows if r.get("error") is None and not r["exact"]]
                if errs:
                    print(f"   {label}: {name}: endpoint error (share of the area) median "
                          f"{np.median(errs):.1e}, max {max(errs):.1e} on the inexact pairs")
        for n in notes:
            print(f"   {n}")

        dev_file = files["dev corpus"]
        ours, fl = speed(dev, dev_file, args.runs, rounds)
    sizes = np.array([len(p["source"]) + len(p["target"]) for p in dev])
    print(f"\n2. speed on the dev corpus ({len(dev)} pairs, median {int(np.median(sizes))} "
          f"source + target vertices): morph() + frames(21), median over pairs of the median "
          f"of {args.runs} runs in each of {rounds} alternating rounds (ms)")
    print(f"{'method':<22} {'median':>8} {'p90':>8} {'max':>8} {'M median':>9}"
          f" {'/ flubber arr':>14} {'/ flubber str':>14} {'cpu median':>11}")
    verts = {m: np.median([r["vertices"] for r in results["dev corpus"][m]
                           if r.get("error") is None]) for m in SPEED_METHODS}
    fl_arr = fl_str = None
    if fl is not None:
        fl_arr, fl_str = float(np.median(fl[:, 0])), float(np.median(fl[:, 1]))
    for m in SPEED_METHODS:
        v, cpu = ours[m][:, 0], ours[m][:, 1]
        med = float(np.nanmedian(v))
        line = (f"{m + (' (default)' if m == DEFAULT else ''):<22} {med:>8.2f}"
                f" {np.nanpercentile(v, 90):>8.2f} {np.nanmax(v):>8.2f} {verts[m]:>9.0f}")
        if fl is not None:
            line += f" {med / fl_arr:>14.1f} {med / fl_str:>14.1f}"
        else:
            line += f" {'':>14} {'':>14}"
        print(line + f" {np.nanmedian(cpu):>11.2f}")
    if fl is not None:
        fm = np.median([r["vertices"] for r in results["dev corpus"]["flubber"]])
        for k, name in ((0, "flubber 0.4.2 (array)"), (1, "flubber 0.4.2 (string)")):
            print(f"{name:<22} {np.median(fl[:, k]):>8.2f} {np.percentile(fl[:, k], 90):>8.2f}"
                  f" {fl[:, k].max():>8.2f} {fm:>9.0f}")
    else:
        print("(flubber not run)")

    cert_pairs = [p for _, ps in sets for p in ps]
    cert_rows = [r for label, _ in sets for r in results[label][DEFAULT]]
    cert = certificate_speed(cert_pairs, cert_rows, max(args.runs, 5))
    print(f"\n   certificate growmorph.validity(m) of default morphs with 400-600 vertices "
          f"(M, knots per path), median of {max(args.runs, 5)} runs:")
    for name, m, k, ms in cert:
        print(f"   {name:<48} M={m:<4} knots<={k:<3} {ms:8.2f} ms")
    if cert:
        print(f"   median {np.median([c[3] for c in cert]):.2f} ms over {len(cert)} morphs "
              f"(M {min(c[1] for c in cert)}-{max(c[1] for c in cert)})")
    else:
        print("   (no default morph with 400-600 vertices)")

    print("\n3. failing pairs (default and geodesic): inner frame k of 0..200, first bad; "
          "endpoint errors; errors")
    any_fail = False
    for label, pairs in sets:
        for method in (DEFAULT, "geodesic"):
            for p, r in zip(pairs, results[label].get(method, [])):
                if r.get("error"):
                    print(f"   {label} | {p['name']} | {method} | error | {r['error']}")
                elif r["invalid"] or r["crossing"] or not r["exact"]:
                    what = []
                    if r["invalid"]:
                        t = r["bad_frame"] / (FRAMES - 1)
                        what.append(f"frame {r['bad_frame']} (t={t:.3f}): {r['reason']}"
                                    f"{' [crossing]' if r['crossing'] else ''}")
                    if not r["exact"]:
                        what.append(f"endpoint error {r['end_error']:.2e} of the area")
                    if "certified" in r:
                        what.append(f"certified={r['certified']}, first_invalid_t="
                                    f"{r['first_invalid_t']}")
                    print(f"   {label} | {p['name']} | {method} | " + "; ".join(what))
                else:
                    continue
                any_fail = True
    if not any_fail:
        print("   none")
    wrong = [(label, p["name"]) for label, pairs in sets
             for p, r in zip(pairs, results[label][DEFAULT])
             if r.get("error") is None and r["certified"] and (r["invalid"] or r["crossing"])]
    if wrong:
        print("   certified but invalid in the 201 frames: "
              + ", ".join(f"{a}: {b}" for a, b in wrong))
    bugs = [(label, method, p["name"], r["error"]) for label, pairs in sets
            for method, rows in results[label].items() for p, r in zip(pairs, rows) if r.get("bug")]
    if bugs:
        print("\n   exceptions that are not GrowmorphError (bugs):")
        for label, method, name, err in bugs:
            print(f"   {label} | {name} | {method} | {err}")
    print(f"\n(total {time.perf_counter() - t_start:.0f} s; load average at the end: "
          + " ".join(f"{x:.2f}" for x in os.getloadavg()) + ")")


if __name__ == "__main__":
    sys.exit(main())
