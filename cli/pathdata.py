"""SVG path data (the ``d`` attribute) from Bezier segments, whole or cut in chunks.

Notation: ``segments`` ``(k, 4, 2)`` ``[p0, c1, c2, p1]`` per segment, ``p``
points, ``apex`` ``(k, 2)`` the control point of a quadratic segment, ``P`` the
precision (decimals).

The form is compact and valid SVG path syntax: ``M x,y`` once, then per segment
``C x,y x,y x,y`` (or ``Q ax,ay x,y`` where the library marks the segment
quadratic) with no space before a command letter, then ``Z`` for a closed
curve: ``M1,2C3,4 5,6 7,8Q9,10 11,12Z``.  Numbers come from
:func:`cli.numbers.format_rows` (fixed point, trailing zeros trimmed).  Input y
points up (mathematical axes); the SVG y axis points down, so y is negated
unless ``y_down``.

:func:`path_data` is the one source of ``d``: ``cardinal path`` prints it and
the SVG writer writes it, unless it is longer than an attribute may be
(librsvg refuses attributes over 10 MB); then :func:`split_path` cuts it at
segment boundaries into chunks of at most ``limit`` bytes, each a subpath that
starts with ``M`` at its first point.  Split chunks carry no ``Z``: a ``Z`` in
the last chunk would close to that chunk's start, not the curve's.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .numbers import format_rows

MAX_ATTRIBUTE_BYTES = 8_000_000
_M_SEPS = [b",", b""]
_C_SEPS = [b",", b" ", b",", b" ", b",", b""]
_Q_SEPS = [b",", b" ", b",", b""]
_MAX_RUNS = 64  # more runs of one command than this: one table with a mask is quicker
_QUAD_KEEP = np.array([True, True, False, False, True, True])  # Q: the apex, then the end

Floats = NDArray[np.float64]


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
    start, rows = _pieces(segments, quadratic, apex, precision, y_down)
    return start + rows + (b"Z" if _flag(closed, "closed") else b"")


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
    start, rows = _pieces(segments, quadratic, apex, precision, y_down)
    if len(start) + len(rows) + len(tail) <= limit:
        return [start + rows + tail]
    seg = np.asarray(segments, dtype=np.float64)
    chunks = []
    pos = index = 0  # where the chunk starts in `rows`, and its first segment
    while pos < len(rows):
        move = b"M" + format_rows(
            _drawn_table(seg[index : index + 1, 0], y_down), precision, _M_SEPS
        )
        room = limit - len(move)
        end = len(rows)
        if end - pos > room:  # cut before the last command letter that leaves the chunk in room
            window = (pos + 1, pos + room + 1)
            end = max(rows.rfind(b"C", *window), rows.rfind(b"Q", *window))
            if end < 0:
                raise ValueError(f"`limit` must hold one segment's path data, got {limit}")
        chunks.append(move + rows[pos:end])
        index += rows.count(b"C", pos, end) + rows.count(b"Q", pos, end)
        pos = end
    return chunks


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


def _flag(value: object, name: str) -> bool:
    if not isinstance(value, bool | np.bool_):
        raise ValueError(f"`{name}` must be a bool, got {value!r}")
    return bool(value)


def _pieces(
    segments: ArrayLike, quadratic: ArrayLike, apex: ArrayLike, precision: int, y_down: bool
) -> tuple[bytes, bytes]:
    """``M x,y`` and the segment commands (``C`` and ``Q`` appear nowhere else)."""
    seg, quad, top = _checked(segments, quadratic, apex)
    y_down = _flag(y_down, "y_down")
    start = b"M" + format_rows(_drawn_table(seg[:1, 0], y_down), precision, _M_SEPS)
    cuts = np.flatnonzero(quad[1:] != quad[:-1]) + 1
    if len(cuts) >= _MAX_RUNS:
        return start, _mixed(seg, quad, top, precision, y_down)
    texts = []
    for a, b in zip([0, *cuts], [*cuts, len(seg)], strict=True):
        # runs of one command: uniform rows, the fastest way through format_rows
        if quad[a]:
            table, seps, letter = np.concatenate([top[a:b], seg[a:b, 3]], axis=1), _Q_SEPS, b"Q"
        else:
            table, seps, letter = seg[a:b, 1:].reshape(b - a, 6), _C_SEPS, b"C"
        texts.append(format_rows(_drawn_table(table, y_down), precision, seps, letter))
    return start, b"".join(texts)


def _mixed(
    seg: Floats, quad: NDArray[np.bool_], top: Floats, precision: int, y_down: bool
) -> bytes:
    """Commands when C and Q alternate often: one table, a Q row drops its middle pair."""
    q = quad[:, None]
    table = np.concatenate([np.where(q, top, seg[:, 1]), np.where(q, 0.0, seg[:, 2]), seg[:, 3]], 1)
    prefix = np.where(quad, ord("Q"), ord("C")).astype(np.uint8)[:, None]
    keep = np.where(q, _QUAD_KEEP, True)
    return format_rows(_drawn_table(table, y_down), precision, _C_SEPS, prefix, keep=keep)


def _drawn_table(table: Floats, y_down: bool) -> Floats:
    """Rows of x, y pairs as drawn: every second column negated unless ``y_down``."""
    if y_down:
        return table
    out = table.copy()
    np.negative(out[:, 1::2], out=out[:, 1::2])
    return out


def _checked(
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
    if not np.isfinite(seg).all() or not np.isfinite(np.where(quad[:, None], top, 0.0)).all():
        raise ValueError("`segments` and `apex` (where quadratic) must be finite")
    return seg, quad, top
