"""A study's rows on disk while it runs, and read back to resume it.

The checkpoint is the study's CSV (the format of :meth:`Table.to_csv`),
appended to as chunks finish and flushed each time, so a study killed at any
moment (the machine, the scheduler, an impatient user) leaves every row that
had arrived. Reading it back types the cells again (numbers, booleans, empty
cells as ``None``) and drops a last line cut short by the kill.
"""

import csv
import io
import re

from ..io.atomic import write_text

__all__ = ["CheckpointWriter", "read_rows"]

#: Columns that hold text whatever they look like (a pair may be named "17").
TEXT_COLUMNS = ("pair", "method", "status")
_INTEGER = re.compile(r"[+-]?\d+")


def _cell(text: str):
    """A CSV cell as the value :func:`~growmorph.study.compare.compare` had written."""
    if text == "":
        return None
    if text in ("True", "False"):
        return text == "True"
    if _INTEGER.fullmatch(text):
        return int(text)
    try:
        return float(text)  # str(float) round-trips exactly, "nan" included
    except ValueError:
        return text


def read_rows(path) -> tuple:
    """The rows of a (possibly partial) study CSV: ``(columns, rows)``.

    A file that does not exist has no rows. A last line without its newline
    was cut short while being written and is dropped, as is any line whose
    cells do not match the header.
    """
    try:
        with open(path, newline="", encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        return (), []
    if text and not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]
    reader = csv.reader(io.StringIO(text))
    header = next(reader, None)
    if not header:
        return (), []
    rows = []
    for cells in reader:
        if len(cells) != len(header):
            continue
        rows.append({k: (v if k in TEXT_COLUMNS else _cell(v)) for k, v in zip(header, cells)})
    return tuple(header), rows


class CheckpointWriter:
    """Append rows to a study CSV as they arrive: ``with CheckpointWriter(path, cols) as w``.

    The file starts with the header and ``rows`` (the rows a resumed study
    keeps); it is written whole first (atomically), then appended to, and
    flushed after each :meth:`write`.
    """

    def __init__(self, path, columns, rows=()):
        self.path = path
        self.columns = list(columns)
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=self.columns, extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow(_cells(row, self.columns))
        write_text(buf.getvalue(), path)
        self._file = None
        self._writer = None

    def __enter__(self):
        self._file = open(self.path, "a", newline="", encoding="utf-8")
        self._writer = csv.DictWriter(self._file, fieldnames=self.columns,
                                      extrasaction="ignore")
        return self

    def write(self, rows):
        for row in rows:
            self._writer.writerow(_cells(row, self.columns))
        self._file.flush()  # a killed study keeps what had arrived

    def __exit__(self, *exc):
        self._file.close()
        return False


def _cells(row, columns):
    return {k: ("" if row.get(k) is None else row.get(k)) for k in columns}
