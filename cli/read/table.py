"""The lines, fields and layout of a text table: what :mod:`cli.read.csv` reads rows through.

Decisions:

* Delimiter: the most frequent of ``,``, tab, ``;`` on the first non-comment
  line (ties in that order); none of them: runs of whitespace.  A row with the
  wrong number of fields that lacks the delimiter but has another is reported
  as mixed delimiters.
* A first row with a non-empty, non-numeric cell is a header (names are
  case-insensitive).  x, y default to the columns named so, else to the
  columns with a usual geographic name (:data:`GEO_NAMES`: x from ``lon``,
  ``lng``, ``long``, ``longitude`` or ``easting``, y from ``lat``,
  ``latitude`` or ``northing``, whatever their order: a ``lat,lon`` file is not
  read transposed), else to the first columns numeric in the first data row,
  other than tx, ty, tension, bias, curve, shape.  A pair wins over single names
  (``lat,lon,x`` is read as lon, lat), and a name used that two columns carry
  is refused.  ``--x``/``--y`` take a name or a 1-based number.
* ``#`` at the start of a line or after whitespace (outside quotes) comments
  out the rest of the line; blank lines are skipped; double-quoted fields
  (``""`` for a quote) never span lines.
* Numbers are ASCII ``[+-]`` digits, fraction, exponent (:data:`NUMBER`);
  :data:`NONFINITE` are the spellings of NaN and inf, numeric but refused.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass, replace
from typing import NoReturn

from ..names import quote
from .model import MAX_COLUMNS, InputError, ReadOptions

# possessive: a field of a million digits and a letter fails at once, with no backtracking
NUMBER = re.compile(r"[+-]?(?:[0-9]++(?:\.[0-9]*+)?|\.[0-9]++)(?:[eE][+-]?[0-9]++)?")
NONFINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_COMMENT = re.compile(r'"[^"]*"|(?<!\S)#')
_QUOTED = re.compile(r'[ \t]*"((?:[^"]|"")*)"[ \t]*')
_QUOTE_PROBLEM = 'unterminated or misplaced quote (quote a whole field, and double a " inside it)'
DELIMS = (",", "\t", ";")
DELIM_NAMES = {",": "','", "\t": "tab", ";": "';'", None: "spaces"}
SPECIAL = ("tx", "ty", "tension", "bias", "curve", "shape")
TEXT_ROLES = ("curve", "shape")  # names, not numbers
# header names of x and y besides "x" and "y", in order of preference
GEO_NAMES = {
    "x": ("lon", "lng", "long", "longitude", "easting"),
    "y": ("lat", "latitude", "northing"),
}

Row = tuple[int, str]


@dataclass(eq=False)
class Layout:
    """The shape of the table: ``top`` is the header's (or first row's) line."""

    delim: str | None
    ncols: int
    top: int
    first: int
    labels: list[str]
    cols: dict[str, int]


def content(source: str, text: str) -> Iterator[Row]:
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


def split(line: str, delim: str | None, where: tuple[str, int] = ("", 0)) -> list[str]:
    """The fields of a line: unquoted ones stripped, quoted ones as written, quotes removed.

    ``where`` (source, line number) names the line when a quote is not closed
    or a quote stands inside an unquoted field (malformed CSV: refused, never
    guessed at).
    """
    if '"' not in line:
        return line.split() if delim is None else [f.strip() for f in line.split(delim)]
    fields: list[str] = []
    pos, n = 0, len(line)
    while True:
        if delim is None:
            while pos < n and line[pos].isspace():
                pos += 1
            if pos == n:
                return fields
        m = _QUOTED.match(line, pos)
        closed = m is not None and (
            m.end() == n or line[m.end()] == delim or (delim is None and line[m.end() - 1] in " \t")
        )
        if m and closed:
            fields.append(m[1].replace('""', '"'))
            pos = m.end()
        else:
            end = _field_end(line, pos, delim)
            field = line[pos:end]
            if '"' in field:
                source, lineno = where
                column = pos + field.index('"') + 1
                raise InputError(source, f"{lineno}:{column}", _QUOTE_PROBLEM)
            fields.append(field.strip())
            pos = end
        if pos >= n:
            return fields
        pos += 1 if delim is not None else 0
        if delim is not None and pos == n:
            fields.append("")
            return fields


def _field_end(line: str, pos: int, delim: str | None) -> int:
    """Where the unquoted field starting at ``pos`` ends: the next delimiter, or space."""
    if delim is not None:
        end = line.find(delim, pos)
        return len(line) if end < 0 else end
    end = pos
    while end < len(line) and not line[end].isspace():
        end += 1
    return end


def _numeric(cell: str) -> bool:
    return bool(NUMBER.fullmatch(cell) or NONFINITE.fullmatch(cell))


def find_layout(source: str, rows: Iterator[Row], options: ReadOptions) -> tuple[Layout, Row]:
    """The layout from the first rows of ``rows``, and the first data row."""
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
    fields = split(top[1], delim, (source, top[0]))
    names, first = None, top
    if any(f and not _numeric(f) for f in fields):
        names = [f.lower() for f in fields]
        row = next(rows, None)
        if row is None:
            raise InputError(source, str(top[0]), "header only, no data rows")
        first = row
    labels = [quote(f) for f in fields] if names else [str(k + 1) for k in range(len(fields))]
    layout = Layout(delim, len(fields), top[0], first[0], labels, {})
    cells = split(first[1], delim, (source, first[0]))
    if len(cells) != len(fields):
        ragged(source, layout, first, len(cells))
    cols = _columns(source, (str(top[0]), str(first[0])), names, cells, options)
    return replace(layout, cols=cols), first


def _columns(
    source: str,
    lines: tuple[str, str],
    names: list[str] | None,
    cells: list[str],
    options: ReadOptions,
) -> dict[str, int]:
    """Role -> 0-based column: x, y, and whichever of tx, ty, tension, bias, curve, shape apply.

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
    if names and "x" not in cols and "y" not in cols:
        # a named pair first: x with y, else a longitude with a latitude, never one of each
        pairs = [("x", "y"), *((a, b) for a in GEO_NAMES["x"] for b in GEO_NAMES["y"])]
        found = next(((a, b) for a, b in pairs if a in names and b in names), None)
        if found:
            cols["x"], cols["y"] = (_named(source, where, names, n) for n in found)
    for role in ("x", "y"):
        if role not in cols and names:
            taken = set(cols.values())
            known = [n for n in (role, *GEO_NAMES[role]) if n in names]
            known = [n for n in known if names.index(n) not in taken]
            if known:
                cols[role] = _named(source, where, names, known[0])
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


