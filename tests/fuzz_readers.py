"""Coverage-guided fuzz target for the input readers (atheris; not collected by pytest).

Every input is read with each ``--input-format`` (auto, csv, json, geojson);
the closed override and ``--tangents given`` are chosen from a checksum of the
bytes, so a crash replays from its file alone.  The bytes are also read back
through a kind of file chosen the same way (a regular file, a symlink, a FIFO,
a pipe named ``/dev/fd/N``).  Signals need a process of their own: they are
in the hypothesis suite (``tests/test_fuzz_inputs.py``), not here.  ``cli.read.model.InputError`` is
the only failure allowed: any other exception is a crash.

Run it (``atheris==3.0.0``, the last release with a wheel for Python 3.11)::

    .venv/bin/pip install atheris==3.0.0
    mkdir -p build/fuzz-corpus build/fuzz-crashes
    .venv/bin/python tests/fuzz_readers.py -max_total_time=120 -timeout=20 \
        -rss_limit_mb=3072 -artifact_prefix=build/fuzz-crashes/ build/fuzz-corpus samples

A crash file goes to ``tests/regressions/`` (``tests/test_fuzz_inputs.py``
replays every file there through :func:`read_every_way` and the command line).
"""

from __future__ import annotations

import sys
import zlib
from typing import Any

FORMATS = ("auto", "csv", "json", "geojson")
CLOSED = (None, True, False)


def options_for(data: bytes) -> list[Any]:
    """The ReadOptions to try on ``data``: each format, one closed/tangents choice."""
    from cli.read.model import ReadOptions

    key = zlib.crc32(data)
    closed, tangents = CLOSED[key % 3], bool(key // 3 % 2)
    return [ReadOptions(input_format=f, closed=closed, need_tangents=tangents) for f in FORMATS]


def read_every_way(data: bytes, source: str = "fuzz.csv") -> list[str]:
    """Read ``data`` with every option set; the outcome of each, ``ok`` or the message.

    Raises whatever the readers raise other than ``InputError`` (a crash).
    """
    from cli.read import read_input
    from cli.read.model import InputError

    outcomes = []
    for options in options_for(data):
        try:
            curves = read_input(source, data, options)
        except InputError as exc:
            text = str(exc)
            if "\n" in text or not text.startswith(f"{source}:"):
                raise AssertionError(f"bad message: {text!r}") from None
            outcomes.append(text)
        else:
            assert curves, "a successful read gives at least one curve"
            outcomes.append("ok")
    return outcomes


KINDS = ("file", "symlink", "fifo", "pipe")


def read_through(data: bytes, kind: str) -> bytes:
    """``data`` as the command line reads it from a file of ``kind``: a regular file, a
    symlink to one, a FIFO or a pipe named ``/dev/fd/N`` (both fed by a thread)."""
    import os
    import tempfile
    import threading

    from cli.pipeline import read_bytes

    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "in.csv")
        feeder = None
        if kind in ("file", "symlink"):
            with open(os.path.join(folder, "real.csv"), "wb") as out:
                out.write(data)
            os.symlink("real.csv", path) if kind == "symlink" else os.rename(
                os.path.join(folder, "real.csv"), path
            )
        elif kind == "fifo":
            os.mkfifo(path)
            feeder = threading.Thread(target=lambda: open(path, "wb").write(data), daemon=True)
        else:
            r, w = os.pipe()
            path = f"/dev/fd/{r}"
            feeder = threading.Thread(target=lambda: (os.write(w, data), os.close(w)), daemon=True)
        if feeder is not None:
            feeder.start()
        try:
            return read_bytes(path)
        finally:
            if kind == "pipe":
                os.close(r)


def _one_input(data: bytes) -> None:
    read_every_way(data)
    # the file-system side: the same bytes come back through every kind of file
    kind = KINDS[zlib.crc32(data) // 7 % len(KINDS)]
    assert read_through(data, kind) == data, kind


def main() -> None:
    # imported here, not at the top: pytest's doctest collection imports this module
    import atheris
    import numpy  # noqa: F401 - loaded before instrumenting: only cli/ is instrumented

    with atheris.instrument_imports(include=["cli"]):
        import cli.read.csv
        import cli.read.geojson
        import cli.read.json  # noqa: F401

    atheris.Setup(sys.argv, _one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
