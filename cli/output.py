"""Where output goes: stdout or an atomically replaced file, and safe names.

A file is written to a temporary sibling named ``.<name>.cardinal-partial-*``
and renamed over the target with ``os.replace`` once complete, so a killed or
failed run leaves the old file (or none), never a partial one.  A stale
partial file left by ``kill -9`` is never read or reused: each run makes a new
one.  This protects against the process dying, not against power loss.
"""

from __future__ import annotations

import errno
import os
import re
import stat
import sys
from collections.abc import Iterable
from pathlib import Path

PARTIAL = ".cardinal-partial"
_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")
MAX_NAME = 120
NAME_BYTES = 255  # the longest file name (one path component) of common file systems


class OutputError(Exception):
    """A refused or failed output; the message is one line for people."""


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def resolved(path: str) -> str:
    """Where ``-o path`` will write, decided before anything is read.

    A symlink that is there now is followed (its target is replaced, as the
    README says); one that appears later is not: the write replaces it.
    ``-``, ``/dev/fd`` names, FIFOs and devices stay as they are.
    """
    if path == "-" or _open_descriptor(path) is not None:
        return path
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):
            return path
    except OSError:
        pass
    return os.path.realpath(path)


def write_atomic(path: str, chunks: Iterable[bytes | bytearray], target: str | None = None) -> None:
    """Write ``chunks`` to ``path`` via a temporary sibling and ``os.replace``.

    ``target`` is :func:`resolved` of ``path``, taken at the start of the run
    (by default now).  A FIFO or a device such as ``/dev/null`` is written
    directly, since renaming over it would replace it.  The rest is decided at
    write time, on the final name, in the folder opened once (:func:`_replace_in`).
    """
    final = resolved(path) if target is None else target
    try:
        mode = os.stat(final, follow_symlinks=False).st_mode
    except OSError:
        mode = None
    if mode is not None and not (stat.S_ISREG(mode) or stat.S_ISLNK(mode)):
        # opened by its own name: /dev/stdout on a pipe resolves to no file at all
        _write_special(path, Path(final), chunks)
        return
    target_path = Path(final)
    folder = _open_folder(str(target_path.parent), path)
    try:
        _replace_in(folder, target_path.name, path, chunks)
    finally:
        os.close(folder)


def _open_folder(folder: str, shown: str) -> int:
    try:
        return os.open(folder, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
    except OSError as exc:
        raise OutputError(f"{shown}: cannot write: {exc.strerror}") from None


def _replace_in(folder: int, name: str, shown: str, chunks: Iterable[bytes | bytearray]) -> None:
    """Write ``name`` in the open ``folder`` atomically, never following a link there.

    What sits at ``name`` is looked at now, without following it: a file keeps
    its permission bits, and one the user may not write is refused (as a
    shell's ``>`` would; renaming over it would not ask); a symlink is
    replaced, not followed, so a link made there during the run cannot send the
    output elsewhere; a folder is refused.  The partial file is made with
    ``O_EXCL | O_NOFOLLOW`` in the same folder and renamed over ``name``.
    """
    try:
        there = os.stat(name, dir_fd=folder, follow_symlinks=False)
    except FileNotFoundError:
        there = None
    except OSError as exc:
        raise OutputError(f"{shown}: cannot write: {exc.strerror}") from None
    mode = 0o666 & ~_umask()
    if there is not None and stat.S_ISDIR(there.st_mode):
        raise OutputError(f"{shown}: cannot write: Is a folder")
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
            for chunk in chunks:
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
    """An output folder opened once (``mkdir -p`` first): its files are written by name.

    Every file is decided at write time relative to the open folder
    (:func:`_replace_in`), so nothing swapped in during the run, a symlink at a
    target or in place of the folder, can make a write leave it.
    """

    def __init__(self, out_dir: str) -> None:
        make_folder(out_dir)
        self.shown = out_dir
        self.fd = _open_folder(out_dir, out_dir)

    def write(self, name: str, chunks: Iterable[bytes | bytearray]) -> None:
        _replace_in(self.fd, name, os.path.join(self.shown, name), chunks)

    def close(self) -> None:
        os.close(self.fd)


def _write_special(path: str, target: Path, chunks: Iterable[bytes | bytearray]) -> None:
    try:
        with open(target, "wb") as out:
            for chunk in chunks:
                out.write(chunk)
    except BrokenPipeError:
        raise  # a FIFO's reader left, as on stdout: the boundary stops quietly
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror}") from None


