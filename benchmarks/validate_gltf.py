"""Check our glTF output with Khronos's glTF-Validator, the reference importers' yardstick.

Blender (and every other importer) reads morph targets from files that
follow the glTF 2.0 specification; there is no Blender here, so this runs
the specification's own validator (npm ``gltf-validator``, installed into
the peers' cache outside the repository) on the GLB files ``mesh3d.io.save_gltf``
writes, next to loading them back with trimesh and pygltflib. Cases: two
terrain discs merged (plain, and with vertex colours by height, as
``examples/terrain_morph.py`` writes them) and a morph of two caps of a
sphere.

Prints one row per file: faces, vertices, morph targets, the validator's
errors / warnings / infos / hints, and whether trimesh and pygltflib read
back the same counts. Exits 1 if the validator reports an error.

Usage: ``python benchmarks/validate_gltf.py``
"""

import sys
import tempfile
from pathlib import Path

import matplotlib
import numpy as np
import pygltflib
import trimesh
from peers.gltf_validator import validate

import mesh3d
from mesh3d.io import save_gltf
from mesh3d.samples import terrain_disc


def cap(subdivisions, z):
    s = trimesh.creation.icosphere(subdivisions)
    s = s.submesh([np.nonzero(s.triangles_center[:, 2] < z)[0]], append=True)
    return np.asarray(s.vertices), np.asarray(s.faces)


def cases():
    a, b = terrain_disc("jacksboro_fault_dem.npz", 40), terrain_disc("topobathy.npz", 37)
    cmap = matplotlib.colormaps["terrain"]
    coloured = {"color": (cmap(a[0][:, 2] / 0.3), cmap(b[0][:, 2] / 0.3))}
    yield "terrains", mesh3d.morph(a, b)
    yield "terrains, vertex colours", mesh3d.morph(a, b, corner_attributes=coloured)
    yield "sphere caps", mesh3d.morph(cap(2, 0.2), cap(3, -0.3))


def read_back(path):
    """(faces, morph targets) as trimesh and pygltflib read the file."""
    scene = trimesh.load(str(path), process=False)
    meshes = list(scene.geometry.values()) if hasattr(scene, "geometry") else [scene]
    faces = sum(len(m.faces) for m in meshes)
    g = pygltflib.GLTF2().load(str(path))
    targets = sum(len(p.targets or []) for m in g.meshes for p in m.primitives)
    return faces, targets


def main():
    with tempfile.TemporaryDirectory(prefix="growmorph-gltf-") as tmp:
        rows, paths = [], []
        for k, (name, m) in enumerate(cases()):
            path = Path(tmp) / f"case{k}.glb"
            save_gltf(m, path)
            rows.append((name, m, path, *read_back(path)))
            paths.append(path)
        reports = validate(paths)
    if reports is None:
        return 0
    print(f"{'case':<26} {'faces':>7} {'vertices':>9} {'targets':>8} {'errors':>7} "
          f"{'warnings':>9} {'infos':>6} {'hints':>6}  read back (trimesh faces, targets)")
    bad = 0
    for (name, m, _, faces, targets), rep in zip(rows, reports):
        iss, info = rep["issues"], rep["info"]
        bad += iss["numErrors"]
        same = faces == len(m.faces) == info["totalTriangleCount"] and targets == 1
        print(f"{name:<26} {len(m.faces):>7} {info['totalVertexCount']:>9} "
              f"{targets:>8} {iss['numErrors']:>7} {iss['numWarnings']:>9} "
              f"{iss['numInfos']:>6} {iss['numHints']:>6}  "
              f"{'same' if same else f'DIFFERENT ({faces}, {targets})'}")
        for msg in iss["messages"][:5]:
            print(f"    {msg.get('code')}: {msg.get('message')} at {msg.get('pointer')}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
