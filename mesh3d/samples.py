"""Real meshes from data that ships with matplotlib: no download.

matplotlib bundles two terrain grids, ``jacksboro_fault_dem.npz`` (a
digital elevation model) and ``topobathy.npz`` (topography and bathymetry).
:func:`terrain_disc` turns either into a disc mesh, the input the supermesh
and the mesh morph take. :func:`disc_patch` cuts a disc out of any triangle
mesh (closed or open, e.g. a scanned model) with a geodesic ball.
"""

import operator

import numpy as np

__all__ = ["TERRAINS", "disc_patch", "terrain_disc"]

#: The terrain grids bundled with matplotlib.
TERRAINS = ("jacksboro_fault_dem.npz", "topobathy.npz")


def terrain_disc(name: str = TERRAINS[0], n: int = 64, z_scale: float = 0.3):
    """A terrain as a disc mesh: the grid cells inside the unit circle.

    Parameters
    ----------
    name : {'jacksboro_fault_dem.npz', 'topobathy.npz'}
    n : int
        Grid cells across (the largest centred square of the data, sampled).
    z_scale : float
        Height of the terrain after scaling it to [0, z_scale].

    Returns
    -------
    V : (N, 3) float64
        x, y in [-1, 1]; z the scaled elevation.
    F : (F, 3) int64
        Counter-clockwise triangles, each cell split by a diagonal that
        alternates (so no direction is preferred).

    Examples
    --------
    >>> V, F = terrain_disc(n=8)
    >>> V.shape[1], F.shape[1], bool(np.hypot(V[:, 0], V[:, 1]).max() <= 1.0)
    (3, 3, True)
    """
    import matplotlib.cbook as cbook

    data = cbook.get_sample_data(name)
    z = np.asarray(data["elevation" if "elevation" in data.files else "topo"], np.float64)
    side = min(z.shape)
    r0, c0 = (z.shape[0] - side) // 2, (z.shape[1] - side) // 2
    idx = np.round(np.linspace(0, side - 1, n + 1)).astype(int)
    zz = z[r0 + idx][:, c0 + idx]
    zz = (zz - zz.min()) / max(np.ptp(zz), 1e-12) * z_scale
    xs = np.linspace(-1, 1, n + 1)
    X, Y = np.meshgrid(xs, xs)
    V = np.column_stack([X.ravel(), Y.ravel(), zz.ravel()])
    inside = np.hypot(X, Y) <= 1.0
    j, i = np.nonzero(inside[:-1, :-1] & inside[:-1, 1:] & inside[1:, :-1] & inside[1:, 1:])
    a = j * (n + 1) + i
    b, c, d = a + 1, a + n + 2, a + n + 1
    odd = ((i + j) % 2 == 1)[:, None]
    first = np.where(odd, np.column_stack([a, b, c]), np.column_stack([a, b, d]))
    second = np.where(odd, np.column_stack([a, c, d]), np.column_stack([b, c, d]))
    F = np.stack([first, second], axis=1).reshape(-1, 3)
    used, F = np.unique(F, return_inverse=True)
    return V[used], F.reshape(-1, 3).astype(np.int64)


