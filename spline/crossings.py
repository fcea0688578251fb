"""Self-intersections of a curve of Bezier segments; the one home of shapely.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` and ``u``
the parameters of the two branches through a crossing, ``g = i + s`` a point's
global parameter on segment ``i``, ``E`` the curve's extent (its bounding
box diagonal), ``tol`` the flattening tolerance.

Method:

1. loops inside one segment are solved in closed form: ``B(s) = B(u)`` with
   ``s != u`` divided by ``s - u`` is ``a1 + a2 S + a3 (S^2 - P) = 0`` in
   ``S = s + u``, ``P = s u``: linear in ``P`` (:func:`loops`);
2. the curve is flattened within ``tol`` (:func:`spline.outline.outline`: the
   points of :func:`spline.sample.flatten`, computed from the coordinate rows),
   consecutive duplicate points dropped, and one ``shapely.LineString`` asks
   ``is_simple`` (a closed curve's closing vertex is a legitimate self-touch
   of the ring);
3. only when it is not simple, ``shapely.node`` gives the crossing points of
   the polyline (if floating noding fails, as it can on overlaps, a union
   snap-rounded to a grid of ``1e-10 E`` does); the polyline edges through
   each (within ``1e-9 E``) pair up (:mod:`spline.noding`), and every pair of
   non-adjacent edges starts Newton's method on ``B_i(s) - B_j(u) = 0``
   (:mod:`spline.refine`: vectorised; a branch leaving its segment moves to
   the next one), accepted at a residual below ``RESIDUAL * E``.

Neighbouring segments share an end point and adjacent edges a vertex: pairs
converging to the same global parameter (within ``1e-9``) are the same point,
not a crossing.  Nor is a meeting of two neighbouring segments within
``JOINT * E`` of their joint and ``1e-3`` of it in both parameters: at a kink
turning back (a zero tangent between opposite chords) the branches leave the
joint tangent to each other, closer than rounding can separate.  Crossings
closer than ``MERGE * E`` merge (a triple point is one point).

Limits: a loop through a joint is found when the flattening crosses itself
too: measured on a cusp loop cut in two, loops wider than ``2.2 tol`` were
found, those of ``1.1`` to ``1.6 tol`` missed or found by where the cut fell.
Loops inside a segment are found at any size.  A tangential touch is found
when the flattening touches or crosses there (Newton then converges
linearly); a near miss closer than ``tol`` whose flattening crosses is
rejected by Newton.  A crossing at a grazing angle ``a`` is placed only to
about ``RESIDUAL * E / a`` along the branches.  An overlap (a stretch traced
twice: a straight segment turning back, collinear pieces, branches meeting
with the same tangent and curvature) gives ``overlap=True`` and no points.
An open curve whose end returns to its start (within ``1e-9 E``) touches
itself there.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .inflection import reversals
from .noding import incident, pairs
from .outline import outline, turns_back
from .points import Array
from .refine import NEAR, cross, osculating, refine, trivial
from .sample import positions
from .shape import Shape, as_shape

__all__ = ["Crossings", "loops", "polygon_simple", "refine", "region_covers", "self_intersections"]

MERGE = 1e-9

Index = NDArray[np.intp]


class Crossings(NamedTuple):
    """Self-intersections: ``point`` ``(m, 2)``, branches ``(first, s)`` and ``(second, u)``."""

    point: Array
    first: Index
    s: Array
    second: Index
    u: Array
    overlap: bool


def loops(segments: Array | Shape) -> tuple[Index, Array, Array]:
    """Self-intersections inside single segments: ``(segment, s, u)`` with ``u < s``.

    ``S = cross(a1, a3) / cross(a3, a2)``, ``P = S^2 + (a3.a1 + S a3.a2) / |a3|^2``,
    and ``s, u`` the roots of ``z^2 - S z + P``, both in [0, 1].

    >>> seg = np.array([[[0, 0], [2, 2], [-1, 2], [1, 0]]], dtype=float)
    >>> index, s, u = loops(seg)
    >>> index.tolist(), (s + u).round(12).tolist(), positions(seg, index, s).round(12).tolist()
    ([0], [1.0], [[0.5, 0.6]])
    """
    sh = as_shape(segments)
    (x1, x2, x3), (y1, y2, y3) = sh.ax[1:], sh.ay[1:]
    c = x3 * y2 - y3 * x2
    with np.errstate(invalid="ignore", divide="ignore"):
        big = -(x3 * y1 - y3 * x1) / c
    # u >= -1e-12 and s <= 1 + 1e-12 with u <= s need S = s + u in that range:
    # only those segments go on (the same arithmetic, on fewer columns)
    at = np.flatnonzero((big >= -3e-12) & (big <= 2.0 + 3e-12))
    (x1, x2, x3), (y1, y2, y3), c, big = sh.ax[1:, at], sh.ay[1:, at], c[at], big[at]
    n2, n3 = np.hypot(x2, y2), np.hypot(x3, y3)
    with np.errstate(invalid="ignore", divide="ignore"):
        prod = big**2 + (x3 * x1 + y3 * y1 + big * (x3 * x2 + y3 * y2)) / n3**2
        root = np.sqrt(big**2 - 4.0 * prod)
        s, u = 0.5 * (big + root), 0.5 * (big - root)
    ok = (np.abs(c) > 1e-12 * n2 * n3) & (u >= -1e-12) & (s <= 1.0 + 1e-12) & (root > NEAR)
    index = np.flatnonzero(ok)
    return at[index], np.clip(s[index], 0.0, 1.0), np.clip(u[index], 0.0, 1.0)


def _flat_crossings(
    segments: Array, closed: bool, v: Array, seg: Index, s: Array, extent: float
) -> tuple[Index, Array, Index, Array, bool]:
    """Crossings of the polyline ``v`` refined on the Beziers; and whether pieces overlap."""
    import shapely

    line = shapely.LineString(v)
    try:
        noded = shapely.node(line)
    except shapely.errors.GEOSException:  # overlaps can defeat floating noding: snap
        noded = shapely.union_all(line, grid_size=0.1 * NEAR * extent)
    parts = shapely.get_parts(noded)
    ends = np.concatenate([shapely.get_coordinates(shapely.get_point(parts, e)) for e in (0, -1)])
    x = np.unique(ends, axis=0)
    node, edge, lam = incident(v, x, NEAR * extent)
    r, q = pairs(node, edge)
    e1, e2 = np.minimum(edge[r], edge[q]), np.maximum(edge[r], edge[q])
    swap = edge[r] > edge[q]
    l1, l2 = np.where(swap, lam[q], lam[r]), np.where(swap, lam[r], lam[q])
    n_edges = len(v) - 1
    apart = (e2 - e1 >= 2) & ~(closed & (e1 == 0) & (e2 == n_edges - 1))
    e1, e2, l1, l2 = e1[apart], e2[apart], l1[apart], l2[apart]

    def start(e: Index, lam: Array) -> tuple[Index, Array]:
        s_end = np.where(seg[e + 1] == seg[e], s[e + 1], 1.0)
        return seg[e], s[e] + lam * (s_end - s[e])

    (i, si), (j, uj) = start(e1, l1), start(e2, l2)
    i, si, j, uj, ok = refine(segments, closed, i, si, j, uj, extent)
    d1, d2 = v[e1 + 1] - v[e1], v[e2 + 1] - v[e2]
    parallel = np.abs(cross(d1, d2)) <= 1e-9 * np.hypot(*d1.T) * np.hypot(*d2.T)
    keep = ok & ~trivial(segments, closed, i, si, j, uj, extent)
    same = osculating(segments, i, si, j, uj, extent)
    over = (~ok & parallel) | (keep & same)
    keep &= ~same
    return i[keep], si[keep], j[keep], uj[keep], bool(over.any())


def _merged(segments: Array, i: Index, s: Array, j: Index, u: Array, extent: float) -> Crossings:
    """Crossings sorted by ``(first, s)``, merged when closer than ``MERGE * E``."""
    swap = (j < i) | ((j == i) & (u < s))
    i, j = np.where(swap, j, i), np.where(swap, i, j)
    s, u = np.where(swap, u, s), np.where(swap, s, u)
    order = np.lexsort((s, i))
    i, s, j, u = i[order], s[order], j[order], u[order]
    x = positions(segments, i, s)
    _, first = np.unique(np.round(x / (MERGE * extent)), axis=0, return_index=True)
    keep = np.sort(first)
    return Crossings(x[keep], i[keep], s[keep], j[keep], u[keep], False)


def self_intersections(
    segments: Array, closed: bool, tolerance: float, extent: float, shape: Shape | None = None
) -> Crossings:
    """Self-intersections of the curve, found on a flattening and refined (module notes).

    ``tolerance`` is the flattening's, ``extent`` the curve's size ``E``;
    ``shape`` the segments' :class:`~spline.shape.Shape` if already known.

    >>> from spline import build
    >>> eight = build([[1, 1], [2, 0], [1, -1], [-1, 1], [-2, 0], [-1, -1]], closed=True)
    >>> found = self_intersections(eight.segments, True, 1e-3, 4.0)
    >>> found.point.round(12).tolist(), found.first.tolist(), found.s.round(12).tolist()
    ([[0.0, 0.0]], [2], [0.5])
    """
    import shapely

    sh = as_shape(segments if shape is None else shape)  # translation-invariant parts only
    origin = segments[0, 0]
    # relative coordinates: translation changes nothing
    line = outline(sh.x - origin[0], sh.y - origin[1], tolerance)
    k = len(segments)
    li, ls, lu = loops(sh)
    parts = [(li, ls, li, lu)]
    v = line.points
    overlap = bool(reversals(sh).any()) or turns_back(v, closed)
    if not shapely.LineString(v).is_simple:
        relative = segments - origin
        i, si, j, uj, over = _flat_crossings(relative, closed, v, line.segment, line.s, extent)
        parts.append((i, si, j, uj))
        overlap = overlap or over
    if not closed and np.hypot(*(segments[-1, 3] - origin)) <= NEAR * extent:  # back at start
        parts.append((np.array([0]), np.array([0.0]), np.array([k - 1]), np.array([1.0])))
    i = np.concatenate([p[0] for p in parts]).astype(np.intp)
    si = np.concatenate([p[1] for p in parts]).astype(np.float64)
    j = np.concatenate([p[2] for p in parts]).astype(np.intp)
    uj = np.concatenate([p[3] for p in parts]).astype(np.float64)
    if not len(i):
        none = np.zeros(0, dtype=np.intp)
        return Crossings(np.zeros((0, 2)), none, np.zeros(0), none, np.zeros(0), overlap)
    found = _merged(segments - origin, i, si, j, uj, extent)
    return found._replace(point=found.point + origin, overlap=overlap)


def region_covers(outline: Array, polygon: Array, slack: float) -> bool:
    """Whether the region inside the closed polyline ``outline``, grown by ``slack``,
    covers the closed polygon through ``polygon`` ``(n, 2)``.

    >>> square = np.array([[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]], dtype=float)
    >>> region_covers(square, np.array([[0, 0], [2, 0], [1, 1]]), 1e-9)
    True
    >>> region_covers(square, np.array([[0, 0], [2, 0], [1, 3]]), 1e-9)
    False
    """
    import shapely

    ring = np.concatenate([polygon, polygon[:1]])
    grown = shapely.buffer(shapely.Polygon(outline), slack, quad_segs=2)
    return bool(grown.covers(shapely.LineString(ring)))


def polygon_simple(points: Array, closed: bool) -> bool:
    """Whether the polygon (``closed``) or polyline through ``points`` ``(n, 2)`` is simple.

    Consecutive repeats are dropped first.  A closed polygon may touch itself
    only at its closing vertex; an open polyline whose end returns to its start
    is not simple (as in :func:`self_intersections`).

    >>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    >>> polygon_simple(square, True), polygon_simple(square[[0, 2, 1, 3]], True)
    (True, False)
    """
    import shapely

    ring = np.concatenate([points, points[:1]]) if closed else points
    fresh = np.ones(len(ring), dtype=bool)
    fresh[1:] = np.any(ring[1:] != ring[:-1], axis=1)
    ring = ring[fresh]
    if len(ring) < (4 if closed else 2) or (not closed and np.all(ring[0] == ring[-1])):
        return False
    return bool(shapely.LineString(ring).is_simple)
