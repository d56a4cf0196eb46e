"""Editor responsiveness: recomputing the preview after an edit, and memory over many edits.

Targets (issue: the Qt editor): preview recomputation for two 200-vertex
shapes under 50 ms per edit; memory flat over 1000 edits. Measures the
model (morph + decomposition + the frame at the current time + crossing
flags), which is what the canvas redraws from.

Usage: ``python benchmarks/bench_editor.py``
"""

import time
import tracemalloc

import numpy as np

from gui.model import EditorModel


def blob(n, k, amp, phase=0.0):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + amp * np.sin(k * a + phase)
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def edit(m, k):
    m.move("target", 0.01 * np.sin(k), 0.01 * np.cos(k), merge=True)
    m.frame()
    m.crossing_frames()


def main():
    m = EditorModel()
    m.set_shape("source", blob(200, 5, 0.3))
    m.set_shape("target", blob(200, 3, 0.5, 0.4))
    m.set_time(0.5)
    for method in ("perimeter", "projection", "auto", "linear"):
        m.set_option("method", method)
        ts = []
        for k in range(30):
            t0 = time.perf_counter()
            edit(m, k)
            ts.append(time.perf_counter() - t0)
        print(f"{method:>10}: {1e3 * np.median(ts):7.1f} ms per edit (median of 30; "
              f"morph of {m.morph.n_vertices} vertices)")
    m.set_option("method", "perimeter")
    tracemalloc.start()
    for k in range(100):
        edit(m, k)
    base = tracemalloc.get_traced_memory()[0]
    for k in range(1000):
        edit(m, k)
    after = tracemalloc.get_traced_memory()[0]
    print(f"memory after 100 edits {base / 1e6:.2f} MB, after 1100 edits {after / 1e6:.2f} MB "
          "(drags merge into one undo step)")


if __name__ == "__main__":
    main()
