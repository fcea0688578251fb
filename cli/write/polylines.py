"""``sample``: polylines from the library, written as CSV, JSON, GeoJSON or WKT.

A closed curve's polyline ends at its first point, and is a Polygon in GeoJSON
and WKT; several curves in WKT are one ``GEOMETRYCOLLECTION`` (a member a
line).  No polyline has two consecutive points with the same text: rounding
can make neighbours equal, and the repeat is left out (GIS readers reject
rings with repeated vertices); a ring that rounding makes touch or cross itself
gets more decimals (:func:`_unspoiled`).  ``--tolerance E`` is kept by the written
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

from spline.points import offsets_of

from ..errors import UsageProblem
from ..names import quote
from ..numtext.formatter import MAX_PRECISION, equal_text, row_chunks
from ..pipeline import Built, whole_set
from ..read.model import POINTS, InputError
from . import rounding

if TYPE_CHECKING:
    from ..pipeline import Input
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


def _polyline(
    item: Built, how: tuple[str, float], precision: int, said: list[str] | None = None
) -> Any:
    """The library's polyline; its refusals (too many points) name the file and curve.

    A curve too short for ``--spacing D`` to give it a line (2 points) or a ring
    (3 and the closing one: a ring shorter than 2 D) is written through its own
    points, its segments' ends, with a warning: an islet beside a continent
    sampled at the continent's spacing stays a ring.  The warning goes to
    ``said``, to be given once every curve is written (a run that then fails
    says one line).
    """
    from spline import SplineError, sample

    kind, value = how
    seg = item.curve.segments
    flat = rounding.flattening(value, precision) if kind == "tolerance" else value
    try:
        if kind == "per_segment":
            return sample.per_segment(seg, int(value))
        if kind == "spacing":
            line = sample.by_spacing(seg, value)
            if len(line.points) >= (4 if item.curve.closed else 2):
                return line
            if said is not None:
                source = item.source
                said.append(f"warning: {source.source}: curve {quote(item.name)}: --spacing "
                            f"{value:g} leaves it {len(line.points)} "
                            f"point{'' if len(line.points) == 1 else 's'}; written through its "
                            f"{len(item.curve.points)} points")  # fmt: skip
            return sample.per_segment(seg, 1)
        return sample.flatten(seg, flat)
    except SplineError as exc:
        from ..errors import user_terms

        # the library saw the flattening's tolerance: the user gave another
        text = str(exc).replace(f"`tolerance` {flat!r}", f"`tolerance` {value!r}")
        where = item.source
        message = f"curve {quote(item.name)}: {user_terms(text)}"
        raise InputError(where.source, where.place, message) from None


def _polylines(
    named: list[tuple[Built, int]], how: tuple[str, float], said: list[str] | None = None
) -> list[Any]:
    """Every curve's polyline: ``--per-segment`` of a collection in one product
    (:func:`spline.sample.per_segment_set`), else (and for a refusal) curve by curve."""
    from spline import SplineError
    from spline.sample import MAX_POINTS, per_segment_set

    kind, value = how
    if kind != "per_segment" or len(named) < 2:
        return [_polyline(item, how, precision, said) for item, precision in named]
    done = whole_set([item for item, _ in named])  # its arrays as they are: no curve made
    if done is not None:
        segments, offsets = done.segments, done.offsets
    else:
        parts = [item.curve.segments for item, _ in named]
        segments, offsets = np.concatenate(parts), offsets_of([len(s) for s in parts])
    if len(segments) * int(value) + len(named) <= MAX_POINTS:
        try:
            return per_segment_set(segments, offsets, int(value))
        except SplineError:
            pass
    return [_polyline(item, how, precision, said) for item, precision in named]


def _blocks(
    named: list[tuple[Built, int]], lines: list[Any], extra: list[str], fixed: bool
) -> list[tuple[Built, Any, list[int]]]:
    """:func:`_distinct` of every curve; the repeats of all curves of one precision found
    in one pass (a run of about :data:`_WINDOW` rows at a time) when there are no columns
    (the same rows), wherever in the input they are."""
    out: list[Any] = [None] * len(named)
    refused: dict[int, InputError] = {}  # the first curve's refusal is the one raised

    def alone(j: int, precision: int) -> None:
        try:
            out[j] = (named[j][0], *_distinct(named[j][0], lines[j], extra, precision, fixed))
        except InputError as exc:
            refused[j] = exc.with_traceback(None)

    groups: dict[int, list[int]] = {}
    for j, (_, precision) in enumerate(named):
        groups.setdefault(precision, []).append(j)
    for precision, everyone in groups.items():
        if len(everyone) < 2 or extra:
            for j in everyone:
                alone(j, precision)
            continue
        for members in _chunked(everyone, [len(lines[j].points) for j in everyone]):
            _repeats_of(members, named, lines, precision, out, alone)
    if refused:
        raise refused[min(refused)]
    return out


def _chunked(members: list[int], rows: list[int]) -> Iterator[list[int]]:
    """``members`` in runs of about :data:`_WINDOW` rows (at least one each): the repeats of
    a run found in one pass, without a copy of every curve's rows at once."""
    run: list[int] = []
    total = 0
    for j, n in zip(members, rows, strict=True):
        if run and total + n > _WINDOW:
            yield run
            run, total = [], 0
        run.append(j)
        total += n
    if run:
        yield run


