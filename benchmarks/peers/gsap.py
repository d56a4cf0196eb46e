"""Run GSAP's MorphSVGPlugin (npm) headless in jsdom on a pairs file with node.

GSAP morphs by normalising both paths into cubic Bezier curves with matching
point counts (``MorphSVGPlugin.pathFilter``, shapeIndex ``"auto"``, map
``"size"``: the plugin's defaults) and interpolating every coordinate
linearly. Points of the curves at fixed parameters are linear in the control
points, so flattening both normalised paths at the same parameters gives
exactly corresponding polygons: GSAP's morph is the straight vertex-path
morph between them, and our metrics apply.

gsap and jsdom are installed from the npm registry into a cache folder
outside the repository (``GROWMORPH_PEERS_CACHE``, default: the temp folder).
"""

import json
import shutil
import subprocess

import numpy as np

from .flubber import CACHE

GSAP_JS = r"""
const {JSDOM} = require('jsdom');
const dom = new JSDOM('<!doctype html><svg xmlns="http://www.w3.org/2000/svg"></svg>');
global.window = dom.window; global.document = dom.window.document;
global.navigator = dom.window.navigator;
const {gsap} = require('gsap');
const {MorphSVGPlugin} = require('gsap/dist/MorphSVGPlugin');
gsap.registerPlugin(MorphSVGPlugin);
const fs = require('fs');
const pairs = JSON.parse(fs.readFileSync(process.argv[2])).pairs;
const runs = parseInt(process.argv[3]);
const pieces = 4;  // points per cubic segment when flattening
function d(ring) {  // our rings are y-up; GSAP does not care which way y points
  return 'M' + ring.map(p => p[0] + ',' + p[1]).join(' L') + ' Z';
}
function flatten(path) {
  const raw = MorphSVGPlugin.stringToRawPath(path)[0];  // [x0, y0, cx1, cy1, cx2, cy2, x, y, ...]
  const out = [];
  for (let i = 0; i + 7 < raw.length; i += 6) {
    for (let k = 0; k < pieces; k++) {
      const u = k / pieces, v = 1 - u;
      const b = [v * v * v, 3 * v * v * u, 3 * v * u * u, u * u * u];
      out.push([b[0] * raw[i] + b[1] * raw[i + 2] + b[2] * raw[i + 4] + b[3] * raw[i + 6],
                b[0] * raw[i + 1] + b[1] * raw[i + 3] + b[2] * raw[i + 5] + b[3] * raw[i + 7]]);
    }
  }
  return out;
}
const out = [];
for (const p of pairs) {
  const t = [];
  let paths = null;
  for (let r = 0; r < runs; r++) {
    const t0 = process.hrtime.bigint();
    paths = [d(p.source), d(p.target)];
    MorphSVGPlugin.pathFilter(paths, 'auto', 'size');
    t.push(Number(process.hrtime.bigint() - t0) / 1e6);
  }
  t.sort((a, b) => a - b);
  out.push({ms: t[t.length >> 1], start: flatten(paths[0]), end: flatten(paths[1])});
}
console.log(JSON.stringify(out));
"""


def gsap_results(pairs_file, runs: int = 3):
    """Per pair: median ms of pathFilter and the flattened polygons; None without node."""
    if shutil.which("node") is None or shutil.which("npm") is None:
        print("(node not found: GSAP is not run)")
        return None
    CACHE.mkdir(parents=True, exist_ok=True)
    modules = CACHE / "node_modules"
    if not (modules / "gsap").exists() or not (modules / "jsdom").exists():
        subprocess.run(["npm", "install", "--silent", "--prefix", str(CACHE), "gsap@3",
                        "jsdom@24"], check=True, capture_output=True)
    script = CACHE / "bench_gsap.js"
    script.write_text(GSAP_JS)
    res = subprocess.run(["node", str(script), str(pairs_file), str(runs)], check=True,
                         capture_output=True, text=True, cwd=CACHE)
    out = json.loads(res.stdout)
    for r in out:
        r["start"], r["end"] = np.asarray(r["start"]), np.asarray(r["end"])
    return out
