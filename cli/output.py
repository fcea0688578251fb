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


class OutputError(Exception):
    """A refused or failed output; the message is one line for people."""


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(path: str, chunks: Iterable[bytes | bytearray]) -> None:
    """Write ``chunks`` to ``path`` via a temporary sibling and ``os.replace``.

    A symlink is followed (its target is replaced); a FIFO or a device such as
    ``/dev/null`` is written directly, since renaming over it would replace it.
    A replaced file keeps its permission bits; a new one gets ``0666 & ~umask``.
    """
    try:
        mode = os.stat(path).st_mode
    except OSError:
        mode = None
    if mode is not None and not stat.S_ISREG(mode):
        # opened by its own name: /dev/stdout on a pipe resolves to no file at all
        _write_special(path, Path(path), chunks)
        return
    target = Path(os.path.realpath(path))
    # a file that is there keeps its permissions, and one we may not write is not replaced
    # (as a shell's > would refuse it; renaming over it would not ask)
    mode = 0o666 & ~_umask() if mode is None else stat.S_IMODE(mode) & 0o777
    if target.exists() and not os.access(target, os.W_OK):
        raise OutputError(f"{path}: cannot write: Permission denied")
    folder = target.parent if str(target.parent) else Path(".")
    try:
        fd, tmp = _partial(folder, target.name)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror}") from None
    try:
        with os.fdopen(fd, "wb") as out:
            for chunk in chunks:
                out.write(chunk)
        os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(exc, OSError):
            raise OutputError(f"{path}: cannot write: {exc.strerror}") from None
        raise


def _partial(folder: Path, name: str) -> tuple[int, str]:
    """A new file ``.<name>.<random>.cardinal-partial`` in ``folder``, mode 0600.

    What ``tempfile.mkstemp`` does, without its import (a few ms of start-up).
    """
    for _ in range(100):
        path = os.path.join(folder, f".{name}.{os.urandom(6).hex()}{PARTIAL}")
        try:
            return os.open(path, os.O_RDWR | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o600), path
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no free temporary name", str(folder))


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


def write_output(path: str, chunks: Iterable[bytes | bytearray]) -> None:
    """Write to stdout for ``-``, to the descriptor a ``/dev/fd`` name names, else atomically.

    ``-o /dev/stdout`` is stdout itself, wherever it goes: renaming over the
    file a shell redirected stdout to would drop what others wrote there.
    """
    fd = 1 if path == "-" else _open_descriptor(path)
    if fd == 1:
        if sys.stdout is None:
            raise OutputError("stdout is closed; name a file with -o")
        out = sys.stdout.buffer
        for chunk in chunks:
            out.write(chunk)
        out.flush()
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
        write_atomic(path, chunks)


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
    made by :func:`make_folder` once there is a file to write.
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
