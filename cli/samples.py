"""``sample``: polylines from the library, written as CSV, JSON, GeoJSON or WKT.

A closed curve's polyline ends at its first point, and is a Polygon in GeoJSON
and WKT.  No polyline has two consecutive points with the same text: rounding
can make neighbours equal, and the repeat is left out (GIS readers reject
rings with repeated vertices).  ``--tolerance E`` is kept by the written
polyline, rounding included (:func:`flattening`).  Numbers use the fixed-point
formatter; ``s`` always has 9 decimals, ``segment`` none, ``curvature`` the
precision of the coordinates plus the digits needed for 1/extent.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import numpy as np

from .errors import UsageProblem
from .inputs import InputError
from .numbers import row_chunks
from .pipeline import Built

COLUMNS = ("segment", "s", "curvature")


def sampling_of(opts: dict[str, Any]) -> tuple[str, float]:
    """Which sampling: exactly one of --per-segment, --spacing, --tolerance (default 16)."""
    chosen = [(k, opts[k]) for k in ("per_segment", "spacing", "tolerance") if opts[k] is not None]
    if len(chosen) > 1:
        raise UsageProblem("choose one of --per-segment, --spacing and --tolerance")
    extra = [c for c in opts["columns"].split(",") if c]
    for column in extra:
        if column not in COLUMNS:
            raise UsageProblem(f"--columns: unknown column {column!r} (use segment, s, curvature)")
        if extra.count(column) > 1:
            raise UsageProblem(f"--columns: {column!r} given twice")
    if extra and opts["fmt"] == "wkt":
        raise UsageProblem("--columns cannot be used with --format wkt")
    return chosen[0] if chosen else ("per_segment", 16)


def coarse_rounding(opts: dict[str, Any], how: tuple[str, float]) -> str | None:
    """The warning for a ``--precision`` that rounds by more than the sampling's bound.

    ``None`` when the precision is the default (which keeps the bound) or fine enough.
    """
    kind, value = how
    given = opts.get("precision")
    bound = {"tolerance": value / 10, "spacing": value / 1000}.get(kind)
    if given is None or bound is None:
        return None
    r = 0.5 * 2.0**0.5 * 10.0**-given
    if r <= bound:
        return None
    share = "a tenth" if kind == "tolerance" else "a thousandth"
    return (
        f"warning: --precision {given} moves points by up to {r:.3g}, more than {share} of "
        f"--{kind} {value:g}; the written polyline is that much less exact"
    )


def flattening(tolerance: float, precision: int) -> float:
    """The library's tolerance for ``--tolerance E`` written at ``P`` decimals: ``E - r``.

    ``r = 0.5 sqrt(2) 10^-P`` is how far rounding can move a point, so the
    written polyline stays within ``E`` of the curve.  The default precision
    keeps ``r <= E / 10``; a coarser ``--precision`` is the caller's choice, and
    the polyline is then flattened within ``0.9 E`` and rounded as asked.

    >>> flattening(1e-3, 5), flattening(1e-3, 1)
    (0.0009929289321881345, 0.0009000000000000001)
    """
    r = 0.5 * 2.0**0.5 * 10.0**-precision
    return tolerance - r if r <= tolerance / 10 else 0.9 * tolerance


def _polyline(item: Built, how: tuple[str, float], precision: int) -> Any:
    """The library's polyline; its refusals (too many points) name the file and curve."""
    from spline import SplineError, sample

    kind, value = how
    seg = item.curve.segments
    try:
        if kind == "per_segment":
            return sample.per_segment(seg, int(value))
        if kind == "spacing":
            return sample.by_spacing(seg, value)
        return sample.flatten(seg, flattening(value, precision))
    except SplineError as exc:
        where = item.source
        raise InputError(where.source, where.place, f"curve {item.name!r}: {exc}") from None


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
            digits.append(precision + 4)
    return np.column_stack(cols), digits


def _distinct(item: Built, table: Any, precision: int) -> Any:
    """The rows without those whose written point repeats the one before.

    Rounding can make neighbours equal; GIS readers reject such rings.  A
    polyline left with too few points (2 open, 3 and the closing one closed) is
    refused: the precision is too coarse for the curve.
    """
    from .numbers import repeated_rows

    repeated = repeated_rows(table[:, :2], precision)
    if repeated.any():
        table = table[~repeated]  # a copy only when needed: the table can be large
    least = 4 if item.curve.closed else 2
    if len(table) < least:
        where = item.source
        raise InputError(
            where.source,
            where.place,
            f"curve {item.name!r}: only {len(table)} distinct point{'' if len(table) == 1 else 's'}"
            f" at {precision} decimals; raise --precision",
        )
    return table


def sample_bytes(
    named: list[tuple[Built, int]], how: tuple[str, float], opts: dict[str, Any]
) -> bytes:
    """Every curve's polyline in the chosen format."""
    return b"".join(sample_chunks(named, how, opts))


def sample_chunks(
    named: list[tuple[Built, int]], how: tuple[str, float], opts: dict[str, Any]
) -> Iterator[bytes | bytearray]:
    """:func:`sample_bytes` in consecutive pieces, to write without holding the text whole.

    Every polyline is made (and every refusal raised) now, before the first
    piece; the text is formatted as the pieces are taken.
    """
    extra = [c for c in opts["columns"].split(",") if c]
    fmt = opts["fmt"]
    blocks = []
    for item, precision in named:
        line = _polyline(item, how, precision)
        table, digits = _table(item, line, extra, precision)
        blocks.append((item, _distinct(item, table, precision), digits))
    if fmt == "csv":
        return _csv(blocks, extra, several=len(named) > 1)
    if fmt == "wkt":
        return (piece for item, table, digits in blocks for piece in _wkt(item, table, digits))
    if fmt == "json":
        return _json(blocks, extra)
    return _geojson(blocks, extra)


def _csv_name(name: str) -> bytes:
    quoted = '"' + name.replace('"', '""') + '"' if any(c in name for c in ',"\n\r') else name
    return quoted.encode() + b","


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


def _wkt(item: Built, table: Any, digits: list[int]) -> Iterator[bytes | bytearray]:
    yield b"POLYGON ((" if item.curve.closed else b"LINESTRING ("
    yield from _trimmed(row_chunks(table, digits, [b" ", b", "]), 2)
    yield b"))\n" if item.curve.closed else b")\n"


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
