"""Entry point of the ``cardinal`` console script."""

from __future__ import annotations


def main() -> None:
    """Run the command line (the commands land with the command-line issue)."""
    raise SystemExit("cardinal: the command line is not built yet")
