"""The growmorph command end to end, on the example files."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

import growmorph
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


def test_every_demo_is_certified_and_says_so_without_a_warning(tmp_path, capsys):
    # the README's first command: its example must not warn about itself
    assert main(["demo", "--example", "all", "--out", str(tmp_path), "--frames", "6",
                 "--size", "60"]) == 0
    out, err = capsys.readouterr()
    assert not any("warning" in line for line in said(err)), err
    assert "tentacles: a seed grows five curling tentacles (auto: geodesic growing" in out
    from growmorph.examples import EXAMPLES, example_pair
    for name, (_, options, _) in EXAMPLES.items():
        m = growmorph.morph(*example_pair(name), **options)
        assert m.meta["certified"], name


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
    assert res.stderr.startswith(f"growmorph: error: {a} and {b}: ")
    assert res.stderr.rstrip().endswith("; or place the target with --align centre")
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


HORNS = (EXAMPLES / "horns-source.svg", EXAMPLES / "horns-target.svg")


@pytest.mark.parametrize("option, value, message", [
    ("--precision", "-3", "expected a whole number from 0 to 12, got -3"),
    ("--precision", "1.5", "expected a whole number, got '1.5'"),
    ("--resample", "abc", "expected 'auto' or an edge length > 0, got 'abc'"),
    ("--resample", "0", "expected 'auto' or an edge length > 0"),
    ("--size", "0", "expected a whole number from 1 to 8192, got 0"),
    ("--duration", "-1", "expected a number > 0, got '-1'"),
    ("--duration", "nan", "expected a number > 0"),
    ("--frames", "1", "expected a whole number from 2"),
    ("--png-frames", "0", "expected a whole number from 1"),
    ("--tolerance", "0", "expected a number in (0, 0.5]"),
    ("--fill", "notacolour", "'notacolour' is not a colour; give a name such as 'red'"),
    ("--fill", "none", "a colour is needed here"),
    ("--stroke", "#12", "'#12' is not a colour"),
    ("--background", "rgb(1,2)", "is not a colour"),
    ("--source-subpath", "-1", "expected a whole number >= 0"),
    ("--method", "nope", "invalid choice: 'nope'"),
])
@pytest.mark.parametrize("outputs", [["-o", "x.svg"], ["--gif", "x.gif"]])
def test_every_option_is_checked_when_the_command_is_read(tmp_path, monkeypatch, capsys, option,
                                                          value, message, outputs):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exit_:
        main(["morph", *map(str, HORNS), *outputs, f"{option}={value}"])
    assert exit_.value.code == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert last.startswith(f"growmorph morph: error: argument {option}: ") and message in last
    assert list(tmp_path.iterdir()) == []  # nothing was written


def test_compare_checks_its_methods_and_metrics_when_read(tmp_path):
    res = run("compare", tmp_path / "pairs.json", "--methods", "perimeter,bogus")
    assert res.returncode == 2 and "argument --methods: unknown method 'bogus'" in res.stderr
    res = run("compare", tmp_path / "pairs.json", "--metrics", "travel,speed")
    assert res.returncode == 2 and "unknown metric group 'speed'" in res.stderr
    res = run("compare", tmp_path / "pairs.json", "--workers", "0")
    assert res.returncode == 2 and "argument --workers" in res.stderr


def test_one_colour_parser_for_svg_and_gif(tmp_path):
    from PIL import Image

    res = run("morph", *HORNS, "-o", tmp_path / "m.svg", "--gif", tmp_path / "m.gif",
              "--fill", "rgb(255, 0, 0)", "--stroke", "none", "--background", "lime",
              "--frames", "3", "--size", "80")
    assert res.returncode == 0, res.stderr
    svg = (tmp_path / "m.svg").read_text()
    assert 'fill="#ff0000"' in svg and 'stroke="none"' in svg and 'fill="#00ff00"' in svg
    im = Image.open(tmp_path / "m.gif").convert("RGB")
    assert im.getpixel((1, 1)) == (0, 255, 0)
    assert (255, 0, 0) in {c for _, c in im.getcolors(4096)}


def test_dash_writes_to_standard_output(tmp_path):
    res = subprocess.run([sys.executable, "-m", "growmorph", "morph", *map(str, HORNS), "-o", "-",
                          "--json", "m.json", "--frames", "4"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith("<svg") and res.stdout.rstrip().endswith("</svg>")
    assert not (tmp_path / "-").exists()
    assert res.stderr.strip().splitlines()[-1] == "m.json"  # the files, out of the SVG's way
    assert "m.json" not in res.stdout
    res = subprocess.run([sys.executable, "-m", "growmorph", "morph", *map(str, HORNS), "-o", "-",
                          "--json", "-"], capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 1 and "-o and --json both write to standard output" in res.stderr


def test_an_input_is_never_overwritten(tmp_path):
    source = tmp_path / "s.svg"
    source.write_bytes(HORNS[0].read_bytes())
    before = source.read_bytes()
    for flag in ("-o", "--json", "--gif", "--png", "--decomposition"):
        res = run("morph", source, HORNS[1], flag, source)
        assert res.returncode == 1
        assert res.stderr == (f"growmorph: error: refusing to write {source}: it is the input "
                              f"{source}; give the output another name\n")
    (tmp_path / "t.svg").symlink_to(HORNS[1])
    res = run("morph", source, f"{tmp_path / 't.svg'}#x", "-o", HORNS[1])
    assert res.returncode == 1 and "it is the input" in res.stderr
    assert source.read_bytes() == before


def test_outputs_go_through_symlinks_and_keep_the_umask(tmp_path):
    real = tmp_path / "real.svg"
    real.write_text("old")
    (tmp_path / "link.svg").symlink_to(real)
    outs = {"-o": tmp_path / "link.svg", "--json": tmp_path / "m.json",
            "--gif": tmp_path / "m.gif", "--png": tmp_path / "m.png",
            "--decomposition": tmp_path / "d.svg"}
    res = subprocess.run(
        [sys.executable, "-c", "import os, sys; os.umask(0o022); from growmorph.cli import main;"
         " sys.exit(main(sys.argv[1:]))", "morph", *map(str, HORNS), "--frames", "3",
         "--size", "60", *[str(x) for kv in outs.items() for x in kv]],
        capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "link.svg").is_symlink() and "<animate" in real.read_text()
    for path in (real, *list(outs.values())[1:]):
        assert oct(path.stat().st_mode & 0o777) == oct(0o644), path


@pytest.mark.parametrize("out, message", [
    ("missing/x.svg", "cannot write missing/x.svg: the folder missing does not exist; "
                      "create it first or write somewhere else"),
    (".", "cannot write .: it is a folder; give the name of a file inside it"),
])
@pytest.mark.parametrize("flag", ["-o", "--json", "--gif", "--png"])
def test_a_missing_folder_or_a_folder_is_one_line_naming_it(tmp_path, out, message, flag):
    res = subprocess.run([sys.executable, "-m", "growmorph", "morph", *map(str, HORNS), flag, out],
                         capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 1 and res.stderr == f"growmorph: error: {message}\n"


def test_a_pipe_is_written_not_replaced(tmp_path):
    # A pipe stands for devices (/dev/null) too: the tests never touch a real device.
    import os
    import stat
    import threading

    fifo = tmp_path / "out.svg"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    reader.start()
    res = run("morph", *HORNS, "-o", fifo, "--frames", "3")
    reader.join(10)
    assert res.returncode == 0, res.stderr
    assert got and got[0].startswith(b"<svg") and stat.S_ISFIFO(os.stat(fifo).st_mode)


def test_the_default_method_is_the_librarys():
    import growmorph.api
    from growmorph.cli import _parser

    args = _parser().parse_args(["morph", "a.svg", "b.svg"])
    assert args.method == getattr(growmorph.api, "DEFAULT_METHOD", "perimeter")


def said(err: str) -> list:
    """The lines of standard error but the one-time compile notice, which the first test in
    a process to meet an uncompiled kernel prints, whichever test that is (random order)."""
    from growmorph._jit import COMPILING

    return [line for line in err.splitlines() if line != COMPILING]


def test_a_morph_that_crosses_itself_is_warned_about(tmp_path, monkeypatch, capsys):
    import growmorph.cli as cli

    real = cli.morph

    def flagged(*args, **kwargs):
        m = real(*args, **kwargs)
        m.meta.update(certified=False, first_invalid_t=0.37)
        return m

    monkeypatch.setattr(cli, "morph", flagged)
    assert main(["morph", *map(str, HORNS), "-o", str(tmp_path / "m.svg"), "--frames", "3"]) == 0
    err = said(capsys.readouterr().err)
    assert err == ["growmorph: warning: the outline crosses itself first at t = 0.37; try "
                   "--method auto, --schedule sequential, or move the shapes"]

    def certified(*args, **kwargs):
        m = real(*args, **kwargs)
        m.meta.update(certified=True, first_invalid_t=None)
        return m

    monkeypatch.setattr(cli, "morph", certified)
    assert main(["morph", *map(str, HORNS), "-o", str(tmp_path / "m.svg"), "--frames", "3"]) == 0
    assert said(capsys.readouterr().err) == []


def test_the_decomposition_of_a_baseline_is_refused_before_any_work(tmp_path):
    res = run("morph", *HORNS, "--method", "linear", "--decomposition", tmp_path / "d.svg")
    assert res.returncode == 1 and "--decomposition: the linear method has no core" in res.stderr
    assert not (tmp_path / "d.svg").exists()


def test_an_internal_error_is_one_line_that_says_it_is_a_bug(monkeypatch, capsys, tmp_path):
    import growmorph.cli as cli

    def broken(*args, **kwargs):
        raise KeyError("oops")

    monkeypatch.setattr(cli, "morph", broken)
    assert main(["morph", *map(str, HORNS), "-o", str(tmp_path / "m.svg")]) == 1
    err = "\n".join(said(capsys.readouterr().err))
    assert err.startswith("growmorph: internal error: KeyError") and "--debug" in err
    with pytest.raises(KeyError):
        main(["--debug", "morph", *map(str, HORNS), "-o", str(tmp_path / "m.svg")])


def test_the_option_checks_shared_by_the_command_line_the_editor_and_the_writers():
    import numpy as np

    from growmorph import options as opt
    from growmorph.errors import InvalidOptionError

    assert opt.whole("3", "n") == 3 and opt.whole(np.int64(3), "n") == 3
    assert opt.whole(4.0, "n") == 4
    for bad in (True, np.bool_(True), 2.5, "2.5", "x", None, [1]):
        with pytest.raises(InvalidOptionError, match="n: expected a whole number"):
            opt.whole(bad, "n")
    with pytest.raises(InvalidOptionError, match="n: expected a whole number from 1 to 3, got 4"):
        opt.whole(4, "n", 1, 3)
    assert opt.number("0.5", "t", 0.0, 1.0) == 0.5 and opt.number(1, "t", 0.0, 1.0) == 1.0
    for bad in ("nan", "inf", float("-inf"), True, "x", 1.5):
        with pytest.raises(InvalidOptionError, match="t: expected a number"):
            opt.number(bad, "t", 0.0, 1.0)
    with pytest.raises(InvalidOptionError, match="d: expected a number > 0, got 0"):
        opt.number(0, "d", 0.0, above=True)
    assert opt.resample(None) is None and opt.resample("auto") == "auto"
    assert opt.resample("0.25") == 0.25
    assert [opt.colour(c) for c in ("red", "#0f0", " #0000FF ", "rgb(1, 2, 3)", (4, 5, 6),
                                    "hsl(0, 100%, 50%)")] == [
        "#ff0000", "#00ff00", "#0000ff", "#010203", "#040506", "#ff0000"]
    assert opt.colour("none", allow_none=True) is None and opt.colour(None, allow_none=True) is None
    for bad in ("none", "notacolour", "#12", (1, 2), (0, 0, 256), 7, '"/><x'):
        with pytest.raises(InvalidOptionError, match="fill: "):
            opt.colour(bad, "fill")
    assert opt.default_method() in opt.methods()
    assert set(opt.growth_methods()) <= set(opt.methods()) and "auto" in opt.growth_methods()
    assert "linear" not in opt.growth_methods() and "projection-2" in opt.part_methods()


DATA = Path(__file__).resolve().parents[1] / "data"


def test_linear_morphs_shapes_with_holes_end_to_end(tmp_path):
    from PIL import Image

    res = run("morph", DATA / "glyph-o.svg", DATA / "glyph-b.svg", "--method", "linear",
              "-o", tmp_path / "m.svg", "--gif", tmp_path / "m.gif", "--png", tmp_path / "m.png",
              "--json", tmp_path / "m.json", "--frames", "6", "--size", "80")
    assert res.returncode == 0, res.stderr
    # several rings are certified too, and a bad one gets one warning line
    from growmorph.io.morph_json import load

    v = growmorph.validity(load(tmp_path / "m.json"))
    if v.certified:
        assert res.stderr == ""
    else:
        assert res.stderr == (f"growmorph: warning: the rings cross or touch first at t = "
                              f"{v.first_invalid_t:.2f}; try the default method (auto), or "
                              "move the shapes (--align centre)\n")
    svg = (tmp_path / "m.svg").read_text()
    assert svg.count("<path") == 1 and 'fill-rule="evenodd"' in svg
    data = json.loads((tmp_path / "m.json").read_text())
    assert len(data["rings"]) == 3  # the o's ring and hole, the B's second hole is born
    assert Image.open(tmp_path / "m.gif").n_frames == 6
    assert (tmp_path / "m.png").stat().st_size > 0


@pytest.mark.parametrize("method", [None, "projection", "geodesic"])
def test_core_increment_morphs_shapes_with_holes_end_to_end(tmp_path, method):
    extra = [] if method is None else ["--method", method]
    res = run("morph", DATA / "glyph-o.svg", DATA / "glyph-b.svg", "-o", tmp_path / "m.svg",
              "--json", tmp_path / "m.json", "--frames", "5", *extra)
    assert res.returncode == 0, res.stderr
    data = json.loads((tmp_path / "m.json").read_text())
    assert len(data["rings"]) == 3  # the o's ring and hole, the B's second hole is born
    svg = (tmp_path / "m.svg").read_text()
    assert svg.count("<path") == 1 and 'fill-rule="evenodd"' in svg


def test_hash_index_and_subpath_select_simple_outlines(tmp_path):
    styled = DATA / "styled.svg"
    # #1 is the solid square (inspect's numbering); the ring, #0, has a hole
    res = run("morph", f"{styled}#1", f"{styled}#solid", "--json", tmp_path / "a.json",
              "--align", "centre")
    assert res.returncode == 0, res.stderr
    # #0 keeps its hole; the two do not overlap, so the ring with its hole shrinks away
    # and the square grows: three rings in the morph
    res = run("morph", f"{styled}#0", f"{styled}#1", "--json", tmp_path / "b.json")
    assert res.returncode == 0, res.stderr
    assert len(json.loads((tmp_path / "b.json").read_text())["rings"]) == 3
    # --source-subpath keeps working: one subpath's outline, so core-increment takes it
    res = run("morph", f"{styled}#ring", f"{styled}#solid", "--source-subpath", "0",
              "--json", tmp_path / "c.json", "--align", "centre")
    assert res.returncode == 0, res.stderr
    # without a selector the drawn shapes are united: two pieces, one with a hole
    res = run("morph", styled, DATA / "glyph-8.svg", "--method", "linear", "--align", "bbox",
              "--json", tmp_path / "d.json")
    assert res.returncode == 0, res.stderr
    assert len(json.loads((tmp_path / "d.json").read_text())["rings"]) >= 4


def test_inspect_labels_rings_and_says_what_is_drawn():
    res = run("inspect", DATA / "styled.svg")
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert "ring" in lines[1] and "fill (evenodd): 1 piece with 1 hole" in lines[1]
    assert "ring 0: exterior" in lines[2] and "ring 1: hole" in lines[3]
    rows = {line.split()[1]: line for line in lines[4:] if line[:3].strip().isdigit()}
    assert rows["hidden"].endswith("no (display: none)")
    assert rows["ghost"].endswith("no (visibility: hidden)")
    assert rows["faint"].endswith("no (opacity: 0)")
    assert rows["outline"].endswith("no (no fill and no stroke)")
    assert "#index" in lines[-1]
    res = run("inspect", DATA / "feather-aperture.svg")
    assert "stroke (width 2): 1 piece with 1 hole" in res.stdout
