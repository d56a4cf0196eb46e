"""Studies on a Dask cluster (a LocalCluster of 2 workers), and the command's --scheduler."""

import csv
import os
import signal
import socket
import sys
from concurrent.futures import Executor

import pytest
from distributed import Client, LocalCluster  # the dev extra's: missing, it fails, never skips

from growmorph.cli import main
from growmorph.study import cluster as study_cluster
from growmorph.study.checkpoint import read_rows
from growmorph.study.compare import compare
from growmorph.study.dispatch import slots_of

from ...conftest import square
from .test_scheduling import same_rows

METHODS = ["perimeter", "linear"]
METRICS = ["crossings", "travel", "area"]


@pytest.fixture(scope="module")
def threads_cluster():
    """Two workers as threads of this process, reached over TCP like a real cluster."""
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp://",
                      host="127.0.0.1", dashboard_address="127.0.0.1:0") as lc:
        yield lc


@pytest.fixture
def study(dev_pairs):
    pairs = dev_pairs[:8]
    pairs.insert(2, {"name": "apart", "source": square(), "target": square(9, 9)})
    return pairs


@pytest.fixture
def serial(study):
    return compare(study, METHODS, frames=11, metrics=METRICS, progress=False)


def test_a_dask_cluster_gives_the_serial_table(threads_cluster, study, serial):
    with Client(threads_cluster, set_as_default=False) as client:
        executor = client.get_executor()
        assert slots_of(executor) == 2
        table = compare(study, METHODS, frames=11, metrics=METRICS, progress=False,
                        executor=executor, chunk_size=2)
    assert same_rows(table.rows, serial.rows, table.columns)
    assert {r["status"] for r in table if r["pair"] == "apart"} == {"NoOverlapError", "ok"}


class KillsADaskWorker(Executor):
    """Delegates to a Dask executor; kills a worker process when the 5th task is sent."""

    _max_workers = 2  # a window of 4 tasks in flight

    def __init__(self, client):
        self.inner = client.get_executor()
        self.pids = client.run(os.getpid)  # worker address -> pid
        self.submitted = 0
        self.killed = None

    def submit(self, fn, *args, **kwargs):
        self.submitted += 1
        if self.submitted == 5:  # one task is back, three are on the workers
            self.killed = next(iter(self.pids.values()))
            os.kill(self.killed, signal.SIGKILL)
        return self.inner.submit(fn, *args, **kwargs)


def test_a_dask_worker_killed_mid_study_loses_no_rows(study, serial):
    # real worker processes (one thread each), restarted by their nannies
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0") as lc, \
            Client(lc, set_as_default=False) as client:
        engine = KillsADaskWorker(client)
        table = compare(study, METHODS, frames=11, metrics=METRICS, progress=False,
                        executor=engine, chunk_size=1)
        assert engine.killed is not None
        with pytest.raises(ProcessLookupError):
            os.kill(engine.killed, 0)  # that worker is gone
    assert same_rows(table.rows, serial.rows, table.columns)


def _pairs_file(tmp_path, pairs):
    import json

    import numpy as np

    path = tmp_path / "pairs.json"
    path.write_text(json.dumps({"pairs": [
        {"name": p["name"], "source": np.asarray(p["source"]).tolist(),
         "target": np.asarray(p["target"]).tolist()} for p in pairs]}))
    return path


def _results(folder):
    with open(folder / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: v for k, v in r.items() if k != "seconds"} for r in rows]


def test_the_command_runs_on_a_scheduler(threads_cluster, study, tmp_path, capsys):
    pairs = _pairs_file(tmp_path, study[:4])
    common = ["compare", str(pairs), "--methods", "perimeter,linear", "--metrics",
              "crossings,travel"]
    assert main([*common, "--out", str(tmp_path / "here")]) == 0
    assert main([*common, "--out", str(tmp_path / "dask"), "--scheduler",
                 threads_cluster.scheduler_address, "--chunk-size", "1"]) == 0
    assert _results(tmp_path / "dask") == _results(tmp_path / "here")
    assert len(_results(tmp_path / "dask")) == 8
    # a resume finds every row done and runs none again
    capsys.readouterr()
    assert main([*common, "--out", str(tmp_path / "dask"), "--resume", "--workers", "2"]) == 0
    assert "resuming from" in capsys.readouterr().err
    assert _results(tmp_path / "dask") == _results(tmp_path / "here")


