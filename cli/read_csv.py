"""CSV, TSV and whitespace-separated text: rows of numbers to curves.

Notation: ``p`` points ``(n, 2)`` from the x, y columns, ``m`` given tangents
from ``tx``, ``ty``, ``t`` tension per point; ``bias`` is per segment (row
``i`` sets the segment leaving point ``i``).

Decisions:

* Delimiter: the most frequent of ``,``, tab, ``;`` on the first non-comment
  line (ties in that order); none of them: runs of whitespace.  A row with the
  wrong number of fields that lacks the delimiter but has another is reported
  as mixed delimiters.
* A first row with a non-empty, non-numeric cell is a header (names are
  case-insensitive).  x, y default to the columns named so, else to the first
  columns numeric in the first data row, other than tx, ty, tension, bias,
  curve.  ``--x``/``--y`` take a name or a 1-based number.
* ``#`` at the start of a line or after whitespace (outside quotes) comments
  out the rest of the line; blank lines are skipped; double-quoted fields
  (``""`` for a quote) never span lines.
* ``curve``: rows with one value form one curve, in order of first appearance;
  they need not be contiguous and keep file order; an empty value is unnamed.
* tx, ty are read only with ``need_tangents``; other columns are ignored, not
  validated.  Numbers are ASCII ``[+-]`` digits, fraction, exponent; NaN, inf
  and overflow are errors.
* Speed: all-numeric bodies go through ``np.loadtxt``; anything else, or any
  failure, takes the row-by-row path, which finds the first error in file order.
"""

from __future__ import annotations

import csv
import io
import math
import re
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, replace
from itertools import chain
from typing import NoReturn

import numpy as np

from .inputs import (
    MAX_COLUMNS,
    MAX_LINES,
    Array,
    InputError,
    Raw,
    ReadOptions,
    finish,
    quote,
)

NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
NONFINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_COMMENT = re.compile(r'"[^"]*"|(?<!\S)#')
_WS_FIELD = re.compile(r'"((?:[^"]|"")*)"|([^\s"]+)')
DELIMS = (",", "\t", ";")
DELIM_NAMES = {",": "','", "\t": "tab", ";": "';'", None: "spaces"}
SPECIAL = ("tx", "ty", "tension", "bias", "curve")
_NUMERIC = b"0123456789.eE+-"

Row = tuple[int, str]


@dataclass(frozen=True)
class Layout:
    """The shape of the table: ``top`` is the header's (or first row's) line."""

    delim: str | None
    ncols: int
    top: int
    first: int
    labels: list[str]
    cols: dict[str, int]


def read(source: str, data: bytes, text: str, options: ReadOptions) -> list[Raw]:
    """The curves of a text table; ``data`` is ``text`` encoded (no BOM)."""
    lines = data.count(b"\n") + 1
    if lines > MAX_LINES:
        raise InputError(source, None, f"{lines} lines, more than the limit of {MAX_LINES}")
    short = _repeated(data)
    if short is not None:
        # every copy parses as the first: two copies fail exactly as many do
        finish(source, read(source, short, short.decode("utf-8"), options), options)
    rows = _content(source, text)
    layout, first = _layout(source, rows, options)
    table = None if "curve" in layout.cols else _fast(data, layout)
    if table is not None:
        return _raws(layout, table, None, [layout.first])
    cells, where = _collect(source, layout, chain([first], rows))
    return _raws(layout, _convert(source, layout, cells, where), cells.get("curve"), where)


def _repeated(data: bytes) -> bytes | None:
    """A first line and two copies of the next when the rest repeats that one line."""
    d = data if data.endswith(b"\n") else data + b"\n"
    for start in (0, d.find(b"\n") + 1):
        size = d.find(b"\n", start) + 1 - start
        if size <= 0 or (len(d) - start) % size:
            continue
        line, count = d[start : start + size], (len(d) - start) // size
        if count > 2 and d[start + size : start + 2 * size] == line and d[start:] == line * count:
            return d[: start + 2 * size]
    return None


def _content(source: str, text: str) -> Iterator[Row]:
    """Non-blank lines with comments cut, and their 1-based numbers.

    Lines end at LF (CRLF's CR is stripped); a CR left inside a line is an
    old Mac line end, refused rather than read as one long line.
    """
    start, lineno = 0, 0
    while start <= len(text):
        end = text.find("\n", start)
        end = len(text) if end < 0 else end
        lineno += 1
        line = text[start:end]
        start = end + 1
        if "#" in line:
            line = next((line[: m.start()] for m in _COMMENT.finditer(line) if m[0] == "#"), line)
        line = line.strip()
        if "\r" in line:
            column = line.index("\r") + 1
            message = "carriage return inside a line (old Mac line ends?); use LF or CRLF"
            raise InputError(source, f"{lineno}:{column}", message)
        if line:
            yield lineno, line


