"""The ``growmorph`` command: morph SVG shapes, run the demo, inspect files.

    growmorph morph SOURCE TARGET -o out.svg [--gif out.gif] [--png out.png] [--json out.json]
    growmorph demo [--out DIR] [--example NAME]
    growmorph inspect FILE.svg
    growmorph compare PAIRS.json --methods perimeter,linear,... --out DIR
                      [--workers N | --scheduler tcp://host:8786] [--resume]
    growmorph mesh A.obj B.ply -o morph.glb [--gif morph.gif] [--png strip.png]
                   [--anchor I J] [--weights mean-value|tutte|harmonic] [--frame T out.obj]

SOURCE and TARGET are ``file.svg``, ``file.svg#id`` or ``file.svg#index``
(the index ``growmorph inspect`` prints); without a selector, what the
file draws (its drawn shapes united). Shapes with holes or several pieces
are morphed by ``--method linear``; the other methods take one simple
outline and say so. ``--source-subpath K`` / ``--target-subpath K`` take
one subpath's outline instead. ``growmorph mesh`` morphs two disc meshes
(any file trimesh reads) by topology merging (:mod:`mesh3d`). Every option is
checked when the command line is read (status 2, with the option named);
other errors print one line ``growmorph: error: ...`` saying what to do and
exit with status 1; ``--debug`` shows the traceback instead. An output
named ``-`` is written to standard output; no output may overwrite an input.
"""

import argparse
import os
import sys
from pathlib import Path

import numpy as np

from . import __version__
from . import options as opt
from ._jit import announce_compiling
from .api import morph
from .errors import (
    GrowmorphError,
    InvalidOptionError,
    NoOverlapError,
    WriteError,
)
from .geometry import signed_area
from .io.atomic import check_target, is_stdout, write_text
from .io.svg_in import list_shapes, parse_source, read_input, read_shape
from .shapes import describe
from .tolerance import MAX_CHORD, TINY, tol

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
    if not isinstance(source, np.ndarray) or not isinstance(target, np.ndarray):
        return _align_geometry(source, target, how)
    if how == "centre":
        return target - _centroid(target) + _centroid(source)
    lo_s, hi_s = source.min(axis=0), source.max(axis=0)
    lo_t, hi_t = target.min(axis=0), target.max(axis=0)
    k = (hi_s - lo_s).max() / max((hi_t - lo_t).max(), TINY)
    return (target - (lo_t + hi_t) / 2) * k + (lo_s + hi_s) / 2


def _align_geometry(source, target, how):
    """:func:`align` for shapely geometries (shapes with holes or pieces) and rings."""
    from shapely import affinity
    from shapely.geometry import Polygon

    def geom(shape):
        return Polygon(shape) if isinstance(shape, np.ndarray) else shape

    s, t = geom(source), geom(target)
    if how == "centre":
        cs, ct = s.centroid, t.centroid
        moved = affinity.translate(t, cs.x - ct.x, cs.y - ct.y)
    else:
        ls, hs = np.reshape(s.bounds, (2, 2))
        lt, ht = np.reshape(t.bounds, (2, 2))
        k = (hs - ls).max() / max((ht - lt).max(), TINY)
        ct, cs = (lt + ht) / 2, (ls + hs) / 2
        moved = affinity.affine_transform(t, [k, 0, 0, k, *(cs - k * ct)])
    if isinstance(target, np.ndarray):
        return np.asarray(moved.exterior.coords)[:-1]
    return moved


#: The outputs of ``growmorph morph``: attribute, option.
OUTPUTS = (("output", "-o"), ("gif", "--gif"), ("png", "--png"), ("json", "--json"),
           ("decomposition", "--decomposition"))


def _outputs(args) -> dict:
    """``{option: path}`` of the outputs asked for."""
    return {flag: getattr(args, name) for name, flag in OUTPUTS
            if getattr(args, name, None) not in (None, "")}


def check_outputs(outputs: dict, inputs=()):
    """Refuse, before any work, outputs that cannot be written or that collide.

    ``outputs`` is ``{option: path}``. Each path must be writable (see
    :func:`growmorph.io.atomic.check_target`: not an input, not a folder,
    its folder exists); at most one goes to standard output, and no two
    name the same file.
    """
    seen = {}
    for flag, path in outputs.items():
        real = check_target(path, inputs)
        key = real if real == "-" else os.path.normcase(real)
        if key in seen:
            what = "standard output" if real == "-" else f"the same file {path}"
            raise WriteError(f"{seen[key]} and {flag} both write to {what}; "
                             "give each output its own name")
        seen[key] = flag