def test_a_resumed_command_runs_what_is_left(study, tmp_path, capsys):
    pairs = _pairs_file(tmp_path, study[:3])
    out = tmp_path / "study"
    args = ["compare", str(pairs), "--methods", "perimeter,linear", "--metrics", "crossings",
            "--out", str(out)]
    assert main(args) == 0
    whole = _results(out)
    text = (out / "results.csv").read_text().splitlines(keepends=True)
    (out / "results.csv").write_text("".join(text[:3]) + text[3][:5])  # killed while writing
    kept_seconds = [r["seconds"] for r in read_rows(out / "results.csv")[1]]
    capsys.readouterr()
    assert main([*args, "--resume"]) == 0
    assert "2 finished rows there" in capsys.readouterr().err
    assert _results(out) == whole
    assert [r["seconds"] for r in read_rows(out / "results.csv")[1][:2]] == kept_seconds


def test_an_interrupted_command_keeps_its_rows_for_the_resume(study, tmp_path, monkeypatch,
                                                               capsys):
    from growmorph.study import rows as study_rows

    pairs = _pairs_file(tmp_path, study[:3])
    out = tmp_path / "study"
    args = ["compare", str(pairs), "--methods", "perimeter,linear", "--metrics", "crossings",
            "--out", str(out)]
    assert main([*args, "--out", str(tmp_path / "whole")]) == 0
    real, calls = study_rows.morph, []

    def interrupted(*a, **k):
        calls.append(1)
        if len(calls) == 4:
            raise KeyboardInterrupt  # the user stops the study at the 4th row
        return real(*a, **k)

    monkeypatch.setattr(study_rows, "morph", interrupted)
    with pytest.raises(KeyboardInterrupt):
        main(args)
    assert len(read_rows(out / "results.csv")[1]) == 2  # the first pair's rows were kept
    capsys.readouterr()
    calls.clear()
    monkeypatch.setattr(study_rows, "morph", lambda *a, **k: calls.append(1) or real(*a, **k))
    assert main([*args, "--resume"]) == 0
    assert len(calls) == 4 and "2 finished rows there" in capsys.readouterr().err
    assert _results(out) == _results(tmp_path / "whole")


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _error_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_an_unreachable_scheduler_is_one_line_with_the_address_and_the_fix(
        study, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(study_cluster, "CONNECT_SECONDS", 0.5)
    pairs = _pairs_file(tmp_path, study[:1])
    address = f"tcp://127.0.0.1:{_free_port()}"
    assert main(["compare", str(pairs), "--out", str(tmp_path / "s"),
                 "--scheduler", address]) == 1
    line = _error_line(capsys)
    assert line.startswith(f"growmorph: error: cannot reach the Dask scheduler at {address}")
    assert "dask scheduler" in line and f"dask worker {address}" in line


def test_a_scheduler_without_workers_says_so(study, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(study_cluster, "CONNECT_SECONDS", 0.5)
    pairs = _pairs_file(tmp_path, study[:1])
    with LocalCluster(n_workers=0, processes=False, protocol="tcp://", host="127.0.0.1",
                      dashboard_address="127.0.0.1:0") as lc:
        assert main(["compare", str(pairs), "--out", str(tmp_path / "s"),
                     "--scheduler", lc.scheduler_address]) == 1
        line = _error_line(capsys)
    assert f"the Dask scheduler at {lc.scheduler_address} has no workers" in line
    assert f"dask worker {lc.scheduler_address}" in line


def test_without_distributed_the_command_says_what_to_install(study, tmp_path, monkeypatch,
                                                              capsys):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails
    pairs = _pairs_file(tmp_path, study[:1])
    assert main(["compare", str(pairs), "--out", str(tmp_path / "s"),
                 "--scheduler", "tcp://127.0.0.1:8786"]) == 1
    line = _error_line(capsys)
    assert "'distributed' package is not installed" in line
    assert "pip install 'growmorph[cluster]'" in line


@pytest.mark.parametrize("argv, message", [
    (["--scheduler", "http://host:8786"], "unknown protocol http://"),
    (["--scheduler", "tcp://host:99999"], "port 99999 is out of range"),
    (["--scheduler", "tcp://two words"], "is not a scheduler address"),
    (["--scheduler", "tcp://host:8786", "--workers", "2"], "not allowed with argument"),
    (["--chunk-size", "0"], "argument --chunk-size"),
])
def test_the_scheduling_options_are_checked_when_read(tmp_path, capsys, argv, message):
    with pytest.raises(SystemExit) as exit_:
        main(["compare", str(tmp_path / "pairs.json"), *argv])
    assert exit_.value.code == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("address", ["tcp://host:8786", "host:8786", "tls://10.1.2.3:8786",
                                      "tcp://[::1]:8786", "scheduler"])
def test_addresses_dask_takes_are_taken(address):
    assert study_cluster.check_address(address) == address