def _split(line: str, delim: str | None) -> list[str]:
    if '"' in line:
        if delim is None:
            return [
                m[2] if m[1] is None else m[1].replace('""', '"') for m in _WS_FIELD.finditer(line)
            ]
        return [f.strip() for f in next(csv.reader([line], delimiter=delim, skipinitialspace=True))]
    if delim is None:
        return line.split()
    return [f.strip() for f in line.split(delim)]


def _numeric(cell: str) -> bool:
    return bool(NUMBER.fullmatch(cell) or NONFINITE.fullmatch(cell))


def _layout(source: str, rows: Iterator[Row], options: ReadOptions) -> tuple[Layout, Row]:
    top = next(rows, None)
    if top is None:
        raise InputError(source, None, "no data rows (only comments and blank lines)")
    counts = [top[1].count(d) for d in DELIMS]
    delim = DELIMS[counts.index(max(counts))] if max(counts) else None
    width = max(counts) + 1 if delim else len(top[1].split())
    if width > MAX_COLUMNS:
        raise InputError(
            source, str(top[0]), f"{width} fields, more than the limit of {MAX_COLUMNS}"
        )
    fields = _split(top[1], delim)
    names, first = None, top
    if any(f and not _numeric(f) for f in fields):
        names = [f.lower() for f in fields]
        row = next(rows, None)
        if row is None:
            raise InputError(source, str(top[0]), "header only, no data rows")
        first = row
    labels = [quote(f) for f in fields] if names else [str(k + 1) for k in range(len(fields))]
    layout = Layout(delim, len(fields), top[0], first[0], labels, {})
    cells = _split(first[1], delim)
    if len(cells) != len(fields):
        _ragged(source, layout, first, len(cells))
    cols = _columns(source, (str(top[0]), str(first[0])), names, cells, options)
    return replace(layout, cols=cols), first


def _columns(
    source: str,
    lines: tuple[str, str],
    names: list[str] | None,
    cells: list[str],
    options: ReadOptions,
) -> dict[str, int]:
    """Role -> 0-based column: x, y, and whichever of tx, ty, tension, bias, curve apply.

    ``lines`` are the header's (or first row's) and the first data row's.
    """
    where = lines[0]
    cols = {role: names.index(role) for role in SPECIAL if names and role in names}
    if not options.need_tangents:
        cols = {r: c for r, c in cols.items() if r not in ("tx", "ty")}
    elif "tx" not in cols or "ty" not in cols:
        raise InputError(source, where, "given tangents need 'tx' and 'ty' columns")
    for role, value in (("x", options.x), ("y", options.y)):
        if value is not None:
            cols[role] = _pick(source, where, value, names, len(cells), role)
        elif names and role in names:
            cols[role] = names.index(role)
    free = [
        k
        for k, cell in enumerate(cells)
        if _numeric(cell) and k not in cols.values() and not (names and names[k] in SPECIAL)
    ]
    for role in ("x", "y"):
        if role not in cols:
            if not free:
                raise InputError(source, lines[1], f"no numeric column for {role}")
            cols[role] = free.pop(0)
    return cols


def _pick(
    source: str, where: str, value: str, names: list[str] | None, ncols: int, role: str
) -> int:
    if names and value.lower() in names:
        return names.index(value.lower())
    if re.fullmatch(r"[0-9]+", value):
        if 1 <= int(value) <= ncols:
            return int(value) - 1
        raise InputError(source, where, f"--{role} {value}: no such column (rows have {ncols})")
    known = f"columns {', '.join(map(quote, names[:10]))}" if names else "no header"
    raise InputError(source, where, f"--{role} {quote(value)}: no such column ({known})")


def _ragged(source: str, layout: Layout, row: Row, k: int) -> NoReturn:
    lineno, line = row
    if layout.delim is None or layout.delim not in line:
        # a tab is whitespace to a whitespace-separated table
        others = [
            d for d in DELIMS if d != layout.delim and d in line and (layout.delim or d != "\t")
        ]
        spaces = layout.delim is not None and len(line.split()) == layout.ncols
        if others or spaces:
            raise InputError(
                source,
                str(lineno),
                f"mixed delimiters: {DELIM_NAMES[others[0]] if others else 'spaces'} here, "
                f"{DELIM_NAMES[layout.delim]} on line {layout.top}",
            )
    plural = "" if k == 1 else "s"
    raise InputError(
        source, str(lineno), f"{k} field{plural}, expected {layout.ncols} as on line {layout.top}"
    )


