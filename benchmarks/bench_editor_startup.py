"""Editor start-up: time to the first preview, and how long the UI thread is blocked.

Each run is a fresh process that opens the editor window on the spiral
example pair (``examples/spiral-*.svg``, method ``auto``, offscreen) and
measures, from before its first import:

- *window*: the window is built and shown;
- *preview*: the first morph is shown;
- *badge*: its certificate is shown;
- *warmed*: the warm-up is over (all kernels compiled or loaded);
- *longest block*: the longest gap between two ticks of a 50 ms QTimer
  started before the window is built, less the 50 ms: how long the UI
  thread answered no event at worst;
- whether the status bar showed the compile notice.

Side by side: the editor as the ``growmorph-editor`` command opens it
(``warm_up=True``: the kernels are warmed in the worker first, see
``gui/warmup.py``) and as it opened before (``warm_up=False``: the first
preview computed on the UI thread while the window is built). A warm cache
is the machine's own numba cache after a run that fills it (median of
``--runs`` runs); ``--cold`` adds one run of each with ``NUMBA_CACHE_DIR``
set to a new empty folder (each compiles everything: about a minute on two
cores).

Usage: ``python benchmarks/bench_editor_startup.py [--runs 5] [--cold] [--screenshot PNG]``
(``--screenshot``: in the cold run with the warm-up, the window while the
compile notice shows, rendered to this PNG).
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TICK_MS = 50

CHILD = r"""
import time
t0 = time.perf_counter()
import json, sys
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication
from growmorph.io.svg_in import read_input
from gui.app import MainWindow
from gui.model import EditorModel
from gui.warmup import COMPILING_MESSAGE

warm_up, examples, shot, tick_ms = sys.argv[1] == "1", sys.argv[2], sys.argv[3], int(sys.argv[4])
app = QApplication([])
out = {"import": time.perf_counter() - t0, "notice": False}
ticks, state = [], {}

def tick():
    ticks.append(time.perf_counter())
    w = state.get("window")
    if w is None:
        return
    now = time.perf_counter() - t0
    if w.statusBar().currentMessage() == COMPILING_MESSAGE and not out["notice"]:
        out["notice"] = True
        if shot:
            w.grab().save(shot, "PNG")
    m = w.model
    if "preview" not in out and m.morph is not None:  # shown (deferred while warming)
        out["preview"] = now
    if "preview" in out and "badge" not in out and w.certificate.text() not in ("", "checking..."):
        out["badge"] = now
        out["certificate"] = w.certificate.text()
    if "badge" in out and not w.recompute.warming and "end" not in out:
        out["end"] = now
        QTimer.singleShot(4 * tick_ms, app.quit)  # a few more ticks

def build():
    model = EditorModel()
    model.set_shape("source", read_input(examples + "/spiral-source.svg"))
    model.set_shape("target", read_input(examples + "/spiral-target.svg"))
    w = MainWindow(model, warm_up=warm_up)
    w.recompute.warmed.connect(lambda _r: out.update(warmed=time.perf_counter() - t0))
    w.show()
    state["window"] = w
    out["window"] = time.perf_counter() - t0
    out.setdefault("warmed", out["window"])  # no warm-up: nothing to wait for

timer = QTimer()
timer.setInterval(tick_ms)
timer.timeout.connect(tick)
timer.start()
QTimer.singleShot(3 * tick_ms, build)  # after a few ticks: the build's own block counts
QTimer.singleShot(600_000, app.quit)
app.exec()
gaps = [b - a for a, b in zip(ticks, ticks[1:])]
out["block"] = max(gaps) - tick_ms / 1000 if gaps else float("nan")
print(json.dumps(out))
"""


def one_run(warm_up: bool, cache=None, shot: str = "") -> dict:
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", GROWMORPH_EDITOR_NO_PROMPT="1",
               GROWMORPH_EDITOR_HOME=tempfile.mkdtemp(prefix="growmorph-editor-"))
    env.pop("NUMBA_DISABLE_JIT", None)
    if cache is not None:
        env["NUMBA_CACHE_DIR"] = str(cache)
    run = subprocess.run([sys.executable, "-c", CHILD, "1" if warm_up else "0",
                          str(REPO / "examples"), shot, str(TICK_MS)],
                         cwd=REPO, env=env, capture_output=True, text=True, timeout=900)
    shutil.rmtree(env["GROWMORPH_EDITOR_HOME"], ignore_errors=True)
    if run.returncode != 0:
        raise SystemExit(f"run failed:\n{run.stderr[-3000:]}")
    return json.loads(run.stdout.strip().splitlines()[-1])


def row(label: str, runs: list) -> str:
    def med(key):
        return statistics.median(r[key] for r in runs)

    notice = sum(r["notice"] for r in runs)
    return (f"| {label:<34} | {len(runs):>4} | {med('window'):7.2f} | {med('preview'):8.2f} | "
            f"{med('badge'):7.2f} | {med('warmed'):7.2f} | {1e3 * med('block'):10.0f} | "
            f"{notice}/{len(runs)} "
            f"| {runs[0]['certificate']} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5, help="warm runs per variant (median)")
    ap.add_argument("--cold", action="store_true", help="add one cold-cache run of each")
    ap.add_argument("--screenshot", default="", help="PNG of the window during the compile "
                                                     "notice (cold run with the warm-up)")
    args = ap.parse_args()
    rows = []
    if args.cold:
        for warm_up in (True, False):
            cache = Path(tempfile.mkdtemp(prefix="growmorph-numba-cache-"))
            try:
                runs = [one_run(warm_up, cache, args.screenshot if warm_up else "")]
            finally:
                shutil.rmtree(cache, ignore_errors=True)
            rows.append(row(f"cold cache, warm_up={warm_up}", runs))
            print(rows[-1], flush=True)
    one_run(True)  # fills the machine's cache if it is not full yet
    for warm_up in (True, False):
        rows.append(row(f"warm cache, warm_up={warm_up}",
                        [one_run(warm_up) for _ in range(args.runs)]))
        print(rows[-1], flush=True)
    print()
    print("Editor start-up, spiral example pair (auto), offscreen; seconds from the first "
          "import; block: the longest the UI thread answered no 50 ms tick, less 50 ms")
    print("| variant                            | runs |  window |  preview |   badge |  warmed | "
          "block (ms) | notice | badge |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(r)


if __name__ == "__main__":
    main()
