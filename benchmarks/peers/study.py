"""Peers side by side: flubber's frames scored with our metrics, next to our methods.

flubber (npm) is run with node on the same pairs; its frames are linear
interpolations of matched points, so its morph is a vertex-path morph from
its first to its last frame, and every metric of ``growmorph.study`` applies.
GSAP's MorphSVGPlugin runs headless in jsdom (``peers/gsap.py``). Both are
skipped with a message where node is missing.

Usage: ``python benchmarks/peers/study.py [PAIRS.json] [--methods a,b] [--out DIR]``
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from growmorph import PathMorph, VertexPaths  # noqa: E402
from growmorph.study import metrics as M  # noqa: E402
from growmorph.study.compare import Table, compare  # noqa: E402
from growmorph.study.datasets import load_pairs  # noqa: E402
from peers.flubber import flubber_results  # noqa: E402
from peers.gsap import gsap_results  # noqa: E402

DEFAULT_PAIRS = Path(__file__).resolve().parents[3] / "shared" / "corpus" / "dev_pairs.json"


def _score(name, pair, start, end, seconds, frames):
    """A study row for a peer's straight vertex-path morph from ``start`` to ``end``."""
    vp = VertexPaths(np.tile([0.0, 1.0], (len(start), 1)), np.stack([start, end], axis=1))
    m = PathMorph(np.asarray(pair["source"]), np.asarray(pair["target"]), vp, name)
    row = {"pair": pair["name"], "method": name, "status": "ok", "vertices": len(start),
           "seconds": seconds}
    row["crossing_frames"], row["crossing_share"] = M.crossing_share(m, frames)
    row["first_crossing_t"] = M.first_crossing_time(m)
    a = M.area_curve(m)
    row["min_area_ratio"], row["area_monotonic"] = a["min_area_ratio"], a["monotonic"]
    row["travel"] = M.travel(m)
    row["turning_distortion"] = M.turning_distortion(m)
    return row


def peer_rows(pairs_file, pairs, frames=21):
    """Rows for flubber (its frames are linear between its first and last) and GSAP."""
    rows = []
    for p, r in zip(pairs, flubber_results(pairs_file, runs=3) or []):
        f = np.asarray(r["frames"], dtype=np.float64)
        rows.append(_score("flubber", p, f[0], f[-1], r["array"] / 1e3, frames))
    for p, r in zip(pairs, gsap_results(pairs_file, runs=3) or []):
        rows.append(_score("gsap-morphsvg", p, r["start"], r["end"], r["ms"] / 1e3, frames))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="?", default=str(DEFAULT_PAIRS))
    ap.add_argument("--methods", default="perimeter,projection,auto,linear,edge-angle")
    ap.add_argument("--out", default=None, help="write results.csv and summary.md here")
    args = ap.parse_args(argv)
    pairs = load_pairs(args.pairs)
    groups = ["crossings", "first_crossing", "area", "travel", "turning"]
    ours = compare(pairs, args.methods.split(","), metrics=groups, progress=False)
    table = Table(ours.rows + peer_rows(args.pairs, pairs), ours.columns)
    summary = table.summary()
    print(summary.to_markdown(["method", "ok", "pairs_with_crossings", "median_first_crossing_t",
                               "median_min_area_ratio", "median_travel", "median_ms"]))
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        table.to_csv(out / "results.csv")
        (out / "summary.md").write_text(summary.to_markdown(), encoding="utf-8")


if __name__ == "__main__":
    main()
