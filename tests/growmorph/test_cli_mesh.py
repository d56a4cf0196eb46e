"""``growmorph mesh``: two disc mesh files in, a glTF morph (and renders, frames) out."""

import subprocess
import sys

import numpy as np
import pygltflib
import pytest
import trimesh

from growmorph.cli import MESH_WEIGHTS, main
from mesh3d.samples import terrain_disc


@pytest.fixture(scope="module")
def discs(tmp_path_factory):
    """A source OBJ and a target PLY, small terrain discs, and their arrays."""
    d = tmp_path_factory.mktemp("discs")
    a = terrain_disc("jacksboro_fault_dem.npz", n=8)
    b = terrain_disc("topobathy.npz", n=9)
    trimesh.Trimesh(*a, process=False).export(d / "a.obj")
    trimesh.Trimesh(*b, process=False).export(d / "b.ply")
    return d / "a.obj", d / "b.ply", a, b


def vec3(g, accessor):
    """The float32 VEC3 values of a GLB accessor."""
    view = g.bufferViews[g.accessors[accessor].bufferView]
    data = g.binary_blob()[view.byteOffset:view.byteOffset + view.byteLength]
    return np.frombuffer(data, np.float32).reshape(-1, 3).astype(np.float64)


def one_error_line(capsys, *parts):
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("growmorph: error: "), err
    for part in parts:
        assert part in lines[0], (part, lines[0])
    return lines[0]


def test_glb_holds_the_supermesh_and_one_morph_target(discs, tmp_path, capsys):
    a, b, (Va, _), (Vb, _) = discs
    out = tmp_path / "m.glb"
    assert main(["mesh", str(a), str(b), "-o", str(out)]) == 0
    assert capsys.readouterr().out.split() == [str(out)]
    g = pygltflib.GLTF2().load(str(out))
    prim = g.meshes[0].primitives[0]
    assert len(prim.targets) == 1 and g.meshes[0].weights == [0.0]
    loaded = trimesh.load(str(out), force="mesh", process=False)
    p0 = np.asarray(loaded.vertices)
    # t = 0 is the source surface: its vertices span the source's box (float32 in the file)
    assert np.allclose(p0.min(axis=0), Va.min(axis=0), atol=1e-5)
    assert np.allclose(p0.max(axis=0), Va.max(axis=0), atol=1e-5)
    n_pos = g.accessors[prim.attributes.POSITION].count
    assert n_pos == len(p0) and g.accessors[prim.targets[0]["POSITION"]].count == n_pos
    # the morph target moves it onto the target's box
    p1 = vec3(g, prim.attributes.POSITION) + vec3(g, prim.targets[0]["POSITION"])
    assert np.allclose(p1.min(axis=0), Vb.min(axis=0), atol=1e-5)
    assert np.allclose(p1.max(axis=0), Vb.max(axis=0), atol=1e-5)


