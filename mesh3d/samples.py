"""Real meshes from data that ships with matplotlib: no download.

matplotlib bundles two terrain grids, ``jacksboro_fault_dem.npz`` (a
digital elevation model) and ``topobathy.npz`` (topography and bathymetry).
:func:`terrain_disc` turns either into a disc mesh, the input the supermesh
and the mesh morph take.
"""

import numpy as np

__all__ = ["TERRAINS", "terrain_disc"]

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
