"""A progress line on stderr: only on a terminal, only once a batch passes a second."""

from __future__ import annotations

import sys
import time


class Progress:
    """Counts inputs; draws ``n/total`` on stderr after the first second."""

    def __init__(self, total: int, quiet: bool) -> None:
        self.total = total
        self.count = 0
        self.start = time.monotonic()
        self.enabled = not quiet and total > 1 and sys.stderr.isatty()
        self.drawn = False

    def step(self) -> None:
        self.count += 1
        if self.enabled and time.monotonic() - self.start > 1.0:
            sys.stderr.write(f"\rcardinal: {self.count}/{self.total} inputs")
            sys.stderr.flush()
            self.drawn = True

    def done(self) -> None:
        if self.drawn:
            sys.stderr.write("\n")
            sys.stderr.flush()