def test_gltf_gif_png_and_frames(discs, tmp_path, capsys):
    a, b, (Va, Fa), _ = discs
    outs = {k: tmp_path / k for k in ("m.gltf", "m.gif", "m.png", "half.obj", "start.ply")}
    assert main(["mesh", str(a), str(b), "-o", str(outs["m.gltf"]), "--gif", str(outs["m.gif"]),
                 "--frames", "3", "--png", str(outs["m.png"]), "--png-frames", "2",
                 "--frame", "0.5", str(outs["half.obj"]),
                 "--frame", "0", str(outs["start.ply"])]) == 0
    assert capsys.readouterr().out.split() == [str(p) for p in outs.values()]
    assert pygltflib.GLTF2().load(str(outs["m.gltf"])).meshes[0].primitives[0].targets
    assert outs["m.gif"].read_bytes()[:6] == b"GIF89a"
    assert outs["m.png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    start = trimesh.load(str(outs["start.ply"]), process=False)
    half = trimesh.load(str(outs["half.obj"]), process=False)
    assert len(start.faces) == len(half.faces) >= len(Fa)
    # the t = 0 frame lies on the source surface: same total area
    area = trimesh.Trimesh(Va, Fa, process=False).area
    assert start.area == pytest.approx(area, rel=1e-5)


def test_anchor_and_weights(discs, tmp_path, capsys):
    a, b, _, _ = discs
    for weights in MESH_WEIGHTS:
        out = tmp_path / f"{weights}.obj"
        assert main(["mesh", str(a), str(b), "--anchor", "0", "0", "--weights", weights,
                     "--frame", "1", str(out)]) == 0, capsys.readouterr().err
        assert len(trimesh.load(str(out), process=False).faces) > 0


def test_supermesh_quality_options_reach_the_morph(discs, tmp_path, capsys):
    a, b, _, _ = discs
    plain, fewer = tmp_path / "plain.obj", tmp_path / "fewer.obj"
    assert main(["mesh", str(a), str(b), "--frame", "0", str(plain)]) == 0
    assert main(["mesh", str(a), str(b), "--pn", "--flip", "--feature-angle", "10",
                 "--approximate", "both", "--frame", "0", str(fewer)]) == 0, \
        capsys.readouterr().err
    n_plain = len(trimesh.load(str(plain), process=False).faces)
    n_fewer = len(trimesh.load(str(fewer), process=False).faces)
    assert 0 < n_fewer < n_plain  # feature edges only: a smaller supermesh
    unsnapped = tmp_path / "unsnapped.obj"
    assert main(["mesh", str(a), str(b), "--snap", "0", "--frame", "0", str(unsnapped)]) == 0
    assert n_plain < len(trimesh.load(str(unsnapped), process=False).faces)  # snapping is on


def test_the_weights_are_mesh3d_s():
    from mesh3d.parametrization import WEIGHTS

    assert tuple(MESH_WEIGHTS) == tuple(WEIGHTS)


def test_gif_to_standard_output_lists_files_on_stderr(discs, tmp_path, capfdbinary):
    a, b, _, _ = discs
    out = tmp_path / "m.glb"
    assert main(["mesh", str(a), str(b), "-o", str(out), "--png", "-", "--png-frames", "1"]) == 0
    cap = capfdbinary.readouterr()
    assert cap.out[:8] == b"\x89PNG\r\n\x1a\n" and str(out).encode() in cap.err


def test_not_a_disc(discs, tmp_path, capsys):
    a, _, _, _ = discs
    sphere = tmp_path / "sphere.obj"
    trimesh.creation.icosphere(1).export(sphere)
    assert main(["mesh", str(a), str(sphere), "-o", str(tmp_path / "m.glb")]) == 1
    one_error_line(capsys, "sphere.obj", "target", "closed surface", "cut it open")
    two = tmp_path / "two.ply"
    m = trimesh.load(str(a), process=False)
    trimesh.util.concatenate([m, m.copy().apply_translation([5, 0, 0])]).export(two)
    assert main(["mesh", str(two), str(a), "-o", str(tmp_path / "m.glb")]) == 1
    one_error_line(capsys, "two.ply", "source", "2 pieces")
    assert not (tmp_path / "m.glb").exists()


def test_unreadable_inputs(discs, tmp_path, capsys):
    a, _, _, _ = discs
    assert main(["mesh", str(a), str(tmp_path / "missing.ply"), "-o",
                 str(tmp_path / "m.glb")]) == 1
    one_error_line(capsys, "missing.ply", "cannot read", "check the file name")
    junk = tmp_path / "junk.obj"
    junk.write_text("hello\n")
    assert main(["mesh", str(junk), str(a), "-o", str(tmp_path / "m.glb")]) == 1
    one_error_line(capsys, "junk.obj", "no triangles")


def test_outputs_are_checked_before_the_work(discs, tmp_path, capsys):
    a, b, _, _ = discs
    before = a.read_bytes()
    assert main(["mesh", str(a), str(b), "--frame", "0", str(a)]) == 1
    one_error_line(capsys, "refusing to write", str(a), "another name")
    assert a.read_bytes() == before
    assert main(["mesh", str(a), str(b), "-o", str(tmp_path / "x.glb"),
                 "--gif", str(tmp_path / "x.glb")]) == 1
    one_error_line(capsys, "-o and --gif", "own name")
    assert main(["mesh", str(a), str(b), "-o", str(tmp_path / "nowhere" / "m.glb")]) == 1
    one_error_line(capsys, "does not exist")
    assert main(["mesh", str(a), str(b)]) == 1
    one_error_line(capsys, "nothing to write", "-o OUT.glb")


@pytest.mark.parametrize("extra, message", [
    (["-o", "m.obj"], "ending in .glb or .gltf"),
    (["--frame", "1.5", "x.obj"], "from 0 to 1"),
    (["--frame", "0.5", "x.txt"], ".obj, .ply, .stl or .off"),
    (["--frame", "0.5"], "expected 2 arguments"),
    (["--anchor", "-1", "0", "--frame", "0", "x.obj"], ">= 0"),
    (["--anchor", "a", "0", "--frame", "0", "x.obj"], "whole number"),
    (["--weights", "cotan", "--frame", "0", "x.obj"], "invalid choice"),
    (["--frames", "1", "--gif", "x.gif"], "2 to 1000"),
    (["--duration", "0", "--gif", "x.gif"], "> 0"),
    (["--feature-angle", "200", "--frame", "0", "x.obj"], "feature-angle"),
    (["--approximate", "source", "--frame", "0", "x.obj"], "invalid choice"),
    (["--snap", "2", "--frame", "0", "x.obj"], "snap"),
])
def test_bad_options_are_usage_errors(discs, extra, message, capsys):
    a, b, _, _ = discs
    with pytest.raises(SystemExit) as exc:
        main(["mesh", str(a), str(b), *extra])
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_anchor_off_the_boundary(discs, tmp_path, capsys):
    a, b, (Va, Fa), _ = discs
    from mesh3d import check_disc

    inner = sorted(set(range(len(Va))) - set(check_disc((Va, Fa)).boundary.tolist()))[0]
    args = ["mesh", str(a), str(b), "--frame", "0", str(tmp_path / "x.obj")]
    assert main([*args, "--anchor", str(inner), "0"]) == 1
    one_error_line(capsys, "--anchor", f"vertex {inner} of {a}", "boundary vertex")
    assert main([*args, "--anchor", "0", "100000"]) == 1
    one_error_line(capsys, "--anchor", str(b), "vertices")


def test_debug_shows_the_traceback(discs, tmp_path):
    a, _, _, _ = discs
    sphere = tmp_path / "sphere.obj"
    trimesh.creation.icosphere(1).export(sphere)
    from mesh3d import InvalidMeshError

    with pytest.raises(InvalidMeshError):
        main(["--debug", "mesh", str(a), str(sphere), "-o", str(tmp_path / "m.glb")])


def test_reading_the_command_line_does_not_import_mesh3d():
    code = ("import sys; from growmorph.cli import _parser; _parser().parse_args("
            "['mesh', 'a.obj', 'b.ply', '-o', 'm.glb']); print('mesh3d' in sys.modules)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "False"
