"""The growmorph command end to end, on the example files."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from growmorph.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SVG = '<svg xmlns="http://www.w3.org/2000/svg">{}</svg>'


def run(*args):
    return subprocess.run([sys.executable, "-m", "growmorph", *map(str, args)],
                          capture_output=True, text=True)


def test_demo_writes_svg_gif_png(tmp_path):
    assert main(["demo", "--out", str(tmp_path), "--frames", "12", "--size", "120"]) == 0
    for name in ("tentacles.svg", "tentacles.gif", "tentacles.png",
                 "tentacles-decomposition.svg", "tentacles-source.svg", "tentacles-target.svg"):
        assert (tmp_path / name).stat().st_size > 0, name


def test_morph_the_example_files(tmp_path):
    out = tmp_path / "m.svg"
    res = run("morph", EXAMPLES / "horns-source.svg", EXAMPLES / "horns-target.svg",
              "-o", out, "--gif", tmp_path / "m.gif", "--json", tmp_path / "m.json",
              "--png", tmp_path / "m.png", "--frames", "10", "--size", "100",
              "--method", "projection", "--schedule", "sequential")
    assert res.returncode == 0, res.stderr
    assert "<animate" in out.read_text()
    data = json.loads((tmp_path / "m.json").read_text())
    assert data["method"] == "projection" and data["options"]["schedule"] == "sequential"


def test_demo_sources_keep_their_mutual_position(tmp_path):
    # The demo's source and target files, morphed again, give the same morph.
    main(["demo", "--out", str(tmp_path), "--frames", "4", "--size", "60",
          "--example", "spiral"])
    res = run("morph", tmp_path / "spiral-source.svg", tmp_path / "spiral-target.svg",
              "--json", tmp_path / "again.json")
    assert res.returncode == 0, res.stderr
    again = json.loads((tmp_path / "again.json").read_text())
    assert [p["kind"] for p in again["decomposition"]["parts"]] == ["grow"]


def test_inspect_lists_shapes(tmp_path):
    f = tmp_path / "s.svg"
    f.write_text('<svg xmlns="http://www.w3.org/2000/svg"><rect id="box" width="2" height="1"/>'
                 '<path id="two" d="M0 0H9V9H0Z M1 1H2V2H1Z"/></svg>')
    res = run("inspect", f)
    assert res.returncode == 0
    lines = res.stdout.splitlines()
    assert "box" in lines[1] and "rect" in lines[1] and "yes" in lines[1]
    assert "two" in lines[2] and " 2 " in lines[2]


@pytest.mark.parametrize("args, message", [
    (["morph", "missing.svg", "missing.svg", "-o", "x.svg"], "cannot read"),
    (["morph", EXAMPLES / "horns-source.svg", EXAMPLES / "horns-target.svg"], "nothing to write"),
    (["morph", EXAMPLES / "horns-source.svg#nope", EXAMPLES / "horns-target.svg", "-o", "x.svg"],
     "no shape with id"),
])
def test_errors_are_one_line_without_traceback(tmp_path, args, message):
    res = subprocess.run([sys.executable, "-m", "growmorph", *map(str, args)],
                         capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 1
    assert res.stderr.startswith("growmorph: error: ") and message in res.stderr
    assert "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_no_overlap_advice_and_debug_traceback(tmp_path):
    a = tmp_path / "a.svg"
    b = tmp_path / "b.svg"
    a.write_text(SVG.format('<rect width="1" height="1"/>'))
    b.write_text(SVG.format('<rect x="5" width="1" height="1"/>'))
    res = run("morph", a, b, "-o", tmp_path / "x.svg")
    assert res.returncode == 1 and "move the shapes" in res.stderr
    res = run("--debug", "morph", a, b, "-o", tmp_path / "x.svg")
    assert res.returncode != 0 and "Traceback" in res.stderr and "NoOverlapError" in res.stderr


def test_align_centre_makes_disjoint_files_overlap(tmp_path):
    a = tmp_path / "a.svg"
    b = tmp_path / "b.svg"
    a.write_text(SVG.format('<rect width="4" height="1"/>'))
    b.write_text(SVG.format('<rect x="50" width="1" height="4"/>'))
    res = run("morph", a, b, "--align", "centre", "-o", tmp_path / "x.svg")
    assert res.returncode == 0, res.stderr


@pytest.mark.parametrize("method", ["linear", "edge-angle"])
def test_morph_with_a_baseline(tmp_path, method):
    res = run("morph", EXAMPLES / "horns-source.svg", EXAMPLES / "horns-target.svg",
              "-o", tmp_path / "m.svg", "--method", method, "--frames", "5")
    assert res.returncode == 0, res.stderr


def test_align_places_the_target_on_the_source():
    import numpy as np

    from growmorph.cli import align

    src = np.array([[0, 0], [4, 0], [4, 2], [0, 2]], float)
    tgt = np.array([[10, 10], [11, 10], [11, 14], [10, 14]], float)
    centre = align(src, tgt, "centre")
    np.testing.assert_allclose(centre.mean(axis=0), [2, 1])
    box = align(src, tgt, "bbox")
    np.testing.assert_allclose([box.min(axis=0), box.max(axis=0)], [[1.5, -1], [2.5, 3]])
    assert align(src, tgt, "none") is tgt