def _repeats_of(
    members: list[int], named: list[tuple[Built, int]], lines: list[Any], precision: int,
    out: list[Any], alone: Any,
) -> None:  # fmt: skip
    """:func:`_blocks` of the curves ``members``, of one precision, in one pass."""
    from ..numtext.formatter import repeated_rows

    points = [lines[i].points for i in members]
    sizes = np.array([len(p) for p in points])
    starts = offsets_of(sizes)
    repeated = repeated_rows(np.concatenate(points), precision)
    repeated[starts[:-1]] = False  # a curve's first row repeats nothing
    kept = sizes - np.add.reduceat(repeated, starts[:-1])
    for k, i in enumerate(members):
        item = named[i][0]
        least = 4 if item.closed else 2
        if kept[k] < least:  # more decimals, or its refusal: as one curve
            alone(i, precision)
            continue
        drop = repeated[starts[k] : starts[k + 1]]
        table = points[k] if kept[k] == sizes[k] else points[k][~drop]
        out[i] = (item, table, [precision, precision])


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

    least = 4 if item.closed else 2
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
            f"point{'' if len(table) == 1 else 's'} at {precision} decimals; "
            + rounding.precision_advice(precision),
        )
    return table, digits


def _unspoiled(
    blocks: list[Any], lines: list[Any], extra: list[str], fixed: bool, said: list[str]
) -> list[Any]:
    """``blocks`` with more decimals for each ring that its rounding makes touch or cross
    itself, where its polyline does not: at the hairpin tip of a narrow estuary, rounding
    to the default decimals of a country's size wrote one vertex twice (``A, B, A``),
    and GEOS calls such a ring invalid.  With an explicit ``--precision`` (``fixed``)
    the rings keep it, and one warning says how many rounding spoiled."""
    from ..numtext.formatter import MAX_PRECISION

    out = list(blocks)
    todo = [j for j, (item, _, _) in enumerate(out) if item.closed]
    spoiled: list[int] = []
    first = True
    while todo:
        bad = _spoiled([out[j][1] for j in todo], [out[j][2][0] for j in todo])
        spoiled = [todo[k] for k in bad]
        if first and spoiled:  # of those, the rings whose own polyline is simple
            own = set(_spoiled([lines[j].points for j in spoiled], [None] * len(spoiled)))
            spoiled = [j for n, j in enumerate(spoiled) if n not in own]
        first = False
        if fixed:
            break
        todo = []
        for j in spoiled:
            item, _, digits = out[j]
            if digits[0] < MAX_PRECISION:
                out[j] = (item, *_distinct(item, lines[j], extra, digits[0] + 1, fixed))
                todo.append(j)
    if fixed and spoiled:
        item, _, digits = out[spoiled[0]]
        n = len(spoiled)
        said.append(f"warning: rounding to --precision {digits[0]} makes {n} "
                    f"ring{'' if n == 1 else 's'} touch or cross itself (curve "
                    f"{quote(item.name)}{' and others' if n > 1 else ''}); more decimals "
                    f"keep {'it' if n == 1 else 'them'} simple")  # fmt: skip
    return out


