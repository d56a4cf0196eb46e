"""The one writer: atomic, through links, never over an input, a device or a folder."""

import os
import stat
import threading

import pytest

from growmorph.errors import GrowmorphError, WriteError
from growmorph.io import atomic
from growmorph.io.atomic import check_target, write_bytes, write_text


@pytest.fixture
def umask_022():
    old = os.umask(0o022)
    yield
    os.umask(old)


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_a_new_file_gets_the_umask_permissions(tmp_path, umask_022):
    path = write_text("hello", tmp_path / "a.svg")
    assert path.read_text() == "hello"
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    os.umask(0o077)
    assert stat.S_IMODE(write_bytes(b"x", tmp_path / "b.png").stat().st_mode) == 0o600


def test_a_replaced_file_keeps_its_permissions_and_leaves_no_temporary(tmp_path, umask_022):
    path = tmp_path / "a.json"
    path.write_text("old")
    path.chmod(0o640)
    write_text("new", path)
    assert path.read_text() == "new" and stat.S_IMODE(path.stat().st_mode) == 0o640
    assert leftovers(tmp_path) == []


def test_a_failed_write_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "a.svg"
    path.write_text("old")

    def refuse(src, dst):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(atomic.os, "replace", refuse)
    with pytest.raises(WriteError, match=r"cannot write .*a\.svg: Permission denied"):
        write_text("new", path)
    assert path.read_text() == "old" and leftovers(tmp_path) == []


def test_a_symlink_is_written_through(tmp_path):
    target = tmp_path / "real.svg"
    target.write_text("old")
    link = tmp_path / "link.svg"
    link.symlink_to(target)
    write_text("new", link)
    assert link.is_symlink() and target.read_text() == "new"
    dangling = tmp_path / "dangling.svg"
    dangling.symlink_to(tmp_path / "not-yet.svg")
    write_text("made", dangling)
    assert dangling.is_symlink() and (tmp_path / "not-yet.svg").read_text() == "made"


def test_a_full_disk_is_one_line_and_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "a.gif"
    path.write_bytes(b"old")

    def full(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "fsync", full)
    with pytest.raises(WriteError) as err:
        write_bytes(b"new", path)
    assert str(err.value) == (f"cannot write {path}: No space left on device; "
                              "free some space or write elsewhere")
    assert path.read_bytes() == b"old" and leftovers(tmp_path) == []


def read_pipe(fifo):
    """Start reading ``fifo`` in a thread; ``join()`` returns what came through."""
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    reader.start()

    def join():
        reader.join(10)
        return got[0] if got else None

    return join


def test_a_pipe_is_written_not_replaced(tmp_path):
    # A pipe stands for every file that is not a regular one (devices such as /dev/null
    # take the same path; the tests never touch the real ones, which a bug would replace).
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    join = read_pipe(fifo)
    write_bytes(b"through the pipe", fifo)
    assert join() == b"through the pipe" and stat.S_ISFIFO(os.stat(fifo).st_mode)
    link = tmp_path / "link"
    link.symlink_to(fifo)  # through a link to it, too
    join = read_pipe(fifo)
    write_text("again", link)
    assert join() == b"again" and stat.S_ISFIFO(os.stat(fifo).st_mode) and link.is_symlink()
    assert leftovers(tmp_path) == []


def test_dash_is_standard_output(capsysbinary, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert write_text("<svg/>", "-") == "-"
    assert capsysbinary.readouterr().out == b"<svg/>"
    assert not (tmp_path / "-").exists()


def test_an_input_is_never_overwritten(tmp_path, monkeypatch):
    source = tmp_path / "in.svg"
    source.write_text("input")
    (tmp_path / "hard.svg").hardlink_to(source)
    (tmp_path / "sub").mkdir()
    monkeypatch.chdir(tmp_path / "sub")
    for spelling in (source, "../in.svg", tmp_path / "hard.svg"):
        with pytest.raises(WriteError, match="refusing to write .*it is the input"):
            write_text("output", spelling, inputs=[str(source)])
    assert source.read_text() == "input"
    write_text("output", tmp_path / "out.svg", inputs=[source, None, "-"])  # others are fine


def test_a_folder_or_a_missing_folder_is_one_clear_line(tmp_path):
    with pytest.raises(WriteError) as err:
        write_text("x", tmp_path)
    assert str(err.value) == (f"cannot write {tmp_path}: it is a folder; "
                              "give the name of a file inside it")
    with pytest.raises(WriteError) as err:
        write_text("x", tmp_path / "missing" / "x.svg")
    msg = str(err.value)
    assert f"the folder {tmp_path / 'missing'} does not exist" in msg and ".tmp" not in msg
    (tmp_path / "file").write_text("")
    with pytest.raises(WriteError, match="the folder .*file is not a folder"):
        check_target(tmp_path / "file" / "x.svg")
    # A WriteError is a GrowmorphError (one line in the CLI) and an OSError.
    assert isinstance(err.value, GrowmorphError) and isinstance(err.value, OSError)


def test_wrong_data_types_are_refused(tmp_path):
    with pytest.raises(TypeError):
        write_bytes("text", tmp_path / "a")
    with pytest.raises(TypeError):
        write_text(b"bytes", tmp_path / "a")
    assert not (tmp_path / "a").exists()
