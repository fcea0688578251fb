"""Files replaced atomically inside an open folder, the names of ``--out-dir`` files, and
:class:`OutputError` (a refused or failed output).

A file is written to a temporary sibling ``.<name>.<random>.cardinal-partial``
and renamed over its name with ``os.replace`` once complete, so a killed or
failed run leaves the old file (or none), never a partial one; a partial file
left by ``kill -9`` is never read or reused.  Everything is relative to a
folder opened once, when the run starts: what stands at a name is looked at
without following it at write time, the partial file is made ``O_EXCL |
O_NOFOLLOW``, and the rename replaces whatever link was put there, so nothing
swapped in during the run can make a write leave the folder.  This protects
against the process dying, not against power loss (no fsync).
"""

from __future__ import annotations

import errno
import os
import re
import stat
from collections.abc import Iterable, Iterator

from .names import quote

PARTIAL = ".cardinal-partial"
NAME_BYTES = 255  # the longest file name (one path component) of common file systems
MAX_NAME = 120
# what a stem may keep: letters and digits of any script, "_", ".", "-"
_UNSAFE = re.compile(r"[^\w.-]+")


WRITE = 1 << 20  # bytes a write gathers at least, but for the last


class OutputError(Exception):
    """A refused or failed output; the message is one line for people."""


def coalesced(chunks: Iterable[bytes | bytearray]) -> Iterator[bytes | bytearray]:
    """``chunks`` gathered into writes of :data:`WRITE` bytes or more: the same bytes.

    A collection's writers give a piece or two per curve; written one by one,
    each is a call and a copy through an 8 KB buffer (0.15 s for the 20,000
    pieces of 10,000 features, 0.05 s gathered).  A piece is copied as it
    comes, so a writer may reuse a buffer it has given; a large one is
    written as it is.
    """
    held = bytearray()
    for chunk in chunks:
        if len(chunk) >= WRITE:
            if held:
                yield held
                held = bytearray()
            yield chunk
            continue
        held += chunk
        if len(held) >= WRITE:
            yield held
            held = bytearray()
    if held:
        yield held


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def open_folder(folder: str, shown: str, *, created: bool = False) -> int:
    """The folder as a descriptor; one this run ``created`` must not be a link by now."""
    flags = os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC | (os.O_NOFOLLOW if created else 0)
    try:
        return os.open(folder, flags)
    except OSError as exc:
        raise OutputError(f"{shown}: cannot write: {exc.strerror}") from None


def replace_in(folder: int, name: str, shown: str, chunks: Iterable[bytes | bytearray]) -> None:
    """Write ``name`` in the open ``folder`` atomically, never following a link there.

    What stands at ``name`` now: a file keeps its permission bits, and one the
    user may not write is refused (as a shell's ``>`` would; renaming over it
    would not ask); a symlink is replaced, not followed; a folder is refused.
    """
    try:
        there = os.stat(name, dir_fd=folder, follow_symlinks=False)
    except FileNotFoundError:
        there = None
    except OSError as exc:
        raise OutputError(f"{shown}: cannot write: {exc.strerror}") from None
    mode = 0o666 & ~_umask()
    if there is not None and stat.S_ISDIR(there.st_mode):
        raise OutputError(f"{shown}: cannot write: Is a directory")
    if there is not None and stat.S_ISREG(there.st_mode):
        if not os.access(name, os.W_OK, dir_fd=folder):
            raise OutputError(f"{shown}: cannot write: Permission denied")
        mode = stat.S_IMODE(there.st_mode) & 0o777
    try:
        fd, tmp = _partial(folder, name)
    except OSError as exc:
        raise OutputError(f"{shown}: cannot write: {exc.strerror}") from None
    try:
        with os.fdopen(fd, "wb") as out:
            for chunk in coalesced(chunks):
                out.write(chunk)
            os.fchmod(out.fileno(), mode)
        os.replace(tmp, name, src_dir_fd=folder, dst_dir_fd=folder)
    except BaseException as exc:
        try:
            os.unlink(tmp, dir_fd=folder)
        except OSError:
            pass
        if isinstance(exc, OSError) and not isinstance(exc, BrokenPipeError):
            raise OutputError(f"{shown}: cannot write: {exc.strerror}") from None
        raise


def _partial(folder: int, name: str) -> tuple[int, bytes]:
    """A new file ``.<name>.<random>.cardinal-partial`` in ``folder``, mode 0600.

    What ``tempfile.mkstemp`` does, without its import (a few ms of start-up),
    relative to the open folder and never through a link.  A long ``name`` is
    cut so that the partial name keeps within the 255 bytes a file name may have.
    """
    base = os.fsencode(name)[: NAME_BYTES - len(b"..") - 12 - len(PARTIAL)]
    flags = os.O_RDWR | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC
    for _ in range(100):
        tmp = b"." + base + b"." + os.urandom(6).hex().encode() + PARTIAL.encode()
        try:
            return os.open(tmp, flags, 0o600, dir_fd=folder), tmp
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no free temporary name", name)


class OutFolder:
    """``--out-dir``: made (as ``mkdir -p``) and opened when the run starts, before any read.

    Its files are written by name relative to the open folder (:func:`replace_in`),
    so a link put in place of the folder, or at a target, during the run changes
    nothing.  A folder this run made and left empty is removed again.
    """

    def __init__(self, out_dir: str) -> None:
        self.shown = out_dir
        self.created = False
        if not os.path.isdir(out_dir):
            if os.path.lexists(out_dir):
                raise OutputError(f"{out_dir}: not a folder")
            try:
                os.makedirs(out_dir)
            except OSError as exc:
                reason = exc.strerror
                raise OutputError(f"{out_dir}: cannot create the folder: {reason}") from None
            self.created = True
        self.fd = open_folder(out_dir, out_dir, created=self.created)
        self.written = 0

    def write(self, name: str, chunks: Iterable[bytes | bytearray]) -> None:
        replace_in(self.fd, name, os.path.join(self.shown, name), chunks)
        self.written += 1

    def close(self) -> None:
        os.close(self.fd)
        if self.created and not self.written:
            try:
                os.rmdir(self.shown)
            except OSError:
                pass


def safe_stem(source: str) -> str:
    """A file name stem from an input name that cannot leave the output folder.

    >>> safe_stem("data/Grèce 2.csv"), safe_stem("../../x"), safe_stem(".."), safe_stem("-")
    ('Grèce_2', 'x', 'curve', 'stdin')
    """
    base = "stdin" if source == "-" else os.path.basename(source.replace("\\", "/"))
    stem = base.rsplit(".", 1)[0] if "." in base.lstrip(".") else base
    stem = _UNSAFE.sub("_", stem).strip("._") or "curve"
    return stem[:MAX_NAME]


def out_dir_names(sources: list[str], suffix: str) -> tuple[list[str | None], list[str]]:
    """The file name of each input in the output folder, and the refusals.

    The second of two inputs with the same stem gets None and a one-line
    message; the others keep their names (every input is tried).
    """
    seen: dict[str, str] = {}
    names: list[str | None] = []
    refused: list[str] = []
    for source in sources:
        shown = "<stdin>" if source == "-" else source
        name = safe_stem(source) + suffix
        if name in seen:
            refused.append(
                f"{shown}: same output name {quote(name)} as {seen[name]}; rename one input"
            )
            names.append(None)
            continue
        seen[name] = shown
        names.append(name)
    return names, refused
