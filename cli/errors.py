"""Failures become one line on stderr and an exit code, here and nowhere else."""

from __future__ import annotations

import click

from .inputs import InputError
from .output import OutputError

USAGE, REQUIRE = 2, 1


class UsageProblem(Exception):
    """A combination of options that cannot work (exit 2)."""


def say(message: str) -> None:
    """One line on stderr, prefixed with the program name."""
    click.echo(f"cardinal: {' '.join(message.split())}", err=True)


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
