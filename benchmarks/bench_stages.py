"""Where the time of a morph goes (issue 17): ``morph()`` + ``frames(21)`` stage by stage.

For each method, every dev pair (superimposed at their centroids, as in
``bench_crossing_free.py``) is morphed ``--runs`` times; wall time is
summed per stage by wrapping the step functions where the pipeline calls
them, so a stage is everything below its function:

- ``input checks``: :func:`growmorph.geometry.as_ring` of both shapes;
- ``arrangement``: the noding and faces (:func:`growmorph.arrangement.arrange`,
  GEOS ``node`` + ``polygonize``);
- ``decomposition``: the rest of ``decompose_rings`` (core, parts, chains);
- ``growth``: the growing method of every part (``grow``, the batch of a
  morph's geodesic parts and the geodesic tries of ``auto``);
- ``certificate``: :func:`growmorph.validity` (``auto`` only);
- ``merge``: the parts' paths laid into one set of vertex paths;
- ``frames(21)``: evaluating 21 frames;
- ``rest``: what is left (option checks, the morph object, Python glue;
  also the crossing counts by which ``auto``'s last try picks a method per
  part, which the dev corpus never reaches: its first try is certified).

The figures are ms per pair, the mean over pairs and runs (a stage's total
share is what the mean shows; medians of parts do not add up), and the
share of the total. flubber's ``interpolate`` + 21 frames on the same pairs
(string and array output, node) is printed next to it when node is
present. The load average is printed: on a shared machine compare the
rows of one run, not runs.

Usage: ``python benchmarks/bench_stages.py [PAIRS.json] [--runs 5]
[--methods perimeter,geodesic,auto]``
"""

import argparse
import functools
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np
from bench_crossing_free import centre_pairs
from peers.flubber import flubber_results

import growmorph
import growmorph.certificate as certificate
import growmorph.core_increment as core_increment
import growmorph.core_increment.auto as auto
import growmorph.core_increment.decomposition as decomposition
import growmorph.core_increment.geodesic as geodesic
from growmorph.study.datasets import load_pairs

HERE = Path(__file__).resolve().parent
DEFAULT_PAIRS = HERE.parent.parent / "shared" / "corpus" / "dev_pairs.json"
STAGES = ["input checks", "arrangement", "decomposition", "growth", "certificate", "merge",
          "frames(21)", "rest"]

#: (module, function name, stage): the functions wrapped, where the pipeline looks them up.
WRAPPED = [
    (core_increment, "as_ring", "input checks"),
    (decomposition, "arrange", "arrangement"),
    (core_increment, "decompose_rings", "decomposition"),
    (core_increment, "grow", "growth"),
    (auto, "grow", "growth"),
    (geodesic, "geodesic", "growth"),  # auto's tries import it when they run
    (geodesic, "geodesic_parts", "growth"),  # a morph's geodesic parts, in one batch
    (certificate, "validity", "certificate"),
    (core_increment, "merge", "merge"),
    (auto, "merge", "merge"),
]


class StageClock:
    """Exclusive wall time per stage: a wrapped call inside another (``arrange``
    inside ``decompose_rings``) counts for its own stage only."""

    def __init__(self):
        self.total = dict.fromkeys(STAGES, 0.0)
        self._children = []  # per open call: time spent in wrapped calls below it

    def wrap(self, fn, stage):
        @functools.wraps(fn)
        def timed(*args, **kwargs):
            self._children.append(0.0)
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                dt = time.perf_counter() - t0
                self.total[stage] += dt - self._children.pop()
                if self._children:
                    self._children[-1] += dt
        return timed


def profile(pairs, method, runs):
    clock = StageClock()
    saved = [(mod, name, getattr(mod, name)) for mod, name, _ in WRAPPED]
    for mod, name, stage in WRAPPED:
        setattr(mod, name, clock.wrap(getattr(mod, name), stage))
    try:
        whole = 0.0
        for _ in range(runs):
            for p in pairs:
                t0 = time.perf_counter()
                m = growmorph.morph(p["source"], p["target"], method=method)
                t1 = time.perf_counter()
                m.frames(21)
                t2 = time.perf_counter()
                clock.total["frames(21)"] += t2 - t1
                whole += t2 - t0
    finally:
        for mod, name, fn in saved:
            setattr(mod, name, fn)
    n = runs * len(pairs)
    per = {k: 1e3 * v / n for k, v in clock.total.items()}
    per["rest"] = 1e3 * whole / n - sum(v for k, v in per.items() if k != "rest")
    return per, 1e3 * whole / n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="?", default=str(DEFAULT_PAIRS))
    ap.add_argument("--runs", type=int, default=5, help="runs per pair")
    ap.add_argument("--methods", default="perimeter,geodesic,auto")
    args = ap.parse_args(argv)
    print("load average at start: " + " ".join(f"{x:.2f}" for x in os.getloadavg()))
    pairs = centre_pairs(load_pairs(args.pairs))
    methods = args.methods.split(",")
    for p in pairs[:5]:  # imports and caches
        for method in methods:
            growmorph.morph(p["source"], p["target"], method=method).frames(21)
    rows = {method: profile(pairs, method, args.runs) for method in methods}
    print(f"\n{len(pairs)} dev pairs, centred; morph() + frames(21), ms per pair "
          f"(mean over pairs and {args.runs} runs) and share of the total\n")
    print(f"| stage | {' | '.join(methods)} |")
    print("|---|" + "---|" * len(methods))
    for stage in STAGES:
        cells = [f"{rows[m][0][stage]:.3f} ({100 * rows[m][0][stage] / rows[m][1]:.0f} %)"
                 for m in methods]
        print(f"| {stage} | {' | '.join(cells)} |")
    print(f"| **total** | {' | '.join(f'**{rows[m][1]:.3f}**' for m in methods)} |")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "pairs.json"
        path.write_text(json.dumps({"pairs": [{"source": np.asarray(p["source"]).tolist(),
                                               "target": np.asarray(p["target"]).tolist()}
                                              for p in pairs]}))
        fl = flubber_results(path, args.runs)
    if fl:
        s = np.mean([r["string"] for r in fl])
        a = np.mean([r["array"] for r in fl])
        print(f"\nflubber 0.4.2 interpolate + 21 frames on the same pairs, mean ms per pair: "
              f"{s:.3f} (string output), {a:.3f} (array output)")
    print("load average at the end: " + " ".join(f"{x:.2f}" for x in os.getloadavg()))


if __name__ == "__main__":
    main()
