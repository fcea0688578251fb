"""Input curves: the data model, the errors, the limits, and the reader dispatch.

Notation: ``p`` points ``(n, 2)``, ``m`` given tangents ``(n, 2)``, ``t``
tension per point ``(n,)``; bias is per segment (entry ``i`` sets the segment
leaving point ``i``).

Decisions shared by every format:

* Format: ``auto`` reads JSON when the first non-blank byte is ``[`` or ``{``
  (GeoJSON when it is an object whose ``type`` is a GeoJSON type), else text.
* Closed: the ``closed`` option wins; else what the input says (JSON
  ``"closed"``, Polygon rings); else a last point equal to the first.  A closed
  curve loses that closing duplicate, from every per-point array too; an open
  one (forced or explicit ``"closed": false``) keeps it.
* Too few points counts distinct points as :func:`spline.build` does (repeats
  dropped, wrap-around included): 2 for an open curve, 3 for a closed one.
* Names: the input's, else the file stem (``<stdin>`` -> ``stdin``), numbered
  ``stem-1, stem-2, ...`` when several curves are unnamed; holes are
  ``<polygon>-hole-1, ...``; clashes get ``-2``, ``-3``, ... appended.
* ``--x``/``--y`` name CSV columns: given with a JSON or GeoJSON input they
  could not take effect, and the input is refused.
* Errors are :class:`InputError`, one line naming the file and the place.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import PurePath

import numpy as np
from numpy.typing import NDArray

from .names import clean_name, unique

Array = NDArray[np.float64]

MAX_INPUT_BYTES = 1 << 30  # 1 GiB: the caller checks with check_size before reading
MAX_POINTS = 20_000_000  # points per input, all curves together
MAX_LINES = 25_000_000  # lines of text, or JSON arrays, checked before parsing
MAX_COLUMNS = 1000  # fields per text row
MAX_DEPTH = 64  # JSON nesting
FORMATS = ("auto", "csv", "json", "geojson")


@dataclass(eq=False)
class InputCurve:
    """One curve read from the input, validated and ready for :func:`spline.build`."""

    name: str
    points: Array
    closed: bool
    tangents: Array | None
    tension: Array | None
    bias: Array | None
    source: str
    place: str


@dataclass(eq=False)
class ReadOptions:
    """What the command line says about the input."""

    input_format: str = "auto"
    x: str | None = None
    y: str | None = None
    closed: bool | None = None
    need_tangents: bool = False


class InputError(Exception):
    """Bad input; ``str(err)`` is the whole one-line message.

    ``place`` is ``None``, a text position ``"3"`` or ``"3:2"`` (line, column;
    ``InputCurve.place``'s ``"line 3"`` too), or a JSON path ``"$.features[0]"``.
    """

    def __init__(self, source: str, place: str | None, message: str):
        if place is not None and place.startswith("line "):
            place = place[5:]
        self.source, self.place = source, place
        self.message = message.replace("\n", "\\n")
        where = source.replace("\n", "\\n")
        if place is None:
            text = f"{where}: {self.message}"
        elif place.startswith("$"):
            text = f"{where}: {place}: {self.message}"
        else:
            text = f"{where}:{place}: {self.message}"
        super().__init__(text)


@dataclass
class Raw:
    """A curve as a reader found it, before names, closing and counts.

    ``where`` is the error place of the curve; ``hole`` is ``(index of the
    outer ring's Raw, hole number)`` for a Polygon hole.
    """

    points: Array
    where: str
    name: str | None = None
    closed: bool | None = None
    tangents: Array | None = None
    tension: Array | None = None
    bias: Array | None = None
    hole: tuple[int, int] | None = None


def quote(text: str) -> str:
    """``repr`` of ``text`` cut to 40 characters, safe to put in a message."""
    return repr(text[:40]) + ("..." if len(text) > 40 else "")


def check_size(source: str, nbytes: int) -> None:
    """Raise :class:`InputError` when an input of ``nbytes`` is over the limit."""
    if nbytes > MAX_INPUT_BYTES:
        raise InputError(
            source, None, f"{nbytes} bytes, more than the limit of {MAX_INPUT_BYTES} (1 GiB)"
        )


def _line_of(data: bytes, offset: int) -> str:
    return str(data.count(b"\n", 0, offset) + 1)


def _decode(source: str, data: bytes) -> str:
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise InputError(source, "1", "UTF-16 text (byte order mark); save it as UTF-8")
    nul = data.find(b"\x00")
    if nul >= 0:
        raise InputError(source, _line_of(data, nul), f"binary data (NUL byte at offset {nul})")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        bad = data[exc.start]
        raise InputError(
            source, _line_of(data, exc.start), f"not UTF-8 (byte 0x{bad:02x} at offset {exc.start})"
        ) from None


def read_input(source: str, data: bytes, options: ReadOptions) -> list[InputCurve]:
    """Read every curve of one input; ``source`` names it in messages."""
    if options.input_format not in FORMATS:
        raise InputError(source, None, f"unknown input format {quote(options.input_format)}")
    text = _decode(source, data)
    if text.startswith("\ufeff"):
        text, data = text[1:], data[3:]
    if not data.strip():
        raise InputError(source, None, "empty input")
    fmt = options.input_format
    if fmt == "auto":
        fmt = "json" if data.lstrip()[:1] in (b"[", b"{") else "csv"
    # the readers import this module's model, and each command needs one: import
    # them here, only the one the input needs
    if fmt == "csv":
        from . import read_csv

        raws = read_csv.read(source, data, text, options)
    else:
        from . import read_geojson, read_json

        if options.x is not None or options.y is not None:
            flag = "--x" if options.x is not None else "--y"
            raise InputError(source, None, f"{flag} names a CSV column; this input is JSON")
        doc = read_json.parse(source, data, text, fast=fmt == "json")
        geo = fmt == "geojson" or (
            options.input_format == "auto" and read_geojson.is_geojson(doc.value)
        )
        raws = read_geojson.read(doc, options) if geo else read_json.read(doc, options)
    return finish(source, raws, options)


def _stem(source: str) -> str:
    if source == "<stdin>":
        return "stdin"
    return PurePath(source).stem or "curve"


def finish(source: str, raws: list[Raw], options: ReadOptions) -> list[InputCurve]:
    """Names, closing and point counts: the readers' curves made :class:`InputCurve`."""
    total = sum(len(r.points) for r in raws)
    if total > MAX_POINTS:
        raise InputError(source, None, f"{total} points, more than the limit of {MAX_POINTS}")
    stem = clean_name(_stem(source))
    unnamed = sum(r.name is None and r.hole is None for r in raws)
    used: set[str] = set()
    names: list[str] = []
    curves = []
    k = 0
    for raw in raws:
        if raw.hole is not None:
            base = f"{names[raw.hole[0]]}-hole-{raw.hole[1]}"
        elif raw.name is None:
            k += 1
            base = stem if unnamed == 1 else f"{stem}-{k}"
        else:
            base = clean_name(raw.name)
        names.append(unique(base, used))
        curves.append(_curve(source, raw, names[-1], options))
    return curves


def _distinct(p: Array, closed: bool) -> int:
    """Distinct points as :func:`spline.build` keeps them."""
    if len(p) == 0:
        return 0
    step = (p[1:, 0] != p[:-1, 0]) | (p[1:, 1] != p[:-1, 1])
    if not closed:
        return 1 + int(np.count_nonzero(step))
    kept = p[np.concatenate([[True], step])]
    return 1 + int(np.count_nonzero((kept[1:, 0] != kept[0, 0]) | (kept[1:, 1] != kept[0, 1])))


def _drop_last(a: Array | None) -> Array | None:
    return None if a is None else a[:-1]


def _curve(source: str, raw: Raw, name: str, options: ReadOptions) -> InputCurve:
    p, m, t, b = raw.points, raw.tangents, raw.tension, raw.bias
    loops = len(p) >= 2 and bool(np.all(p[-1] == p[0]))
    closed = options.closed if options.closed is not None else raw.closed
    closed = loops if closed is None else closed
    if closed and loops:
        p, m, t, b = p[:-1], _drop_last(m), _drop_last(t), _drop_last(b)
    need = 3 if closed else 2
    k = _distinct(p, closed)
    if k < need:
        kind = "a closed" if closed else "an open"
        plural = "" if k == 1 else "s"
        raise InputError(
            source,
            raw.where,
            f"curve {quote(name)} has {k} distinct point{plural}; "
            f"{kind} curve needs at least {need}",
        )
    place = raw.where if raw.where.startswith("$") else f"line {raw.where}"
    return InputCurve(name, p, closed, m, t, b, source, place)