def _spoiled(tables: list[Any], precisions: list[int | None]) -> list[int]:
    """The positions of the rings (tables whose first two columns are ``x``, ``y``, ending at
    their first point) that GEOS does not call simple once rounded to their precision (None:
    as they are).  Rounded values are what the text reads back as, to the last bit but in a
    tie.  Rings of one precision go together, about :data:`_WINDOW` vertices at a time, so
    that the copies stay small beside the tables (a ring of 4 million points: its own)."""
    import shapely

    out: list[int] = []
    groups: dict[int | None, list[int]] = {}
    for k, precision in enumerate(precisions):
        groups.setdefault(precision, []).append(k)
    for precision, members in groups.items():
        for run in _chunked(members, [len(tables[k]) for k in members]):
            sizes = [len(tables[k]) for k in run]
            xy = np.concatenate([tables[k][:, :2] for k in run])
            if precision is not None:
                scale = 10.0**precision
                xy *= scale
                np.rint(xy, out=xy)
                xy /= scale
            ids = np.repeat(np.arange(len(run)), sizes)
            rings = shapely.linearrings(xy, indices=ids)
            del xy, ids
            simple = shapely.is_simple(rings)
            out += [k for k, ok in zip(run, simple.tolist(), strict=True) if not ok]
    return sorted(out)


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
    named: list[tuple[Built, int]],
    how: tuple[str, float],
    request: SampleRequest,
    inputs: list[Input] | None = None,
) -> bytes:
    """Every curve's polyline in the chosen format."""
    return b"".join(sample_chunks(named, how, request, inputs))


def sample_chunks(
    named: list[tuple[Built, int]],
    how: tuple[str, float],
    request: SampleRequest,
    inputs: list[Input] | None = None,
) -> Iterator[bytes | bytearray]:
    """:func:`sample_bytes` in consecutive pieces, to write without holding the text whole.

    Every polyline is made (and every refusal raised) now, before the first
    piece; the text is formatted as the pieces are taken.  ``inputs`` (the
    inputs that hold the curves of ``named``) give GeoJSON and WKT their
    features (:mod:`cli.write.features`); without them each curve is one.
    """
    extra = [c for c in request.columns.split(",") if c]
    fmt = request.fmt
    fixed = request.precision is not None
    said: list[str] = []
    lines = _polylines(named, how, said)
    blocks = _unspoiled(_blocks(named, lines, extra, fixed), lines, extra, fixed, said)
    top: dict[str, Any] = {}
    if fmt == "geojson" and inputs is not None:
        from .features import collection_members

        top, differ = collection_members(inputs)
        said += [differ] if differ else []
    if not request.quiet:  # every refusal is past: the warnings of a run that succeeds
        from ..errors import say

        for warning in said:
            say(warning)
    if fmt == "csv":
        return _csv(blocks, extra, several=len(named) > 1)
    if fmt == "json":
        return _json(blocks, extra)
    from .features import features_of

    if inputs is None:
        from ..pipeline import Input
        from ..read.model import Curves

        inputs = [Input([item for item, _ in named], Curves([], []))]
    tables = Tables(blocks)
    features = features_of(inputs, members=fmt != "wkt")  # WKT writes no members
    if fmt == "wkt":
        return _wkts(features, tables)
    return _geojson(features, tables, extra, top)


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


