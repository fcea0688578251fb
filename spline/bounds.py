"""The exact bounding box of Bezier segments: light enough for every command.

Notation: ``x`` one coordinate's control points as rows ``(4, k)``
(``p0, c1, c2, p1``), ``s`` the segment parameter.  Per coordinate the
extremes are at the ends or at the roots in (0, 1) of
``B'(s) = 3 (c1 - p0) (1-s)^2 + 6 (c2 - c1) (1-s) s + 3 (p1 - c2) s^2``.
"""

from __future__ import annotations

import numpy as np

from .inflection import Shape, quadratic_roots
from .points import Array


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

    Per coordinate the extremes are at the ends or at the roots in (0, 1) of
    ``B'(s) = 3 (c1 - p0) (1-s)^2 + 6 (c2 - c1) (1-s) s + 3 (p1 - c2) s^2``.

    >>> bbox(np.array([[[0, 0], [0, 1], [1, 1], [1, 0]]], dtype=float)).tolist()
    [0.0, 0.0, 1.0, 0.75]
    """
    if isinstance(segments, Shape):
        x, y = segments.x, segments.y
    else:
        x, y = segments[:, :, 0].T, segments[:, :, 1].T
    (xl, xh), (yl, yh) = _range(x), _range(y)
    return np.array([xl, yl, xh, yh])


def _range(x: Array) -> tuple[float, float]:
    """Minimum and maximum of one coordinate over the curve, rows ``(4, k)``.

    Only segments whose control points pass the end points' range can reach
    past it, so only those are solved (few: this is what keeps 1e6 fast).
    """
    low = min(float(x[0].min()), float(x[3].min()))
    high = max(float(x[0].max()), float(x[3].max()))
    reach = (np.minimum(x[1], x[2]) < low) | (np.maximum(x[1], x[2]) > high)
    if reach.any():
        seg_low, seg_high = _extremes(x[:, reach])
        low, high = min(low, float(seg_low.min())), max(high, float(seg_high.max()))
    return low, high
