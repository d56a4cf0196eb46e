"""The one way growmorph writes a file: atomically, and never over the wrong thing.

Every output (SVG, JSON, GIF, PNG, the editor's projects, recovery copies
and screenshots) goes through :func:`write_bytes` or :func:`write_text`:

- ``"-"`` writes to standard output;
- a symbolic link is written through: its target gets the new content and
  the link stays a link;
- a device, a pipe or another non-regular file is opened and written
  directly (``/dev/null``, a FIFO), never replaced by a plain file;
- a regular file is written to a temporary file in the same folder, then
  renamed over the old one, so a failed write leaves the old file as it
  was and no temporary file behind. A new file gets the usual permissions
  (``0666`` less the umask); a replaced one keeps its permissions;
- a path that is one of the ``inputs`` (the same file by
  :func:`os.path.samefile`, so hard links and other spellings count too)
  is refused, and so is a folder or a path whose folder does not exist,
  each with one line saying what to do (:class:`~growmorph.errors.WriteError`).
"""

import os
import secrets
import stat
import sys
from pathlib import Path

from ..errors import WriteError

__all__ = ["STDOUT", "check_target", "is_stdout", "write_bytes", "write_text"]

#: The output name that means standard output.
STDOUT = "-"


def is_stdout(path) -> bool:
    """Whether ``path`` names standard output (``"-"``)."""
    return isinstance(path, (str, os.PathLike)) and os.fspath(path) == STDOUT


def _same_file(a: str, b) -> bool:
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError, TypeError):  # either side missing or not a path
        return False


def check_target(path, inputs=()) -> str:
    """Check that ``path`` can be written; return the real path written to.

    Called by the writers, and by the command line before a slow morph so
    that a wrong output name fails at once.

    Raises
    ------
    WriteError
        ``path`` is one of ``inputs``, a folder, or in a folder that does
        not exist.
    """
    if is_stdout(path):
        return STDOUT
    name = os.fspath(path)
    if not name:
        raise WriteError("an output file name is empty; give a file name such as morph.svg")
    real = os.path.realpath(name)  # through symbolic links, dangling ones too
    for source in inputs:
        if source is not None and not is_stdout(source) and _same_file(real, source):
            raise WriteError(f"refusing to write {name}: it is the input {os.fspath(source)}; "
                             "give the output another name")
    if os.path.isdir(real):
        raise WriteError(f"cannot write {name}: it is a folder; "
                         "give the name of a file inside it")
    folder = os.path.dirname(real) or "."
    if not os.path.isdir(folder):
        shown = os.path.dirname(name) or folder
        what = "is not a folder" if os.path.exists(folder) else "does not exist"
        raise WriteError(f"cannot write {name}: the folder {shown} {what}; "
                         "create it first or write somewhere else")
    return real


def _message(name: str, err: OSError) -> str:
    reason = err.strerror or str(err)
    if err.errno in (13, 1):  # EACCES, EPERM
        return f"cannot write {name}: {reason}; choose a folder you can write to"
    if err.errno == 28:  # ENOSPC
        return f"cannot write {name}: {reason}; free some space or write elsewhere"
    return f"cannot write {name}: {reason}"


def _write_stdout(data: bytes):
    out = sys.stdout
    buffer = getattr(out, "buffer", None)
    if buffer is not None:
        out.flush()
        buffer.write(data)
        buffer.flush()
    else:  # a replaced sys.stdout without a byte layer
        out.write(data.decode("utf-8", errors="replace"))
        out.flush()


def _write_in_place(real: str, data: bytes):
    """Write a device or a pipe directly: it cannot be replaced, only written to."""
    with open(real, "wb", buffering=0) as f:
        view = memoryview(data)
        while view:
            view = view[f.write(view):]


def _write_replacing(real: str, data: bytes, mode):
    folder, base = os.path.split(real)
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
    for _ in range(100):
        tmp = os.path.join(folder, f".{base}.{secrets.token_hex(4)}.tmp")
        try:
            fd = os.open(tmp, flags, 0o666)  # the umask applies, as for any new file
            break
        except FileExistsError:
            continue
    else:
        raise FileExistsError(f"no free temporary name next to {real}")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            if mode is not None:
                os.fchmod(f.fileno(), mode)  # a replaced file keeps its permissions
            os.fsync(f.fileno())
        os.replace(tmp, real)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def write_bytes(data: bytes, path, inputs=()):
    """Write ``data`` to ``path`` (see the module's notes); return ``path``.

    Parameters
    ----------
    data : bytes
    path : str or path-like
        The file to write, or ``"-"`` for standard output.
    inputs : iterable of path-like
        Files that must not be overwritten (the inputs of the command).

    Returns
    -------
    pathlib.Path or str
        ``path`` as a :class:`~pathlib.Path`, or ``"-"``.

    Raises
    ------
    WriteError
        The file cannot be written; the message names it and says why.
    """
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise TypeError(f"data: expected bytes, got {type(data).__name__}")
    real = check_target(path, inputs)
    name = os.fspath(path)
    try:
        if real == STDOUT:
            _write_stdout(bytes(data))
            return STDOUT
        try:
            st = os.stat(real)
        except FileNotFoundError:
            st = None
        if st is not None and not stat.S_ISREG(st.st_mode):
            _write_in_place(real, bytes(data))
        else:
            _write_replacing(real, bytes(data),
                             None if st is None else stat.S_IMODE(st.st_mode))
    except OSError as err:
        raise WriteError(_message(name, err)) from err
    return Path(path)


def write_text(text: str, path, inputs=()):
    """Write ``text`` as UTF-8 to ``path``; see :func:`write_bytes`."""
    if not isinstance(text, str):
        raise TypeError(f"text: expected str, got {type(text).__name__}")
    return write_bytes(text.encode("utf-8"), path, inputs)
