"""Meshes in and morphs out.

- :func:`load_mesh`: any file trimesh reads (OBJ, PLY, STL, glTF/GLB, ...).
- :func:`save_gltf`: a glTF 2.0 file (``.glb`` binary or ``.gltf`` with the
  buffer embedded) holding the supermesh at t = 0 and one morph target, the
  t = 1 positions: Blender imports it as a mesh with one shape key, and
  three.js, Babylon and trimesh read it. With a colour attribute the
  vertices are written once per corner (``COLOR_0`` is per vertex in glTF).
- :func:`save_frame`: the mesh at one time as OBJ, PLY, STL or OFF.
- :func:`render_filmstrip` (PNG) and :func:`save_gif`: matplotlib 3D axes,
  faces shaded by their normals.
"""

import base64
import io as _io
from pathlib import Path

import numpy as np

from growmorph.errors import InvalidOptionError
from growmorph.io.atomic import write_bytes

__all__ = ["load_mesh", "render_filmstrip", "save_frame", "save_gif", "save_gltf"]


def load_mesh(path):
    """Read a triangle mesh file with trimesh (scenes are merged into one mesh).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    trimesh.Trimesh
    """
    import trimesh

    from .errors import InvalidMeshError

    try:
        mesh = trimesh.load(str(path), force="mesh")
    except (ValueError, OSError) as err:
        raise InvalidMeshError(f"{path}: could not read a mesh ({err})") from err
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise InvalidMeshError(f"{path}: no triangles found")
    return mesh


def _pad4(b: bytes) -> bytes:
    return b + b"\x00" * (-len(b) % 4)


def save_gltf(m, path, color="color"):
    """Write a morph as glTF 2.0 with the t = 1 shape as a morph target.

    Parameters
    ----------
    m : MeshMorph
    path : str or Path
        ``.glb`` (binary) or ``.gltf`` (JSON, buffer embedded as a data URI).
    color : str or None
        Name of an RGB(A) corner attribute of ``m`` to write as ``COLOR_0``
        (its t = 0 values); ignored when ``m`` has no such attribute.

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pygltflib
    >>> from mesh3d.mesh_morph import morph
    >>> tri = ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> tent = ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 0.5]],
    ...         [[0, 1, 3], [1, 2, 3], [2, 0, 3]])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     g = pygltflib.GLTF2().load(str(save_gltf(morph(tri, tent, (0, 0)), d + "/m.glb")))
    >>> len(g.meshes[0].primitives[0].targets)
    1
    """
    import pygltflib as gl

    path = Path(path)
    if path.suffix.lower() not in (".glb", ".gltf"):
        raise InvalidOptionError(f"save_gltf: expected a .glb or .gltf path, got {path.name!r}")
    p0 = m.at(0.0)
    p1 = m.at(1.0)
    faces = m.faces
    colors = None
    if color is not None and color in m.corner_attributes:
        c = np.asarray(m.corner_attributes[color][0], np.float64)
        if c.ndim == 3 and c.shape[2] in (3, 4):
            colors = np.clip(c.reshape(-1, c.shape[2]), 0.0, 1.0).astype(np.float32)
    (n0, bad0), (n1, bad1) = m.normals(0.0, return_mask=True), m.normals(1.0, return_mask=True)
    # glTF wants unit normals: a vertex whose faces all vanish at one end takes the other's
    n0 = np.where(bad0[:, None], n1, n0)
    n1 = np.where(bad1[:, None], n0, n1)
    if colors is not None:  # one vertex per corner
        p0, p1 = p0[faces.ravel()], p1[faces.ravel()]
        n0, n1 = n0[faces.ravel()], n1[faces.ravel()]
        faces = np.arange(3 * len(faces)).reshape(-1, 3)
    pos = p0.astype(np.float32)
    delta = (p1 - p0).astype(np.float32)
    nrm = n0.astype(np.float32)
    ndelta = (n1 - n0).astype(np.float32)  # a morph target's NORMAL is a displacement
    idx = faces.astype(np.uint32)
    chunks = [idx.tobytes(), pos.tobytes(), delta.tobytes(), nrm.tobytes(), ndelta.tobytes()]
    if colors is not None:
        chunks.append(colors.tobytes())
    offsets, blob = [], b""
    for ch in chunks:
        offsets.append(len(blob))
        blob += _pad4(ch)
    views = [gl.BufferView(buffer=0, byteOffset=offsets[0], byteLength=len(chunks[0]),
                           target=gl.ELEMENT_ARRAY_BUFFER)]
    views += [gl.BufferView(buffer=0, byteOffset=o, byteLength=len(ch), target=gl.ARRAY_BUFFER)
              for o, ch in zip(offsets[1:], chunks[1:])]
    acc = [
        gl.Accessor(bufferView=0, componentType=gl.UNSIGNED_INT, count=idx.size, type=gl.SCALAR,
                    max=[int(idx.max())], min=[int(idx.min())]),
        gl.Accessor(bufferView=1, componentType=gl.FLOAT, count=len(pos), type=gl.VEC3,
                    max=pos.max(axis=0).tolist(), min=pos.min(axis=0).tolist()),
        gl.Accessor(bufferView=2, componentType=gl.FLOAT, count=len(delta), type=gl.VEC3,
                    max=delta.max(axis=0).tolist(), min=delta.min(axis=0).tolist()),
        gl.Accessor(bufferView=3, componentType=gl.FLOAT, count=len(nrm), type=gl.VEC3),
        gl.Accessor(bufferView=4, componentType=gl.FLOAT, count=len(ndelta), type=gl.VEC3),
    ]
    attrs = gl.Attributes(POSITION=1, NORMAL=3)
    if colors is not None:
        acc.append(gl.Accessor(bufferView=5, componentType=gl.FLOAT, count=len(colors),
                               type=gl.VEC4 if colors.shape[1] == 4 else gl.VEC3))
        attrs.COLOR_0 = 5
    prim = gl.Primitive(attributes=attrs, indices=0, targets=[{"POSITION": 2, "NORMAL": 4}],
                        mode=gl.TRIANGLES)
    mesh = gl.Mesh(primitives=[prim], weights=[0.0], extras={"targetNames": ["target"]})
    gltf = gl.GLTF2(scene=0, scenes=[gl.Scene(nodes=[0])], nodes=[gl.Node(mesh=0, name="morph")],
                    meshes=[mesh], accessors=acc, bufferViews=views,
                    buffers=[gl.Buffer(byteLength=len(blob))],
                    asset=gl.Asset(generator="growmorph mesh3d", version="2.0"))
    if path.suffix.lower() == ".glb":
        gltf.set_binary_blob(blob)
        data = b"".join(gltf.save_to_bytes())
    else:
        gltf.buffers[0].uri = ("data:application/octet-stream;base64,"
                               + base64.b64encode(blob).decode("ascii"))
        data = gltf.to_json().encode("utf-8")
    write_bytes(data, path)  # atomically, never half a file
    return path


