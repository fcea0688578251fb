"""``sample``: polylines from the library, written as CSV, JSON, GeoJSON or WKT.

A closed curve's polyline ends at its first point, and is a Polygon in GeoJSON
and WKT; several curves in WKT are one ``GEOMETRYCOLLECTION`` (a member a
line).  No polyline has two consecutive points with the same text: rounding
can make neighbours equal, and the repeat is left out (GIS readers reject
rings with repeated vertices).  ``--tolerance E`` is kept by the written
polyline, rounding included (:mod:`cli.write.rounding`).  Numbers use the
fixed-point formatter; ``s`` always has 9 decimals, ``segment`` none,
``curvature`` the precision of the coordinates plus the digits needed for
1/size (the drawing's larger side).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import UsageProblem
from ..names import quote
from ..numtext.formatter import MAX_PRECISION, row_chunks
from ..pipeline import Built
from ..read.model import InputError
from . import rounding

if TYPE_CHECKING:
    from ..requests import SampleRequest

COLUMNS = ("segment", "s", "curvature")


def sampling_of(request: SampleRequest) -> tuple[str, float]:
    """Which sampling: exactly one of --per-segment, --spacing, --tolerance (default 16)."""
    given = (("per_segment", request.per_segment), ("spacing", request.spacing),
             ("tolerance", request.tolerance))  # fmt: skip
    chosen = [(k, v) for k, v in given if v is not None]
    if len(chosen) > 1:
        raise UsageProblem("choose one of --per-segment, --spacing and --tolerance")
    extra = [c for c in request.columns.split(",") if c]
    for column in extra:
        if column not in COLUMNS:
            raise UsageProblem(
                f"--columns: unknown column {quote(column)} (use segment, s, curvature)"
            )
        if extra.count(column) > 1:
            raise UsageProblem(f"--columns: {quote(column)} given twice")
    if extra and request.fmt == "wkt":
        raise UsageProblem("--columns cannot be used with --format wkt")
    return chosen[0] if chosen else ("per_segment", 16)


def _polyline(item: Built, how: tuple[str, float], precision: int) -> Any:
    """The library's polyline; its refusals (too many points) name the file and curve."""
    from spline import SplineError, sample

    kind, value = how
    seg = item.curve.segments
    flat = rounding.flattening(value, precision) if kind == "tolerance" else value
    try:
        if kind == "per_segment":
            return sample.per_segment(seg, int(value))
        if kind == "spacing":
            return sample.by_spacing(seg, value)
        return sample.flatten(seg, flat)
    except SplineError as exc:
        from ..errors import user_terms

        # the library saw the flattening's tolerance: the user gave another
        text = str(exc).replace(f"`tolerance` {flat!r}", f"`tolerance` {value!r}")
        where = item.source
        message = f"curve {quote(item.name)}: {user_terms(text)}"
        raise InputError(where.source, where.place, message) from None


def _table(item: Built, line: Any, extra: list[str], precision: int) -> tuple[Any, list[int]]:
    from spline.bezier import curvature

    if not extra:
        return line.points, [precision, precision]  # no copy of the largest array
    cols = [line.points[:, 0], line.points[:, 1]]
    digits = [precision, precision]
    for name in extra:
        if name == "segment":
            cols.append(line.segment.astype(np.float64))
            digits.append(0)
        elif name == "s":
            cols.append(line.s)
            digits.append(9)
        else:
            k = curvature(item.curve.segments, line.s, line.segment)
            cols.append(np.where(np.isfinite(k), k, 0.0))
            digits.append(min(precision + 4, MAX_PRECISION))
    return np.column_stack(cols), digits


def _distinct(
    item: Built, line: Any, extra: list[str], precision: int, fixed: bool
) -> tuple[Any, list[int]]:
    """The table and its decimals, without the rows whose point repeats the one before.

    Rounding can make neighbours equal; GIS readers reject such rings.  A curve
    that the input's default precision would leave with too few points (2
    open, 3 and the closing one closed: an islet beside a continent) gets more
    decimals; with an explicit ``--precision`` (``fixed``) it is refused.
    """
    from ..numtext.formatter import repeated_rows

    least = 4 if item.curve.closed else 2
    while True:
        table, digits = _table(item, line, extra, precision)
        repeated = repeated_rows(table[:, :2], precision)
        kept = len(table) - int(np.count_nonzero(repeated))
        if kept >= least or fixed or precision == MAX_PRECISION:
            break
        precision += 1
    if kept < len(table):
        table = _compacted(table, repeated)
    if len(table) < least:
        where = item.source
        raise InputError(
            where.source,
            where.place,
            f"curve {quote(item.name)}: only {len(table)} distinct "
            f"point{'' if len(table) == 1 else 's'} at {precision} decimals; raise --precision",
        )
    return table, digits


def _compacted(table: Any, drop: Any) -> Any:
    """``table[~drop]`` in place, block by block: no second table of its size.

    The table is this command's own (the polyline's points, or the columns
    stacked from them); rows only move towards the front, so each block is
    read before anything is written over it.
    """
    block = 1 << 16
    done = 0
    for lo in range(0, len(table), block):
        rows = table[lo : lo + block][~drop[lo : lo + block]]  # a copy of one block at most
        table[done : done + len(rows)] = rows
        done += len(rows)
    return table[:done]


