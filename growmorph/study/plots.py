"""Figures for studies (matplotlib, no screen needed)."""

import io
from pathlib import Path

import numpy as np

from ..api import morph
from ..errors import GrowmorphError
from ..geometry import crossing_pairs
from ..io.atomic import write_bytes
from ..tolerance import scale_of
from .compare import _label

__all__ = ["area_curves", "filmstrip_grid", "metric_bars"]


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def filmstrip_grid(source, target, methods, path, moments=(0.0, 0.25, 0.5, 0.75, 1.0),
                   cell: float = 1.4, title: str | None = None):
    """Methods x moments, like the thesis's figures 8.12-8.18; crossing edges in red.

    Parameters
    ----------
    methods : iterable of str or (str, dict)
    moments : sequence of float
        Times of the columns.
    """
    from matplotlib.patches import Polygon as Patch

    plt = _plt()
    methods = [(m, {}) if isinstance(m, str) else (m[0], dict(m[1])) for m in methods]
    fig, axes = plt.subplots(len(methods), len(moments), squeeze=False,
                             figsize=(cell * len(moments) + 1.2, cell * len(methods) + 0.3))
    rows = []
    for name, opts in methods:
        try:
            rows.append(morph(source, target, method=name, **opts).frames(np.array(moments)))
        except GrowmorphError as err:
            rows.append(err)
    good = [r for r in rows if not isinstance(r, Exception)]
    pts = np.concatenate([r.reshape(-1, 2) for r in good]) if good else np.zeros((1, 2))
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.05 * float((hi - lo).max() or 1.0)
    scale = scale_of(pts)
    for r, ((name, opts), frames) in enumerate(zip(methods, rows)):
        for c, t in enumerate(moments):
            ax = axes[r, c]
            ax.set_axis_off()
            ax.set_xlim(lo[0] - pad, hi[0] + pad)
            ax.set_ylim(lo[1] - pad, hi[1] + pad)
            ax.set_aspect("equal")
            if r == 0:
                ax.set_title(f"t = {t:g}", fontsize=8)
            if isinstance(frames, Exception):
                if c == 0:
                    ax.text(0.0, 0.5, type(frames).__name__, transform=ax.transAxes, fontsize=7)
                continue
            f = frames[c]
            ax.add_patch(Patch(f, closed=True, facecolor="#3a7bd5", edgecolor="#1d3d6b",
                               lw=0.5))
            for e in np.unique(crossing_pairs(f, scale)):
                seg = f[[e, (e + 1) % len(f)]]
                ax.plot(seg[:, 0], seg[:, 1], color="red", lw=1.2)
        axes[r, 0].text(-0.08, 0.5, _label(name, opts), transform=axes[r, 0].transAxes,
                        ha="right",
                        va="center", fontsize=8)
    if title:
        fig.suptitle(title, fontsize=9)
    _save(fig, path)
    plt.close(fig)
    return Path(path)


def metric_bars(table, metric: str, path, title: str | None = None):
    """Per method: a box plot of ``metric`` over the pairs (``pairs_with_crossings``: a bar)."""
    plt = _plt()
    methods = list(dict.fromkeys(table.column("method")))
    fig, ax = plt.subplots(figsize=(1.1 * len(methods) + 1.5, 3.0))
    if metric == "pairs_with_crossings":
        share = [np.mean([r["crossing_frames"] > 0 for r in table.where(method=m).rows
                          if r["status"] == "ok"] or [np.nan]) for m in methods]
        ax.bar(methods, share, color="#3a7bd5")
        ax.set_ylim(0, 1)
        ax.set_ylabel("share of pairs with a crossing")
    else:
        data = [[r[metric] for r in table.where(method=m).rows
                 if r["status"] == "ok" and r.get(metric) is not None] for m in methods]
        ax.boxplot([d if d else [np.nan] for d in data])
        ax.set_xticks(np.arange(1, len(methods) + 1), methods)
        ax.set_ylabel(metric)
    ax.tick_params(axis="x", rotation=30, labelsize=8)
    ax.set_title(title or metric, fontsize=9)
    _save(fig, path)
    plt.close(fig)
    return Path(path)


def area_curves(source, target, methods, path, frames: int = 65):
    """Area over time of each method's morph, relative to the source's area."""
    from ..geometry import signed_area

    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 3))
    ts = np.linspace(0, 1, frames)
    for m in methods:
        name, opts = (m, {}) if isinstance(m, str) else (m[0], dict(m[1]))
        try:
            f = morph(source, target, method=name, **opts).frames(ts)
        except GrowmorphError:
            continue
        areas = np.array([signed_area(r) for r in f])
        ax.plot(ts, areas / areas[0], label=name)
    ax.set_xlabel("t")
    ax.set_ylabel("area / source area")
    ax.legend(fontsize=7)
    _save(fig, path)
    plt.close(fig)
    return Path(path)


def _save(fig, path):
    """Write a figure as PNG through the one atomic writer (never half a file)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight", dpi=100)
    write_bytes(buf.getvalue(), path)
