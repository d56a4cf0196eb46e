"""Benchmark of mesh3d.ccd: correctness and speed on constructed queries, one thread.

Prints, for point-triangle and edge-edge queries:

- contacts: N generic queries with a known contact time (built at that time,
  then moved linearly): false negatives (missed, or reported later than the
  contact), share within 1e-9 of the contact time, earlier contacts found
  (another root, checked to be a real contact);
- misses: N queries that miss at the constructed root by 1e-6 of their size:
  false positives (a reported hit where the primitives are not within 1e-8 of
  the size at the reported time: a real contact at another root is not a
  false positive, and is counted apart);
- microseconds per query, vectorised, the median of several runs (process
  time, one thread);
- ipctk's Tight-Inclusion CCD on a subsample of the same generic contacts, in
  a subprocess with a timeout (it is slow, and can hang on degenerate
  queries), with its time per query and the agreement rate (same hit, and
  both times within 1e-4).

Then first_contact on a real terrain mesh of about 10k faces (matplotlib's
sample DEM): a morph that never touches itself, and one that folds over
itself, against 1000 sampled frames with Moller's static test.

ipctk is not a dependency: install it for the benchmark only, outside the
repository, e.g. ``pip install --target ~/.cache/growmorph-bench/ipctk ipctk``
(the default place looked in; ``--ipctk PATH`` or ``GROWMORPH_BENCH_IPCTK``
name another). Without it the column is skipped with a note.

Run: ``python benchmarks/bench_ccd.py [--n 100000] [--repeats 5] [--ipc-n 1000]``
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from mesh3d.ccd import edge_edge, first_contact, point_triangle  # noqa: E402
from mesh3d.ccd_cases import edge_edge_queries, point_triangle_queries  # noqa: E402
from mesh3d.ccd_geom import point_triangle_distance, segment_segment_distance  # noqa: E402

DEFAULT_IPCTK = Path.home() / ".cache" / "growmorph-bench" / "ipctk"

_IPC_CHILD = r"""
import json, sys, time
sys.path.insert(0, sys.argv[1])
import numpy as np
import ipctk
q = np.load(sys.argv[2])
kind = sys.argv[3]
ccd = ipctk.TightInclusionCCD(tolerance=1e-6, max_iterations=10**6, conservative_rescaling=1.0)
fn = ccd.point_triangle_ccd if kind == "pt" else ccd.edge_edge_ccd
hits, tois = [], []
t = time.process_time()
for i in range(q.shape[1]):
    # ipctk's order: all four points at t = 0, then at t = 1
    h, toi = fn(q[0, i], q[2, i], q[4, i], q[6, i], q[1, i], q[3, i], q[5, i], q[7, i])
    hits.append(bool(h))
    tois.append(float(toi))
