"""The segments of a curve near points: candidates for the points' distance to the curve.

Notation: ``segments`` ``(k, 4, 2)``, ``q`` points ``(n, 2)``, ``reach`` how far to look
for each point.  A segment lies in the box of its control points, so a segment whose box
is farther than ``reach`` from a point is farther than that from it.
"""

from __future__ import annotations

import numpy as np

from ...points import Array, Index


def near(segments: Array, q: Array, reach: Array) -> tuple[Index, Index]:
    """The pairs ``(point, segment)`` whose segment's control box lies within ``reach``
    of the point (``(n,)``, each point its own; one shapely tree of the boxes).

    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]], [[3, 0], [3, 1], [3, 2], [3, 3]]], float)
    >>> p, s = near(seg, np.array([[1.5, 0.5], [3.5, 2.0]]), np.array([0.6, 0.6]))
    >>> sorted(zip(p.tolist(), s.tolist()))
    [(0, 0), (1, 1)]
    """
    import shapely

    lo, hi = segments.min(axis=1), segments.max(axis=1)
    tree = shapely.STRtree(shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1]))
    grown = shapely.box(q[:, 0] - reach, q[:, 1] - reach, q[:, 0] + reach, q[:, 1] + reach)
    point, segment = tree.query(grown, predicate="intersects")
    return point.astype(np.intp), segment.astype(np.intp)