def _shape_names(blocks: list[Any]) -> dict[int, str] | None:
    """A distinct ``shape`` value per unit (by ``id`` of its Unit), so that CSV and JSON
    read back as the same shapes; None when no curve is a ring of one."""
    from ..names import Unique

    units = [item.source.unit for item, _, _ in blocks if item.source.unit is not None]
    if not units:
        return None
    unique = Unique()
    names: dict[int, str] = {}
    for unit in units:
        if id(unit) not in names:
            names[id(unit)] = unique(unit.name)
    return names


def _csv(blocks: list[Any], extra: list[str], several: bool) -> Iterator[bytes | bytearray]:
    shapes = _shape_names(blocks)
    header = (["shape"] if shapes else []) + (["curve"] if several else []) + ["x", "y", *extra]
    yield ",".join(header).encode() + b"\n"
    for item, table, digits in blocks:
        seps = [b","] * (table.shape[1] - 1) + [b"\n"]
        prefix = _csv_name(item.name) if several else b""
        if shapes is not None:
            unit = item.source.unit
            prefix = (_csv_name(shapes[id(unit)]) if unit is not None else b",") + prefix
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


_MARK = b"\x01"  # starts each table's text in a window: no number or separator holds it
_WINDOW = 1 << 16  # rows formatted together


class Tables(dict[int, tuple[Any, list[int]]]):
    """id of a Built -> its table and decimals; and the coordinates' text of many small
    tables formatted together, a window of tables at a time.

    A formatter pass costs about as much for 20 rows as for thousands, so the
    tables of a collection are formatted :data:`_WINDOW` rows at a time, each
    table's first row marked, and the text cut at the marks: the same bytes as
    one table at a time.  A window holds tables of one number of decimals, the
    next ones in order that have it, so that a collection whose curves have
    two precisions, mixed, is still formatted in windows of thousands of rows.
    Only one window per kind and precision is held.
    """

    def __init__(self, blocks: list[Any]) -> None:
        super().__init__((id(item), (table, digits)) for item, table, digits in blocks)
        self.order = [(table, digits) for _, table, digits in blocks]
        self.at = {id(table): j for j, (table, _) in enumerate(self.order)}
        self.texts: dict[tuple[str, int], bytes] = {}
        self.windows: dict[tuple[str, tuple[int, ...]], list[int]] = {}

    def _window(self, kind: str, first: int) -> None:
        """Format, as ``kind``, the table ``first`` and the next ones of its decimals, up to
        :data:`_WINDOW` rows; the last window of that kind and those decimals is dropped."""
        digits = self.order[first][1][:2]
        key = (kind, tuple(digits))
        for j in self.windows.pop(key, []):
            self.texts.pop((kind, j), None)
        members, rows = [], 0
        for j in range(first, len(self.order)):
            if rows >= _WINDOW:
                break
            table, d = self.order[j]
            if j > first and (d[:2] != digits or len(table) == 0):
                continue  # another window's, or no text
            if j > first and len(table) > _WINDOW:
                break  # streamed alone
            members.append(j)
            rows += len(table)
        group = [self.order[j][0][:, :2] for j in members]
        prefix = np.full((rows, 1), ord(" ") if kind == "wkt" else ord("["), dtype=np.uint8)
        if kind != "wkt":
            prefix = np.concatenate([np.full((rows, 1), ord(" "), dtype=np.uint8), prefix], 1)
        starts = np.cumsum([0] + [len(t) for t in group[:-1]])
        prefix[starts, 0] = _MARK[0]
        seps = [b" ", b","] if kind == "wkt" else [b", ", b"],"]
        text = b"".join(row_chunks(np.concatenate(group), digits, seps, prefix))
        for j, piece in zip(members, text.split(_MARK)[1:], strict=True):
            self.texts[(kind, j)] = piece[:-1]  # the last row's comma
        self.windows[key] = members

    def rows(self, kind: str, table: Any, digits: list[int]) -> Iterator[bytes | bytearray]:
        """The rows of ``table`` as ``kind`` (``"json"``: ``[x, y], [x, y]``; ``"wkt"``:
        ``x y, x y``), from the window when the table is one of the blocks'."""
        held = self.held(kind, table)
        if held is not None:
            yield held
        elif kind == "wkt":  # a large one (or none): streamed alone
            yield from _trimmed(row_chunks(table[:, :2], digits[:2], [b" ", b", "]), 2)
        else:
            yield from _trimmed(row_chunks(table[:, :2], digits[:2], [b", ", b"], "],
                                           prefix=b"["), 2)  # fmt: skip

    def held(self, kind: str, table: Any) -> bytes | None:
        """:meth:`rows` of a table formatted in a window, at once; None for one streamed."""
        j = self.at.get(id(table))
        if j is None or len(table) == 0 or len(table) > _WINDOW:
            return None
        if (kind, j) not in self.texts:
            self._window(kind, j)
        return self.texts[(kind, j)]