_FD = re.compile(r"/dev/fd/([0-9]+)|/proc/self/fd/([0-9]+)|/dev/std(out|err)")


def _open_descriptor(path: str) -> int | None:
    """The descriptor that ``/dev/stdout``, ``/dev/fd/N`` or ``/proc/self/fd/N`` names."""
    match = _FD.fullmatch(path)
    if match is None:
        return None
    if match[3]:
        return 1 if match[3] == "out" else 2
    return int(match[1] or match[2])


def drop_stdout() -> None:
    """What stdout still buffers goes to the null device: the exit would fail to write it."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def write_output(path: str, chunks: Iterable[bytes | bytearray], target: str | None = None) -> None:
    """Write to stdout for ``-``, to the descriptor a ``/dev/fd`` name names, else atomically.

    ``-o /dev/stdout`` is stdout itself, wherever it goes: renaming over the
    file a shell redirected stdout to would drop what others wrote there.
    """
    fd = 1 if path == "-" else _open_descriptor(path)
    if fd == 1:
        if sys.stdout is None:
            raise OutputError("stdout is closed; name a file with -o")
        out = sys.stdout.buffer
        try:
            for chunk in chunks:
                out.write(chunk)
            out.flush()
        except BrokenPipeError:
            raise
        except OSError as exc:  # a full disk behind a redirection, say
            drop_stdout()
            raise OutputError(f"<stdout>: cannot write: {exc.strerror}") from None
    elif fd is not None:
        try:
            with os.fdopen(os.dup(fd), "wb") as handle:
                for chunk in chunks:
                    handle.write(chunk)
        except BrokenPipeError:
            raise
        except OSError as exc:
            raise OutputError(f"{path}: cannot write: {exc.strerror}") from None
    else:
        write_atomic(path, chunks, target)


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


def safe_stem(source: str) -> str:
    """A file name stem from an input name that cannot leave the output folder."""
    base = "stdin" if source == "-" else os.path.basename(source.replace("\\", "/"))
    stem = base.rsplit(".", 1)[0] if "." in base.lstrip(".") else base
    stem = _UNSAFE.sub("_", stem).strip("._") or "curve"
    return stem[:MAX_NAME]


def out_dir_targets(out_dir: str, sources: list[str], suffix: str) -> list[str]:
    """One path per input inside ``out_dir``; two inputs with one stem are refused.

    Something else than a folder at ``out_dir`` is refused; a missing one is
    made by :class:`OutFolder` once there is a file to write.  The names are
    checked here; where they land is decided again at write time.
    """
    folder = Path(out_dir)
    if (folder.exists() or folder.is_symlink()) and not folder.is_dir():
        raise OutputError(f"{out_dir}: not a folder")
    seen: dict[str, str] = {}
    targets = []
    root = folder.resolve()
    for source in sources:
        stem = safe_stem(source)
        if stem in seen:
            shown = "<stdin>" if source == "-" else source
            raise OutputError(
                f"{shown}: same output name {stem + suffix!r} as {seen[stem]}; rename one input"
            )
        seen[stem] = "<stdin>" if source == "-" else source
        target = folder / (stem + suffix)
        if target.resolve().parent != root:
            raise OutputError(f"{source}: output name {stem!r} leaves {out_dir}")
        targets.append(str(target))
    return targets


def make_folder(out_dir: str) -> None:
    """Create ``out_dir`` and its parents when missing, as ``mkdir -p``."""
    try:
        Path(out_dir).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{out_dir}: cannot create the folder: {exc.strerror}") from None
