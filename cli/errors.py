"""Failures become one line on stderr and an exit code, here and nowhere else."""

from __future__ import annotations

import re

import click

from .files import OutputError
from .read.model import InputError

USAGE, REQUIRE = 2, 1


class UsageProblem(Exception):
    """A combination of options that cannot work (exit 2)."""


# the library's parameter names, in the command line's words
_TERMS = {
    "points": "coordinates",
    "tension": "the tension",
    "bias_value": "the bias",
    "given_tangents": "the given tangents (tx, ty)",
    "ends='paper'": "--ends paper",
    "spacing": "--spacing",
    "tolerance": "--tolerance",
    "n": "--per-segment",
    "segments": "the curve's control points",
}
_PARAMETER = re.compile(r"`([^`]+)`")
_NUMPY_REPR = re.compile(r"np\.(?:float|int)\d*\(([^()]*)\)")


def user_terms(message: str) -> str:
    """A library message in the command line's terms: options and words, no numpy reprs.

    >>> user_terms("`segments` must be finite, got np.float64(inf)")
    "the curve's control points must be finite, got inf"
    """
    message = _NUMPY_REPR.sub(r"\1", message)
    return _PARAMETER.sub(lambda m: _TERMS.get(m[1], m[1]), message)


def say(message: str) -> None:
    """One line on stderr, prefixed with the program name (nothing when stderr is unusable).

    Unprintables (a line end in a file name, a terminal escape) are escaped
    before the line is made one line, so that they stay visible.
    """
    from .names import shown_text
    from .progress import wiped

    try:
        with wiped():  # the progress line, if drawn, gives way and comes back below
            click.echo(f"cardinal: {' '.join(shown_text(message).split())}", err=True)
    except OSError:  # stderr closed or full: nowhere left to say it
        pass


class Stopped(BaseException):
    """A signal asked the run to stop (``SIGINT``, ``SIGTERM``, ``SIGHUP``).

    A ``BaseException``, as ``KeyboardInterrupt`` is: it passes every handler of
    ordinary failures, and the cleanups on its way (a partial file) still run.
    """

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def stop_on(signum: int, frame: object) -> None:
    """The signal handler: stop where the program is, cleaning up on the way out."""
    raise Stopped(signum)


def closed_pipe() -> int:
    """The reader of our output went away (``| head``): stop quietly with exit 0.

    A closed pipe is how a shell says "enough", not an error, so that
    ``set -o pipefail`` recipes keep working.  Whatever is still buffered for
    stdout goes to the null device, or Python would complain at exit.
    """
    from .output import drop_stdout

    drop_stdout()
    return 0


def report_failure(exc: BaseException) -> int:
    """Print ``exc`` as one line for people; the exit code is 2."""
    if isinstance(exc, InputError | OutputError | UsageProblem):
        say(str(exc))
    elif isinstance(exc, MemoryError):
        say("out of memory; the input is too large for this machine")
    elif isinstance(exc, ValueError):
        say(str(exc) or type(exc).__name__)
    else:
        say(f"internal error: {type(exc).__name__}: {exc} (rerun with --debug for details)")
    return USAGE
