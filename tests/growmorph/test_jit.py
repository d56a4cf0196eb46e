"""The compiled-loop settings: a cold cache is announced once, a warm one loads silently."""

import os
import subprocess
import sys
import textwrap


def test_a_cold_cache_is_announced_once_and_a_warm_one_not_at_all(tmp_path):
    # a kernel of its own in a fresh folder: compiled on the first run, loaded after
    (tmp_path / "tiny_kernel.py").write_text(textwrap.dedent("""
        from growmorph._jit import kernel
        def _twice(x):
            return 2.0 * x
        twice = kernel(_twice)
    """))
    script = textwrap.dedent("""
        import sys
        from growmorph._jit import announce_compiling
        announce_compiling()
        announce_compiling()        # a second call adds no second line
        import tiny_kernel
        print(tiny_kernel.twice(1.5), tiny_kernel.twice(2.5))
    """)
    env = dict(os.environ, PYTHONPATH=str(tmp_path), NUMBA_DISABLE_JIT="0")
    runs = [subprocess.run([sys.executable, "-c", script], env=env, cwd=tmp_path,
                           capture_output=True, text=True, timeout=300) for _ in range(2)]
    assert [r.returncode for r in runs] == [0, 0], runs[0].stderr
    assert runs[0].stdout.split() == ["3.0", "5.0"] == runs[1].stdout.split()
    assert runs[0].stderr.count("compiling") == 1
    assert "compiling" not in runs[1].stderr


def test_a_closed_stream_loses_the_notice_not_the_compilation():
    import io

    from growmorph._jit import _FirstCompile

    stream = io.StringIO()
    stream.close()
    listener = _FirstCompile(stream, "compiling")
    listener.on_start(None)  # no error
    assert listener.said
    listener = _FirstCompile(None, "compiling")  # None: standard error at that moment
    swapped = io.StringIO()
    old, sys.stderr = sys.stderr, swapped
    try:
        listener.on_start(None)
        listener.on_start(None)  # once only
    finally:
        sys.stderr = old
    assert swapped.getvalue() == "compiling\n"
