"""CSV, TSV and whitespace-separated text: rows of numbers to curves.

Notation: ``p`` points ``(n, 2)`` from the x, y columns, ``m`` given tangents
from ``tx``, ``ty``, ``t`` tension per point; ``bias`` is per segment (row
``i`` sets the segment leaving point ``i``).

Decisions (the delimiter, header, columns, comments and number grammar are
:mod:`cli.read.table`'s):

* ``curve``: rows with one value form one curve, in order of first appearance;
  they need not be contiguous and keep file order; an empty value is unnamed.
* ``shape``: rows with one value form one shape (a
  :class:`~cli.read.model.Unit`: a glyph with its counters, a country with
  its islands and lakes), whose rings are closed curves told apart by the
  ``curve`` column (none: the shape is one ring).  Which rings are holes
  follows from how they nest (:mod:`cli.read.finish`).  An empty value is no
  shape.
* tx, ty are read only with ``need_tangents``; other columns are ignored, not
  validated.  NaN, inf and overflow are errors.
* Speed: all-numeric bodies are parsed at once, by :mod:`cli.numtext.parser` (decimal
  fields of up to 19 digits with an optional exponent of up to 4 digits) or
  else ``np.loadtxt``; anything else, or any failure, takes the row-by-row
  path, which finds the first error in file order.
"""

from __future__ import annotations

import io
import math
import warnings
from collections.abc import Iterator
from itertools import chain

import numpy as np

from spline.points import MAX_COORDINATE

from ..names import quote
from ..numtext import parser
from .finish import finish
from .model import MAX_LINES, Array, InputError, Raw, ReadOptions
from .table import (
    NONFINITE,
    NUMBER,
    TEXT_ROLES,
    Layout,
    Row,
    content,
    find_layout,
    offset,
    ragged,
    split,
)

_NUMERIC = b"0123456789.eE+-"


def read(source: str, data: bytes, text: str, options: ReadOptions) -> list[Raw]:
    """The curves of a text table; ``data`` is ``text`` encoded (no BOM)."""
    if len(data) >= MAX_LINES:  # a shorter input cannot have more lines
        lines = int(np.count_nonzero(np.frombuffer(data, np.uint8) == 10)) + 1
        if lines > MAX_LINES:
            raise InputError(source, None, f"{lines} lines, more than the limit of {MAX_LINES}")
    short = _repeated(data)
    if short is not None:
        # every copy parses as the first: two copies fail exactly as many do
        finish(source, read(source, short, short.decode("utf-8"), options), options)
    rows = content(source, text)
    layout, first = find_layout(source, rows, options)
    named = "curve" in layout.cols or "shape" in layout.cols
    table = None if named else _fast(data, layout)
    if table is not None:
        return _raws(layout, table, None, None, [layout.first])
    cells, where = _collect(source, layout, chain([first], rows))
    table = _convert(source, layout, cells, where)
    return _raws(layout, table, cells.get("curve"), cells.get("shape"), where)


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


def _fast(data: bytes, layout: Layout) -> dict[str, Array] | None:
    """The all-numeric body at once (:mod:`cli.numtext.parser`, else ``np.loadtxt``), or None."""
    start = offset(data, layout.first)
    if parser.giant(data, start):
        return None
    arr = parser.parse(data, start, layout.delim, layout.ncols)
    if arr is None:
        if data.find(b"\r", start) >= 0:
            data = data.replace(b"\r\n", b"\n")  # same lines: a lone CR is no line end
            start = offset(data, layout.first)
        arr = _loadtxt(data[start:], layout)
    if arr is None:
        return None
    table = {role: arr[:, c] for role, c in layout.cols.items()}
    if not _valid(table):
        return None
    if layout.ncols == 2 and (layout.cols["x"], layout.cols["y"]) == (0, 1):
        table["xy"] = arr  # the points already, as _raws would stack them
    return table


def _loadtxt(body: bytes, layout: Layout) -> Array | None:
    """What :mod:`cli.numtext.parser` leaves (long exponents, spaces around fields)."""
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
    return arr


def _valid(table: dict[str, Array]) -> bool:
    """Finite, coordinates within ``MAX_COORDINATE``, tension >= 0, bias in (-1, 1): the
    checks of ``_number``, vectorised."""
    if not all(np.isfinite(a).all() for a in table.values()):
        return False
    if any(np.abs(a).max(initial=0.0) > MAX_COORDINATE for r, a in table.items() if r in _COORDS):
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
        fields = split(row[1], layout.delim, (source, row[0]))
        if len(fields) != layout.ncols:
            ragged(source, layout, row, len(fields))
        for role, c in roles:
            cells[role].append(fields[c])
        lines.append(row[0])
    return cells, lines


_LONG_CELL = 1000  # characters: longer fields are converted one by one
_COORDS = ("x", "y", "tx", "ty")  # within MAX_COORDINATE, as the library wants them


def _floats(cells: list[str]) -> Array | None:
    if cells and max(map(len, cells)) > _LONG_CELL:
        return None  # a giant field: cell by cell, without copies of it (and a short message)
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
    roles = [role for role in layout.cols if role not in TEXT_ROLES]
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
        if role in _COORDS and abs(v) > MAX_COORDINATE:  # what the library refuses: said here
            raise InputError(
                source, place, f"beyond +-{MAX_COORDINATE:g} in column {label}: {text}"
            )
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
    layout: Layout,
    table: dict[str, Array],
    names: list[str] | None,
    shapes: list[str] | None,
    lines: list[int],
) -> list[Raw]:
    p = table["xy"] if "xy" in table else np.column_stack([table["x"], table["y"]])
    m = np.column_stack([table["tx"], table["ty"]]) if "tx" in table else None
    t, b = table.get("tension"), table.get("bias")
    if names is None and shapes is None:
        return [Raw(p, str(lines[0]), None, None, m, t, b)]
    keys: list[tuple[str, str]] | zip[tuple[str, str]]
    if shapes is None:
        keys = [("", n) for n in names or ()]
    else:
        keys = zip(shapes, shapes if names is None else names, strict=True)
    groups: dict[tuple[str, str], list[int]] = {}
    for i, key in enumerate(keys):
        groups.setdefault(key, []).append(i)
    out = []
    for (shape, name), idx in groups.items():
        k = np.array(idx, dtype=np.intp)
        raw = Raw(p[k], str(lines[idx[0]]), name or None, None, _take(m, k), _take(t, k),
                  _take(b, k))  # fmt: skip
        if shape:  # a ring: closed, as a Polygon's
            raw.closed, raw.shape = True, shape
        out.append(raw)
    return out
