"""Reading inputs: one entry point, :func:`read_input`, and the format dispatch.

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

from typing import TYPE_CHECKING

from ..names import quote
from .finish import finish
from .model import FORMATS, Curves, Feature, InputCurve, InputError, Raw, ReadOptions

if TYPE_CHECKING:
    from . import json

__all__ = ["Curves", "InputCurve", "InputError", "ReadOptions", "read_input"]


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


def read_input(source: str, data: bytes, options: ReadOptions) -> Curves:
    """Read every curve of one input; ``source`` names it in messages.

    The result is a list of the curves; its ``left_out`` holds the errors of
    the curves of a collection that were left out (:func:`.finish.finish`).
    """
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
    # each input needs one reader: import only that one
    if fmt == "csv":
        from . import csv

        raws = csv.read(source, data, text, options)
    else:
        from . import json

        if options.x is not None or options.y is not None:
            flag = "--x" if options.x is not None else "--y"
            raise InputError(source, None, f"{flag} names a CSV column; this input is JSON")
        doc = json.parse(source, data, text, fast=fmt == "json")
        try:
            raws, features, members = _read_json(doc, fmt, options)
            again = doc.unread()
        except InputError:
            if doc.lists is None:
                raise
            again = True
        if again:  # a position list parsed at once stood where a reader took none, or a
            # reader failed: read again as json.loads gives it, for what it is and says
            doc = json.parse(source, data, text, fast=False, at_once=False)
            raws, features, members = _read_json(doc, fmt, options)
        curves = finish(source, raws, options, features)
        curves.members = members
        return curves
    return finish(source, raws, options)


def _read_json(
    doc: json.Doc, fmt: str, options: ReadOptions
) -> tuple[list[Raw], list[Feature] | None, dict[str, object]]:
    """The curves of a parsed JSON input, and its features and collection's own members
    when it is GeoJSON."""
    from . import geojson, json

    if fmt == "geojson" or (options.input_format == "auto" and geojson.is_geojson(doc.value)):
        return geojson.read(doc, options)
    return json.read(doc, options), None, {}