def _face_components(faces, eoh):
    """Labels of the edge-connected components of ``faces`` (two faces touch when they share
    an edge; ``eoh`` is :func:`~mesh3d.mesh.unique_edges`'s edge of each half-edge)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    nf = len(faces)
    e = eoh.ravel()
    order = np.argsort(e, kind="stable")
    es = e[order]
    same = np.nonzero(es[1:] == es[:-1])[0]
    f0, f1 = order[same] // 3, order[same + 1] // 3
    g = coo_matrix((np.ones(len(f0)), (f0, f1)), shape=(nf, nf))
    return connected_components(g, directed=False)[1]


def _patch_at(F, eoh, on_border, dist, radius, center):
    """Face mask of the hole-filled patch at ``radius`` (see :func:`disc_patch`), or None."""
    inside = (dist[F] <= radius).all(axis=1)
    if not inside.any():
        return None
    label = np.full(len(F), -1)
    label[inside] = _face_components(F[inside], eoh[inside])
    sizes = np.bincount(label[inside])
    best = np.flatnonzero(sizes == sizes.max())
    if len(best) > 1:  # a tie: prefer the piece around the centre
        around = np.unique(label[inside & (F == center).any(axis=1)])
        best = np.intersect1d(best, around) if len(np.intersect1d(best, around)) else best
    keep = label == best[0]
    rest = ~keep & np.isfinite(dist[F]).all(axis=1)
    if not rest.any():
        return keep
    # The other faces of the surface, in edge-connected pieces: the one outside the patch
    # stays out, the pieces enclosed by the patch's inner boundary loops (holes) go in.
    idx = np.flatnonzero(rest)
    piece = _face_components(F[idx], eoh[idx])
    n = piece.max() + 1
    patch_edges = np.zeros(eoh.max() + 1, bool)
    patch_edges[eoh[keep].ravel()] = True
    touches = np.zeros(n, bool)  # shares an edge with the patch
    np.logical_or.at(touches, piece, patch_edges[eoh[idx]].any(axis=1))
    open_ = np.zeros(n, bool)  # reaches the surface's own boundary: not a hole
    np.logical_or.at(open_, piece, on_border[eoh[idx]].any(axis=1))
    fill = touches & ~open_
    if not open_.any():  # a closed surface: the piece reaching farthest is the outside
        far = np.full(n, -np.inf)
        np.maximum.at(far, piece, dist[F[idx]].max(axis=1))
        fill[int(np.argmax(far))] = False
    keep[idx[fill[piece]]] = True
    return keep


def disc_patch(vertices, faces, center, radius):
    """A topological disc cut out of a triangle mesh by a geodesic ball.

    The faces whose three vertices are within geodesic distance ``radius`` of
    vertex ``center`` (shortest paths along the mesh's edges, Dijkstra), the
    largest edge-connected piece of them, with the holes filled: the faces
    enclosed by the piece's inner boundary loops are added back, so that one
    boundary loop is left. When that is still not a disc (the ball wraps
    around a handle, reaches a hole of the mesh itself, or covers a whole
    closed surface), the radius shrinks, through the radii at which faces
    drop out, until it is.

    Parameters
    ----------
    vertices : (N, 3) array-like of float
    faces : (F, 3) array-like of int
        A closed or open triangle mesh; orientation is kept.
    center : int
        Index of the vertex the ball is around.
    radius : float
        Geodesic radius, in the units of ``vertices``; > 0.

    Returns
    -------
    V : (M, 3) float64
        The patch's vertices (those of its faces, in their original order).
    F : (K, 3) int64
        Its faces, reindexed into ``V``; ``mesh3d.check_disc(V, F)`` passes.

    Raises
    ------
    InvalidMeshError
        Bad arrays, ``center`` or ``radius``, or no disc can be made around
        ``center`` at ``radius`` or any smaller radius.

    Examples
    --------
    >>> import mesh3d
    >>> octahedron = [[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    >>> cells = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4],
    ...          [1, 0, 5], [2, 1, 5], [3, 2, 5], [0, 3, 5]]
    >>> V, F = disc_patch(octahedron, cells, center=4, radius=1.5)
    >>> len(V), len(F), mesh3d.check_disc(V, F).boundary.tolist()
    (5, 4, [0, 1, 2, 3])
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    from .errors import InvalidMeshError
    from .mesh import as_arrays, check_disc, unique_edges

    V, F = as_arrays(vertices, faces)
    try:
        c = operator.index(center)
    except TypeError:
        raise InvalidMeshError(
            f"disc_patch: center must be a vertex index (an int), got {center!r}") from None
    if isinstance(center, (bool, np.bool_)) or not 0 <= c < len(V):
        raise InvalidMeshError(f"disc_patch: center must be a vertex index in 0..{len(V) - 1}, "
                               f"got {center!r}")
    try:
        r = float(radius)
    except (TypeError, ValueError):
        raise InvalidMeshError(f"disc_patch: radius must be a number, got {radius!r}") from None
    if not (np.isfinite(r) and r > 0):
        raise InvalidMeshError(f"disc_patch: radius must be finite and > 0, got {radius!r}")
    if not (F == c).any():
        raise InvalidMeshError(f"disc_patch: vertex {c} is on no face; pick a vertex of the mesh")
    edges, eoh = unique_edges(F)
    length = np.linalg.norm(V[edges[:, 1]] - V[edges[:, 0]], axis=1)
    length = np.maximum(length, np.finfo(float).tiny)  # a zero weight would be no edge
    g = coo_matrix((length, (edges[:, 0], edges[:, 1])), shape=(len(V), len(V))).tocsr()
    dist = dijkstra(g, directed=False, indices=c)
    on_border = np.bincount(eoh.ravel(), minlength=len(edges)) == 1
    reach = dist[F].max(axis=1)  # the smallest radius that keeps each face
    smallest = float(reach[(F == c).any(axis=1)].min())
    if r < smallest:
        raise InvalidMeshError(
            f"disc_patch: radius {r:.4g} keeps no face around vertex {c} (a face is kept when "
            f"all three of its vertices are within the radius); use at least {smallest:.4g}")
    # radii to try: r, then the distinct face reaches below it, with growing steps
    radii = np.unique(reach[np.isfinite(reach) & (reach <= r)])[::-1]
    if not len(radii) or radii[0] < r:
        radii = np.concatenate([[r], radii])
    k, tried, why = 0, 0, ""
    while k < len(radii) and radii[k] >= smallest:
        keep = _patch_at(F, eoh, on_border, dist, radii[k], c)
        tried += 1
        if keep is not None:
            used, inv = np.unique(F[keep], return_inverse=True)
            P = (V[used], inv.reshape(-1, 3).astype(np.int64))
            try:
                check_disc(*P)
                return P
            except InvalidMeshError as err:
                why = str(err)
        k += max(1, k // 8)
    raise InvalidMeshError(
        f"disc_patch: no disc around vertex {c} at radius {r:.4g} or any of the {tried - 1} "
        f"smaller radii tried (down to {smallest:.4g}); the last patch was not a disc: {why}")
