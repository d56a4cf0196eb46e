"""Run flubber (npm) on a pairs file with node, side by side with our methods.

flubber is installed from the npm registry into a cache folder outside the
repository (``GROWMORPH_PEERS_CACHE``, default: the temp folder).
"""

import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

CACHE = Path(os.environ.get("GROWMORPH_PEERS_CACHE",
                            Path(tempfile.gettempdir()) / "growmorph-peers"))

FLUBBER_JS = r"""
const flubber = require('flubber');
const fs = require('fs');
const pairs = JSON.parse(fs.readFileSync(process.argv[2])).pairs;
const runs = parseInt(process.argv[3]);
const out = [];
for (const p of pairs) {
  const ts = {};
  for (const mode of ['string', 'array']) {
    const opts = {string: mode === 'string'};
    const t = [];
    let frames = null;
    for (let r = 0; r < runs; r++) {
      const t0 = process.hrtime.bigint();
      const f = flubber.interpolate(p.source, p.target, opts);
      const fr = [];
      for (let i = 0; i <= 20; i++) fr.push(f(i / 20));
      t.push(Number(process.hrtime.bigint() - t0) / 1e6);
      if (mode === 'array') frames = fr;
    }
    t.sort((a, b) => a - b);
    ts[mode] = t[t.length >> 1];
    if (mode === 'array') ts.frames = frames;
  }
  out.push(ts);
}
console.log(JSON.stringify(out));
"""


def flubber_results(pairs_file, runs):
    """Per pair: median ms (string and array output) and flubber's 21 frames; None without node."""
    if shutil.which("node") is None or shutil.which("npm") is None:
        print("(node not found: flubber is not run)")
        return None
    CACHE.mkdir(parents=True, exist_ok=True)
    if not (CACHE / "node_modules" / "flubber").exists():
        subprocess.run(["npm", "install", "--silent", "--prefix", str(CACHE), "flubber@0.4.2"],
                       check=True, capture_output=True)
    script = CACHE / "bench_flubber.js"
    script.write_text(FLUBBER_JS)
    res = subprocess.run(["node", str(script), str(pairs_file), str(runs)], check=True,
                         capture_output=True, text=True, cwd=CACHE)
    return json.loads(res.stdout)


