"""Failures become one line on stderr and an exit code, here and nowhere else."""

from __future__ import annotations

import os
import sys

import click

from .inputs import InputError
from .output import OutputError

USAGE, REQUIRE = 2, 1


class UsageProblem(Exception):
    """A combination of options that cannot work (exit 2)."""


def say(message: str) -> None:
    """One line on stderr, prefixed with the program name (nothing when stderr is closed)."""
    try:
        click.echo(f"cardinal: {' '.join(message.split())}", err=True)
    except BrokenPipeError:
        pass


def closed_pipe() -> int:
    """The reader of our output went away (``| head``): stop quietly with exit 0.

    A closed pipe is how a shell says "enough", not an error, so that
    ``set -o pipefail`` recipes keep working.  Whatever is still buffered for
    stdout goes to the null device, or Python would complain at exit.
    """
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # no real stdout (a test runner): nothing is buffered
        pass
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