def _offset(data: bytes, line: int) -> int:
    pos = 0
    for _ in range(line - 1):
        pos = data.index(b"\n", pos) + 1
    return pos


def _fast(data: bytes, layout: Layout) -> dict[str, Array] | None:
    """The all-numeric body through ``np.loadtxt``; None when anything is off."""
    body = data[_offset(data, layout.first) :]
    if b"\r" in body:
        body = body.replace(b"\r\n", b"\n")
    if body.translate(None, _NUMERIC + b" \t\n" + (layout.delim or "").encode()):
        return None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            arr = np.loadtxt(io.BytesIO(body), delimiter=layout.delim, comments=None, ndmin=2)
    except ValueError:
        return None
    if arr.shape[1] != layout.ncols:
        return None
    table = {role: arr[:, c] for role, c in layout.cols.items()}
    return table if _valid(table) else None


def _valid(table: dict[str, Array]) -> bool:
    """Finite, tension >= 0, bias in (-1, 1): the checks of ``_number``, vectorised."""
    if not all(np.isfinite(a).all() for a in table.values()):
        return False
    if "tension" in table and (table["tension"] < 0).any():
        return False
    return not ("bias" in table and (np.abs(table["bias"]) >= 1).any())


def _collect(
    source: str, layout: Layout, rows: Iterator[Row]
) -> tuple[dict[str, list[str]], list[int]]:
    """The cells of the columns in use, per role, and each row's line."""
    roles = list(layout.cols.items())
    cells: dict[str, list[str]] = {role: [] for role in layout.cols}
    lines: list[int] = []
    for row in rows:
        fields = _split(row[1], layout.delim)
        if len(fields) != layout.ncols:
            _ragged(source, layout, row, len(fields))
        for role, c in roles:
            cells[role].append(fields[c])
        lines.append(row[0])
    return cells, lines


def _floats(cells: list[str]) -> Array | None:
    joined = "".join(cells)
    if not joined.isascii() or joined.encode().translate(None, _NUMERIC):
        return None
    try:
        return np.array(cells, dtype=np.float64)
    except ValueError:
        return None


def _convert(
    source: str, layout: Layout, cells: dict[str, list[str]], lines: list[int]
) -> dict[str, Array]:
    """Numbers per role: vectorised, or cell by cell to raise the first error."""
    roles = [role for role in layout.cols if role != "curve"]
    table = {role: _floats(cells[role]) for role in roles}
    good = {role: a for role, a in table.items() if a is not None and _valid({role: a})}
    if len(good) == len(roles):
        return good
    # cell by cell, in file order, only the columns that failed: the first error raises
    order = sorted((layout.cols[role], role) for role in roles if role not in good)
    out = {role: np.empty(len(lines)) for _, role in order}
    for i, lineno in enumerate(lines):
        for c, role in order:
            out[role][i] = _number(source, layout, cells[role][i], f"{lineno}:{c + 1}", c, role)
    return good | out


def _number(source: str, layout: Layout, cell: str, place: str, col: int, role: str) -> float:
    label = layout.labels[col]
    if NUMBER.fullmatch(cell):
        v = float(cell)
        text = cell if len(cell) <= 40 else cell[:40] + "..."
        if math.isinf(v):
            raise InputError(source, place, f"number out of range in column {label}: {text}")
        if role == "tension" and v < 0:
            raise InputError(source, place, f"tension must be >= 0, got {text}")
        if role == "bias" and not -1 < v < 1:
            raise InputError(source, place, f"bias must be in (-1, 1), got {text}")
        return v
    if not cell:
        raise InputError(source, place, f"empty cell in column {label}")
    if NONFINITE.fullmatch(cell):
        raise InputError(source, place, f"not a finite number in column {label}: {quote(cell)}")
    raise InputError(source, place, f"not a number in column {label}: {quote(cell)}")


def _take(a: Array | None, k: np.ndarray) -> Array | None:
    return None if a is None else np.ascontiguousarray(a[k])


def _raws(
    layout: Layout, table: dict[str, Array], names: list[str] | None, lines: list[int]
) -> list[Raw]:
    p = np.column_stack([table["x"], table["y"]])
    m = np.column_stack([table["tx"], table["ty"]]) if "tx" in table else None
    t, b = table.get("tension"), table.get("bias")
    if names is None:
        return [Raw(p, str(lines[0]), None, None, m, t, b)]
    groups: dict[str, list[int]] = {}
    for i, name in enumerate(names):
        groups.setdefault(name, []).append(i)
    out = []
    for name, idx in groups.items():
        k = np.array(idx, dtype=np.intp)
        out.append(
            Raw(p[k], str(lines[idx[0]]), name or None, None, _take(m, k), _take(t, k), _take(b, k))
        )
    return out