def _write_outputs(m, args, inputs=()):
    from .io import morph_json
    from .io.raster import filmstrip_png, write_gif
    from .io.svg_out import animated_svg, decomposition_svg

    written = []
    style = {"fill": args.fill, "stroke": args.stroke}
    if args.output:
        text = animated_svg(m, frames=args.frames, duration=args.duration, loop=not args.once,
                            pingpong=args.pingpong, size=args.size, precision=args.precision,
                            background=args.background, **style)
        written.append(write_text(text, args.output, inputs))
    if args.gif:
        written.append(write_gif(m, args.gif, frames=args.frames, duration=args.duration,
                                 size=args.size, loop=not args.once, pingpong=args.pingpong,
                                 background=args.background or "white", inputs=inputs,
                                 **style))
    if args.png:
        written.append(filmstrip_png(m, args.png, n=args.png_frames, fill=args.fill,
                                     inputs=inputs))
    if args.json:
        written.append(morph_json.save(m, args.json, inputs))
    if getattr(args, "decomposition", None):
        if "decomposition" not in m.meta:
            raise GrowmorphError(f"--decomposition: the {m.method} method has no core and "
                                 "parts to draw; use a core-increment method "
                                 f"({', '.join(opt.growth_methods())})")
        written.append(write_text(decomposition_svg(m.meta["decomposition"], args.size),
                                  args.decomposition, inputs))
    return written


def _report(written, stream=None):
    """List the files written: on stdout, or on stderr when stdout carries an output."""
    if stream is None:
        stream = sys.stderr if any(is_stdout(p) for p in written) else sys.stdout
    for path in written:
        if not is_stdout(path):
            print(path, file=stream)


def warn_uncertified(m, stream=None):
    """One line on stderr when a morph is known to cross itself (``meta['certified']``).

    For several rings the certificate (:func:`growmorph.validity`) covers the
    rings crossing or touching each other too, and the advice differs.
    """
    if m.meta.get("certified") is not False:
        return False
    t = m.meta.get("first_invalid_t")
    at = f" first at t = {t:.2f}" if t is not None else ""
    if len(m.rings) > 1:
        advice = "try the default method (auto), or move the shapes (--align centre)"
        print(f"growmorph: warning: the rings cross or touch{at}; {advice}",
              file=stream or sys.stderr)
        return True
    print(f"growmorph: warning: the outline crosses itself{at}; try --method auto, "
          "--schedule sequential, or move the shapes", file=stream or sys.stderr)
    return True


def _morph_options(args) -> dict:
    if args.method not in opt.growth_methods():  # the baselines take no growth options
        return {"method": args.method}
    opts = {"method": args.method, "schedule": args.schedule, "timing": args.timing,
            "interpolation": args.interpolation, "projection_steps": args.projection_steps}
    if args.resample is not None:
        opts["resample"] = args.resample
    return opts


def cmd_morph(args):
    outputs = _outputs(args)
    if not outputs:
        raise GrowmorphError("nothing to write: give -o OUT.svg, --gif, --png, --json "
                             "or --decomposition")
    inputs = [parse_source(args.source)[0], parse_source(args.target)[0]]
    check_outputs(outputs, inputs)
    if args.decomposition and args.method not in opt.growth_methods():
        raise InvalidOptionError(f"--decomposition: the {args.method} method has no core and "
                                 "parts to draw; use a core-increment method "
                                 f"({', '.join(opt.growth_methods())})")
    source = _read(args.source, args.source_subpath, args.tolerance)
    target = _read(args.target, args.target_subpath, args.tolerance)
    target = align(source, target, args.align)
    try:
        m = morph(source, target, **_morph_options(args))
    except NoOverlapError as err:
        hint = "; or place the target with --align centre" if args.align == "none" else ""
        raise NoOverlapError(f"{args.source} and {args.target}: {err}{hint}") from err
    written = _write_outputs(m, args, inputs)
    warn_uncertified(m)
    _report(written)
    return 0


