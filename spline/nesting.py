"""How the closed rings of one shape nest: which are holes, and which ring each hole is in.

Notation: ``p`` a ring's points ``(n, 2)`` (closed: the last point joins the
first), ``depth`` the number of other rings that contain a ring, ``parent``
the innermost of them.

A ring is inside another when its first point is, by the even-odd rule
(a point on the other's boundary counts as inside); rings of a valid shape
do not cross, so one point tells.  A ring of even depth is an exterior ring
(depth 0: an outline; 2: an island in a lake), of odd depth a hole of its
parent.  This is how ``fill-rule="evenodd"`` draws them, and how a glyph's
counters and a country's lakes and islands are told apart without a format
that says so.  Cost: one point test per pair of rings whose boxes nest, each
linear in the outer ring's points.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .points import Array, Index


def _inside(q: Array, p: Array) -> bool:
    """Whether the point ``q`` lies in the ring ``p`` or on it (even-odd rule)."""
    x0, y0 = p[:, 0], p[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    qx, qy = float(q[0]), float(q[1])
    side = (x1 - x0) * (qy - y0) - (y1 - y0) * (qx - x0)
    between = (np.minimum(x0, x1) <= qx) & (qx <= np.maximum(x0, x1))
    between &= (np.minimum(y0, y1) <= qy) & (qy <= np.maximum(y0, y1))
    if np.any(between & (side == 0.0)):
        return True  # on an edge
    up = (y0 <= qy) & (qy < y1)  # an upward edge crossing the ray's height
    down = (y1 <= qy) & (qy < y0)
    return bool(np.count_nonzero((up & (side > 0.0)) | (down & (side < 0.0))) % 2)


def nesting(rings: Sequence[Array]) -> tuple[Index, Index]:
    """``depth`` and ``parent`` (-1: none) of each closed ring (module notes).

    >>> square = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], dtype=float)
    >>> depth, parent = nesting([square, square * 0.5 + 1, square * 0.25 + 1.5, square + 9])
    >>> depth.tolist(), parent.tolist()
    ([0, 1, 2, 0], [-1, 0, 1, -1])
    """
    m = len(rings)
    lo = np.array([r.min(axis=0) for r in rings]).reshape(m, 2)
    hi = np.array([r.max(axis=0) for r in rings]).reshape(m, 2)
    inside = np.zeros((m, m), dtype=bool)  # inside[a, b]: ring a lies in ring b
    for a in range(m):
        boxed = np.flatnonzero(np.all(lo[a] >= lo, axis=1) & np.all(hi[a] <= hi, axis=1))
        for b in boxed.tolist():
            if b != a and not (inside[b, a] and np.array_equal(lo[a], lo[b])):
                inside[a, b] = _inside(rings[a][0], rings[b])
    depth: Index = inside.sum(axis=1).astype(np.intp)
    parent = np.full(m, -1, dtype=np.intp)
    for a in np.flatnonzero(depth).tolist():
        around = np.flatnonzero(inside[a])
        parent[a] = around[np.argmax(depth[around])]
    return depth, parent
