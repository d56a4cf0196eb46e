"""The main window: canvas, options panel, timeline, export; and the ``growmorph-editor`` command.

Widgets write to the model and redraw from it; while a widget is set from
the model its signals are blocked, so an update does not echo back.

The ``growmorph-editor`` command opens the window with ``warm_up=True``:
growmorph's compiled loops are compiled, or loaded from numba's cache, in
the recompute worker (:mod:`gui.warmup`), and the status bar says so while
numba compiles (a minute on a new machine; never on a warm one). The
window stays responsive meanwhile: it shows the shapes at once and their
morph when the worker has computed it (its first job); the side-by-side
view is built once the warm-up is done (it morphs on the UI thread).
"""

import argparse
import os
import sys
import tempfile
from pathlib import Path

from PySide6.QtCore import QSettings, Qt, QTimer
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (
    QApplication,
    QCheckBox,
    QComboBox,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QInputDialog,
    QLabel,
    QListWidget,
    QMainWindow,
    QMessageBox,
    QProgressDialog,
    QPushButton,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from growmorph import options as opt
from growmorph._jit import announce_compiling
from growmorph.errors import GrowmorphError, InvalidOptionError
from growmorph.io.atomic import check_target, write_bytes

from .canvas import Canvas
from .compare import CompareView
from .model import OPTION_CHOICES, PART_METHODS, PER_PART_REFUSED, EditorModel, ring_label
from .recompute import Recomputer
from .triangle_picker import install_picker
from .warmup import COMPILING_MESSAGE

SLIDER_STEPS = 1000
AUTOSAVE_MS = 30_000


def autosave_path() -> Path:
    """Where the editor keeps its recovery copy between saves."""
    default = Path(tempfile.gettempdir()) / "growmorph-editor"
    base = os.environ.get("GROWMORPH_EDITOR_HOME") or default
    return Path(base) / "autosave.growmorph.json"


class CrossingStrip(QWidget):
    """A thin strip above the timeline: red where a frame of the morph has a crossing."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.flags = []
        self.setFixedHeight(6)

    def set_flags(self, flags):
        self.flags = [bool(f) for f in flags]
        self.update()

    def paintEvent(self, event):
        from PySide6.QtGui import QColor, QPainter

        if not self.flags:
            return
        painter = QPainter(self)
        w, n = self.width(), len(self.flags)
        for k, flag in enumerate(self.flags):
            if flag:
                x0, x1 = int(w * (k - 0.5) / (n - 1)), int(w * (k + 0.5) / (n - 1))
                painter.fillRect(max(x0, 0), 0, max(x1 - x0, 1), self.height(), QColor("#d62728"))
        painter.end()


class _Cancelled(Exception):
    """The user cancelled an export."""


class MainWindow(QMainWindow):
    """The editor: a canvas of the model, its options, a timeline and export."""

    def __init__(self, model: EditorModel | None = None, warm_up: bool = False):
        """``warm_up``: warm the compiled kernels in the worker, the first preview there too.

        Off by default, so a window built by a script or a test computes its
        morph at once; the ``growmorph-editor`` command turns it on.
        """
        super().__init__()
        self.model = model or EditorModel()
        self.path = None
        self.imported = {}  # role -> the SVG file it came from: never written over
        self.setWindowTitle("growmorph editor")
        self.recompute = Recomputer(self.model, self)  # before the views: they redraw after it
        self.compiling = False  # numba is compiling the warm-up's kernels: the status says so
        self.recompute.compiling.connect(self._compiling)
        self.recompute.warmed.connect(self._warmed)
        if warm_up:
            self.recompute.warm_up()  # before anything asks the model for its morph
        self.canvas = Canvas(self.model)
        self.canvas.part_clicked.connect(self.select_part)
        self.canvas.message.connect(lambda text: self.statusBar().showMessage(text))

        # options panel
        self.combos = {}
        form = QFormLayout()
        for name, choices in OPTION_CHOICES.items():
            box = QComboBox()
            for c in choices:
                box.addItem(str(c), c)
            box.currentIndexChanged.connect(lambda _i, n=name, b=box: self._option_from(n, b))
            form.addRow(name.replace("_", " "), box)
            self.combos[name] = box
        self.parts = QListWidget()
        self.parts.currentRowChanged.connect(self._part_row)
        self.part_method = QComboBox()
        self.part_method.addItem("(global method)", None)
        for m in PART_METHODS:
            self.part_method.addItem(m, m)
        self.part_method.currentIndexChanged.connect(self._part_method_from)
        self.banner = QLabel()
        self.banner.setWordWrap(True)
        self.banner.setStyleSheet("color: #a00000")
        self.dropped = QLabel()  # per-part methods whose part is gone
        self.dropped.setWordWrap(True)
        self.dropped.setStyleSheet("color: #8a5a00")
        panel = QVBoxLayout()
        panel.addLayout(form)
        self.parts_label = QLabel("Parts (shift-click one on the canvas):")
        self.parts_label.setWordWrap(True)
        panel.addWidget(self.parts_label)
        panel.addWidget(self.parts)
        panel.addWidget(self.part_method)
        panel.addWidget(self.dropped)
        self.onion = QCheckBox("onion skin")
        self.onion.toggled.connect(self._set_onion)
        panel.addWidget(self.onion)
        panel.addWidget(self.banner)
        panel.addStretch(1)

        # timeline
        self.slider = QSlider(Qt.Horizontal)
        self.slider.setRange(0, SLIDER_STEPS)
        self.slider.valueChanged.connect(lambda v: self.model.set_time(v / SLIDER_STEPS))
        self.play = QPushButton("Play")
        self.play.setCheckable(True)
        self.play.toggled.connect(self._toggle_play)
        self.timer = QTimer(self)
        self.timer.setInterval(30)
        self.speed = QComboBox()
        for label, v in (("0.5x", 0.5), ("1x", 1.0), ("2x", 2.0)):
            self.speed.addItem(label, v)
        self.speed.setCurrentIndex(1)
        self.timer.timeout.connect(self._tick)
        self.time_label = QLabel()
        self.crossings = QLabel()
        self.certificate = QLabel()  # "certified", or where the outline first crosses
        timeline = QHBoxLayout()
        self.strip = CrossingStrip()
        track = QVBoxLayout()  # the strip right above the slider, so the marks line up
        track.setSpacing(0)
        track.addWidget(self.strip)
        track.addWidget(self.slider)
        timeline.addWidget(self.play)
        timeline.addWidget(self.speed)
        timeline.addLayout(track, 1)
        timeline.addWidget(self.time_label)
        timeline.addWidget(self.crossings)
        timeline.addWidget(self.certificate)

        views = QHBoxLayout()
        views.addWidget(self.canvas, 1)
        self._views, self._compare = views, None
        if not self.recompute.warming:
            self._build_compare()
        left = QVBoxLayout()
        left.addLayout(views, 1)
        left.addLayout(timeline)
        root = QHBoxLayout()
        root.addLayout(left, 1)
        side = QWidget()
        side.setLayout(panel)
        side.setFixedWidth(230)
        root.addWidget(side)
        central = QWidget()
        central.setLayout(root)
        self.setCentralWidget(central)
        self._menus()
        self.model.subscribe(self._on_model)
        self._on_model("all")
        self.setAcceptDrops(True)
        self.autosave = QTimer(self)
        self.autosave.setInterval(AUTOSAVE_MS)
        self.autosave.timeout.connect(self.write_autosave)
        self.autosave.start()
        self.resize(960, 640)

    @property
    def compare(self) -> CompareView:
        """The side-by-side view (built on first use while the kernels warm up)."""
        return self._build_compare()

    def _build_compare(self) -> CompareView:
        if self._compare is None:
            self._compare = CompareView(self.model)
            self._compare.hide()
            self._views.addWidget(self._compare, 1)
        return self._compare

    # -- warm-up -----------------------------------------------------------------------
    def _compiling(self):
        self.compiling = True
        self.statusBar().showMessage(COMPILING_MESSAGE)

    def _warmed(self, report):
        self.compiling = False
        for step, why in report.failed.items():
            print(f"growmorph-editor: warming {step} failed: {why}", file=sys.stderr)
        self._build_compare()
        self.statusBar().showMessage(self._status())

    def _status(self) -> str:
        m = self.model
        if self.compiling:
            return COMPILING_MESSAGE
        if m.morph is not None:
            return "ready"
        if m.error:
            return str(m.error)
        return "computing the preview..." if m.ready and m.defer else "import two shapes"

    # -- menus -------------------------------------------------------------------------
    def _menus(self):
        def action(menu, text, slot, key=None):
            a = QAction(text, self)
            if key:
                a.setShortcut(QKeySequence(key))
            a.triggered.connect(slot)
            menu.addAction(a)
            return a

        f = self.menuBar().addMenu("&File")
        action(f, "Import source SVG...", lambda: self.import_dialog("source"))
        action(f, "Import target SVG...", lambda: self.import_dialog("target"))
        action(f, "Source from a glyph...", lambda: self.glyph_dialog("source"))
        action(f, "Target from a glyph...", lambda: self.glyph_dialog("target"))
        action(f, "Open project...", self.open_dialog, QKeySequence.Open)
        action(f, "Save project", self.save, QKeySequence.Save)
        action(f, "Export animated SVG...", lambda: self.export_dialog("svg"))
        action(f, "Export GIF...", lambda: self.export_dialog("gif"))
        action(f, "Export PNG frames...", lambda: self.export_dialog("png"))
        self.recent_menu = f.addMenu("Recent projects")
        self._fill_recent()
        e = self.menuBar().addMenu("&Edit")
        action(e, "Undo", self.model.undo, QKeySequence.Undo)
        action(e, "Redo", self.model.redo, QKeySequence.Redo)
        action(e, "Draw source", lambda: self.canvas.start_drawing("source"))
        action(e, "Draw target", lambda: self.canvas.start_drawing("target"))
        action(e, "Draw a hole in the selected shape", self.canvas.start_hole)
        v = self.menuBar().addMenu("&View")
        self.compare_action = action(v, "Compare side by side", self.toggle_compare)
        self.compare_action.setCheckable(True)
        self.picker_action = install_picker(self, v)

    # -- model -> widgets ----------------------------------------------------------------
    def _on_model(self, what):
        m = self.model
        if what == "certified":
            self._show_certificate(m.morph)
            return
        for name, box in self.combos.items():
            box.blockSignals(True)
            box.setCurrentIndex(max(box.findData(m.options[name]), 0))
            box.blockSignals(False)
        self.slider.blockSignals(True)
        self.slider.setValue(round(m.time * SLIDER_STEPS))
        self.slider.blockSignals(False)
        self.time_label.setText(f"t = {m.time:.2f}")
        if what != "time":
            self._refresh_parts()
            err = m.error
            self.banner.setText("" if err is None else str(err))
            flags = m.crossing_frames() > 0
            self.strip.set_flags(flags if m.morph is not None else [])
            n = int(flags[1:-1].sum()) if m.morph is not None else 0
            self.crossings.setText(f"{n} of {len(flags) - 2} frames cross"
                                   if m.morph is not None else "")
            self._show_certificate(m.morph)
            self.statusBar().showMessage(self._status())

    def _show_certificate(self, morph):
        """The validity badge: certified, or the first time the outline crosses itself.

        A certificate not computed yet is computed in the background (it takes
        longer than the morph); the badge reads "checking..." meanwhile.
        """
        if self.recompute.certify(morph):
            self.certificate.setText("checking...")
            self.certificate.setStyleSheet("color: #777777")
            self.certificate.setToolTip("checking whether the outline stays simple")
            return
        cert = self.recompute.certificate(morph)
        certified = cert["certified"]
        if certified is True:
            self.certificate.setText("certified")
            self.certificate.setStyleSheet("color: #2a7a2a; font-weight: bold")
            self.certificate.setToolTip("the outline is simple for every t")
        elif certified is False:
            t = cert["first_invalid_t"]
            self.certificate.setText("crosses itself" if t is None
                                     else f"first crossing at t = {t:.2f}")
            self.certificate.setStyleSheet("color: #d62728; font-weight: bold")
            self.certificate.setToolTip("the outline crosses itself from this time on")
        elif morph is not None and len(morph.rings) > 1:  # no certificate for these (yet)
            self.certificate.setText("not certified")
            self.certificate.setStyleSheet("color: #777777")
            self.certificate.setToolTip(cert["reason"] or "no certificate for this morph of "
                                        "several rings: check the frames on the timeline")
        else:
            self.certificate.setText("")
            self.certificate.setToolTip("")

    def _refresh_parts(self):
        dec = self.model.decomposition
        row = self.parts.currentRow()
        self.parts.blockSignals(True)
        self.parts.clear()
        plan = self.model.ring_plan if dec is None else None
        self.parts_label.setText("Parts (shift-click one on the canvas):" if self.model.simple
                                 else "Rings (shift-click a part on the canvas):")
        for k, ring in enumerate(plan or ()):  # shapes with holes: the rings, no per-part methods
            self.parts.addItem(ring_label(k, ring))
            self.parts.item(k).setToolTip(
                f"depth {ring.depth}; source ring {ring.source}, target ring {ring.target}; "
                + ", ".join(f"{what} {t0:.2f}-{t1:.2f}" for what, (t0, t1)
                            in sorted(ring.windows.items())))
        if dec is not None:
            chosen = self.model.morph.meta.get("part_methods", {})
            own = self.model.part_methods
            for p in dec.parts:
                kind = "vanishing" if p.kind == "vanish" else "growing"
                mark = " (set)" if p.id in own else ""
                self.parts.addItem(f"{p.id}: {kind}, {chosen.get(p.id, '?')}{mark}")
        self.parts.setCurrentRow(min(row, self.parts.count() - 1))
        self.parts.blockSignals(False)
        self._part_row(self.parts.currentRow())
        dropped = self.model.dropped_part_methods
        self.dropped.setText("" if not dropped else "Not applied, their part is gone: "
                             + "; ".join(c.describe() for c in dropped)
                             + " (undo brings the part back)")

    # -- widgets -> model ----------------------------------------------------------------
    def _option_from(self, name, box):
        self.model.set_option(name, box.currentData())

    def _part_row(self, row):
        if self.canvas.highlight != (row if row >= 0 else None):
            self.canvas.highlight = row if row >= 0 else None
            self.canvas.redraw()
        self.part_method.blockSignals(True)
        self.part_method.setEnabled(row >= 0 and self.model.simple)
        self.part_method.setToolTip("" if self.model.simple else PER_PART_REFUSED)
        current = self.model.part_methods.get(row) if row >= 0 else None
        self.part_method.setCurrentIndex(max(self.part_method.findData(current), 0))
        self.part_method.blockSignals(False)

    def select_part(self, part_id):
        self.parts.setCurrentRow(part_id)

    def _part_method_from(self, _index):
        row = self.parts.currentRow()
        if row >= 0:
            self._guard(self.model.set_part_method, row, self.part_method.currentData())

    def toggle_compare(self, on: bool):
        """Show or hide the same pair morphed by a second method, beside the canvas."""
        on = bool(on)
        self.compare.setVisible(on)  # shown, it draws (CompareView.showEvent)
        self.compare_action.setChecked(on)

    def _set_onion(self, on):
        self.canvas.onion = 2 if on else 0
        self.canvas.redraw()

    def _toggle_play(self, on):
        self.play.setText("Pause" if on else "Play")
        (self.timer.start if on else self.timer.stop)()

    def _tick(self):
        t = self.model.time + 0.01 * self.speed.currentData()  # 1x: 3 s for the whole morph
        self.model.set_time(0.0 if t > 1.0 else t)

    # -- files -------------------------------------------------------------------------
    def _guard(self, fn, *args):
        try:
            return fn(*args)
        except (GrowmorphError, OSError) as err:
            self.statusBar().showMessage(str(err))
            self.banner.setText(str(err))
            return None

    def import_svg(self, role, path):
        from growmorph.io.svg_in import parse_source, read_input

        def load():
            self.model.set_shape(role, read_input(path))
            self.imported[role] = parse_source(path)[0]

        return self._guard(load)

    def inputs(self, keep=None) -> list:
        """Files an export or a save must not replace: the project and the imported SVGs."""
        files = [*self.imported.values(), self.path]
        return [f for f in files if f and f != keep]

    def import_dialog(self, role):
        path, _ = QFileDialog.getOpenFileName(self, f"Import {role}", "", "SVG (*.svg)")
        if path:
            self.import_svg(role, path)

    def import_glyph(self, role, char, font="DejaVu Sans"):
        from .model import glyph_shape

        return self._guard(lambda: self.model.set_shape(role, glyph_shape(char, font)))

    def glyph_dialog(self, role):
        char, ok = QInputDialog.getText(self, f"{role} from a glyph", "Character:")
        if ok and char:
            self.import_glyph(role, char[0])

    def dragEnterEvent(self, event):
        if event.mimeData().hasUrls():
            event.acceptProposedAction()

    def dropEvent(self, event):
        """Dropped SVG files: the first fills the source if empty, else the target."""
        for url in event.mimeData().urls():
            role = "source" if self.model.outline("source") is None else "target"
            self.import_svg(role, url.toLocalFile())

    def _fill_recent(self):
        self.recent_menu.clear()
        for path in QSettings("growmorph", "editor").value("recent", [], type=list):
            a = QAction(path, self)
            a.triggered.connect(lambda _=False, p=path: self.open_project(p))
            self.recent_menu.addAction(a)

    def _remember(self, path):
        settings = QSettings("growmorph", "editor")
        recent = [str(path)] + [p for p in settings.value("recent", [], type=list)
                                if p != str(path)]
        settings.setValue("recent", recent[:8])
        self._fill_recent()

    def write_autosave(self):
        """Keep a recovery copy of unsaved work (removed when the editor closes cleanly)."""
        if self.model.dirty:
            path = autosave_path()
            path.parent.mkdir(parents=True, exist_ok=True)
            self._guard(self.model.write_copy, path)  # a recovery copy is not a save

    def closeEvent(self, event):
        if self.model.dirty and not os.environ.get("GROWMORPH_EDITOR_NO_PROMPT"):
            answer = QMessageBox.question(
                self, "growmorph", "Save the changes before closing?",
                QMessageBox.Save | QMessageBox.Discard | QMessageBox.Cancel)
            if answer == QMessageBox.Cancel or (answer == QMessageBox.Save
                                                and self.save() is None):
                event.ignore()
                return
        autosave_path().unlink(missing_ok=True)
        event.accept()

    def open_dialog(self):
        path, _ = QFileDialog.getOpenFileName(self, "Open project", "",
                                              "growmorph project (*.growmorph.json)")
        if path:
            self.open_project(path)

    def open_project(self, path) -> bool:
        """Load a project into this window; a broken file leaves the work as it was."""
        try:
            self.model.open(path)
        except (GrowmorphError, OSError) as err:
            self.statusBar().showMessage(str(err))
            self.banner.setText(str(err))
            return False
        self.path = path
        self._remember(path)
        return True

    def save(self, path=None):
        path = path or self.path
        if path is None:
            path, _ = QFileDialog.getSaveFileName(self, "Save project", "untitled.growmorph.json")
            if not path:
                return None
        # the project may be saved over itself, never over an imported SVG
        saved = self._guard(self.model.save, path, self.inputs(keep=self.path))
        if saved is not None:
            self.path = path
            self._remember(saved)
        return saved

    def export(self, kind, path, frames=60):
        from growmorph.io.atomic import write_text
        from growmorph.io.raster import write_gif
        from growmorph.io.svg_out import animated_svg

        inputs = self.inputs()  # an export never replaces the project or an imported SVG
        m = self.model.current_morph()  # never a result still being recomputed
        if m is None:
            self.statusBar().showMessage("nothing to export: " + str(self.model.error or ""))
            return None
        if kind == "svg":
            return self._guard(lambda: write_text(animated_svg(m, frames=frames), path, inputs))
        if kind == "png":
            from growmorph.io.raster import filmstrip_png

            return self._guard(lambda: filmstrip_png(m, path, min(frames, 9), inputs=inputs))
        dialog = QProgressDialog("Rendering the GIF...", "Cancel", 0, frames, self)
        dialog.setWindowModality(Qt.WindowModal)
        dialog.setMinimumDuration(300)

        def step(done, total):
            dialog.setValue(done)
            QApplication.processEvents()
            if dialog.wasCanceled():
                raise _Cancelled

        try:
            return self._guard(lambda: write_gif(m, path, frames=frames, progress=False,
                                                 on_frame=step, inputs=inputs))
        except _Cancelled:
            self.statusBar().showMessage("export cancelled; nothing was written")
            return None
        finally:
            dialog.close()

    def export_dialog(self, kind):
        path, _ = QFileDialog.getSaveFileName(self, f"Export {kind.upper()}", f"morph.{kind}")
        if path:
            self.export(kind, path)

    def screenshot(self, path):
        """Render the window to a PNG file (through the atomic writer); returns the path.

        Raises
        ------
        WriteError
            The file cannot be written (the message says why).
        """
        from PySide6.QtCore import QBuffer, QByteArray, QIODevice

        check_target(path)
        # the morph and its certificate, as they will be shown (after a warm-up, however long)
        self.recompute.wait(-1 if self.recompute.warming else 5000)
        QApplication.processEvents()
        self.canvas.fit()
        data = QByteArray()
        buf = QBuffer(data)
        buf.open(QIODevice.WriteOnly)
        if not self.grab().save(buf, "PNG"):
            raise GrowmorphError(f"cannot render the window for {path}")
        buf.close()
        return write_bytes(bytes(data.data()), path)


def _time(text):
    """``--time``: a number from 0 to 1 (a later time is refused, not clamped)."""
    try:
        return opt.number(text, "time", 0.0, 1.0)
    except InvalidOptionError as err:
        raise argparse.ArgumentTypeError(
            f"expected a time from 0 to 1 (0: the source, 1: the target), got {text!r}"
        ) from err


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="growmorph-editor", description="The growmorph editor.")
    ap.add_argument("project", nargs="?", help="a .growmorph.json project to open")
    ap.add_argument("--source", help="SVG for the source shape (file.svg or file.svg#id)")
    ap.add_argument("--target", help="SVG for the target shape")
    ap.add_argument("--method", choices=opt.methods(),
                    help=f"morph method (default {opt.default_method()})")
    ap.add_argument("--save", help="save the project here, then go on")
    ap.add_argument("--time", type=_time, default=None, help="time to show, 0..1")
    ap.add_argument("--screenshot", help="render the window to this PNG and exit")
    args = ap.parse_args(argv)
    announce_compiling()  # the first preview on a new machine compiles growmorph's loops
    app = QApplication.instance() or QApplication(sys.argv[:1])
    try:
        from growmorph.io.svg_in import parse_source, read_input

        inputs = [p for p in (args.project, *(parse_source(getattr(args, r))[0]
                                              for r in ("source", "target")
                                              if getattr(args, r))) if p]
        # a wrong name fails before any work; --save may replace the project it opened
        if args.screenshot:
            check_target(args.screenshot, inputs)
        if args.save:
            check_target(args.save, [p for p in inputs if p != args.project])
        recovery = autosave_path()
        if args.project:
            model = EditorModel.load(args.project)
        elif recovery.exists() and not args.screenshot and not (args.source or args.target):
            answer = QMessageBox.question(None, "growmorph",
                                          "The editor did not close cleanly. Restore its work?")
            model = EditorModel.load(recovery) if answer == QMessageBox.Yes else EditorModel()
        else:
            model = EditorModel()
        for role in ("source", "target"):
            if getattr(args, role):
                model.set_shape(role, read_input(getattr(args, role)))
        if args.method:
            model.set_option("method", args.method)
        if args.time is not None:
            model.set_time(args.time)
        if args.save:
            model.save(args.save)
    except (GrowmorphError, OSError) as err:
        print(f"growmorph-editor: error: {err}", file=sys.stderr)
        return 1
    window = MainWindow(model, warm_up=True)
    window.imported = {r: parse_source(getattr(args, r))[0] for r in ("source", "target")
                       if getattr(args, r)}
    if args.project:
        window.path = args.project
    if args.save:
        window.path = args.save
    if args.screenshot:
        window.show()
        app.processEvents()
        try:
            window.screenshot(Path(args.screenshot))
        except (GrowmorphError, OSError) as err:
            print(f"growmorph-editor: error: {err}", file=sys.stderr)
            return 1
        return 0
    window.show()
    return app.exec()


if __name__ == "__main__":
    sys.exit(main())