def _table_of(ring: Any, tables: Tables) -> tuple[Any, list[int]]:
    """A ring's table as written: closed, and backwards when RFC 7946 says so."""
    table, digits = tables[id(ring.curve)]
    if not ring.curve.curve.closed:  # a ring read open (--open): closed, unless it ends there
        x, y = table[[0, -1], 0], table[[0, -1], 1]
        same = equal_text(x[:1], x[1:], digits[0]) & equal_text(y[:1], y[1:], digits[1])
        if not same[0]:
            table = np.concatenate([table, table[:1]])
    return (table[::-1] if ring.backwards else table), digits


def _wkts(features: list[Any], tables: Tables) -> Iterator[bytes | bytearray]:
    """One geometry for one feature; several make one ``GEOMETRYCOLLECTION``, a member a line,
    so that the file is one WKT any reader takes whole.  A null geometry has no WKT."""
    nodes = [f.geometry for f in features if f.geometry is not None]
    if len(nodes) == 1:
        yield from _wkt(nodes[0], tables)
        yield b"\n"
        return
    yield b"GEOMETRYCOLLECTION (\n"
    for j, node in enumerate(nodes):
        yield from _wkt(node, tables)
        yield b",\n" if j < len(nodes) - 1 else b"\n"
    yield b")\n"


def _wkt_coords(table: Any, digits: list[int], tables: Tables) -> Iterator[bytes | bytearray]:
    yield b"("
    yield from tables.rows("wkt", table, digits)
    yield b")"


def _ring_list(rings: list[Any], tables: Tables, kind: str) -> Iterator[bytes | bytearray]:
    """A polygon's rings as written: ``(ring, ...)`` in WKT, ``[ring, ...]`` in GeoJSON."""
    wkt = kind == "wkt"
    yield b"(" if wkt else b"["
    for k, ring in enumerate(rings):
        yield b", " if k else b""
        yield from (_wkt_coords if wkt else _coords)(*_table_of(ring, tables), tables)
    yield b")" if wkt else b"]"


def _as_read(v: float) -> str:
    """A passed-through coordinate as the shortest text that reads back as it: ``5``, not
    ``5.0`` (-0.0 stays itself)."""
    text = repr(v)
    return text[:-2] if text.endswith(".0") and text != "-0.0" else text


