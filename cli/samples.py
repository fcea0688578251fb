"""``sample``: polylines from the library, written as CSV, JSON, GeoJSON or WKT.

A closed curve's polyline ends at its first point, and is a Polygon in GeoJSON
and WKT.  Numbers use the fixed-point formatter; ``s`` always has 9 decimals,
``segment`` none, ``curvature`` the precision of the coordinates plus the digits
needed for 1/extent.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from .errors import UsageProblem
from .inputs import InputError
from .numbers import format_rows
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
    if extra and opts["fmt"] == "wkt":
        raise UsageProblem("--columns cannot be used with --format wkt")
    return chosen[0] if chosen else ("per_segment", 16)


def _polyline(item: Built, how: tuple[str, float]) -> Any:
    """The library's polyline; its refusals (too many points) name the file and curve."""
    from spline import SplineError, sample

    kind, value = how
    seg = item.curve.segments
    try:
        if kind == "per_segment":
            return sample.per_segment(seg, int(value))
        if kind == "spacing":
            return sample.by_spacing(seg, value)
        return sample.flatten(seg, value)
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


def sample_bytes(
    named: list[tuple[Built, int]], how: tuple[str, float], opts: dict[str, Any]
) -> bytes:
    """Every curve's polyline in the chosen format."""
    extra = [c for c in opts["columns"].split(",") if c]
    fmt = opts["fmt"]
    blocks = []
    for item, precision in named:
        line = _polyline(item, how)
        table, digits = _table(item, line, extra, precision)
        blocks.append((item, table, digits))
    if fmt == "csv":
        return _csv(blocks, extra, several=len(named) > 1)
    if fmt == "wkt":
        return b"".join(_wkt(item, table, digits) for item, table, digits in blocks)
    if fmt == "json":
        return _json(blocks, extra)
    return _geojson(blocks, extra)


def _csv_name(name: str) -> bytes:
    quoted = '"' + name.replace('"', '""') + '"' if any(c in name for c in ',"\n\r') else name
    return quoted.encode() + b","


def _csv(blocks: list[Any], extra: list[str], several: bool) -> bytes:
    header = (["curve"] if several else []) + ["x", "y", *extra]
    out = [",".join(header).encode() + b"\n"]
    for item, table, digits in blocks:
        seps = [b","] * (table.shape[1] - 1) + [b"\n"]
        prefix = _csv_name(item.name) if several else b""
        out.append(format_rows(table, digits, seps, prefix))
    return b"".join(out)


def _wkt(item: Built, table: Any, digits: list[int]) -> bytes:
    body = format_rows(table, digits, [b" ", b", "])[:-2]
    if item.curve.closed:
        return b"POLYGON ((" + body + b"))\n"
    return b"LINESTRING (" + body + b")\n"


def _coords(table: Any, digits: list[int]) -> bytes:
    return b"[" + format_rows(table[:, :2], digits[:2], [b", ", b"], "], prefix=b"[")[:-2] + b"]"


def _json_numbers(values: Any, digits: int) -> bytes:
    return b"[" + format_rows(values[:, None], [digits], [b", "])[:-2] + b"]"


def _json(blocks: list[Any], extra: list[str]) -> bytes:
    parts = []
    for item, table, digits in blocks:
        head = {"name": item.name, "closed": item.curve.closed}
        text = json.dumps(head)[:-1].encode() + b', "points": ' + _coords(table, digits)
        for j, name in enumerate(extra, start=2):
            text += f', "{name}": '.encode() + _json_numbers(table[:, j], digits[j])
        parts.append(text + b"}")
    return b"[\n" + b",\n".join(parts) + b"\n]\n"


def _geojson(blocks: list[Any], extra: list[str]) -> bytes:
    features = []
    for item, table, digits in blocks:
        coords = _coords(table, digits)
        kind = "Polygon" if item.curve.closed else "LineString"
        geometry = b'{"type": "' + kind.encode() + b'", "coordinates": '
        geometry += (b"[" + coords + b"]" if item.curve.closed else coords) + b"}"
        props = json.dumps({"name": item.name})[:-1].encode()
        for j, name in enumerate(extra, start=2):
            props += f', "{name}": '.encode() + _json_numbers(table[:, j], digits[j])
        features.append(
            b'{"type": "Feature", "properties": ' + props + b'}, "geometry": ' + geometry + b"}"
        )
    return b'{"type": "FeatureCollection", "features": [\n' + b",\n".join(features) + b"\n]}\n"
