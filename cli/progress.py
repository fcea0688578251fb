"""One progress line on stderr while a run lasts: only on a terminal, only after a second.

A daemon thread redraws ``cardinal: 3/10 inputs, iceland.geojson: checking (4 s)``
twice a second, from the first second of the run on, when stderr is a
terminal and ``-q`` is not given; nothing at all otherwise (a pipe, a file, a
CI log).  The commands say what they are doing (:func:`now`); the line is
wiped when the run ends (:func:`finish`, called by the one error boundary in
``cli.main``), so the terminal keeps only the run's own messages.  The
library's long calls run numpy, which lets the thread draw.
"""

from __future__ import annotations

import os
import shutil
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager


# seconds before the line appears (the tests shorten it through the environment)
def _delay() -> float:
    try:
        return max(0.0, float(os.environ.get("CARDINAL_PROGRESS_DELAY", "1.0")))
    except ValueError:
        return 1.0


DELAY = _delay()
PERIOD = 0.5  # seconds between redraws


class Progress:
    """The progress line of one run: inputs done out of ``total``, and the step under way."""

    def __init__(self, total: int, quiet: bool) -> None:
        self.total = total
        self.count = 0
        self.label = ""
        self.counted = True  # the line begins with the inputs read
        self.start = time.monotonic()
        stream = sys.stderr
        self.enabled = not quiet and stream is not None and stream.isatty()
        self.drawn = False
        self.held = False  # not drawn while the user types (points from a terminal)
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread: threading.Thread | None = None
        if self.enabled:
            self._thread = threading.Thread(target=self._run, name="cardinal-progress", daemon=True)
            self._thread.start()

    def step(self) -> None:
        """One more input done."""
        self.count += 1

    def line(self) -> str:
        """The line as drawn now."""
        parts = [f"{self.count}/{self.total} inputs"] if self.total > 1 and self.counted else []
        if self.label:
            parts.append(self.label)
        seconds = int(time.monotonic() - self.start)
        return f"cardinal: {', '.join(parts) or 'working'} ({seconds} s)"

    def _run(self) -> None:
        if self._stop.wait(DELAY):
            return
        while True:
            width = max(_columns() - 1, 20)
            with self._lock:
                if self._stop.is_set():
                    return
                if not self.held:
                    try:
                        sys.stderr.write("\r" + self.line()[:width] + "\033[K")
                        sys.stderr.flush()
                    except (OSError, ValueError):  # the terminal went away
                        return
                    self.drawn = True
            if self._stop.wait(PERIOD):
                return

    def wipe(self) -> None:
        """Wipe the line if it is drawn (the caller holds the lock)."""
        if self.drawn:
            try:
                sys.stderr.write("\r\033[K")
                sys.stderr.flush()
            except (OSError, ValueError):
                pass
            self.drawn = False

    def done(self) -> None:
        """Stop drawing and wipe the line."""
        self._stop.set()
        with self._lock:
            self.wipe()


def _columns() -> int:
    """The width of stderr's terminal (stdout may be a file), else 80."""
    try:
        columns = os.get_terminal_size(sys.stderr.fileno()).columns
    except (OSError, ValueError, AttributeError):
        columns = 0
    return columns or shutil.get_terminal_size().columns  # a terminal of no size: 80


_current: Progress | None = None


def begin(total: int, quiet: bool) -> Progress:
    """The run's progress line (one per run; a second call keeps the first)."""
    global _current
    if _current is None:
        _current = Progress(total, quiet)
    return _current


def now(label: str, counted: bool = True) -> None:
    """Say what the run is doing now (shown on the line, if there is one); ``counted``:
    after the inputs read so far (a label that counts for itself says False)."""
    if _current is not None:
        _current.label = label
        _current.counted = counted


def _shown() -> Progress | None:
    """The run's line, if it is drawn at all."""
    line = _current
    return line if line is not None and line.enabled else None


@contextmanager
def wiped() -> Iterator[None]:
    """Write to stderr with the line out of the way (it is drawn again on the next tick)."""
    line = _shown()
    if line is None:
        yield
        return
    with line._lock:
        line.wipe()
        yield


@contextmanager
def held() -> Iterator[None]:
    """No line while the block runs (reading points typed at the terminal: the line would
    be drawn over what the user types); it is drawn again after."""
    line = _shown()
    if line is None:
        yield
        return
    with line._lock:
        line.wipe()
        line.held = True
    try:
        yield
    finally:
        line.held = False


def writing() -> None:
    """The output is being written: the line ends first unless stdout is a regular file.

    On a terminal the output would follow the line; on a pipe it goes on to a
    reader that may print it on this terminal (``| head``), where the next redraw
    would land in the middle of it, and the first line of it after the stale one.
    """
    import stat

    now("writing")
    try:
        to_file = sys.stdout is not None and stat.S_ISREG(os.fstat(sys.stdout.fileno()).st_mode)
    except (OSError, ValueError, AttributeError):  # no descriptor (a test's stream): a pipe
        to_file = False
    if not to_file:
        finish()


def finish() -> None:
    """End the run's line, if any."""
    global _current
    if _current is not None:
        _current.done()
        _current = None