def _wkt(node: Any, tables: Tables) -> Iterator[bytes | bytearray]:
    """One geometry's WKT, streamed."""
    kind, parts = node.kind, node.parts
    yield kind.upper().encode() + b" "
    if (isinstance(parts, list) or kind in POINTS) and not len(parts):
        yield b"EMPTY"
    elif kind in POINTS:  # as it came
        texts = [f"{_as_read(x)} {_as_read(y)}" for x, y in parts.tolist()]
        inner = texts[0] if kind == "Point" else ", ".join(f"({t})" for t in texts)
        yield f"({inner})".encode()
    elif kind == "LineString":
        yield from _wkt_coords(*tables[id(parts)], tables)
    elif kind == "Polygon":
        yield from _ring_list(parts, tables, "wkt")
    else:
        yield b"("
        for k, part in enumerate(parts):
            yield b", " if k else b""
            if kind == "MultiLineString":
                yield from _wkt_coords(*tables[id(part)], tables)
            elif kind == "MultiPolygon":
                yield from _ring_list(part, tables, "wkt")
            else:
                yield from _wkt(part, tables)
        yield b")"


def _coords(table: Any, digits: list[int], tables: Tables) -> Iterator[bytes | bytearray]:
    yield b"["
    yield from tables.rows("json", table, digits)
    yield b"]"


def _json_numbers(values: Any, digits: int) -> Iterator[bytes | bytearray]:
    yield b"["
    yield from _trimmed(row_chunks(values[:, None], [digits], [b", "]), 2)
    yield b"]"


def _json(blocks: list[Any], extra: list[str]) -> Iterator[bytes | bytearray]:
    tables = Tables(blocks)
    shapes = _shape_names(blocks) or {}
    yield b"[\n"
    for k, (item, table, digits) in enumerate(blocks):
        head: dict[str, Any] = {"name": item.name, "closed": item.curve.closed}
        if item.source.unit is not None:
            head["shape"] = shapes[id(item.source.unit)]
        yield (b",\n" if k else b"") + json.dumps(head)[:-1].encode() + b', "points": '
        yield from _coords(table, digits, tables)
        for j, name in enumerate(extra, start=2):
            yield f', "{name}": '.encode()
            yield from _json_numbers(table[:, j], digits[j])
        yield b"}"
    yield b"\n]\n"


def _geometry(node: Any, tables: Tables) -> Iterator[bytes | bytearray]:
    """One geometry's GeoJSON, streamed, its foreign members after its coordinates."""
    yield from _shape(node, tables)
    if node.members:
        yield b", " + _STRICT(node.members)[1:-1].encode()
    yield b"}"


def _shape(node: Any, tables: Tables) -> Iterator[bytes | bytearray]:
    """:func:`_geometry` without its closing brace."""
    kind, parts = node.kind, node.parts
    if kind == "GeometryCollection":
        yield b'{"type": "GeometryCollection", "geometries": ['
        for k, member in enumerate(parts):
            yield b", " if k else b""
            yield from _geometry(member, tables)
        yield b"]"
        return
    yield b'{"type": "' + kind.encode() + b'", "coordinates": '
    if kind in POINTS:  # as it came
        points = "[" + ", ".join(f"[{_as_read(x)}, {_as_read(y)}]" for x, y in parts.tolist()) + "]"
        yield (points[1:-1] if kind == "Point" and len(parts) else points).encode()
    elif isinstance(parts, list) and not parts:
        yield b"[]"
    elif kind == "LineString":
        yield from _coords(*tables[id(parts)], tables)
    elif kind == "Polygon":
        yield from _ring_list(parts, tables, "json")
    else:
        yield b"["
        for k, part in enumerate(parts):
            yield b", " if k else b""
            if kind == "MultiLineString":
                yield from _coords(*tables[id(part)], tables)
            else:
                yield from _ring_list(part, tables, "json")
        yield b"]"


