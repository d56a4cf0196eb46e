"""The timing the benchmark scripts share: the median of several calls."""

import time

import numpy as np


def median_ms(fn, runs):
    """Median wall time of ``runs`` calls of ``fn()``, in ms, after one untimed call
    (first-call costs: compiling, allocations, caches)."""
    fn()
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1e3 * float(np.median(times))
