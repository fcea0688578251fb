"""The polyline that the crossing search hands to shapely: a flattening, from coordinate rows.

Notation: ``x``, ``y`` the control points' rows ``(4, k)`` (``p0, c1, c2,
p1``, as in :class:`~spline.analysis.shape.Shape`), ``m`` pieces per segment,
``tol`` the flattening tolerance, ``N`` the polyline's vertex count.

:func:`outline` gives exactly the points of :func:`spline.sample.flatten`
(the same piece counts, the same Bernstein sums, the same end point): a
polyline within ``tol`` of the curve.  It differs in cost only.  It reads
rows instead of ``(k, 4, 2)`` strides and evaluates only the points inside
segments; a point at ``s = 0`` is the segment's first control point, which
is what the Bernstein sum gives there.  On a curve of a million short
segments nearly every vertex is a joint.  Consecutive repeated vertices are
dropped (shapely counts a zero-length edge as a self-touch).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ...points import Array, Index, offsets_of
from ...sample import MAX_POINTS, flatten

_BLOCK = 1 << 16  # edges per block of the test for edges turning back
_SEGMENTS = 1 << 15  # segments per block of the flattening, at most
_VERTICES = 1 << 14  # vertices per block of the flattening, about (a segment is not cut): in cache


class Outline(NamedTuple):
    """Vertices ``(N, 2)`` with their ``segment`` and ``s`` ``(N,)``, repeats dropped."""

    points: Array
    segment: Index
    s: Array


def piece_counts(x: Array, y: Array, tol: float | Array) -> Array:
    """:func:`spline.sample.piece_counts` from rows: ``ceil(sqrt(max|B''| / (8 tol)))``
    (``tol`` one for all segments, or each segment's).

    >>> x, y = np.array([[0.0], [1.0], [2.0], [3.0]]), np.array([[0.0], [1.0], [1.0], [0.0]])
    >>> piece_counts(x, y, 0.01).tolist()
    [9.0]
    """
    ax, ay = x[0] - 2.0 * x[1] + x[2], y[0] - 2.0 * y[1] + y[2]
    bx, by = x[1] - 2.0 * x[2] + x[3], y[1] - 2.0 * y[2] + y[3]
    m: Array = np.ones(x.shape[1])
    # one piece, surely (10% below the bound, in squares): most segments of a long curve
    with np.errstate(over="ignore", invalid="ignore"):
        square = np.maximum(ax * ax + ay * ay, bx * bx + by * by)
        more = np.flatnonzero(~(square <= 0.9 * (8.0 * tol / 6.0) ** 2))
    ax, ay, bx, by = ax[more], ay[more], bx[more], by[more]
    tol = np.asarray(tol)
    if tol.ndim:
        tol = tol[more]
    top = 6.0 * np.maximum(np.hypot(ax, ay), np.hypot(bx, by))
    with np.errstate(over="ignore"):
        m[more] = np.maximum(np.ceil(np.sqrt(top / (8.0 * tol)) * (1.0 + 1e-12)), 1.0)
    return m


def outline(x: Array, y: Array, tol: float) -> Outline:
    """The flattening within ``tol`` of the curve with control rows ``x``, ``y`` (module notes).

    >>> x, y = np.array([[0.0], [1.0], [2.0], [3.0]]), np.array([[0.0], [1.0], [1.0], [0.0]])
    >>> line = outline(x, y, 0.2)
    >>> line.points.tolist(), line.s.tolist()
    ([[0.0, 0.0], [1.5, 0.75], [3.0, 0.0]], [0.0, 0.5, 1.0])
    """
    return outlines(x, y, tol, np.array([0, x.shape[1]]))[0]


def outlines(
    x: Array, y: Array, tol: float | Array, offsets: Index, *, where: bool = True
) -> tuple[Outline, Index]:
    """The :func:`outline` of each curve of a set, one after the other, and the ragged offsets
    ``(m + 1,)`` of its vertices: curve ``c`` owns segments ``offsets[c]:offsets[c + 1]``
    (at least one) and ``tol`` is each segment's (or one for all).  ``where=False`` leaves
    the vertices' ``segment`` and ``s`` out (empty), for a caller that needs the points only.

    The vertices are made a block of at most ``_SEGMENTS`` segments and about
    ``_VERTICES`` vertices at a time, so that only the output
    is as long as the flattening.

    >>> x = np.array([[0.0, 4.0], [1.0, 5.0], [2.0, 6.0], [3.0, 7.0]])
    >>> line, at = outlines(x, np.zeros((4, 2)), 0.2, np.array([0, 1, 2]))
    >>> line.points[:, 0].tolist(), at.tolist()
    ([0.0, 3.0, 4.0, 7.0], [0, 2, 4])
    """
    k = x.shape[1]
    m = piece_counts(x, y, np.asarray(tol, dtype=np.float64))
    each = np.add.reduceat(m, offsets[:-1]) + 1.0
    for c in np.flatnonzero(~(each <= MAX_POINTS)):  # too many points: flatten says so
        span = slice(int(offsets[c]), int(offsets[c + 1]))
        flatten(np.stack([x[:, span].T, y[:, span].T], axis=-1), float(np.min(tol)))
    mi = m.astype(np.intp)
    counts = mi.copy()
    counts[np.asarray(offsets[1:], dtype=np.intp) - 1] += 1  # each curve's end point, last
    opens = np.zeros(k, dtype=bool)
    opens[np.asarray(offsets[:-1], dtype=np.intp)] = True  # segments that begin a curve
    total_in = int(counts.sum())  # at most this many vertices: one buffer, filled in order
    points = np.empty((total_in, 2))
    segment = np.empty(total_in if where else 0, dtype=np.intp)
    params = np.empty(total_in if where else 0)
    kept, filled = np.zeros(k, dtype=np.intp), 0
    before = None  # the last vertex of the block before
    ends = np.cumsum(counts)
    lo = 0
    while lo < k:
        reach = int(np.searchsorted(ends, ends[lo] - counts[lo] + _VERTICES, "right"))
        hi = min(max(reach, lo + 1), lo + _SEGMENTS, k)
        own = counts[lo:hi]
        first = np.cumsum(own) - own
        rank = np.arange(int(first[-1] + own[-1])) - np.repeat(first, own)
        s = rank / np.repeat(m[lo:hi], own)
        px, py = _bernstein_sums(x, lo, hi, own, s), _bernstein_sums(y, lo, hi, own, s)
        # s = 0: the segment's first control point; a curve's end: its last
        px[first], py[first] = x[0, lo:hi], y[0, lo:hi]
        last = lo + np.flatnonzero(own > mi[lo:hi])
        tail = first[last - lo] + mi[last]
        px[tail], py[tail] = x[3, last], y[3, last]
        if where:
            index = np.repeat(np.arange(lo, hi), own)
        fresh = np.ones(len(px), dtype=bool)
        fresh[1:] = (px[1:] != px[:-1]) | (py[1:] != py[:-1])
        if before is not None:  # the same test across the blocks' seam
            fresh[0] = (px[0] != before[0]) | (py[0] != before[1])
        fresh[first[opens[lo:hi]]] = True  # a curve's first vertex is never another's repeat
        before = (px[-1], py[-1])
        n = int(np.count_nonzero(fresh))
        points[filled : filled + n, 0], points[filled : filled + n, 1] = px[fresh], py[fresh]
        if where:
            segment[filled : filled + n], params[filled : filled + n] = index[fresh], s[fresh]
        filled += n
        kept[lo:hi] = np.add.reduceat(fresh, first)  # kept vertices per segment
        lo = hi
    total = np.zeros(k + 1, dtype=np.intp)
    np.cumsum(kept, out=total[1:])
    at = total[np.asarray(offsets, dtype=np.intp)]
    at[-1] = total[-1]
    points.resize((filled, 2), refcheck=False)  # in place: no second copy of the vertices
    if where:
        segment.resize(filled, refcheck=False)
        params.resize(filled, refcheck=False)
    return Outline(points, segment, params), at


def outline_each(curves: Sequence[Array], tol: float) -> list[Array]:
    """The points of the :func:`outline` within ``tol`` of each curve (segments
    ``(k, 4, 2)`` each), flattened in one pass.

    >>> one = np.array([[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]])
    >>> [p.tolist() for p in outline_each([one, one + 5.0], 0.1)]
    [[[0.0, 0.0], [3.0, 0.0]], [[5.0, 5.0], [8.0, 5.0]]]
    """
    from ..shape import as_shape

    if not len(curves):
        return []
    sh = as_shape(np.concatenate(curves))
    line, at = outlines(sh.x, sh.y, tol, offsets_of([len(c) for c in curves]), where=False)
    return [line.points[a:b] for a, b in zip(at[:-1].tolist(), at[1:].tolist(), strict=True)]


def _bernstein_sums(row: Array, lo: int, hi: int, own: Index, s: Array) -> Array:
    """The Bernstein sums of control row ``row`` ``(4, k)`` at ``s``: ``own[c]`` values of
    segment ``lo + c`` after one another, for the segments ``lo`` to ``hi``."""
    u = 1.0 - s
    # bezier.bernstein's weights, as four rows: the same products, the same bits
    w = (u * u * u, 3.0 * u * u * s, 3.0 * u * s * s, s * s * s)
    value = w[0] * np.repeat(row[0, lo:hi], own)
    for j in (1, 2, 3):
        value += w[j] * np.repeat(row[j, lo:hi], own)
    out: Array = value
    return out


def turns_back(v: Array, closed: bool) -> bool:
    """Whether two consecutive polyline edges ``v`` ``(N, 2)`` run back over each other.

    >>> turns_back(np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]]), False)
    True
    """
    return bool(turns_back_each(v, np.array([0, len(v)]), np.array([closed]))[0])


def turns_back_each(v: Array, at: Index, closed: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """:func:`turns_back` of each polyline of a set: vertices ``v[at[c]:at[c + 1]]``.

    >>> v = np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    >>> turns_back_each(v, np.array([0, 3, 6]), np.array([False, False])).tolist()
    [True, False]
    """
    m = len(at) - 1
    # edge e joins vertices e and e + 1; pairs (e, e + 1) turning back at all are few:
    # found a block of edges at a time, then tested exactly
    pairs = max(len(v) - 2, 0)
    found = [np.zeros(0, dtype=np.intp)]
    for lo in range(0, pairs, _BLOCK):
        hi = min(lo + _BLOCK, pairs)
        dx, dy = np.diff(v[lo : hi + 2, 0]), np.diff(v[lo : hi + 2, 1])
        found.append(lo + np.flatnonzero(dx[:-1] * dx[1:] + dy[:-1] * dy[1:] < 0))
    e = np.concatenate(found)
    # the last vertex of each curve starts no edge: pairs that straddle two curves are out
    straddle = np.concatenate([at[1:-1] - 2, at[1:-1] - 1])
    e = e[~np.isin(e, straddle)]
    count = np.diff(at)
    ring = np.flatnonzero(closed & (count >= 2))
    # around a closed curve: its last edge and its first
    e0, e1 = np.concatenate([e, at[ring + 1] - 2]), np.concatenate([e + 1, at[ring]])
    dx0, dy0 = v[e0 + 1, 0] - v[e0, 0], v[e0 + 1, 1] - v[e0, 1]
    dx1, dy1 = v[e1 + 1, 0] - v[e1, 0], v[e1 + 1, 1] - v[e1, 1]
    back = (dx0 * dx1 + dy0 * dy1 < 0) & (
        np.abs(dx0 * dy1 - dy0 * dx1) <= 1e-12 * (np.hypot(dx0, dy0) * np.hypot(dx1, dy1))
    )
    owner = np.searchsorted(at, e0, side="right") - 1
    out: NDArray[np.bool_] = np.zeros(m, dtype=bool)
    out[owner[back]] = True
    return out