def _columns(
    node: Any, tables: Tables, extra: list[str], first: bool = False
) -> Iterator[bytes | bytearray]:
    """``, "s": [...]`` per column (no comma before the ``first``): one array for a feature
    of one curve, else one per curve in the order of its coordinates (a ring's as written)."""
    from .features import curves_in

    curves = curves_in(node)
    rings = {id(r.curve): r for r in _rings_in(node)}
    for j, name in enumerate(extra, start=2):
        yield ("" if first and j == 2 else ", ").encode() + f'"{name}": '.encode()
        yield b"" if len(curves) == 1 else b"["
        for k, item in enumerate(curves):
            ring = rings.get(id(item))
            table, digits = tables[id(item)] if ring is None else _table_of(ring, tables)
            values = table[:, j]
            if name == "curvature" and ring is not None and ring.backwards:
                values = -values  # signed along the ring as written (0.0 stays 0.0: + 0.0)
                values += 0.0
            yield b", " if k else b""
            yield from _json_numbers(values, digits[j])
        yield b"" if len(curves) == 1 else b"]"


def _rings_in(node: Any) -> list[Any]:
    """Every ring of a geometry, members of a GeometryCollection too."""
    if node.kind == "GeometryCollection":
        return [r for member in node.parts for r in _rings_in(member)]
    if node.kind == "Polygon":
        return list(node.parts)
    if node.kind == "MultiPolygon":
        return [r for p in node.parts for r in p]
    return []


def _members(f: Any, tables: Tables, extra: list[str]) -> Iterator[bytes | bytearray]:
    """A GeoJSON input's feature up to its geometry: its members as they came, the
    columns added to its ``properties`` (where a property of that name is replaced)."""
    columns = bool(extra) and f.geometry is not None and f.geometry.kind not in POINTS
    if not columns:  # one encoding of them all: the text of one key after the other
        yield _STRICT(f.members)[:-1].encode()
        return
    members = dict(f.members)
    if not isinstance(members.get("properties"), dict):
        members["properties"] = {}
    yield b"{"
    for k, (key, value) in enumerate(members.items()):
        yield (", " if k else "").encode() + json.dumps(key).encode() + b": "
        if key == "properties":
            props = {name: v for name, v in value.items() if name not in extra}
            yield _STRICT(props)[:-1].encode()
            yield from _columns(f.geometry, tables, extra, first=not props)
            yield b"}"
        else:
            yield _STRICT(value).encode()


_STRICT = json.JSONEncoder(allow_nan=False).encode  # json.dumps(value, allow_nan=False), made once


def _small_line(f: Any, tables: Tables, extra: list[str]) -> bytes | None:
    """A feature of one LineString held in a window, without columns, as one piece (what
    :func:`_members` and :func:`_geometry` write); None for any other."""
    node = f.geometry
    if extra or node is None or node.kind != "LineString" or isinstance(node.parts, list):
        return None
    if node.members:
        return None
    table, _ = tables[id(node.parts)]
    rows = tables.held("json", table)
    if rows is None:
        return None
    head = _STRICT(f.members)[:-1].encode()
    return b"".join((head, b', "geometry": {"type": "LineString", "coordinates": [', rows,
                     b"]}}"))  # fmt: skip


def _geojson(
    features: list[Any], tables: Tables, extra: list[str], top: dict[str, Any]
) -> Iterator[bytes | bytearray]:
    """The FeatureCollection, with ``top``: the input collection's own members."""
    head = _STRICT({"type": "FeatureCollection", **top, "features": []})[:-3]
    yield head.encode() + b"[\n"
    for k, f in enumerate(features):
        yield b",\n" if k else b""
        if f.members is None:
            props = json.dumps({"name": f.name})[:-1].encode()
            yield b'{"type": "Feature", "properties": ' + props
            if f.geometry is not None:
                yield from _columns(f.geometry, tables, extra)
            yield b"}"
        else:
            line = _small_line(f, tables, extra)
            if line is not None:  # nearly every feature of a large collection: one piece
                yield line
                continue
            yield from _members(f, tables, extra)
        yield b', "geometry": '
        if f.geometry is None:
            yield b"null}"
        else:
            yield from _geometry(f.geometry, tables)
            yield b"}"
    yield b"\n]}\n"
