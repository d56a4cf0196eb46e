"""Khronos's glTF-Validator (npm ``gltf-validator``) on GLB files, run with node.

It is installed from the npm registry into the peers' cache folder outside
the repository (``GROWMORPH_PEERS_CACHE``, as for flubber).
"""

import json
import shutil
import subprocess

from .flubber import CACHE

VALIDATOR_JS = r"""
const validator = require('gltf-validator');
const fs = require('fs');
(async () => {
  const out = [];
  for (const path of process.argv.slice(2)) {
    const r = await validator.validateBytes(new Uint8Array(fs.readFileSync(path)));
    out.push({path, issues: r.issues, info: r.info});
  }
  console.log(JSON.stringify(out));
})().catch(e => { console.error(String(e)); process.exit(1); });
"""


def validate(paths):
    """The validator's report of each file (issues and info), or None without node and npm."""
    if shutil.which("node") is None or shutil.which("npm") is None:
        print("(node not found: the glTF validator is not run)")
        return None
    CACHE.mkdir(parents=True, exist_ok=True)
    if not (CACHE / "node_modules" / "gltf-validator").exists():
        subprocess.run(["npm", "install", "--silent", "--prefix", str(CACHE),
                        "gltf-validator@2.0.0-dev.3.10"], check=True, capture_output=True)
    script = CACHE / "validate_gltf.js"
    script.write_text(VALIDATOR_JS)
    res = subprocess.run(["node", str(script), *map(str, paths)], check=True,
                         capture_output=True, text=True, cwd=CACHE)
    return json.loads(res.stdout)
