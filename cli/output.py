"""Where ``-o`` output goes, decided when the run starts: stdout, a descriptor, a device, a file.

:class:`Destination` looks at the path once, before any input is read: a
symlink there is followed then (its target is what gets written); ``-``,
``/dev/stdout`` and ``/dev/fd/N`` write to that descriptor (so a shell's
redirection keeps what others wrote there); a FIFO or a device is opened for
writing as it is, and must still be one at write time (``O_NOFOLLOW``); a file
is replaced atomically in its folder, opened now (:mod:`cli.files`).
"""

from __future__ import annotations

import os
import re
import stat
import sys
from collections.abc import Iterable

from .files import OutputError, coalesced

Chunks = Iterable[bytes | bytearray]
_FD = re.compile(r"/dev/fd/([0-9]+)|/proc/self/fd/([0-9]+)|/dev/std(out|err)")


def descriptor_of(path: str) -> int | None:
    """The descriptor that ``-``, ``/dev/stdout``, ``/dev/fd/N`` or ``/proc/self/fd/N`` names."""
    if path == "-":
        return 1
    match = _FD.fullmatch(path)
    if match is None:
        return None
    if match[3]:
        return 1 if match[3] == "out" else 2
    return int(match[1] or match[2])


class Destination:
    """One ``-o`` output: looked at now, written later, closed at the end."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.fd = descriptor_of(path)
        self.special: str | None = None  # a FIFO or a device, by its real name
        self.folder: int | None = None  # the open folder of a file
        self.name = ""
        if self.fd is not None:
            return
        real = os.path.realpath(path)  # the links that are there now
        try:
            mode = os.stat(real).st_mode
        except OSError:
            mode = None
        if mode is not None and stat.S_ISDIR(mode):
            raise OutputError(f"{path}: cannot write: Is a directory")
        if mode is not None and not stat.S_ISREG(mode):
            self.special = real
            return
        from .files import open_folder

        self.folder = open_folder(os.path.dirname(real) or ".", path)
        self.name = os.path.basename(real)

    def write(self, chunks: Chunks) -> None:
        """Write ``chunks``; a file is replaced whole or not at all."""
        if self.fd == 1:
            _to_stdout(chunks)
        elif self.fd is not None:
            _to_descriptor(os.dup(self.fd), self.path, chunks)
        elif self.special is not None:
            _to_special(self.special, self.path, chunks)
        else:
            from .files import replace_in

            assert self.folder is not None
            replace_in(self.folder, self.name, self.path, chunks)

    def close(self) -> None:
        if self.folder is not None:
            os.close(self.folder)
            self.folder = None


def _to_stdout(chunks: Chunks) -> None:
    if sys.stdout is None:
        raise OutputError("stdout is closed; name a file with -o")
    out = sys.stdout.buffer
    try:
        for chunk in coalesced(chunks):
            out.write(chunk)
        out.flush()
    except BrokenPipeError:
        raise  # the reader left: the boundary stops quietly
    except OSError as exc:  # a full disk behind a redirection, say
        drop_stdout()
        raise OutputError(f"<stdout>: cannot write: {exc.strerror}") from None


def _to_special(real: str, shown: str, chunks: Chunks) -> None:
    """A FIFO or a device, still one now: no link may have taken its place."""
    try:
        fd = os.open(real, os.O_WRONLY | os.O_NOFOLLOW | os.O_CLOEXEC)
    except OSError as exc:
        raise OutputError(f"{shown}: cannot write: {exc.strerror}") from None
    if stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise OutputError(f"{shown}: cannot write: it was replaced by a file during the run")
    _to_descriptor(fd, shown, chunks)


def _to_descriptor(fd: int, shown: str, chunks: Chunks) -> None:
    try:
        with os.fdopen(fd, "wb") as handle:
            for chunk in coalesced(chunks):
                handle.write(chunk)
    except BrokenPipeError:
        raise  # a FIFO's reader left, as on stdout
    except OSError as exc:
        raise OutputError(f"{shown}: cannot write: {exc.strerror}") from None


def drop_stdout() -> None:
    """What stdout still buffers goes to the null device: the exit would fail to write it."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def write_output(path: str, chunks: Chunks, destination: Destination | None = None) -> None:
    """Write ``chunks`` to ``path``, through the ``destination`` taken at the start if given."""
    target = Destination(path) if destination is None else destination
    try:
        target.write(chunks)
    finally:
        if destination is None:
            target.close()


def refuse_overwriting_inputs(output: str, inputs: Iterable[str]) -> None:
    """``-o`` naming one of the inputs would destroy it: refuse."""
    if output == "-" or not os.path.exists(output):
        return
    target = os.stat(output)
    for name in inputs:
        if name == "-":
            try:
                same = os.path.samestat(os.fstat(0), target)  # stdin redirected from it
            except OSError:
                same = False
        else:
            same = os.path.exists(name) and os.path.samefile(name, output)
        if same:
            raise OutputError(f"{output}: refusing to overwrite an input file")