def _read(spec, subpath, tolerance):
    """A ring (simple shapes, or one subpath) or a shapely geometry (holes, pieces)."""
    if subpath is not None:
        return read_shape(spec, subpath=subpath, tolerance=tolerance)
    return read_input(spec, tolerance=tolerance)


def cmd_demo(args):
    from .examples import EXAMPLES, example_pair
    from .io.svg_out import static_svg

    out = Path(args.out)
    _make_folder(out)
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
        print(f"{name}: {about} ({_how_grown(m, options['method'])})")
        written = _write_outputs(m, args)
        warn_uncertified(m)
        for path in written:
            print(f"  {path}")
    return 0


def _how_grown(m, method: str) -> str:
    """How a demo's morph grows, for its line: the method, or what auto chose."""
    if method != "auto":
        return f"{method} growing"
    chosen = sorted(set(m.meta.get("part_methods", {}).values()))
    words = [f"auto: {', '.join(chosen) or 'no parts'} growing", m.meta.get("schedule", "")]
    return ", ".join(w for w in words if w)


def _make_folder(out: Path):
    """Create an output folder, or say in one line why it cannot be."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except FileExistsError as err:
        raise WriteError(f"cannot write into {out}: it is a file, not a folder; "
                         "give a folder name with --out") from err
    except OSError as err:
        raise WriteError(f"cannot create the folder {out}: {err.strerror or err}") from err


def cmd_inspect(args):
    shapes = list_shapes(args.file, tolerance=args.tolerance)
    if not shapes:
        print(f"{args.file}: no shape elements")
        return 0
    print(f"{'#':>3} {'id':<24} {'tag':<9} {'vertices':>8} {'subpaths':>8} "
          f"{'closed':>7} {'simple':>6} {'area':>12}  drawn")
    for s in shapes:
        closed = "yes" if all(s.closed) else ("no" if not any(s.closed) else "some")
        draws = s.draws
        if s.paint.kind is None:
            drawn = f"no ({s.paint.why})"
        elif draws is None:
            drawn = "no (no area)"
        elif draws == "stroke":
            drawn = f"stroke (width {s.paint.stroke_width:g}): {describe(s.region)}"
        else:
            drawn = f"fill ({s.paint.fill_rule}): {describe(s.region)}"
        print(f"{s.index:>3} {(s.id or '-')[:24]:<24} {s.tag:<9} {s.n_vertices:>8} "
              f"{len(s.subpaths):>8} {closed:>7} {'yes' if s.valid else 'no':>6} "
              f"{(s.region.area if s.paint.kind else s.area):>12.6g}  {drawn}")
        if s.paint.kind is not None and len(s.rings) > 1:
            for k, (kind, ring) in enumerate(s.rings):
                print(f"{'':>3}   ring {k}: {kind:<8} {len(ring):>6} vertices, "
                      f"area {abs(signed_area(ring)):.6g}")
    print("select a shape with FILE.svg#id or FILE.svg#index (# above); without one, "
          "the drawn shapes are united")
    return 0


def cmd_compare(args):
    from .study.compare import compare
    from .study.datasets import load_pairs
    from .study.plots import filmstrip_grid, metric_bars

    pairs = load_pairs(args.pairs)
    if args.limit:
        pairs = pairs[:args.limit]
    if not pairs:
        raise GrowmorphError(f"{args.pairs} holds no pairs; add some or give another file")
    methods = args.methods
    metrics = None if "all" in args.metrics else args.metrics
    out = Path(args.out)
    _make_folder(out)
    results = out / "results.csv"
    resume = _resume_rows(results) if args.resume else None
    scheduling = {"chunk_size": args.chunk_size, "checkpoint": results, "resume": resume}
    if args.scheduler:
        from .study.cluster import dask_executor

        with dask_executor(args.scheduler) as executor:
            table = compare(pairs, methods, frames=args.frames, metrics=metrics,
                            executor=executor, **scheduling)
    else:
        table = compare(pairs, methods, frames=args.frames, metrics=metrics,
                        workers=args.workers, **scheduling)
    table.to_csv(results)  # the checkpoint has the rows as they came; this, in order
    summary = table.summary()
    write_text(
        f"# Study of {len(pairs)} pairs from {args.pairs}\n\n{args.frames} frames per morph; "
        "pairs_with_crossings is the share of pairs with a proper crossing in an inner "
        "frame.\n\n" + summary.to_markdown(), out / "summary.md", [args.pairs])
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


def _resume_rows(results):
    """The rows of an earlier run of the study, said on stderr (``--resume``)."""
    from .study.checkpoint import read_rows
    from .study.compare import Table
    from .study.rows import is_final

    columns, rows = read_rows(results)
    final = sum(1 for r in rows if isinstance(r.get("status"), str) and is_final(r["status"]))
    print(f"growmorph: resuming from {results}: {final} finished rows there"
          if rows else f"growmorph: nothing to resume in {results}; running the whole study",
          file=sys.stderr)
    return Table(rows, columns)


def _scheduler_address(text):
    """An argparse ``type``: a Dask scheduler address (checked, not yet connected to)."""
    from .study.cluster import ClusterError, check_address

    try:
        return check_address(text)
    except ClusterError as err:
        raise argparse.ArgumentTypeError(str(err)) from err


#: Weights of the mesh parametrisations (:data:`mesh3d.parametrization.WEIGHTS`; named here
#: so that reading the command line does not import mesh3d).
MESH_WEIGHTS = ("mean-value", "tutte", "harmonic")
#: Suffixes of ``growmorph mesh``'s outputs.
GLTF_SUFFIXES = (".glb", ".gltf")
FRAME_SUFFIXES = (".obj", ".ply", ".stl", ".off")


def _suffixed(suffixes, what):
    """An argparse ``type``: a file name ending in one of ``suffixes``."""
    def convert(text):
        if Path(text).suffix.lower() not in suffixes:
            raise argparse.ArgumentTypeError(
                f"{text!r}: expected a {what} file name ending in "
                f"{', '.join(suffixes[:-1])} or {suffixes[-1]}")
        return text
    convert.__name__ = what
    return convert


class _FrameAction(argparse.Action):
    """``--frame T OUT``, repeatable: T in [0, 1], OUT an OBJ, PLY, STL or OFF file."""

    def __call__(self, parser, namespace, values, option_string=None):
        t, out = values
        try:
            t = opt.number(t, "t", 0.0, 1.0)
        except InvalidOptionError as err:
            raise argparse.ArgumentError(self, f"{str(err)[3:]}; give T OUT, e.g. "
                                               "--frame 0.5 half.obj") from err
        try:
            _suffixed(FRAME_SUFFIXES, "mesh")(out)
        except argparse.ArgumentTypeError as err:
            raise argparse.ArgumentError(self, str(err)) from err
        frames = list(getattr(namespace, self.dest, None) or [])
        frames.append((t, out))
        setattr(namespace, self.dest, frames)


def _mesh_outputs(args) -> dict:
    """``{option: path}`` of ``growmorph mesh``'s outputs."""
    outputs = {flag: getattr(args, name) for name, flag in
               (("output", "-o"), ("gif", "--gif"), ("png", "--png"))
               if getattr(args, name) not in (None, "")}
    for t, path in args.frame or ():
        outputs[f"--frame {t:g}"] = path
    return outputs


