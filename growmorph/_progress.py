"""A small terminal progress bar for long renders (stderr, only on a terminal)."""

import sys
import time


class Progress:
    """``with Progress(total, "GIF") as p: ... p.update()``; silent unless ``enabled``.

    ``enabled=None`` shows the bar when stderr is a terminal.
    """

    def __init__(self, total: int, label: str, enabled=None, stream=None):
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else bool(enabled)
        self.total = max(int(total), 1)
        self.label = label
        self.done = 0
        self._last = 0.0

    def __enter__(self):
        return self

    def update(self, n: int = 1):
        self.done += n
        now = time.monotonic()
        if self.enabled and (now - self._last > 0.1 or self.done >= self.total):
            self._last = now
            width = 30
            filled = int(width * self.done / self.total)
            self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] "
                              f"{self.done}/{self.total}")
            self.stream.flush()

    def __exit__(self, *exc):
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()
        return False
