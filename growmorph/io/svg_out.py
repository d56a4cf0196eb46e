"""SVG output: path data and a filmstrip of frames (y flipped to SVG's y-down)."""

import numpy as np

__all__ = ["filmstrip_svg", "path_data"]


def path_data(ring, precision: int = 2) -> str:
    """SVG path data ``M x y L ... Z`` of a y-up ring, written y-down."""
    p = np.asarray(ring, dtype=np.float64)
    fmt = f"{{:.{precision}f}}"
    coords = [f"{fmt.format(x)} {fmt.format(-y)}" for x, y in p]
    return "M" + " L".join(coords) + " Z"


def filmstrip_svg(frames, cell: int = 120, fill: str = "#3a7bd5", precision: int = 2) -> str:
    """Frames ``(n, M, 2)`` side by side in one SVG, each scaled to a ``cell`` square."""
    f = np.asarray(frames, dtype=np.float64)
    lo = f.reshape(-1, 2).min(axis=0)
    hi = f.reshape(-1, 2).max(axis=0)
    # Every cell shows the same 100 x 100 window, so precision is relative.
    unit = 90.0 / max(float((hi - lo).max()), np.finfo(np.float64).tiny)
    cells = []
    for i, ring in enumerate(f):
        local = (ring - [lo[0], hi[1]]) * unit + [5.0, -5.0]  # path_data flips y
        cells.append(
            f'<svg x="{i * cell}" y="0" width="{cell}" height="{cell}" '
            f'viewBox="0 0 100 100"><path d="{path_data(local, precision)}" '
            f'fill="{fill}" fill-rule="nonzero"/></svg>'
        )
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{cell * len(f)}" height="{cell}">'
            + "".join(cells) + "</svg>")