def _read_disc(path, role):
    """A mesh file as a trimesh, checked to be a disc; errors name the file and the fix."""
    from mesh3d import InvalidMeshError, check_disc
    from mesh3d.io import load_mesh

    try:
        os.stat(path)
    except OSError as err:
        raise InvalidMeshError(f"cannot read {path}: {err.strerror}; check the file name") \
            from err
    try:
        mesh = load_mesh(path)
    except InvalidMeshError as err:
        raise InvalidMeshError(f"{err}; give a triangle mesh file trimesh reads (OBJ, PLY, "
                               "STL, OFF, glTF/GLB)") from err
    try:
        disc = check_disc(mesh)
    except InvalidMeshError as err:
        msg = str(err)
        msg = msg[len("mesh: "):] if msg.startswith("mesh: ") else msg
        raise InvalidMeshError(f"{path} (the {role}): {msg}") from err
    return mesh, disc


def _check_anchor(anchor, discs, paths):
    """``--anchor I J``: each a boundary vertex of its mesh, said before the slow work."""
    for i, disc, path in zip(anchor, discs, paths):
        n = len(disc.vertices)
        if i >= n:
            raise InvalidOptionError(f"--anchor: {path} has {n} vertices (0 to {n - 1}), "
                                     f"not {i}; give a vertex index of the file")
        if i not in set(disc.boundary.tolist()):
            near = ", ".join(str(int(k)) for k in disc.boundary[:4])
            raise InvalidOptionError(f"--anchor: vertex {i} of {path} is not on its boundary; "
                                     f"give a boundary vertex (for example {near})")


