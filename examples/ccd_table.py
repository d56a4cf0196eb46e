"""Tables 7.3 and 7.4 of the thesis, redone: CCD against sampling with a static test.

Four pairs of linearly moving triangles (early collision, late collision, fast
movement, no collision). Table 7.3: the first time of contact (FTC) that
mesh3d.ccd.triangle_triangle computes and the time it takes. Table 7.4: the
sampling approach, Moller's static triangle-triangle test at n equally spaced
times, stopping at the first frame where the triangles meet: the error
``|FTC_ccd - FTC_sampled|`` and the time, '-' where sampling misses the
contact.

Run: ``python examples/ccd_table.py``
"""

import time

import numpy as np

from mesh3d.ccd import triangle_triangle
from mesh3d.ccd_geom import triangles_intersect

TRI = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def cases():
    """name -> (a0, a1, b0, b1), each (3, 3): triangle A and B at t = 0 and t = 1."""
    b = np.array([[0.2, 0.2, 0.0], [0.5, 0.25, 0.1], [0.25, 0.5, -0.1]])
    rot = np.array([[0.8, -0.6, 0.0], [0.6, 0.8, 0.0], [0.0, 0.0, 1.0]])
    return {
        # B falls onto the static A and meets it early
        "early collision": (TRI, TRI, b + [0, 0, 0.15], b + [0, 0, -0.95]),
        # B comes in slowly, turning, and meets A late
        "late collision": (TRI, TRI + [0, 0, 0.05], b @ rot.T + [0.1, 0, 0.9],
                           b @ rot.T + [0.1, 0, 0.0]),
        # a small triangle shoots through A within a twentieth of the interval
        "fast movement": (TRI, TRI, 0.1 * b + [0.2, 0.2, 10.0], 0.1 * b + [0.2, 0.2, -11.0]),
        # B passes beside A
        "no collision": (TRI, TRI, b + [1.2, 1.2, 1.0], b + [1.0, 1.0, -1.0]),
    }


def ccd_ftc(a0, a1, b0, b1, repeats=50):
    args = [x[None] for x in (a0, a1, b0, b1)]
    res = triangle_triangle(*args)
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        triangle_triangle(*args)
        times.append(time.perf_counter() - t)
    ftc = float(res.toi[0]) if res.hit[0] else None
    return ftc, 1e3 * float(np.median(times))


def sampled_ftc(a0, a1, b0, b1, n, repeats=5):
    """First sampled time with a static intersection (Moller), one frame at a time."""
    times = []
    for _ in range(repeats):
        found = None
        t = time.perf_counter()
        for s in np.linspace(0.0, 1.0, n):
            if triangles_intersect((a0 + s * (a1 - a0))[None], (b0 + s * (b1 - b0))[None])[0]:
                found = float(s)
                break
        times.append(time.perf_counter() - t)
    return found, 1e3 * float(np.median(times))


def main():
    cs = cases()
    ccd = {name: ccd_ftc(*c) for name, c in cs.items()}
    print("Table 7.3: CCD (mesh3d.ccd.triangle_triangle, median of 50 runs)")
    print(f"{'type of collision':<18}{'FTC':>12}{'t [ms]':>10}")
    for name, (ftc, ms) in ccd.items():
        print(f"{name:<18}{'-' if ftc is None else f'{ftc:.6f}':>12}{ms:>10.4f}")
    print()
    print("Table 7.4: sampling with Moller's static test (median of 5 runs)")
    head = f"{'samples':>8}" + "".join(f"{name:>26}" for name in cs)
    print(head)
    print(f"{'':>8}" + "".join(f"{'dt':>14}{'t [ms]':>12}" for _ in cs))
    for n in (10, 100, 1000):
        row = f"{n:>8}"
        for name, c in cs.items():
            found, ms = sampled_ftc(*c, n)
            ftc = ccd[name][0]
            dt = "-" if found is None or ftc is None else f"{abs(found - ftc):.2e}"
            row += f"{dt:>14}{ms:>12.3f}"
        print(row)
    print()
    print("'-': no contact found (missed by sampling, or none at all).")


if __name__ == "__main__":
    main()
