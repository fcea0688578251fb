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

from typing import NamedTuple

import numpy as np

from ...bezier import bernstein
from ...points import Array, Index
from ...sample import MAX_POINTS, flatten


class Outline(NamedTuple):
    """Vertices ``(N, 2)`` with their ``segment`` and ``s`` ``(N,)``, repeats dropped."""

    points: Array
    segment: Index
    s: Array


def piece_counts(x: Array, y: Array, tol: float) -> Array:
    """:func:`spline.sample.piece_counts` from rows: ``ceil(sqrt(max|B''| / (8 tol)))``.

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
    k = x.shape[1]
    m = piece_counts(x, y, tol)
    if np.all(m == 1.0):
        index, s = np.append(np.arange(k), k - 1), np.zeros(k + 1)
        s[-1] = 1.0
        px, py = np.append(x[0], x[3, -1]), np.append(y[0], y[3, -1])
    else:
        total = float(np.sum(m))
        if not total + 1 <= MAX_POINTS:  # too many points: flatten says so
            flatten(np.stack([x.T, y.T], axis=-1), tol)
        mi = m.astype(np.intp)
        index = np.repeat(np.arange(k), mi)
        start = np.cumsum(mi) - mi
        s = (np.arange(len(index)) - start[index]) / m[index]
        index, s = np.append(index, k - 1), np.append(s, 1.0)
        px, py = x[0, index], y[0, index]
        inner = np.flatnonzero(s[:-1] > 0.0)
        b = bernstein(s[inner])
        for row, out in ((x, px), (y, py)):
            at = row[:, index[inner]]
            value = b[:, 0] * at[0]
            for j in (1, 2, 3):
                value += b[:, j] * at[j]
            out[inner] = value
        px[-1], py[-1] = x[3, -1], y[3, -1]
    fresh = np.ones(len(px), dtype=bool)
    fresh[1:] = (px[1:] != px[:-1]) | (py[1:] != py[:-1])
    points = np.empty((int(np.count_nonzero(fresh)), 2))
    points[:, 0], points[:, 1] = px[fresh], py[fresh]
    return Outline(points, index[fresh], s[fresh])


def turns_back(v: Array, closed: bool) -> bool:
    """Whether two consecutive polyline edges ``v`` ``(N, 2)`` run back over each other.

    >>> turns_back(np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]]), False)
    True
    """
    dx, dy = np.diff(v[:, 0]), np.diff(v[:, 1])
    n = np.hypot(dx, dy)
    if closed:
        nx, ny, nn = np.roll(dx, -1), np.roll(dy, -1), np.roll(n, -1)
    else:
        dx, dy, n, nx, ny, nn = dx[:-1], dy[:-1], n[:-1], dx[1:], dy[1:], n[1:]
    back = (np.abs(dx * ny - dy * nx) <= 1e-12 * (n * nn)) & (dx * nx + dy * ny < 0)
    return bool(back.any())
