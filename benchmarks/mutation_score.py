"""Mutation score per module: how many deliberate mistakes do the tests catch?

For each module named, the repository (without .git) is copied into a
temporary folder, ``[tool.mutmut]`` there is narrowed to that module and the
tests that exercise it, ``mutmut run`` makes and tests every mutant, and the
table gives killed / survived / total. The working tree is never touched.

A mutant that runs past mutmut's time limit (an endless loop) counts as
killed, as mutmut counts it; "no tests" are mutants in code that no test
reaches, counted as not killed.

Usage::

    python benchmarks/mutation_score.py                 # every module below (long: hours)
    python benchmarks/mutation_score.py certificate geodesic --children 2
    python benchmarks/mutation_score.py certificate --show   # also list the survivors
    python benchmarks/mutation_score.py growing --tests tests/growmorph/test_growing.py
    python benchmarks/mutation_score.py decompose --timeout-multiplier 4  # endless loops end sooner
    python benchmarks/mutation_score.py geodesic --only '*x__share_knots*' --show  # one function

With ``--only`` only the mutants whose names match (mutmut's name globs) are
tested and counted; the module's score is that of a full run.

A run of ``certificate`` takes about ten minutes on two busy cores.
"""

import argparse
import fnmatch
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

#: module name -> (file to mutate, tests that exercise it)
MODULES = {
    "certificate_kernels": ("growmorph/_certificate_kernels.py",
                            ["tests/growmorph/test_certificate*.py"]),
    "counting_sort": ("growmorph/_counting_sort.py", ["tests/growmorph/test_counting_sort.py"]),
    "exact_contacts": ("mesh3d/exact_contacts.py", ["tests/mesh3d/test_multi_merge.py"]),
    "first_failure": ("growmorph/_first_failure.py", ["tests/growmorph/test_first_failure.py"]),
    "paths_kernel": ("growmorph/_paths_kernel.py", ["tests/growmorph/test_paths*.py"]),
    "arrangement_kernels": ("growmorph/_arrangement_kernels.py",
                            ["tests/growmorph/test_arrangement*.py",
                             "tests/growmorph/test_decompos*.py"]),
    "decomposition_kernels": ("growmorph/core_increment/_decomposition_kernels.py",
                              ["tests/growmorph/test_decompos*.py",
                               "tests/growmorph/test_core_increment.py"]),
    "growth_kernels": ("growmorph/core_increment/_growth_kernels.py",
                       ["tests/growmorph/test_growing*.py",
                        "tests/growmorph/test_growth_kernels.py"]),
    "merge_kernels": ("growmorph/core_increment/_merge_kernels.py",
                      ["tests/growmorph/test_merge*.py"]),
    "geodesic_kernels": ("growmorph/core_increment/_geodesic_kernels.py",
                         ["tests/growmorph/test_geodesic*.py"]),
    "geodesic_part": ("growmorph/core_increment/_geodesic_part.py",
                      ["tests/growmorph/test_geodesic*.py"]),
    "compound": ("growmorph/core_increment/compound.py", ["tests/growmorph/test_compound.py"]),
    "certificate": ("growmorph/certificate.py", ["tests/growmorph/test_certificate.py",
                                                  "tests/growmorph/test_certificate_rings.py",
                                                  "tests/growmorph/test_first_failure.py",
                                                  "tests/growmorph/study/test_study.py"]),
    "geodesic": ("growmorph/core_increment/geodesic.py", ["tests/growmorph/test_geodesic*.py"]),
    "core_increment": ("growmorph/core_increment/__init__.py",
                       ["tests/growmorph/test_core_increment*.py",
                        "tests/growmorph/test_auto_tries.py", "tests/growmorph/test_compound.py",
                        "tests/growmorph/test_api.py"]),
    "auto": ("growmorph/core_increment/auto.py", ["tests/growmorph/test_certificate.py",
                                                  "tests/growmorph/test_core_increment.py"]),
    "decompose": ("growmorph/core_increment/decomposition.py",
                  ["tests/growmorph/test_decompose.py",
                   "tests/growmorph/test_decomposition_known.py",
                   "tests/growmorph/test_decomposition_mutants.py",
                   "tests/growmorph/test_core_increment.py"]),
    "growing": ("growmorph/core_increment/growing.py",
                ["tests/growmorph/test_growing.py", "tests/growmorph/test_growing_known.py",
                 "tests/growmorph/test_core_increment.py"]),
    "merge": ("growmorph/core_increment/merger.py",
              ["tests/growmorph/test_merge.py", "tests/growmorph/test_merger_known.py",
               "tests/growmorph/test_core_increment.py"]),
    "geometry": ("growmorph/geometry.py", ["tests/growmorph/test_geometry.py",
                                           "tests/growmorph/test_certificate.py",
                                           "tests/growmorph/test_shapes.py",
                                           "tests/growmorph/baselines"]),
    "paths": ("growmorph/paths.py", ["tests/growmorph/test_paths*.py"]),
    "tolerance": ("growmorph/tolerance.py", ["tests/growmorph/test_geometry.py"]),
    "metrics": ("growmorph/study/metrics.py", ["tests/growmorph/study"]),
    "svg_in": ("growmorph/io/svg_in.py", ["tests/growmorph/io/test_svg_in.py",
                                          "tests/growmorph/io/test_svg_in_known.py"]),
}


