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

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .inflection import reversals
from .outline import joint_turns_back
from .pieces import chord_gap, coarse_counts, piece, split
from .points import Array
from .refine import NEAR, osculating, refine, trivial
from .merge import MERGE, merged
from .shape import Shape, as_shape, power_basis
from .subdivide import starts

__all__ = ["Crossings", "loops", "polygon_simple", "refine", "region_covers", "self_intersections"]

_QUERY = 1 << 15  # boxes per query of the tree: bounded memory

Index = NDArray[np.intp]
Mask = NDArray[np.bool_]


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


def _duplicates(segments: Array) -> Mask:
    """Segments equal to an earlier one, either way round (a stretch traced again)."""
    k = len(segments)
    flat = segments.reshape(k, 8) + 0.0  # -0.0 is 0.0
    back = segments[:, ::-1].reshape(k, 8) + 0.0
    at = np.argmax(flat != back, axis=1)
    rows = np.arange(k)
    canon = np.where((flat[rows, at] <= back[rows, at])[:, None], flat, back)
    _, first = np.unique(canon, axis=0, return_index=True)
    again = np.ones(k, dtype=bool)
    again[first] = False
    point = (flat == np.tile(flat[:, :2], 4)).all(axis=1)  # a segment that is a point
    out: Mask = again & ~point
    return out


def _piece_pairs(
    segments: Array, a: Array, use: Mask, tol: float, eps: float
) -> tuple[Index, Array, Array, Index, Array, Array]:
    """Pairs of coarse pieces of different segments whose capsules meet (module notes)."""
    import shapely

    count = np.where(use, coarse_counts(segments, a, tol), 0)
    i, s0, s1 = split(count)
    g = piece(a, i, s0, s1, segments)
    grow = (g.e + 0.5 * eps)[:, None]
    lo, hi = np.minimum(g.p0, g.p1) - grow, np.maximum(g.p0, g.p1) + grow
    boxes = shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1])
    tree = shapely.STRtree(boxes)
    found_q, found_r = [], []
    for first in range(0, len(boxes), _QUERY):
        q, r = tree.query(boxes[first : first + _QUERY])
        q = q + first
        keep = (q < r) & (i[q] != i[r])
        q, r = q[keep], r[keep]
        gap = chord_gap(g.p0[q], g.p1[q], g.p0[r], g.p1[r])[0]
        keep = gap <= g.e[q] + g.e[r] + eps
        found_q.append(q[keep])
        found_r.append(r[keep])
    q, r = np.concatenate(found_q), np.concatenate(found_r)
    return i[q], s0[q], s1[q], i[r], s0[r], s1[r]


def _flat_crossings(
    segments: Array, closed: bool, use: Mask, tol: float, extent: float,
    progress: Callable[[float], None] | None,
) -> tuple[Index, Array, Index, Array, bool]:
    """Crossings of pieces of different segments refined on the Beziers; and whether pieces overlap."""
    a = power_basis(segments)
    eps = NEAR * extent
    pairs = _piece_pairs(segments, a, use, tol, eps)
    if progress is not None:
        progress(0.3)
    later = None if progress is None else (lambda f: progress(0.3 + 0.6 * f))
    i, si, j, uj, parallel = starts(a, segments, closed, pairs, tol, eps, later)
    i, si, j, uj, ok = refine(segments, closed, i, si, j, uj, extent)
    keep = ok & ~trivial(segments, closed, i, si, j, uj, extent)
    same = osculating(segments, i, si, j, uj, extent)
    over = (~ok & parallel) | (keep & same)
    keep &= ~same
    return i[keep], si[keep], j[keep], uj[keep], bool(over.any())


def self_intersections(
    segments: Array,
    closed: bool,
    tolerance: float,
    extent: float,
    shape: Shape | None = None,
    *,
    progress: Callable[[float], None] | None = None,
) -> Crossings:
    """Self-intersections of the curve, found on pieces and refined (module notes).

    ``tolerance`` is the flattening's, ``extent`` the curve's size ``E``;
    ``shape`` the segments' :class:`~spline.shape.Shape` if already known;
    ``progress``, if given, receives the fraction done (0 to 1) a few times.

    >>> from spline import build
    >>> eight = build([[1, 1], [2, 0], [1, -1], [-1, 1], [-2, 0], [-1, -1]], closed=True)
    >>> found = self_intersections(eight.segments, True, 1e-3, 4.0)
    >>> (found.point.round(12) + 0.0).tolist(), found.first.tolist(), found.s.round(12).tolist()
    ([[0.0, 0.0]], [2], [0.5])
    """
    sh = as_shape(segments if shape is None else shape)
    origin = segments[0, 0]
    relative = segments - origin  # translation changes nothing
    k = len(segments)
    li, ls, lu = loops(sh)
    parts = [(li, ls, li, lu)]
    again = _duplicates(relative)
    overlap = bool(reversals(sh).any() or again.any()) or joint_turns_back(sh, closed, tolerance)
    i, si, j, uj, over = _flat_crossings(relative, closed, ~again, tolerance, extent, progress)
    parts.append((i, si, j, uj))
    overlap = overlap or over
    if not closed and np.hypot(*(segments[-1, 3] - origin)) <= NEAR * extent:  # back at start
        parts.append((np.array([0]), np.array([0.0]), np.array([k - 1]), np.array([1.0])))
    i = np.concatenate([p[0] for p in parts]).astype(np.intp)
    si = np.concatenate([p[1] for p in parts]).astype(np.float64)
    j = np.concatenate([p[2] for p in parts]).astype(np.intp)
    uj = np.concatenate([p[3] for p in parts]).astype(np.float64)
    if progress is not None:
        progress(1.0)
    if not len(i):
        none = np.zeros(0, dtype=np.intp)
        return Crossings(np.zeros((0, 2)), none, np.zeros(0), none, np.zeros(0), overlap)
    x, i, si, j, uj = merged(relative, i, si, j, uj, extent)
    return Crossings(x + origin, i, si, j, uj, overlap)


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