def cmd_mesh(args):
    outputs = _mesh_outputs(args)
    if not outputs:
        raise GrowmorphError("nothing to write: give -o OUT.glb, --gif, --png or "
                             "--frame T OUT.obj")
    inputs = [args.source, args.target]
    check_outputs(outputs, inputs)
    import mesh3d
    from mesh3d.io import render_filmstrip, save_frame, save_gif, save_gltf

    (a, da), (b, db) = _read_disc(args.source, "source"), _read_disc(args.target, "target")
    if args.anchor is not None:
        _check_anchor(args.anchor, (da, db), inputs)
    try:
        m = mesh3d.morph(a, b, anchor=args.anchor, weights=args.weights, snap=args.snap,
                         pn_triangles=args.pn, flip_edges=args.flip,
                         feature_angle=args.feature_angle, approximate=args.approximate)
    except mesh3d.ParametrizationError as err:
        hint = "; try --weights mean-value" if args.weights == "harmonic" else ""
        raise mesh3d.ParametrizationError(f"{args.source} and {args.target}: {err}{hint}") \
            from err
    written = []
    if args.output:
        written.append(save_gltf(m, args.output))
    if args.gif:
        written.append(save_gif(m, args.gif, n=args.frames, duration=args.duration))
    if args.png:
        written.append(render_filmstrip(m, args.png, n=args.png_frames))
    for t, path in args.frame or ():
        written.append(save_frame(m, path, t))
    _report(written)
    return 0


def _checked(check, *args, **kwargs):
    """An argparse ``type`` from a check of :mod:`growmorph.options` (bad values: usage errors)."""
    def convert(text):
        try:
            return check(text, *args, **kwargs)
        except InvalidOptionError as err:
            msg = str(err)
            name = args[0] if args else kwargs.get("name", "")
            if name and msg.startswith(f"{name}: "):
                msg = msg[len(name) + 2:]  # argparse names the option itself
            raise argparse.ArgumentTypeError(msg) from err
    convert.__name__ = getattr(check, "__name__", "value")
    return convert


def _names(known, what):
    """An argparse ``type`` for a comma-separated list of names from ``known()``."""
    def convert(text):
        names = [n.strip() for n in text.split(",") if n.strip()]
        choices = tuple(known())
        unknown = [n for n in names if n not in choices]
        if not names or unknown:
            raise argparse.ArgumentTypeError(
                f"unknown {what} {', '.join(map(repr, unknown))}; choose from "
                f"{', '.join(choices)}" if unknown else f"expected comma-separated {what}s")
        return names
    return convert


def _metric_groups():
    from .study.compare import METRICS

    return ("all", *METRICS)


def _render_options(p):
    p.add_argument("--frames", type=_checked(opt.whole, "frames", 2, 10_000), default=60,
                   help="frames of the animation, >= 2 (default 60)")
    p.add_argument("--duration", type=_checked(opt.number, "duration", 0.0, above=True),
                   default=2.0, help="seconds per pass, > 0 (default 2)")
    p.add_argument("--size", type=_checked(opt.whole, "size", 1, 8192), default=400,
                   help="picture size in pixels, 1..8192 (default 400)")
    p.add_argument("--fill", type=_checked(opt.colour, "fill"), default="#3a7bd5",
                   help="fill colour: a name, #rrggbb or rgb(r, g, b) (default #3a7bd5)")
    p.add_argument("--stroke", type=_checked(opt.colour, "stroke", allow_none=True),
                   default="#1d3d6b", help="outline colour, or 'none' (default #1d3d6b)")
    p.add_argument("--background", type=_checked(opt.colour, "background", allow_none=True),
                   default=None, help="background colour (default: none in SVG, white in GIF)")
    p.add_argument("--precision", type=_checked(opt.whole, "precision", 0, 12), default=1,
                   help="decimals of SVG coordinates, in pixels, 0..12 (default 1)")
    p.add_argument("--once", action="store_true", help="play once instead of looping")
    p.add_argument("--pingpong", action="store_true", help="play forward, then backward")
    p.add_argument("--png-frames", type=_checked(opt.whole, "png-frames", 1, 100), default=7,
                   help="frames in the PNG filmstrip, 1..100 (default 7)")