def expand_tests(tests) -> list:
    """Test paths with any glob (``tests/x/test_geodesic*.py``) expanded, sorted."""
    out = []
    for t in tests:
        out += sorted(str(p.relative_to(REPO)) for p in REPO.glob(t)) if "*" in t else [t]
    return out


def narrowed_config(text: str, module: str, tests, timeout_multiplier=None) -> str:
    """pyproject.toml with [tool.mutmut] set to one module and its tests.

    ``timeout_multiplier`` (mutmut's own setting, 15 by default) bounds each
    mutant to ``(t + 1) * multiplier`` seconds of wall time, ``t`` the time
    its tests took on the unmutated code.
    """
    block = (
        "[tool.mutmut]\n"
        # both packages: a mesh3d module's tests import growmorph's errors too
        'source_paths = ["growmorph", "mesh3d"]\n'
        f'only_mutate = ["{module}"]\n'
        f"pytest_add_cli_args_test_selection = {json.dumps(expand_tests(tests))}\n"
        'pytest_add_cli_args = ["-p", "no:randomly", "-x", "-q"]\n'
    )
    if timeout_multiplier is not None:
        block += f"timeout_multiplier = {float(timeout_multiplier)}\n"
    text = re.sub(r"\[tool\.mutmut\][^\[]*", "", text)
    return text.rstrip() + "\n\n" + block


def print_survivors(work: Path) -> None:
    """Print each surviving mutant of the run in ``work`` as a diff against the code."""
    res = subprocess.run(["mutmut", "results"], cwd=work, capture_output=True, text=True)
    names = [line.split(":")[0].strip() for line in res.stdout.splitlines()
             if line.strip().endswith(": survived")]
    for mutant in names:
        diff = subprocess.run(["mutmut", "show", mutant], cwd=work, capture_output=True,
                              text=True)
        print(f"--- {mutant}\n{diff.stdout.strip()}\n", flush=True)


def matching_stats(work: Path, only) -> dict:
    """Counts like mutmut's own statistics, over the mutants matching ``only`` only."""
    res = subprocess.run(["mutmut", "results", "--all", "true"], cwd=work, capture_output=True,
                         text=True)
    keys = {"killed": "killed", "survived": "survived", "timeout": "timeout",
            "no tests": "no_tests"}
    stats = dict.fromkeys(["total", *keys.values()], 0)
    for line in res.stdout.splitlines():
        name, _, status = line.strip().rpartition(": ")
        if any(fnmatch.fnmatchcase(name, g) for g in only):
            stats["total"] += 1
            if status in keys:
                stats[keys[status]] += 1
    return stats


