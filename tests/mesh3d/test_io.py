"""Morphs out: glTF with a morph target, OBJ/PLY frames, PNG and GIF renders."""

import numpy as np
import pygltflib
import pytest
import trimesh
from PIL import Image

from growmorph.errors import InvalidOptionError
from mesh3d.errors import InvalidMeshError
from mesh3d.io import load_mesh, render_filmstrip, save_frame, save_gif, save_gltf
from mesh3d.mesh_morph import morph

from ..conftest import delaunay_disc as shared_disc


def delaunay_disc(seed, n_boundary=10, n_inner=25, height=0.5):
    return shared_disc(seed, n_boundary, n_inner, height, jitter=0,
                       heights=lambda p, s, h: h * np.cos(2 * p[:, 0] + s))


@pytest.fixture
def m():
    return morph(delaunay_disc(1), delaunay_disc(2, height=1.5))


def _accessor(g, blob, k):
    acc = g.accessors[k]
    view = g.bufferViews[acc.bufferView]
    dtype = {pygltflib.FLOAT: np.float32, pygltflib.UNSIGNED_INT: np.uint32}[acc.componentType]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[acc.type]
    data = np.frombuffer(blob, dtype, acc.count * width, view.byteOffset + (acc.byteOffset or 0))
    return data.reshape(acc.count, width) if width > 1 else data


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_gltf_holds_t0_and_a_morph_target_at_t1(m, tmp_path, suffix):
    path = save_gltf(m, tmp_path / ("morph" + suffix))
    g = pygltflib.GLTF2().load(str(path))
    blob = g.binary_blob() if suffix == ".glb" else g.get_data_from_buffer_uri(g.buffers[0].uri)
    prim = g.meshes[0].primitives[0]
    assert g.meshes[0].weights == [0.0] and len(prim.targets) == 1
    pos = _accessor(g, blob, prim.attributes.POSITION)
    delta = _accessor(g, blob, prim.targets[0]["POSITION"])
    idx = _accessor(g, blob, prim.indices).reshape(-1, 3)
    np.testing.assert_array_equal(idx, m.faces)
    np.testing.assert_allclose(pos, m.at(0), atol=1e-6)
    np.testing.assert_allclose(pos + delta, m.at(1), atol=1e-6)
    # trimesh reads it as a scene with the t = 0 mesh
    scene = trimesh.load(str(path))
    geom = next(iter(scene.geometry.values()))
    assert len(geom.faces) == len(m.faces)


def test_gltf_with_colours_has_one_vertex_per_corner(tmp_path):
    a, b = delaunay_disc(1), delaunay_disc(2)
    ta = trimesh.Trimesh(*a, process=False, face_colors=[255, 0, 0, 255])
    tb = trimesh.Trimesh(*b, process=False, face_colors=[0, 0, 255, 255])
    m = morph(ta, tb)
    g = pygltflib.GLTF2().load(str(save_gltf(m, tmp_path / "c.glb")))
    blob = g.binary_blob()
    prim = g.meshes[0].primitives[0]
    col = _accessor(g, blob, prim.attributes.COLOR_0)
    assert col.shape == (3 * len(m.faces), 4)
    np.testing.assert_allclose(col, np.tile([1, 0, 0, 1], (len(col), 1)))
    pos = _accessor(g, blob, prim.attributes.POSITION)
    np.testing.assert_allclose(pos, m.at(0)[m.faces.ravel()], atol=1e-6)


def test_gltf_wants_a_gltf_suffix(m, tmp_path):
    with pytest.raises(InvalidOptionError, match=".glb or .gltf"):
        save_gltf(m, tmp_path / "m.obj")


@pytest.mark.parametrize("suffix", [".obj", ".ply"])
def test_frames_round_trip_through_trimesh(m, tmp_path, suffix):
    path = save_frame(m, tmp_path / ("f" + suffix), t=0.4)
    back = trimesh.load(str(path), process=False)
    np.testing.assert_allclose(back.vertices, m.at(0.4), atol=1e-6)
    np.testing.assert_array_equal(back.faces, m.faces)
    mesh = load_mesh(path)
    assert len(mesh.faces) == len(m.faces)


def test_load_mesh_errors(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("this is not a mesh\n")
    with pytest.raises(InvalidMeshError):
        load_mesh(bad)


def test_filmstrip_and_gif(m, tmp_path):
    png = render_filmstrip(m, None, n=3)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    path = render_filmstrip(m, tmp_path / "strip.png", n=3, size=1.5)
    with Image.open(path) as im:
        assert im.size[0] == 3 * im.size[1]
        pixels = np.asarray(im.convert("RGB"))
    assert (pixels.std(axis=(0, 1)) > 1).all()  # something was drawn
    gif = save_gif(m, tmp_path / "m.gif", n=4, size=1.5)
    with Image.open(gif) as im:
        assert im.n_frames == 4


def test_gltf_carries_the_normals_of_both_ends(m, tmp_path):
    path = save_gltf(m, tmp_path / "m.glb")
    g = pygltflib.GLTF2().load(str(path))
    prim = g.meshes[0].primitives[0]
    assert prim.attributes.NORMAL is not None and set(prim.targets[0]) == {"POSITION", "NORMAL"}
    blob = g.binary_blob()

    def read(i):
        acc = g.accessors[i]
        view = g.bufferViews[acc.bufferView]
        return np.frombuffer(blob[view.byteOffset:view.byteOffset + view.byteLength],
                             np.float32).reshape(-1, 3)
    n0 = read(prim.attributes.NORMAL)
    n1 = n0 + read(prim.targets[0]["NORMAL"])
    faces = m.faces if len(n0) == m.n_vertices else None
    if faces is not None:
        np.testing.assert_allclose(n0, m.normals(0.0), atol=1e-6)
        np.testing.assert_allclose(n1, m.normals(1.0), atol=1e-6)
    else:  # one vertex per corner
        np.testing.assert_allclose(n0, m.normals(0.0)[m.faces.ravel()], atol=1e-6)
        np.testing.assert_allclose(n1, m.normals(1.0)[m.faces.ravel()], atol=1e-6)
    loaded = trimesh.load(str(path), force="mesh", process=False)
    assert len(loaded.faces) == len(m.faces)