def save_frame(m, path, t=0.0):
    """Write the mesh at time ``t`` as OBJ, PLY, STL or OFF (by the suffix), with trimesh.

    Parameters
    ----------
    m : MeshMorph
    path : str or Path
    t : float

    Returns
    -------
    Path
    """
    import trimesh

    path = Path(path)
    kind = path.suffix.lower().lstrip(".")
    if kind not in ("obj", "ply", "stl", "off"):
        raise InvalidOptionError(
            f"save_frame: expected .obj, .ply, .stl or .off, got {path.name!r}")
    mesh = trimesh.Trimesh(m.at(t), m.faces, process=False)
    data = mesh.export(file_type=kind)
    write_bytes(data.encode("utf-8") if isinstance(data, str) else data, path)
    return path


def _shade(normals, faces, base):
    """Per-face RGBA: ``base`` times a Lambert term of the face's mean vertex normal."""
    n = normals[faces].sum(axis=1)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    light = np.array([0.4, -0.5, 0.77])
    light /= np.linalg.norm(light)
    lam = 0.35 + 0.65 * np.abs(n @ light)
    rgba = np.array(base, np.float64).reshape(-1, 4) * np.ones((len(faces), 1))
    rgba[:, :3] *= lam[:, None]
    return rgba


def _draw(ax, m, t, box):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    p = m.at(t)
    base = np.array([0.55, 0.7, 0.9, 1.0])
    attrs = m.attributes(t)
    c = attrs.get("color")
    if c is not None and c.ndim == 3 and c.shape[2] in (3, 4):
        base = np.ones((len(m.faces), 4))
        base[:, :c.shape[2]] = np.clip(c.mean(axis=1)[:, :4], 0.0, 1.0)  # rounding can pass 1
    ax.add_collection3d(Poly3DCollection(p[m.faces], facecolors=_shade(m.normals(t), m.faces, base),
                                         edgecolors="none"))
    lo, hi = box
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(np.maximum(hi - lo, 1e-9 * np.max(hi - lo)))
    ax.set_axis_off()
    ax.set_title(f"t = {t:.2f}", fontsize=9)


def _box(m):
    pts = np.concatenate([m.at(0.0), m.at(1.0)])
    return pts.min(axis=0), pts.max(axis=0)


def render_filmstrip(m, path=None, n=5, size=2.5, dpi=80):
    """Render ``n`` frames side by side (matplotlib 3D axes) to a PNG.

    Parameters
    ----------
    m : MeshMorph
    path : str or Path or None
        Where to write; None returns the PNG bytes.
    n : int
    size : float
        Inches per frame.

    Returns
    -------
    Path or bytes
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    if n < 1:
        raise InvalidOptionError(f"render_filmstrip: expected n >= 1, got {n}")
    fig = Figure(figsize=(size * n, size), dpi=dpi)
    box = _box(m)
    for k, t in enumerate(np.linspace(0, 1, n)):
        _draw(fig.add_subplot(1, n, k + 1, projection="3d"), m, float(t), box)
    buf = _io.BytesIO()
    fig.savefig(buf, format="png")
    if path is None:
        return buf.getvalue()
    write_bytes(buf.getvalue(), path)
    return Path(path)


def save_gif(m, path, n=21, size=3.0, dpi=80, duration=2.0):
    """Render ``n`` frames (there and back is up to the viewer) to an animated GIF.

    Parameters
    ----------
    m : MeshMorph
    path : str or Path
    n : int
    size : float
        Inches.
    duration : float
        Seconds for the whole animation.

    Returns
    -------
    Path
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from PIL import Image

    if n < 1:
        raise InvalidOptionError(f"save_gif: expected n >= 1, got {n}")
    box = _box(m)
    images = []
    for t in np.linspace(0, 1, n):
        fig = Figure(figsize=(size, size), dpi=dpi)
        canvas = FigureCanvasAgg(fig)
        _draw(fig.add_subplot(1, 1, 1, projection="3d"), m, float(t), box)
        canvas.draw()
        images.append(Image.fromarray(np.asarray(canvas.buffer_rgba())[:, :, :3]))
    buf = _io.BytesIO()
    images[0].save(buf, format="GIF", save_all=True, append_images=images[1:],
                   duration=max(int(1000 * duration / n), 20), loop=0)
    write_bytes(buf.getvalue(), path)
    return Path(path)