dt = time.process_time() - t
print(json.dumps({"hit": hits, "toi": tois, "seconds": dt}))
"""


def distance_at(kind, q, t):
    """Float distance of the primitives of queries q (8, K, 3) at times t (K,)."""
    x = [q[2 * j] + t[:, None] * (q[2 * j + 1] - q[2 * j]) for j in range(4)]
    if kind == "pt":
        return point_triangle_distance(*x)
    return segment_segment_distance(*x)


def size_of(q):
    return np.linalg.norm(q.max(axis=0) - q.min(axis=0), axis=1)


def timed(fn, q, repeats):
    times = []
    for _ in range(repeats):
        t = time.process_time()
        res = fn(*q)
        times.append(time.process_time() - t)
    return res, float(np.median(times))


def run_ipctk(path, q, kind, timeout):
    if not (Path(path) / "ipctk").exists() and not list(Path(path).glob("ipctk*.so")):
        return None, f"ipctk not found in {path}: skipped"
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "q.npy"
        np.save(f, q)
        try:
            out = subprocess.run([sys.executable, "-c", _IPC_CHILD, str(path), str(f), kind],
                                 capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return None, f"ipctk timed out after {timeout} s: skipped"
    if out.returncode != 0:
        return None, f"ipctk failed: {out.stderr.strip()[-200:]}"
    return json.loads(out.stdout), None


def bench_kind(kind, n, repeats, ipc_n, ipc_path, timeout, rng):
    gen, fn = ((point_triangle_queries, point_triangle) if kind == "pt"
               else (edge_edge_queries, edge_edge))
    q, tc = gen(rng, n)
    qm, _ = gen(rng, n, margin=1e-6)
    fn(*q[:, :1000])  # warm up
    res, t_hit = timed(fn, q, repeats)
    resm, t_miss = timed(fn, qm, repeats)
    s = size_of(q)
    fneg = (~res.hit) | (res.toi > tc + 1e-9)
    within = np.abs(res.toi - tc) <= 1e-9
    earlier = res.hit & (res.toi < tc - 1e-9)
    earlier_real = earlier & (distance_at(kind, q, np.where(earlier, res.toi, 0)) <= 1e-8 * s)
    sm = size_of(qm)
    hm = resm.hit
    real = hm & (distance_at(kind, qm, np.where(hm, resm.toi, 0)) <= 1e-8 * sm)
    fpos = hm & ~real
    row = {
        "kind": kind, "n": n, "false_neg": int(fneg.sum()), "within_1e-9": float(within.mean()),
        "earlier": int(earlier.sum()), "earlier_real": int(earlier_real.sum()),
        "max_err_not_earlier": float(np.abs(res.toi - tc)[~earlier & res.hit].max()),
        "miss_hits": int(hm.sum()), "miss_hits_real": int(real.sum()),
        "false_pos": int(fpos.sum()),
        "fp_rate": float(fpos.sum() / max(n - real.sum(), 1)),
        "us_contacts": t_hit / n * 1e6, "us_misses": t_miss / n * 1e6,
    }
    sub = np.sort(rng.choice(n, size=min(ipc_n, n), replace=False))
    ipc, note = run_ipctk(ipc_path, np.ascontiguousarray(q[:, sub]), kind, timeout)
    if ipc is not None:
        ih, it = np.array(ipc["hit"]), np.array(ipc["toi"])
        ours_h, ours_t = res.hit[sub], res.toi[sub]
        agree = (ih == ours_h) & (~ih | (np.abs(it - ours_t) <= 1e-4))
        row.update(ipc_n=len(sub), ipc_us=ipc["seconds"] / len(sub) * 1e6,
                   ipc_agree=float(agree.mean()), ipc_false_neg=int((~ih).sum()))
    row["note"] = note
    return row


def terrain(n=72):
    """matplotlib's sample DEM (Jacksboro fault) as an n x n grid mesh: 2 (n-1)**2 faces."""
    from matplotlib import cbook
    data = cbook.get_sample_data("jacksboro_fault_dem.npz")
    dem = np.asarray(data["elevation"], dtype=np.float64)[:n, :n]
    ny, nx = dem.shape
    y, x = np.mgrid[0:ny, 0:nx].astype(np.float64)
    z = (dem - dem.mean()) / (dem.max() - dem.min()) * 10
    v = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    idx = np.arange(nx * ny).reshape(ny, nx)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, :-1].ravel(), idx[1:, 1:].ravel()
    return v, np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, c], 1)])


def _timed_contact(v0, v1, f, repeats):
    """first_contact's result and the median wall and process times."""
    wall, cpu = [], []
    for _ in range(repeats):
        t, p = time.perf_counter(), time.process_time()
        c = first_contact(v0, v1, f)
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - p)
    return c, float(np.median(wall)), float(np.median(cpu))


