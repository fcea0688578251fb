"""The exact bounding box of Bezier segments: light enough for every command.

Notation: ``x`` one coordinate's control points as rows ``(4, k)``
(``p0, c1, c2, p1``), ``s`` the segment parameter.  Per coordinate the
extremes are at the ends or at the roots in (0, 1) of
``B'(s) = 3 (c1 - p0) (1-s)^2 + 6 (c2 - c1) (1-s) s + 3 (p1 - c2) s^2``.

A segment can reach past the range of the end points only if one of its
inner control points does (the convex hull property), so only those few
segments are solved.  Segments ``(k, 4, 2)`` are read once, in blocks
transposed to rows that stay in cache; only the blocks whose control points
pass the ends' range are read again.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..points import Array
from .roots import quadratic_roots

if TYPE_CHECKING:
    from .shape import Shape

_BLOCK = 1 << 14  # segments per block


def _extremes(x: Array) -> tuple[Array, Array]:
    """Per-segment minimum and maximum ``(k,)`` of one coordinate's cubic rows ``(4, k)``."""
    d0, d1, d2 = x[1] - x[0], x[2] - x[1], x[3] - x[2]
    roots = quadratic_roots(d0, 2.0 * (d1 - d0), d0 - 2.0 * d1 + d2)
    low, high = np.minimum(x[0], x[3]), np.maximum(x[0], x[3])
    seg, col = np.nonzero((roots > 0) & (roots < 1))  # only these need evaluating
    s = roots[seg, col]
    u = 1.0 - s
    r1, r2, r3 = x[1, seg] - x[0, seg], x[2, seg] - x[0, seg], x[3, seg] - x[0, seg]
    v = x[0, seg] + (3.0 * u * s * (u * r1 + s * r2) + s**3 * r3)
    np.minimum.at(low, seg, v)
    np.maximum.at(high, seg, v)
    return low, high


def bbox(segments: Array | Shape) -> Array:
    """Exact bounding box ``[xmin, ymin, xmax, ymax]`` ``(4,)``.

    ``segments`` is ``(k, 4, 2)`` (trusted), or a :class:`spline.analysis.shape.Shape`.

    >>> bbox(np.array([[[0, 0], [0, 1], [1, 1], [1, 0]]], dtype=float)).tolist()
    [0.0, 0.0, 1.0, 0.75]
    """
    if not isinstance(segments, np.ndarray):  # a Shape: rows already
        (xl, xh), (yl, yh) = _range(segments.x), _range(segments.y)
        return np.array([xl, yl, xh, yh])
    k = len(segments)
    flat = np.ascontiguousarray(segments).reshape(k, 8)  # x0 y0 x1 y1 x2 y2 x3 y3
    starts = range(0, k, _BLOCK)
    low, high = np.empty((len(starts), 8)), np.empty((len(starts), 8))
    rows = np.empty((8, min(k, _BLOCK)))
    for b, lo in enumerate(starts):
        block = flat[lo : lo + _BLOCK]
        r = rows[:, : len(block)]
        r[...] = block.T
        r.min(axis=1, out=low[b])
        r.max(axis=1, out=high[b])
    box = np.empty(4)
    for c in (0, 1):  # x, y
        ends_low = min(low[:, c].min(), low[:, 6 + c].min())
        ends_high = max(high[:, c].max(), high[:, 6 + c].max())
        inner_low = np.minimum(low[:, 2 + c], low[:, 4 + c])
        inner_high = np.maximum(high[:, 2 + c], high[:, 4 + c])
        for out in np.flatnonzero((inner_low < ends_low) | (inner_high > ends_high)).tolist():
            x = flat[starts[out] : starts[out] + _BLOCK, c::2].T
            seg_low, seg_high = _range(x)
            ends_low, ends_high = min(ends_low, seg_low), max(ends_high, seg_high)
        box[c], box[2 + c] = ends_low, ends_high
    return box


def _range(x: Array) -> tuple[float, float]:
    """Minimum and maximum of one coordinate over the segments of rows ``(4, k)``.

    Only segments whose control points pass the end points' range can reach
    past it, so only those are solved.
    """
    low = min(float(x[0].min()), float(x[3].min()))
    high = max(float(x[0].max()), float(x[3].max()))
    reach = (np.minimum(x[1], x[2]) < low) | (np.maximum(x[1], x[2]) > high)
    if reach.any():
        seg_low, seg_high = _extremes(x[:, reach])
        low, high = min(low, float(seg_low.min())), max(high, float(seg_high.max()))
    return low, high


def bboxes(segments: Array, offsets: NDArray[np.intp]) -> Array:
    """The exact box of every curve of a set, ``(m, 4)``: :func:`bbox` of each curve's
    segments ``segments[offsets[j]:offsets[j + 1]]``, the same numbers.

    Per curve, the range of its end points, widened by the extremes of the
    segments whose inner control points pass it (as :func:`bbox` does, which
    for a curve of more than one block solves the segments passing their
    block's range: those curves are left to it).

    >>> seg = np.array([[[0, 0], [0, 1], [1, 1], [1, 0]], [[5, 5], [6, 5], [7, 5], [8, 5]]], float)
    >>> bboxes(seg, np.array([0, 1, 2])).tolist()
    [[0.0, 0.0, 1.0, 0.75], [5.0, 5.0, 8.0, 5.0]]
    """
    m = len(offsets) - 1
    out = np.empty((m, 4))
    if m == 0:
        return out
    sizes = np.diff(offsets)
    cid = np.repeat(np.arange(m), sizes)
    starts = offsets[:-1]
    for c in (0, 1):
        x = segments[:, :, c].T  # rows (4, K)
        low = np.minimum.reduceat(np.minimum(x[0], x[3]), starts)
        high = np.maximum.reduceat(np.maximum(x[0], x[3]), starts)
        inner_low, inner_high = np.minimum(x[1], x[2]), np.maximum(x[1], x[2])
        reach = np.flatnonzero((inner_low < low[cid]) | (inner_high > high[cid]))
        if len(reach):
            seg_low, seg_high = _extremes(np.ascontiguousarray(x[:, reach]))
            np.minimum.at(low, cid[reach], seg_low)
            np.maximum.at(high, cid[reach], seg_high)
        out[:, c], out[:, 2 + c] = low, high
    for j in np.flatnonzero(sizes > _BLOCK).tolist():  # as bbox sees them: block by block
        out[j] = bbox(np.ascontiguousarray(segments[offsets[j] : offsets[j + 1]]))
    return out
