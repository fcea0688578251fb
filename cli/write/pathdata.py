"""SVG path data (the ``d`` attribute) from Bezier segments, whole or cut in chunks.

Notation: ``segments`` ``(k, 4, 2)`` ``[p0, c1, c2, p1]`` per segment, ``p``
points, ``apex`` ``(k, 2)`` the control point of a quadratic segment, ``P`` the
precision (decimals).

The form is compact and valid SVG path syntax: ``M x,y`` once, then per segment
``C x,y x,y x,y`` (or ``Q ax,ay x,y`` where the library marks the segment
quadratic) with no space before a command letter, then ``Z`` for a closed
curve: ``M1,2C3,4 5,6 7,8Q9,10 11,12Z``.  Numbers come from
:func:`cli.numtext.formatter.format_rows` (fixed point, trailing zeros trimmed).  Input y
points up (mathematical axes); the SVG y axis points down, so y is negated
unless ``y_down``.

:func:`path_data` is the one source of ``d``: ``cardinal path`` prints it and
the SVG writer writes it, unless it is longer than an attribute may be
(librsvg refuses attributes over 10 MB); then :func:`split_path` cuts it at
segment boundaries into chunks of at most ``limit`` bytes, each a subpath that
starts with ``M`` at its first point.  Split chunks carry no ``Z``: a ``Z`` in
the last chunk would close to that chunk's start, not the curve's.

The commands are formatted ``PIECE`` segments at a time (a
:class:`cli.numtext.formatter.Formatter` per command shape), so neither a table of the
whole curve nor a second copy of its text is made: chunks are joined from
the pieces directly.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..numtext.formatter import Formatter, format_rows

MAX_ATTRIBUTE_BYTES = 8_000_000
_M_SEPS = [b",", b""]
_C_SEPS = [b",", b" ", b",", b" ", b",", b""]
_Q_SEPS = [b",", b" ", b",", b""]
_MAX_RUNS = 64  # more runs of one command than this: one table with a mask is quicker
PIECE = 1 << 13  # segments formatted at a time: their tables stay small

Floats = NDArray[np.float64]
Points = NDArray[np.complex128]  # a point (x, y) as x + iy


def path_data(
    segments: ArrayLike,
    quadratic: ArrayLike,
    apex: ArrayLike,
    closed: bool,
    precision: int,
    y_down: bool = False,
) -> bytes:
    """The path data ``d`` of a curve, in one piece.

    Parameters
    ----------
    segments : (k, 4, 2) array_like
        ``[p0, c1, c2, p1]`` per segment, ``k >= 1``.
    quadratic : (k,) bool array_like
        Segments written ``Q`` with control point ``apex[i]``.
    apex : (k, 2) array_like
        Used where ``quadratic``; other rows are ignored (may be NaN).
    closed : bool
        Append ``Z``.
    precision : int
        Decimals, in ``[0, 17]``.
    y_down : bool
        Keep y as given instead of negating it.

    Examples
    --------
    >>> seg = [[[0, 0], [1, 2], [3, 2], [4, 0]], [[4, 0], [5, -1], [6, 0], [6, 1]]]
    >>> path_data(seg, [False, True], [[0, 0], [5, -1.5]], False, 2)
    b'M0,0C1,-2 3,-2 4,0Q5,1.5 6,-1'
    """
    tail = b"Z" if _flag(closed, "closed") else b""
    start, pieces = _pieces(segments, quadratic, apex, precision, y_down)
    return b"".join([start, *(text for text, _ in pieces), tail])


def split_path(
    segments: ArrayLike,
    quadratic: ArrayLike,
    apex: ArrayLike,
    closed: bool,
    precision: int,
    y_down: bool = False,
    limit: int = MAX_ATTRIBUTE_BYTES,
) -> list[bytes]:
    """:func:`path_data` as chunks of at most ``limit`` bytes, cut between segments.

    One chunk, equal to :func:`path_data`, when it fits; otherwise subpaths, each
    ``M`` at its first point followed by whole segments, with no ``Z``.

    Examples
    --------
    >>> seg = [[[0, 0], [1, 1], [2, 1], [3, 0]], [[3, 0], [4, 1], [5, 1], [6, 0]]]
    >>> split_path(seg, [False, False], [[0, 0], [0, 0]], False, 0, limit=20)
    [b'M0,0C1,-1 2,-1 3,0', b'M3,0C4,-1 5,-1 6,0']
    """
    if isinstance(limit, bool) or not isinstance(limit, int | np.integer) or limit < 1:
        raise ValueError(f"`limit` must be a positive int, got {limit!r}")
    tail = b"Z" if _flag(closed, "closed") else b""
    start, pieces = _pieces(segments, quadratic, apex, precision, y_down)
    seg = np.asarray(segments, dtype=np.float64)
    chunks: list[bytes] = []
    move, parts, size, index = start, [], 0, 0  # the chunk's M, its commands, its first segment
    for part in pieces:
        parts.append(part)
        size += len(part[0])
        while len(move) + size > limit:
            head, done, parts = _cut(parts, limit - len(move))
            chunks.append(b"".join([move, *head]))
            index += done
            size = sum(len(text) for text, _ in parts)
            move = b"M" + format_rows(_drawn_table(seg[index : index + 1, 0], y_down),
                                      precision, _M_SEPS)  # fmt: skip
    rows = [text for text, _ in parts]
    if not chunks:  # the whole path in one piece, closed if the Z fits too
        return [b"".join([start, *rows, tail if len(start) + size + len(tail) <= limit else b""])]
    return chunks + [b"".join([move, *rows])] if size else chunks


def _cut(
    parts: list[tuple[bytes, int]], room: int
) -> tuple[list[bytes], int, list[tuple[bytes, int]]]:
    """Commands cut before the last command letter in ``room`` bytes (after the first letter).

    ``parts`` are (text, segments) of whole segments; returns the texts before
    the cut, how many segments they hold, and the parts after it.
    """
    starts = np.cumsum([0] + [len(text) for text, _ in parts[:-1]])
    j = int(np.searchsorted(starts, room, side="right")) - 1  # the part holding byte `room`
    for i in range(j, -1, -1):
        text, count = parts[i]
        lo, hi = (1 if i == 0 else 0), min(len(text), room - int(starts[i]) + 1)
        end = max(text.rfind(b"C", lo, hi), text.rfind(b"Q", lo, hi))
        if end >= 0:
            before = text.count(b"C", 0, end) + text.count(b"Q", 0, end)
            done = sum(c for _, c in parts[:i]) + before
            head = [t for t, _ in parts[:i]] + [text[:end]]
            return head, done, [(text[end:], count - before), *parts[i + 1 :]]
    raise ValueError(f"`limit` must hold one segment's path data, got {room}")


def drawn_bbox(bbox: ArrayLike, y_down: bool = False) -> tuple[float, float, float, float]:
    """A bounding box ``(xmin, ymin, xmax, ymax)`` in drawn coordinates (y negated unless y_down).

    >>> drawn_bbox([0.0, 1.0, 2.0, 3.0])
    (0.0, -3.0, 2.0, -1.0)
    """
    b = np.asarray(bbox, dtype=np.float64)
    if b.shape != (4,) or not np.isfinite(b).all() or b[0] > b[2] or b[1] > b[3]:
        raise ValueError(f"`bbox` must be finite (xmin, ymin, xmax, ymax), got {bbox!r}")
    x0, y0, x1, y1 = (float(c) for c in b)
    return (x0, y0, x1, y1) if y_down else (x0, -y1, x1, -y0)


def drawn_bboxes(
    bboxes: ArrayLike, y_down: bool = False
) -> list[tuple[float, float, float, float]]:
    """:func:`drawn_bbox` of every row of ``bboxes`` ``(m, 4)``, in one pass.

    >>> drawn_bboxes([[0.0, 1.0, 2.0, 3.0], [4.0, 5.0, 6.0, 7.0]], y_down=True)
    [(0.0, 1.0, 2.0, 3.0), (4.0, 5.0, 6.0, 7.0)]
    """
    b = np.asarray(bboxes, dtype=np.float64)
    if b.ndim != 2 or b.shape[1] != 4:
        raise ValueError(f"`bboxes` must have shape (m, 4), got {b.shape}")
    if not (np.isfinite(b).all() and (b[:, 0] <= b[:, 2]).all() and (b[:, 1] <= b[:, 3]).all()):
        raise ValueError("every bbox must be finite (xmin, ymin, xmax, ymax)")
    drawn = b if y_down else np.column_stack([b[:, 0], -b[:, 3], b[:, 2], -b[:, 1]])
    return [(x0, y0, x1, y1) for x0, y0, x1, y1 in drawn.tolist()]


def _flag(value: object, name: str) -> bool:
    if not isinstance(value, bool | np.bool_):
        raise ValueError(f"`{name}` must be a bool, got {value!r}")
    return bool(value)


def _pieces(
    segments: ArrayLike, quadratic: ArrayLike, apex: ArrayLike, precision: int, y_down: bool
) -> tuple[bytes, Iterator[tuple[bytes, int]]]:
    """``M x,y`` and the segment commands in pieces (text, segments), checked now.

    ``C`` and ``Q`` appear nowhere else.  A piece's table is made for a few
    thousand segments at a time, so no table of the whole curve is held; a
    point ``(x, y)`` is one complex number, so that a pair moves, and its y is
    negated (``conj``), in one operation.
    """
    seg, quad, top = _drawable(segments, quadratic, apex)
    y_down = _flag(y_down, "y_down")
    start = b"M" + format_rows(_drawn_table(seg[:1, 0], y_down), precision, _M_SEPS)
    points = np.ascontiguousarray(seg).view(np.complex128)[..., 0]  # (k, 4)
    tops = np.ascontiguousarray(top).view(np.complex128)[:, 0]
    cuts = np.flatnonzero(quad[1:] != quad[:-1]) + 1
    if len(cuts) >= _MAX_RUNS:
        return start, _mixed(points, quad, tops, precision, y_down)
    return start, _runs(points, quad, tops, precision, y_down, [0, *cuts, len(seg)])


def _drawn(pairs: list[Points], y_down: bool) -> Floats:
    """A table of the given point columns, as drawn."""
    table = np.empty((len(pairs[0]), len(pairs)), dtype=np.complex128)
    for j, column in enumerate(pairs):
        table[:, j] = column
    if not y_down:
        np.conjugate(table, out=table)
    out: Floats = table.view(np.float64)
    return out


def _runs(points: Points, quad: NDArray[np.bool_], tops: Points, precision: int, y_down: bool,
          bounds: list[int]) -> Iterator[tuple[bytes, int]]:  # fmt: skip
    """Runs of one command: uniform rows, the fastest way through the formatter."""
    cubic = Formatter(precision, _C_SEPS)
    square = Formatter(precision, _Q_SEPS)
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        for lo in range(a, b, PIECE):
            hi = min(b, lo + PIECE)
            p = points[lo:hi]
            if quad[a]:
                yield square.text(_drawn([tops[lo:hi], p[:, 3]], y_down), b"Q"), hi - lo
            else:
                yield cubic.text(_drawn([p[:, 1], p[:, 2], p[:, 3]], y_down), b"C"), hi - lo


def _mixed(points: Points, quad: NDArray[np.bool_], tops: Points, precision: int,
           y_down: bool) -> Iterator[tuple[bytes, int]]:  # fmt: skip
    """Commands when C and Q alternate often: one table, a Q row drops its middle pair."""
    rows = Formatter(precision, _C_SEPS)
    for lo in range(0, len(points), PIECE):
        hi = min(len(points), lo + PIECE)
        q, p = quad[lo:hi], points[lo:hi]
        table = _drawn([np.where(q, tops[lo:hi], p[:, 1]), p[:, 2], p[:, 3]], y_down)
        prefix = np.where(q, np.uint8(ord("Q")), np.uint8(ord("C")))[:, None]
        keep = np.ones((hi - lo, 6), dtype=bool)
        keep.view(np.uint16)[:, 1] = np.where(q, 0, 0x0101)  # Q: drop the second pair
        yield rows.text(table, prefix, keep), hi - lo


def _drawn_table(table: Floats, y_down: bool) -> Floats:
    """Rows of x, y pairs as drawn: every second column negated unless ``y_down``."""
    if y_down:
        return table
    out = table.copy()
    np.negative(out[:, 1::2], out=out[:, 1::2])
    return out


def _drawable(
    segments: ArrayLike, quadratic: ArrayLike, apex: ArrayLike
) -> tuple[Floats, NDArray[np.bool_], Floats]:
    seg = np.asarray(segments, dtype=np.float64)
    if seg.ndim != 3 or seg.shape[1:] != (4, 2) or len(seg) == 0:
        raise ValueError(f"`segments` must be a (k, 4, 2) array with k >= 1, got shape {seg.shape}")
    quad = np.asarray(quadratic)
    if quad.dtype != np.bool_ or quad.shape != (len(seg),):
        raise ValueError(
            f"`quadratic` must be a ({len(seg)},) bool array, got {quad.dtype} {quad.shape}"
        )
    top = np.asarray(apex, dtype=np.float64)
    if top.shape != (len(seg), 2):
        raise ValueError(f"`apex` must be a ({len(seg)}, 2) array, got shape {top.shape}")
    pair = np.isfinite(top).view(np.uint16)[:, 0] == 0x0101  # both coordinates finite
    if not (np.isfinite(seg).all() and (pair | ~quad).all()):
        raise ValueError("`segments` and `apex` (where quadratic) must be finite")
    return seg, quad, top


def set_path_data(
    segments: ArrayLike,
    quadratic: ArrayLike,
    apex: ArrayLike,
    offsets: ArrayLike,
    closed: ArrayLike,
    precision: int,
    y_down: bool = False,
) -> list[bytes]:
    """:func:`path_data` of every curve of a set, formatted in one pass: the same bytes.

    Curve ``j`` is ``segments[offsets[j]:offsets[j + 1]]``.  One table holds a
    row per curve start (``M``: its pair in the last two cells) and per segment
    (``C``, or ``Q`` without the middle pair); ``M`` appears nowhere else, so
    the text splits into curves there.

    >>> seg = [[[0, 0], [1, 2], [3, 2], [4, 0]], [[9, 9], [9, 8], [8, 8], [8, 9]]]
    >>> set_path_data(seg, [False, False], [[0, 0], [0, 0]], [0, 1, 2], [False, True], 0)
    [b'M0,0C1,-2 3,-2 4,0', b'M9,-9C9,-8 8,-8 8,-9Z']
    """
    seg, quad, top = _drawable(segments, quadratic, apex)
    o = np.asarray(offsets, dtype=np.intp)
    shut = np.asarray(closed, dtype=bool)
    y_down = _flag(y_down, "y_down")
    m, k = len(o) - 1, len(seg)
    if o.ndim != 1 or m < 1 or o[0] != 0 or o[-1] != k or (np.diff(o) < 1).any():
        raise ValueError("`offsets` must rise from 0 to the number of segments, every curve one")
    if shut.shape != (m,):
        raise ValueError(f"`closed` must hold one flag per curve ({m}), got shape {shut.shape}")
    points = np.ascontiguousarray(seg).view(np.complex128)[..., 0]  # (k, 4)
    tops = np.ascontiguousarray(top).view(np.complex128)[:, 0]
    cid = np.repeat(np.arange(m), np.diff(o))
    row = np.arange(k) + cid + 1  # each curve's rows: its M, then its segments
    moves = o[:-1] + np.arange(m)
    n = k + m
    a, b, c = (np.zeros(n, dtype=np.complex128) for _ in range(3))
    a[row] = np.where(quad, tops, points[:, 1])
    b[row] = points[:, 2]
    c[row] = points[:, 3]
    c[moves] = points[o[:-1], 0]
    letter = np.full(n, ord("C"), dtype=np.uint8)
    letter[row[quad]] = ord("Q")
    letter[moves] = ord("M")
    keep = np.ones((n, 6), dtype=bool)
    keep[row[quad], 2:4] = False  # Q: no middle pair
    keep[moves, :4] = False  # M: the last pair only
    rows = Formatter(precision, _C_SEPS)
    parts = []
    for lo in range(0, n, PIECE):
        hi = min(n, lo + PIECE)
        table = _drawn([a[lo:hi], b[lo:hi], c[lo:hi]], y_down)
        parts.append(rows.text(table, letter[lo:hi, None], keep[lo:hi]))
    text = b"".join(parts)
    del parts  # the text is held once while it is cut, then once in its pieces
    out, at = [], 0
    for z in shut.tolist():  # every curve's text starts at its M (no other row holds one)
        end = text.find(b"M", at + 1)
        end = len(text) if end < 0 else end
        out.append(text[at:end] + b"Z" if z else text[at:end])
        at = end
    return out