def _named(source: str, where: str, names: list[str], name: str) -> int:
    """The column called ``name``; a name on two columns is ambiguous and refused."""
    found = [k for k, n in enumerate(names) if n == name]
    if len(found) > 1:
        numbers = " and ".join(str(k + 1) for k in found[:2])
        raise InputError(
            source,
            where,
            f"column {quote(name)} appears twice (columns {numbers}); choose one by number",
        )
    return found[0]


def _pick(
    source: str, where: str, value: str, names: list[str] | None, ncols: int, role: str
) -> int:
    if names and value.lower() in names:
        return _named(source, where, names, value.lower())
    if re.fullmatch(r"[0-9]+", value):
        if 1 <= int(value) <= ncols:
            return int(value) - 1
        raise InputError(source, where, f"--{role} {value}: no such column (rows have {ncols})")
    known = f"columns {', '.join(map(quote, names[:10]))}" if names else "no header"
    raise InputError(source, where, f"--{role} {quote(value)}: no such column ({known})")


def ragged(source: str, layout: Layout, row: Row, k: int) -> NoReturn:
    """Raise the error of a row of ``k`` fields where ``layout.ncols`` were expected."""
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


def offset(data: bytes, line: int) -> int:
    """The byte offset where 1-based ``line`` starts."""
    pos = 0
    for _ in range(line - 1):
        pos = data.index(b"\n", pos) + 1
    return pos
