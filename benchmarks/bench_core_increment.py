"""Speed and quality of core-increment morphing on the dev corpus.

Prints three tables:

1. time per pair of ``morph()`` + ``frames(21)`` (median over pairs of the
   median of several runs), overall and by vertex count, next to flubber's
   ``interpolate`` + 21 frames on the same pairs when ``node`` is present
   (flubber is installed from npm into a cache folder outside the repo);
2. frame throughput of ``frames(1000)`` on a 1000-vertex morph;
3. the share of pairs with a proper crossing in any inner frame, per method
   and schedule (and flubber's, scored with our crossing test).

Usage: ``python benchmarks/bench_core_increment.py [PAIRS.json] [--runs N] [--quick]``
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from peers.flubber import flubber_results

import growmorph
from growmorph import crossing_frames

HERE = Path(__file__).resolve().parent
DEFAULT_PAIRS = HERE.parent.parent / "shared" / "corpus" / "dev_pairs.json"
#: The method of table 1, the thesis's first (the default, auto, is timed by
#: bench_crossing_free.py).
TIMED = "perimeter"
def time_pair(p, runs, **opts):
    ts = []
    for _ in range(runs):
        t0 = time.perf_counter()
        growmorph.morph(p["source"], p["target"], **opts).frames(21)
        ts.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(ts))


def crossing_share(pairs, **opts):
    hit, failed = 0, 0
    for p in pairs:
        try:
            f = growmorph.morph(p["source"], p["target"], **opts).frames(21)
        except growmorph.GrowmorphError:
            failed += 1
            continue
        hit += bool(crossing_frames(f).any())
    return hit, failed


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="?", default=str(DEFAULT_PAIRS))
    ap.add_argument("--runs", type=int, default=5, help="runs per pair in a round")
    ap.add_argument("--rounds", type=int, default=3, help="alternating rounds of ours and flubber")
    ap.add_argument("--quick", action="store_true", help="skip the slow 'auto' quality rows")
    args = ap.parse_args(argv)
    pairs = json.loads(Path(args.pairs).read_text())["pairs"]
    sizes = np.array([len(p["source"]) + len(p["target"]) for p in pairs])
    print(f"{len(pairs)} pairs from {args.pairs}; vertices per pair (source + target): "
          f"median {int(np.median(sizes))}, max {sizes.max()}; {args.runs} runs per pair in "
          f"each of {args.rounds} rounds\n")

    for p in pairs[:5]:  # warm up imports and caches
        growmorph.morph(p["source"], p["target"], method=TIMED).frames(21)
    # Alternate ours and flubber in rounds, so that drifts of the machine's
    # speed hit both alike; each figure is the median over the rounds.
    rounds_ours, rounds_fl = [], []
    for _ in range(args.rounds):
        rounds_ours.append([time_pair(p, args.runs, method=TIMED) for p in pairs])
        res = flubber_results(args.pairs, args.runs)
        if res:
            rounds_fl.append(res)
    ours = np.median(np.array(rounds_ours), axis=0)
    fl = None
    if rounds_fl:
        fl = [{"string": float(np.median([r[i]["string"] for r in rounds_fl])),
               "array": float(np.median([r[i]["array"] for r in rounds_fl])),
               "frames": rounds_fl[0][i]["frames"]} for i in range(len(pairs))]

    print(f"1. time per pair: morph() + frames(21), method={TIMED!r} (median ms)")
    print(f"{'vertices':>12} {'pairs':>6} {'growmorph':>10} {'flubber str':>12} "
          f"{'flubber arr':>12} {'ratio str':>10} {'ratio arr':>10}")
    bins = [(0, 50), (50, 100), (100, 200), (200, 10**9), (0, 10**9)]
    for lo, hi in bins:
        sel = (sizes >= lo) & (sizes < hi)
        if not sel.any():
            continue
        label = "all" if (lo, hi) == (0, 10**9) else f"{lo}-{hi if hi < 10**9 else ''}"
        row = f"{label:>12} {int(sel.sum()):>6} {np.median(ours[sel]):>10.3f}"
        if fl:
            fs = np.array([r["string"] for r in fl])[sel]
            fa = np.array([r["array"] for r in fl])[sel]
            row += (f" {np.median(fs):>12.3f} {np.median(fa):>12.3f}"
                    f" {np.median(ours[sel]) / np.median(fs):>10.2f}"
                    f" {np.median(ours[sel]) / np.median(fa):>10.2f}")
        print(row)

    print("\n2. frame throughput: frames(T) of the default morph of two blobs, M vertices "
          "(median and fastest of the runs, ms)")
    rng = np.random.default_rng(0)
    ang = np.sort(rng.uniform(0, 2 * np.pi, 600))
    blob = np.column_stack([np.cos(ang), np.sin(ang)]) * (1 + 0.3 * np.sin(5 * ang))[:, None]
    m = growmorph.morph(blob, blob * [1.4, 0.6] + [0.3, 0.0])
    print(f"{'M':>6} {'T':>6} {'ms':>8} {'fastest':>8} {'frames/s':>10}")
    for t in (21, 1000):
        ts = []
        for _ in range(max(args.runs, 11)):
            t0 = time.perf_counter()
            m.frames(t)
            ts.append(time.perf_counter() - t0)
        ms = 1e3 * np.median(ts)
        print(f"{m.n_vertices:>6} {t:>6} {ms:>8.2f} {1e3 * min(ts):>8.2f} "
              f"{t / ms * 1e3:>10.0f}")

    print("\n3. pairs with a proper crossing in any inner frame (21 frames)")
    print(f"{'method':>14} {'schedule':>13} {'pairs':>6} {'share':>7} {'errors':>7}")
    methods = ["perimeter", "half-line", "projection", ("projection", 2)]
    if not args.quick:
        methods.append("auto")
    for method in methods:
        steps = 1
        if isinstance(method, tuple):
            method, steps = method
        for schedule in ("simultaneous", "sequential"):
            hit, failed = crossing_share(pairs, method=method, schedule=schedule,
                                         projection_steps=steps)
            name = method if steps == 1 else f"{method}-{steps}"
            print(f"{name:>14} {schedule:>13} {hit:>6} {hit / len(pairs):>7.0%} {failed:>7}")
    if fl:
        hit = sum(bool(crossing_frames(np.array(r["frames"])).any()) for r in fl)
        print(f"{'flubber':>14} {'':>13} {hit:>6} {hit / len(pairs):>7.0%} {0:>7}")


if __name__ == "__main__":
    sys.exit(main())