def _limit_memory(gigabytes: float) -> None:
    """Cap the address space of mutmut and of every mutant it forks.

    A mutant that turns a loop endless while it appends (the merge walk, say)
    grows by gigabytes a minute, long before mutmut's timeout; with the cap it
    dies of a MemoryError instead, which counts as killed, like a timeout.
    """
    limit = int(gigabytes * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))


def score(name: str, children: int, show: bool, tests=None, memory_gb: float = 3.0,
          timeout_multiplier=None, only=()) -> dict:
    module, default_tests = MODULES[name]
    tests = tests or default_tests
    with tempfile.TemporaryDirectory(prefix="growmorph-mutation-") as tmp:
        work = Path(tmp) / "repo"
        shutil.copytree(REPO, work, ignore=shutil.ignore_patterns(".git", "mutants", "out",
                                                                  "__pycache__"))
        cfg = work / "pyproject.toml"
        cfg.write_text(narrowed_config(cfg.read_text(), module, tests, timeout_multiplier))
        t0 = time.perf_counter()
        # compiled kernels run as the plain Python mutmut mutates (growmorph/_jit.py)
        env = dict(os.environ, NUMBA_DISABLE_JIT="1")
        subprocess.run(["mutmut", "run", "--max-children", str(children), *only], cwd=work,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False,
                       preexec_fn=lambda: _limit_memory(memory_gb), env=env)
        seconds = time.perf_counter() - t0
        subprocess.run(["mutmut", "export-cicd-stats"], cwd=work, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, check=False)
        stats_file = work / "mutants" / "mutmut-cicd-stats.json"
        stats = json.loads(stats_file.read_text()) if stats_file.exists() else {}
        if only:
            stats = matching_stats(work, only)
        if show:
            print_survivors(work)
    stats["seconds"] = seconds
    return stats


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("modules", nargs="*", default=list(MODULES), choices=list(MODULES))
    ap.add_argument("--children", type=int, default=2, help="mutants tested at once")
    ap.add_argument("--show", action="store_true", help="list the surviving mutants")
    ap.add_argument("--memory", type=float, default=3.0, metavar="GB",
                    help="address space allowed to each mutant (default 3 GB)")
    ap.add_argument("--timeout-multiplier", type=float, metavar="X",
                    help="a mutant may run X times as long as its tests on the real code "
                         "(plus X seconds) before it counts as a timeout (mutmut's default: "
                         "15); 4 is plenty and keeps endless loops from taking minutes each")
    ap.add_argument("--tests", nargs="+", metavar="PATH",
                    help="run these tests instead of the module's own (e.g. to score an "
                         "older test set)")
    ap.add_argument("--only", nargs="+", default=(), metavar="GLOB",
                    help="test only the mutants whose names match, e.g. "
                         "'*x__share_knots*' (see mutmut results for the names)")
    args = ap.parse_args(argv)
    if shutil.which("mutmut") is None:
        sys.exit("mutmut is not installed: pip install mutmut")
    print(f"{'module':<12} {'mutants':>8} {'killed':>8} {'survived':>9} {'timeout':>8} "
          f"{'no tests':>9} {'score':>7} {'minutes':>8}")
    for name in args.modules:
        s = score(name, args.children, args.show, args.tests, args.memory,
                  args.timeout_multiplier, args.only)
        total = s.get("total", 0)
        killed = s.get("killed", 0) + s.get("timeout", 0)
        pct = 100.0 * killed / total if total else float("nan")
        print(f"{name:<12} {total:>8} {s.get('killed', 0):>8} {s.get('survived', 0):>9} "
              f"{s.get('timeout', 0):>8} {s.get('no_tests', 0):>9} {pct:>6.1f}% "
              f"{s['seconds'] / 60:>8.1f}", flush=True)


if __name__ == "__main__":
    main()
