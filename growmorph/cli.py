"""The ``growmorph`` command: morph SVG shapes, run the demo, inspect files.

    growmorph morph SOURCE TARGET -o out.svg [--gif out.gif] [--png out.png] [--json out.json]
    growmorph demo [--out DIR] [--example NAME]
    growmorph inspect FILE.svg
    growmorph compare PAIRS.json --methods perimeter,linear,... --out DIR

SOURCE and TARGET are ``file.svg`` or ``file.svg#id``. Errors print one line
``growmorph: error: ...`` and exit with status 1 (2 for bad usage);
``--debug`` shows the traceback instead.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

from . import __version__
from .api import METHODS, morph
from .core_increment import core_increment
from .errors import GrowmorphError
from .io.svg_in import list_shapes, read_shape

__all__ = ["main"]


def _centroid(ring):
    x, y = ring[:, 0], ring[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    a = 3.0 * cross.sum()
    return np.array([((x + x1) * cross).sum() / a, ((y + y1) * cross).sum() / a])


def align(source, target, how: str):
    """Place ``target`` relative to ``source``.

    ``none`` keeps the files' positions (mutual position is the main control
    of core-increment); ``centre`` moves the target's centroid onto the
    source's; ``bbox`` moves and scales the target uniformly so its bounding
    box has the source's centre and the same larger side.
    """
    if how == "none":
        return target
    if how == "centre":
        return target - _centroid(target) + _centroid(source)
    lo_s, hi_s = source.min(axis=0), source.max(axis=0)
    lo_t, hi_t = target.min(axis=0), target.max(axis=0)
    k = (hi_s - lo_s).max() / max((hi_t - lo_t).max(), 1e-300)
    return (target - (lo_t + hi_t) / 2) * k + (lo_s + hi_s) / 2


def _write_outputs(m, args, out_svg=None):
    from .io import morph_json
    from .io.raster import filmstrip_png, write_gif
    from .io.svg_out import animated_svg, decomposition_svg, write_text

    written = []
    style = {"fill": args.fill, "stroke": None if args.stroke == "none" else args.stroke}
    svg_path = out_svg or args.output
    if svg_path:
        text = animated_svg(m, frames=args.frames, duration=args.duration, loop=not args.once,
                            pingpong=args.pingpong, size=args.size, precision=args.precision,
                            background=args.background, **style)
        written.append(write_text(text, svg_path))
    if args.gif:
        written.append(write_gif(m, args.gif, frames=args.frames, duration=args.duration,
                                 size=args.size, loop=not args.once, pingpong=args.pingpong,
                                 background=args.background or "white", **style))
    if args.png:
        written.append(filmstrip_png(m, args.png, n=args.png_frames, fill=args.fill))
    if args.json:
        written.append(morph_json.save(m, args.json))
    if getattr(args, "decomposition", None) and "decomposition" in m.meta:
        written.append(write_text(decomposition_svg(m.meta["decomposition"], args.size),
                                  args.decomposition))
    return written


def _morph_options(args) -> dict:
    if METHODS[args.method] is not core_increment:  # the baselines take no growth options
        return {"method": args.method}
    opts = {"method": args.method, "schedule": args.schedule, "timing": args.timing,
            "interpolation": args.interpolation, "projection_steps": args.projection_steps}
    if args.resample is not None:
        opts["resample"] = args.resample if args.resample == "auto" else float(args.resample)
    return opts


def cmd_morph(args):
    if not (args.output or args.gif or args.png or args.json):
        raise GrowmorphError("nothing to write: give -o OUT.svg, --gif, --png or --json")
    source = read_shape(args.source, subpath=args.source_subpath, tolerance=args.tolerance)
    target = read_shape(args.target, subpath=args.target_subpath, tolerance=args.tolerance)
    target = align(source, target, args.align)
    m = morph(source, target, **_morph_options(args))
    for path in _write_outputs(m, args):
        print(path)
    return 0


def cmd_demo(args):
    from .examples import EXAMPLES, example_pair
    from .io.svg_out import static_svg, write_text

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    names = sorted(EXAMPLES) if args.example == "all" else [args.example]
    for name in names:
        source, target = example_pair(name)
        _, options, about = EXAMPLES[name]
        m = morph(source, target, **options)
        # raw coordinates, so that the two files keep their mutual position
        write_text(static_svg([source], fit=False), out / f"{name}-source.svg")
        write_text(static_svg([target], fit=False), out / f"{name}-target.svg")
        args.output = out / f"{name}.svg"
        args.gif = out / f"{name}.gif"
        args.png = out / f"{name}.png"
        args.json = None
        args.decomposition = out / f"{name}-decomposition.svg"
        print(f"{name}: {about} ({options['method']} growing)")
        for path in _write_outputs(m, args):
            print(f"  {path}")
    return 0


def cmd_inspect(args):
    shapes = list_shapes(args.file, tolerance=args.tolerance)
    if not shapes:
        print(f"{args.file}: no shape elements")
        return 0
    print(f"{'#':>3} {'id':<24} {'tag':<9} {'vertices':>8} {'subpaths':>8} "
          f"{'closed':>7} {'valid':>6} {'area':>12}")
    for s in shapes:
        closed = "yes" if all(s.closed) else ("no" if not any(s.closed) else "some")
        print(f"{s.index:>3} {(s.id or '-')[:24]:<24} {s.tag:<9} {s.n_vertices:>8} "
              f"{len(s.subpaths):>8} {closed:>7} {'yes' if s.valid else 'no':>6} "
              f"{s.area:>12.6g}")
    return 0


def cmd_compare(args):
    from .study.compare import compare
    from .study.datasets import load_pairs
    from .study.plots import filmstrip_grid, metric_bars

    pairs = load_pairs(args.pairs)
    if args.limit:
        pairs = pairs[:args.limit]
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    unknown = [m for m in methods if m not in METHODS]
    if unknown:
        raise GrowmorphError(f"unknown method(s) {unknown}; choose from {sorted(METHODS)}")
    metrics = None if args.metrics == "all" else args.metrics.split(",")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    table = compare(pairs, methods, frames=args.frames, metrics=metrics, workers=args.workers)
    table.to_csv(out / "results.csv")
    summary = table.summary()
    (out / "summary.md").write_text(
        f"# Study of {len(pairs)} pairs from {args.pairs}\n\n{args.frames} frames per morph; "
        "pairs_with_crossings is the share of pairs with a proper crossing in an inner "
        "frame.\n\n" + summary.to_markdown(), encoding="utf-8")
    written = [out / "results.csv", out / "summary.md"]
    if "crossing_frames" in table.columns:
        written.append(metric_bars(table, "pairs_with_crossings", out / "crossings.png",
                                   "pairs with a proper crossing"))
    for metric in ("travel", "min_area_ratio"):
        if metric in table.columns:
            written.append(metric_bars(table, metric, out / f"{metric}.png"))
    first = pairs[0]
    written.append(filmstrip_grid(first["source"], first["target"], methods,
                                  out / "filmstrip.png", title=first["name"]))
    print(summary.to_markdown(), end="")
    for path in written:
        print(path)
    return 0


def _render_options(p):
    p.add_argument("--frames", type=int, default=60, help="frames of the animation (default 60)")
    p.add_argument("--duration", type=float, default=2.0, help="seconds per pass (default 2)")
    p.add_argument("--size", type=int, default=400, help="picture size in pixels (default 400)")
    p.add_argument("--fill", default="#3a7bd5", help="fill colour (default #3a7bd5)")
    p.add_argument("--stroke", default="#1d3d6b", help="outline colour, or 'none'")
    p.add_argument("--background", default=None, help="background colour (default none/white)")
    p.add_argument("--precision", type=int, default=1,
                   help="decimals of SVG coordinates, in pixels (default 1)")
    p.add_argument("--once", action="store_true", help="play once instead of looping")
    p.add_argument("--pingpong", action="store_true", help="play forward, then backward")
    p.add_argument("--png-frames", type=int, default=7, help="frames in the PNG filmstrip")


def _parser():
    ap = argparse.ArgumentParser(
        prog="growmorph", description="Core-increment morphing of 2D shapes (Parus 2009).")
    ap.add_argument("--version", action="version", version=f"growmorph {__version__}")
    ap.add_argument("--debug", action="store_true", help="show tracebacks of errors")
    sub = ap.add_subparsers(dest="command", required=True)

    p = sub.add_parser("morph", help="morph SOURCE into TARGET and write the animation")
    p.add_argument("source", help="file.svg or file.svg#id")
    p.add_argument("target", help="file.svg or file.svg#id")
    p.add_argument("-o", "--output", help="animated SVG to write")
    p.add_argument("--gif", help="animated GIF to write")
    p.add_argument("--png", help="PNG filmstrip to write")
    p.add_argument("--json", help="JSON description of the morph to write")
    p.add_argument("--decomposition", help="SVG of the core and parts to write")
    p.add_argument("--method", default="perimeter", choices=sorted(METHODS),
                   help="growing method or baseline (default perimeter); the growth "
                        "options below apply to perimeter, half-line, projection and auto")
    p.add_argument("--projection-steps", type=int, default=1, choices=(1, 2))
    p.add_argument("--schedule", default="simultaneous", choices=("simultaneous", "sequential"))
    p.add_argument("--timing", default="steps", choices=("steps", "arc"))
    p.add_argument("--interpolation", default="linear", choices=("linear", "cubic"))
    p.add_argument("--resample", default=None,
                   help="subdivide edges longer than this first ('auto': the mean edge)")
    p.add_argument("--align", default="none", choices=("none", "centre", "bbox"),
                   help="place the target: keep the files' positions (default), "
                        "match centroids, or match bounding boxes")
    p.add_argument("--source-subpath", type=int, default=None, metavar="K")
    p.add_argument("--target-subpath", type=int, default=None, metavar="K")
    p.add_argument("--tolerance", type=float, default=1e-3,
                   help="curve flattening tolerance, relative to the shape (default 0.001)")
    _render_options(p)
    p.set_defaults(func=cmd_morph)

    p = sub.add_parser("demo", help="morph a built-in example and write SVG, GIF and PNG")
    p.add_argument("--out", default="out", help="folder to write to (default out/)")
    p.add_argument("--example", default="tentacles",
                   choices=("tentacles", "horns", "spiral", "all"))
    _render_options(p)
    p.set_defaults(func=cmd_demo)

    p = sub.add_parser("compare", help="run methods on a pairs file and write tables and figures")
    p.add_argument("pairs", help="pairs file: {'pairs': [{'name', 'source', 'target'}, ...]}")
    p.add_argument("--methods", default="perimeter,projection,auto,linear,sederberg",
                   help="comma-separated method names")
    p.add_argument("--frames", type=int, default=21)
    p.add_argument("--metrics", default="all",
                   help="comma-separated metric groups, or 'all' "
                        "(crossings,first_crossing,area,travel,turning,edges,endpoints,containment)")
    p.add_argument("--out", default="study", help="folder for results.csv, summary.md, *.png")
    p.add_argument("--workers", type=int, default=None, help="processes to run in parallel")
    p.add_argument("--limit", type=int, default=None, help="only the first N pairs")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("inspect", help="list the shapes an SVG file holds")
    p.add_argument("file")
    p.add_argument("--tolerance", type=float, default=1e-3)
    p.set_defaults(func=cmd_inspect)
    return ap


def main(argv=None) -> int:
    ap = _parser()
    args = ap.parse_args(argv)
    try:
        return args.func(args)
    except (GrowmorphError, OSError, ValueError, KeyError) as err:
        if args.debug:
            raise
        msg = err.args[0] if isinstance(err, KeyError) and err.args else err
        print(f"growmorph: error: {msg}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