def sample_bytes(
    named: list[tuple[Built, int]], how: tuple[str, float], request: SampleRequest
) -> bytes:
    """Every curve's polyline in the chosen format."""
    return b"".join(sample_chunks(named, how, request))


def sample_chunks(
    named: list[tuple[Built, int]], how: tuple[str, float], request: SampleRequest
) -> Iterator[bytes | bytearray]:
    """:func:`sample_bytes` in consecutive pieces, to write without holding the text whole.

    Every polyline is made (and every refusal raised) now, before the first
    piece; the text is formatted as the pieces are taken.
    """
    extra = [c for c in request.columns.split(",") if c]
    fmt = request.fmt
    blocks = []
    fixed = request.precision is not None
    for item, precision in named:
        line = _polyline(item, how, precision)
        blocks.append((item, *_distinct(item, line, extra, precision, fixed)))
    if fmt == "csv":
        return _csv(blocks, extra, several=len(named) > 1)
    if fmt == "wkt":
        return _wkts(blocks)
    if fmt == "json":
        return _json(blocks, extra)
    return _geojson(blocks, extra)


def _csv_name(name: str) -> bytes:
    """The curve column's field: quoted whenever reading it back could change it.

    A delimiter or quote, a ``#`` (a comment when read back), spaces at either
    end (stripped when read back), and a spreadsheet's formula start
    (``=``, ``+``, ``-``, ``@``).
    """
    risky = any(c in name for c in ',"#\t\n\r') or name != name.strip()
    if risky or not name or name[0] in "=+-@":
        name = '"' + name.replace('"', '""') + '"'
    return name.encode() + b","


def _csv(blocks: list[Any], extra: list[str], several: bool) -> Iterator[bytes | bytearray]:
    header = (["curve"] if several else []) + ["x", "y", *extra]
    yield ",".join(header).encode() + b"\n"
    for item, table, digits in blocks:
        seps = [b","] * (table.shape[1] - 1) + [b"\n"]
        prefix = _csv_name(item.name) if several else b""
        yield from row_chunks(table, digits, seps, prefix)


def _trimmed(pieces: Iterator[bytes | bytearray], count: int) -> Iterator[bytes | bytearray]:
    """The pieces without their last ``count`` bytes (a separator after the last row)."""
    held: bytes | bytearray = b""
    for piece in pieces:
        if len(piece) >= count:
            if held:
                yield held
            held = piece
        else:
            held = bytes(held) + bytes(piece)
    yield held[: len(held) - count]


def _wkts(blocks: list[Any]) -> Iterator[bytes | bytearray]:
    """One geometry for one curve; several make one ``GEOMETRYCOLLECTION``, a member a line,
    so that the file is one WKT any reader takes whole."""
    if len(blocks) == 1:
        item, table, digits = blocks[0]
        yield from _wkt(item, table, digits, b"\n")
        return
    yield b"GEOMETRYCOLLECTION (\n"
    for j, (item, table, digits) in enumerate(blocks):
        yield from _wkt(item, table, digits, b",\n" if j < len(blocks) - 1 else b"\n")
    yield b")\n"


def _wkt(item: Built, table: Any, digits: list[int], end: bytes) -> Iterator[bytes | bytearray]:
    """One curve's geometry, streamed, then ``end``."""
    yield b"POLYGON ((" if item.curve.closed else b"LINESTRING ("
    yield from _trimmed(row_chunks(table, digits, [b" ", b", "]), 2)
    yield (b"))" if item.curve.closed else b")") + end


def _coords(table: Any, digits: list[int]) -> Iterator[bytes | bytearray]:
    yield b"["
    yield from _trimmed(row_chunks(table[:, :2], digits[:2], [b", ", b"], "], prefix=b"["), 2)
    yield b"]"


def _json_numbers(values: Any, digits: int) -> Iterator[bytes | bytearray]:
    yield b"["
    yield from _trimmed(row_chunks(values[:, None], [digits], [b", "]), 2)
    yield b"]"


def _json(blocks: list[Any], extra: list[str]) -> Iterator[bytes | bytearray]:
    yield b"[\n"
    for k, (item, table, digits) in enumerate(blocks):
        head = {"name": item.name, "closed": item.curve.closed}
        yield (b",\n" if k else b"") + json.dumps(head)[:-1].encode() + b', "points": '
        yield from _coords(table, digits)
        for j, name in enumerate(extra, start=2):
            yield f', "{name}": '.encode()
            yield from _json_numbers(table[:, j], digits[j])
        yield b"}"
    yield b"\n]\n"


def _geojson(blocks: list[Any], extra: list[str]) -> Iterator[bytes | bytearray]:
    yield b'{"type": "FeatureCollection", "features": [\n'
    for k, (item, table, digits) in enumerate(blocks):
        props = json.dumps({"name": item.name})[:-1].encode()
        yield (b",\n" if k else b"") + b'{"type": "Feature", "properties": ' + props
        for j, name in enumerate(extra, start=2):
            yield f', "{name}": '.encode()
            yield from _json_numbers(table[:, j], digits[j])
        kind = "Polygon" if item.curve.closed else "LineString"
        yield b'}, "geometry": {"type": "' + kind.encode() + b'", "coordinates": '
        yield b"[" if item.curve.closed else b""
        yield from _coords(table, digits)
        yield (b"]" if item.curve.closed else b"") + b"}}"
    yield b"\n]}\n"