def bench_mesh(repeats):
    v0, f = terrain()
    out = {"faces": len(f)}
    # never touching: the terrain flattens, rises by half its width's tenth and grows a bump
    v1 = v0 * [1.0, 1.0, 0.2] + [0, 0, 5.0]
    v1[:, 2] += 3 * np.exp(-((v0[:, 0] - 30) ** 2 + (v0[:, 1] - 40) ** 2) / 200)
    out["apart"] = _timed_contact(v0, v1, f, repeats)
    # folding: the right half slides over the left one, a little raised, and cuts
    # through its hills (the faces along the seam stretch)
    v2 = v0.copy()
    right = v0[:, 0] > 35.5
    v2[right] += [-25.0, 0.0, 1.5]
    out["fold"] = _timed_contact(v0, v2, f, repeats)
    # dense sampling of the fold: the first of 1000 frames with an intersection (Moller),
    # on the pairs the CCD's broad phase keeps over the whole interval
    from mesh3d.ccd import candidate_pairs
    from mesh3d.ccd_geom import triangles_intersect
    t0, t1 = v0[f], v2[f]
    lo = np.minimum(t0.min(1), t1.min(1))
    hi = np.maximum(t0.max(1), t1.max(1))
    pairs = candidate_pairs(lo, hi)
    adj = (f[pairs[:, 0]][:, :, None] == f[pairs[:, 1]][:, None, :]).any(axis=(1, 2))
    pairs = pairs[~adj]
    t = time.perf_counter()
    first = None
    for s in np.linspace(0, 1, 1000):
        x = v0 + s * (v2 - v0)
        if triangles_intersect(x[f[pairs[:, 0]]], x[f[pairs[:, 1]]]).any():
            first = float(s)
            break
    out["sampled"] = (first, time.perf_counter() - t)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="queries of each kind")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--ipc-n", type=int, default=1000, help="subsample given to ipctk")
    ap.add_argument("--ipc-timeout", type=float, default=300.0)
    ap.add_argument("--ipctk", default=os.environ.get("GROWMORPH_BENCH_IPCTK", str(DEFAULT_IPCTK)))
    ap.add_argument("--seed", type=int, default=2009)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    rows = [bench_kind(k, args.n, args.repeats, args.ipc_n, args.ipctk, args.ipc_timeout, rng)
            for k in ("pt", "ee")]
    print(f"mesh3d.ccd: {args.n} queries of each kind, median of {args.repeats} runs, "
          "process time, one thread")
    print()
    head = (f"{'kind':<6}{'false neg':>10}{'<=1e-9':>9}{'earlier':>9}{'real':>7}"
            f"{'max err':>10}{'| miss hits':>12}{'real':>7}{'false pos':>10}{'FP rate':>9}"
            f"{'us/q hit':>10}{'us/q miss':>10}")
    print(head)
    print("-" * len(head))
    for r in rows:
        print(f"{r['kind']:<6}{r['false_neg']:>10}{r['within_1e-9']:>9.4f}{r['earlier']:>9}"
              f"{r['earlier_real']:>7}{r['max_err_not_earlier']:>10.1e}{r['miss_hits']:>12}"
              f"{r['miss_hits_real']:>7}{r['false_pos']:>10}{100 * r['fp_rate']:>8.3f}%"
              f"{r['us_contacts']:>10.2f}{r['us_misses']:>10.2f}")
    print()
    print("'earlier': reported before the constructed contact (another root); 'real': of those,")
    print("the primitives are within 1e-8 of the size at the reported time (a true earlier")
    print("contact).")
    print("'miss hits': misses by 1e-6 at the constructed root reported as hits; 'real': of")
    print("those, within 1e-8 of the size at the reported time (they touch at another root).")
    print()
    print("ipctk Tight-Inclusion CCD (tolerance 1e-6, no rescaling), a subsample of the contacts:")
    for r in rows:
        if r.get("ipc_n"):
            print(f"  {r['kind']}: {r['ipc_n']} queries, {r['ipc_us']:.0f} us/query "
                  f"(ours {r['us_contacts']:.2f}), agreement {100 * r['ipc_agree']:.2f} %, "
                  f"ipctk missed {r['ipc_false_neg']}")
        else:
            print(f"  {r['kind']}: {r['note']}")
    print()
    reps = max(1, min(args.repeats, 3))
    mesh = bench_mesh(reps)
    print(f"first_contact on a real terrain mesh (matplotlib's Jacksboro DEM, {mesh['faces']} "
          f"faces), median of {reps} runs:")
    c, t, p = mesh["apart"]
    print(f"  never touching (flattens, rises, grows a bump): {c} in {t:.3f} s "
          f"(process time {p:.3f} s)")
    c, t, p = mesh["fold"]
    print("  folding (the right half slides over the left): "
          + (f"t = {c.time:.6f}, faces {c.faces}" if c else "None")
          + f" in {t:.3f} s (process time {p:.3f} s)")
    first, t = mesh["sampled"]
    print(f"  1000 sampled frames with Moller's test find the fold first at t = {first} "
          f"({t:.1f} s)")

if __name__ == "__main__":
    main()