def _parser():
    ap = argparse.ArgumentParser(
        prog="growmorph", description="Core-increment morphing of 2D shapes (Parus 2009).")
    ap.add_argument("--version", action="version", version=f"growmorph {__version__}")
    ap.add_argument("--debug", action="store_true", help="show tracebacks of errors")
    sub = ap.add_subparsers(dest="command", required=True)
    tolerance = _checked(opt.number, "tolerance", 0.0, MAX_CHORD, above=True)
    subpath = _checked(opt.whole, "subpath", 0)
    default = opt.default_method()

    p = sub.add_parser("morph", help="morph SOURCE into TARGET and write the animation",
                       description="Outputs named '-' go to standard output.")
    p.add_argument("source", help="file.svg, file.svg#id or file.svg#index "
                                   "(default: what the file draws)")
    p.add_argument("target", help="file.svg, file.svg#id or file.svg#index")
    p.add_argument("-o", "--output", help="animated SVG to write ('-': standard output)")
    p.add_argument("--gif", help="animated GIF to write")
    p.add_argument("--png", help="PNG filmstrip to write")
    p.add_argument("--json", help="JSON description of the morph to write")
    p.add_argument("--decomposition", help="SVG of the core and parts to write")
    p.add_argument("--method", default=default, choices=opt.methods(),
                   help=f"growing method or baseline (default {default}); the growth "
                        f"options below apply to {', '.join(opt.growth_methods())}")
    p.add_argument("--projection-steps", type=int, default=1, choices=opt.PROJECTION_STEPS)
    p.add_argument("--schedule", default=None, choices=opt.SCHEDULES,
                   help="default: the method's own (sequential for geodesic and auto)")
    p.add_argument("--timing", default="steps", choices=opt.TIMINGS)
    p.add_argument("--interpolation", default="linear", choices=opt.INTERPOLATIONS)
    p.add_argument("--resample", default=None, type=_checked(opt.resample, "resample"),
                   help="subdivide edges longer than this first ('auto': the mean edge)")
    p.add_argument("--align", default="none", choices=opt.ALIGNS,
                   help="place the target: keep the files' positions (default), "
                        "match centroids, or match bounding boxes")
    p.add_argument("--source-subpath", type=subpath, default=None, metavar="K",
                   help="morph only subpath K's outline of the source shape")
    p.add_argument("--target-subpath", type=subpath, default=None, metavar="K",
                   help="morph only subpath K's outline of the target shape")
    p.add_argument("--tolerance", type=tolerance, default=tol.chord,
                   help="curve flattening tolerance, relative to the shape "
                        f"(default {tol.chord:g})")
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
                   type=_names(opt.methods, "method"), help="comma-separated method names")
    p.add_argument("--frames", type=_checked(opt.whole, "frames", 2, 10_000), default=21)
    p.add_argument("--metrics", default="all", type=_names(_metric_groups, "metric group"),
                   help="comma-separated metric groups, or 'all' "
                        "(crossings,first_crossing,area,travel,turning,edges,endpoints,containment)")
    p.add_argument("--out", default="study", help="folder for results.csv, summary.md, *.png")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_checked(opt.whole, "workers", 1), default=None,
                       help="processes on this machine to run the study in parallel")
    where.add_argument("--scheduler", type=_scheduler_address, default=None,
                       metavar="ADDRESS",
                       help="run the study on a Dask cluster, e.g. tcp://host:8786 (needs "
                            "pip install 'growmorph[cluster]', and growmorph on the workers)")
    p.add_argument("--chunk-size", type=_checked(opt.whole, "chunk-size", 1), default=None,
                   metavar="PAIRS", help="pairs per task (default: about 32 rows per task)")
    p.add_argument("--resume", action="store_true",
                   help="keep the finished rows of OUT/results.csv (left by a study that "
                        "stopped; give the same --frames) and run only the others")
    p.add_argument("--limit", type=_checked(opt.whole, "limit", 1), default=None,
                   help="only the first N pairs")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("inspect", help="list the shapes an SVG file holds")
    p.add_argument("file")
    p.add_argument("--tolerance", type=tolerance, default=tol.chord)
    p.set_defaults(func=cmd_inspect)

    p = sub.add_parser("mesh", help="morph one disc mesh into another (topology merging)",
                       description="SOURCE and TARGET are triangle meshes that trimesh reads "
                                   "(OBJ, PLY, STL, OFF, glTF/GLB), each a topological disc: "
                                   "one piece, one boundary loop, no handles.")
    p.add_argument("source", help="the source mesh file")
    p.add_argument("target", help="the target mesh file")
    p.add_argument("-o", "--output", type=_suffixed(GLTF_SUFFIXES, "glTF"),
                   help="glTF 2.0 file to write (.glb or .gltf): the supermesh at t = 0 with "
                        "the t = 1 shape as a morph target (a shape key in Blender)")
    p.add_argument("--gif", help="animated GIF to write ('-': standard output)")
    p.add_argument("--png", help="PNG filmstrip to write ('-': standard output)")
    p.add_argument("--frame", nargs=2, action=_FrameAction, metavar=("T", "OUT"), default=None,
                   help="write the mesh at time T in [0, 1] to OUT (.obj, .ply, .stl or .off); "
                        "repeatable")
    p.add_argument("--anchor", nargs=2, type=_checked(opt.whole, "anchor", 0), default=None,
                   metavar=("I", "J"),
                   help="boundary vertex I of SOURCE meets boundary vertex J of TARGET "
                        "(0-based indices as the files list them; default: the rotation "
                        "that best matches the boundaries)")
    p.add_argument("--weights", default="mean-value", choices=MESH_WEIGHTS,
                   help="weights of the planar parametrisations (default mean-value)")
    p.add_argument("--snap", type=_checked(opt.number, "snap", 0.0, 1.0), default=0.5,
                   metavar="F",
                   help="snap target vertices onto source vertices nearer than F times the "
                        "shortest edge in the parametric domain (fewer faces, exact tiling; "
                        "default 0.5, 0: off)")
    p.add_argument("--pn", action="store_true",
                   help="place new vertices on PN triangles of the input faces (curved)")
    p.add_argument("--flip", action="store_true",
                   help="flip auxiliary edges to raise the smallest angles (tiling stays exact)")
    p.add_argument("--feature-angle", type=_checked(opt.number, "feature-angle", 0.0, 180.0),
                   default=None, metavar="DEG",
                   help="insert exactly only the input edges sharper than DEG degrees "
                        "(a smaller supermesh, the other input approximated)")
    p.add_argument("--approximate", choices=("target", "both"), default="target",
                   help="with --feature-angle: which input may be approximated (default target)")
    p.add_argument("--frames", type=_checked(opt.whole, "frames", 2, 1000), default=21,
                   help="frames of the GIF, 2..1000 (default 21)")
    p.add_argument("--duration", type=_checked(opt.number, "duration", 0.0, above=True),
                   default=2.0, help="seconds of the GIF, > 0 (default 2)")
    p.add_argument("--png-frames", type=_checked(opt.whole, "png-frames", 1, 100), default=5,
                   help="frames in the PNG filmstrip, 1..100 (default 5)")
    p.set_defaults(func=cmd_mesh)
    return ap


def main(argv=None) -> int:
    ap = _parser()
    args = ap.parse_args(argv)
    announce_compiling()  # a cold cache costs a minute once: say so rather than sit silent
    try:
        return args.func(args)
    except (GrowmorphError, OSError) as err:
        if args.debug:
            raise
        msg = err
        if isinstance(err, OSError) and not isinstance(err, GrowmorphError):
            msg = f"{err.filename}: {err.strerror}" if err.filename and err.strerror else err
        print(f"growmorph: error: {msg}", file=sys.stderr)
        return 1
    except Exception as err:  # a bug, not a user error: say so, in one line
        if args.debug:
            raise
        print(f"growmorph: internal error: {type(err).__name__}: {err} (this is a bug in "
              "growmorph; run again with --debug and report the traceback)", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
