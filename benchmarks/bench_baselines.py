"""Speed of the classical baselines on the dev corpus, next to flubber.

Targets (issue: classical baselines): ``linear`` and ``merging`` within 2x
flubber's time per pair; ``sederberg`` and ``edge-angle`` under 20 ms median
per pair. Time per pair is ``morph()`` + ``frames(21)``, the median of
several runs, then the median over pairs. Also prints the share of pairs
with a proper crossing in an inner frame.

Usage: ``python benchmarks/bench_baselines.py [PAIRS.json] [--runs N]``
"""

import argparse
import json
import time
from pathlib import Path

import numpy as np
from peers.flubber import flubber_results

import growmorph
from growmorph import crossing_frames

DEFAULT_PAIRS = Path(__file__).resolve().parents[2] / "shared" / "corpus" / "dev_pairs.json"
METHODS = ["linear", "merging", "sederberg", "edge-angle"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="?", default=str(DEFAULT_PAIRS))
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args(argv)
    pairs = json.loads(Path(args.pairs).read_text())["pairs"]
    sizes = [len(p["source"]) + len(p["target"]) for p in pairs]
    print(f"{len(pairs)} pairs, vertices per pair median {int(np.median(sizes))}, "
          f"max {max(sizes)}; {args.runs} runs each\n")
    fl = flubber_results(args.pairs, args.runs)
    ref = float(np.median([r["string"] for r in fl])) if fl else None
    print(f"{'method':>12} {'median ms':>10} {'p90 ms':>8} {'max ms':>8} {'vs flubber':>11} "
          f"{'crossings':>10}")
    for method in METHODS:
        times, hits = [], 0
        for p in pairs:
            ts = []
            for _ in range(args.runs):
                t0 = time.perf_counter()
                f = growmorph.morph(p["source"], p["target"], method=method).frames(21)
                ts.append(time.perf_counter() - t0)
            times.append(1e3 * np.median(ts))
            hits += bool(crossing_frames(f).any())
        med = float(np.median(times))
        ratio = f"{med / ref:>10.2f}x" if ref else f"{'-':>11}"
        print(f"{method:>12} {med:>10.3f} {np.percentile(times, 90):>8.2f} {max(times):>8.1f} "
              f"{ratio} {hits / len(pairs):>10.0%}")
    if fl:
        hits = sum(bool(crossing_frames(np.array(r["frames"])).any()) for r in fl)
        print(f"{'flubber':>12} {ref:>10.3f} {'':>8} {'':>8} {'1.00x':>11} "
              f"{hits / len(pairs):>10.0%}   (string output; array output: "
              f"{np.median([r['array'] for r in fl]):.3f} ms)")


if __name__ == "__main__":
    main()
