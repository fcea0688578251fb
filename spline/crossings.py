"""Self-intersections of a curve of Bezier segments; the one home of shapely.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` and ``u``
the parameters of the two branches through a crossing, ``g = i + s`` a point's
global parameter on segment ``i``, ``E`` the curve's extent (its bounding
box diagonal), ``tol`` the flattening tolerance.

Method:

1. loops inside one segment are solved in closed form: ``B(s) = B(u)`` with
   ``s != u`` divided by ``s - u`` is ``a1 + a2 S + a3 (S^2 - P) = 0`` in
   ``S = s + u``, ``P = s u``: linear in ``P`` (:func:`loops`);
2. the curve is flattened within ``tol`` (:func:`spline.sample.flatten`),
   consecutive duplicate points dropped, and one ``shapely.LineString`` asks
   ``is_simple`` (a closed curve's closing vertex is a legitimate self-touch
   of the ring);
3. only when it is not simple, ``shapely.node`` gives the crossing points of
   the polyline (if floating noding fails, as it can on overlaps, a union
   snap-rounded to a grid of ``1e-10 E`` does); the polyline edges through
   each (within ``1e-9 E``) pair up, and every pair of non-adjacent edges
   starts Newton's method on ``B_i(s) - B_j(u) = 0`` (vectorised; a branch
   leaving its segment moves to the next one), accepted at a residual below
   ``RESIDUAL * E``.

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

from .inflection import Shape, as_shape, power_basis, reversals, speed_vectors
from .points import Array
from .sample import flatten, positions

RESIDUAL = 1e-12
MERGE = 1e-9
NEAR = 1e-9
JOINT = 1e-6
ITERATIONS = 60
_CELLS = 16

Index = NDArray[np.intp]


class Crossings(NamedTuple):
    """Self-intersections: ``point`` ``(m, 2)``, branches ``(first, s)`` and ``(second, u)``."""

    point: Array
    first: Index
    s: Array
    second: Index
    u: Array
    overlap: bool


def _cross(a: Array, b: Array) -> Array:
    out: Array = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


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
    n2, n3 = np.hypot(x2, y2), np.hypot(x3, y3)
    with np.errstate(invalid="ignore", divide="ignore"):
        big = -(x3 * y1 - y3 * x1) / c
        prod = big**2 + (x3 * x1 + y3 * y1 + big * (x3 * x2 + y3 * y2)) / n3**2
        root = np.sqrt(big**2 - 4.0 * prod)
        s, u = 0.5 * (big + root), 0.5 * (big - root)
    ok = (np.abs(c) > 1e-12 * n2 * n3) & (u >= -1e-12) & (s <= 1.0 + 1e-12) & (root > NEAR)
    index = np.flatnonzero(ok)
    return index, np.clip(s[index], 0.0, 1.0), np.clip(u[index], 0.0, 1.0)


def _at(a: Array, s: Array) -> Array:
    """``B(s)`` ``(q, 2)`` from power coefficients ``(q, 4, 2)`` (Horner)."""
    s2 = s[:, None]
    out: Array = a[:, 0] + s2 * (a[:, 1] + s2 * (a[:, 2] + s2 * a[:, 3]))
    return out


def _step(segments: Array, closed: bool, i: Index, s: Array) -> tuple[Index, Array]:
    """Move parameters that left [0, 1] to the neighbouring segment (clamp at open ends)."""
    k = len(segments)
    up, down = s > 1.0, s < 0.0
    i = i + up - down
    s = s - up + down
    if closed:
        return i % k, s
    s = np.where(i > k - 1, 1.0, np.where(i < 0, 0.0, s))
    return np.clip(i, 0, k - 1), s


def refine(
    segments: Array, closed: bool, i: Index, s: Array, j: Index, u: Array, extent: float
) -> tuple[Index, Array, Index, Array, NDArray[np.bool_]]:
    """Newton's method on ``B_i(s) - B_j(u) = 0`` for every pair; ``ok`` where it converged.

    >>> seg = np.array([[[-1, -1], [0, 0], [0, 0], [1, 1]], [[-1, 1], [0, 0], [0, 0], [1, -1]]],
    ...                dtype=float)
    >>> i, s, j, u, ok = refine(seg, False, np.array([0]), np.array([0.4]), np.array([1]),
    ...                         np.array([0.7]), 3.0)
    >>> s.round(12).tolist(), u.round(12).tolist(), ok.tolist()
    ([0.5], [0.5], [True])
    """
    i, j, s, u = i.copy(), j.copy(), s.astype(float), u.astype(float)
    a = power_basis(segments)
    live = np.arange(len(i))
    for _ in range(ITERATIONS):
        ai, aj, sl, ul = a[i[live]], a[j[live]], s[live], u[live]
        f = _at(ai, sl) - _at(aj, ul)
        done = np.hypot(f[:, 0], f[:, 1]) <= 1e-2 * RESIDUAL * extent
        if done.all():
            break
        live, f, ai, aj, sl, ul = live[~done], f[~done], ai[~done], aj[~done], sl[~done], ul[~done]
        di, dj = speed_vectors(ai, sl), speed_vectors(aj, ul)
        det = -_cross(di, dj)
        with np.errstate(invalid="ignore", divide="ignore"):
            ds = np.nan_to_num(_cross(f, dj) / det)
            du = np.nan_to_num(_cross(di, -f) / det)
        i[live], s[live] = _step(segments, closed, i[live], sl + np.clip(ds, -0.5, 0.5))
        j[live], u[live] = _step(segments, closed, j[live], ul + np.clip(du, -0.5, 0.5))
    f = _at(a[i], s) - _at(a[j], u)
    ok = np.hypot(f[:, 0], f[:, 1]) <= RESIDUAL * extent
    return i, s, j, u, ok


def _expand(count: Index) -> tuple[Index, Index]:
    """``(owner, rank)`` for ``count[i]`` items per owner ``i``: ``rank`` 0, 1, ... within."""
    owner = np.repeat(np.arange(len(count)), count)
    return owner, np.arange(len(owner)) - np.repeat(np.cumsum(count) - count, count)


def _incident(v: Array, x: Array, eps: float) -> tuple[Index, Index, Array]:
    """``(node, edge, lambda)`` for every polyline edge within ``eps`` of a node ``x``.

    A grid of cells about one edge long: nodes by cell, edges by the cells of
    their box (long edges, over ``_CELLS`` cells, against the nodes of their
    ``x`` range instead).
    """
    a, c = v[:-1], v[1:]
    lo, hi = np.minimum(a, c) - eps, np.maximum(a, c) + eps
    size = float(np.median(np.max(hi - lo, axis=1)))
    origin = np.minimum(lo.min(axis=0), x.min(axis=0))
    span = np.floor((np.maximum(hi.max(axis=0), x.max(axis=0)) - origin) / size).astype(np.intp)
    c0, c1 = ((q - origin) // size for q in (lo, hi))
    c0, c1 = c0.astype(np.intp), c1.astype(np.intp)
    cells = (c1[:, 0] - c0[:, 0] + 1) * (c1[:, 1] - c0[:, 1] + 1)
    key = ((x - origin) // size).astype(np.intp) @ np.array([span[1] + 1, 1])
    order = np.argsort(key)
    keys = key[order]
    small = np.flatnonzero(cells <= _CELLS)
    edge, rank = _expand(cells[small])
    ny = c1[small, 1] - c0[small, 1] + 1
    e = small[edge]
    want = (c0[e, 0] + rank // ny[edge]) * (span[1] + 1) + c0[e, 1] + rank % ny[edge]
    first, last = np.searchsorted(keys, want, "left"), np.searchsorted(keys, want, "right")
    hit, r = _expand(last - first)
    edges, nodes = [e[hit]], [order[first[hit] + r]]
    xs, xorder = np.sort(x[:, 0]), np.argsort(x[:, 0])
    big = np.flatnonzero(cells > _CELLS)
    first = np.searchsorted(xs, lo[big, 0], "left")
    hit, r = _expand(np.searchsorted(xs, hi[big, 0], "right") - first)
    edges.append(big[hit])
    nodes.append(xorder[first[hit] + r])
    edge, node = np.concatenate(edges), np.concatenate(nodes)
    d, w = c[edge] - a[edge], x[node] - a[edge]
    with np.errstate(invalid="ignore", divide="ignore"):
        lam = np.clip(np.einsum("qd,qd->q", w, d) / np.einsum("qd,qd->q", d, d), 0.0, 1.0)
    gap = w - lam[:, None] * d
    near = np.hypot(gap[:, 0], gap[:, 1]) <= eps
    return node[near], edge[near], lam[near]


def _pairs(node: Index, edge: Index) -> tuple[Index, Index]:
    """All pairs ``(r, q)`` ``r < q`` of incidences at the same node."""
    order = np.lexsort((edge, node))
    node = node[order]
    count = np.searchsorted(node, node, "right") - np.arange(len(node)) - 1
    first, rank = _expand(count)
    return order[first], order[first + 1 + rank]


def _trivial(
    segments: Array, closed: bool, i: Index, s: Array, j: Index, u: Array, extent: float
) -> NDArray[np.bool_]:
    """Pairs naming one point twice, or meeting within ``JOINT * E`` of their shared joint."""
    k = len(segments)
    gap = np.abs((i + s) - (j + u))
    if closed:
        gap = np.minimum(gap, k - gap)
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    joint = np.where(hi - lo == 1, hi, np.where(closed & (lo == 0) & (hi == k - 1), 0, -1))
    near = positions(segments, i, s) - segments[joint, 0]
    close = (joint >= 0) & (np.hypot(near[:, 0], near[:, 1]) <= JOINT * extent)
    close &= gap <= 1e-3  # both branches just beside the joint
    same: NDArray[np.bool_] = (gap <= NEAR) | close
    return same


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
    node, edge, lam = _incident(v, x, NEAR * extent)
    r, q = _pairs(node, edge)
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
    parallel = np.abs(_cross(d1, d2)) <= 1e-9 * np.hypot(*d1.T) * np.hypot(*d2.T)
    keep = ok & ~_trivial(segments, closed, i, si, j, uj, extent)
    same = _osculating(segments, i, si, j, uj, extent)
    over = (~ok & parallel) | (keep & same)
    keep &= ~same
    return i[keep], si[keep], j[keep], uj[keep], bool(over.any())


def _osculating(
    segments: Array, i: Index, s: Array, j: Index, u: Array, extent: float
) -> NDArray[np.bool_]:
    """Pairs whose branches share tangent line and curvature: an overlap, not a point."""
    a = power_basis(segments)
    di, dj = speed_vectors(a[i], s), speed_vectors(a[j], u)
    ni, nj = np.hypot(di[:, 0], di[:, 1]), np.hypot(dj[:, 0], dj[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        tangent = np.abs(_cross(di, dj)) <= 1e-6 * ni * nj
        turn = np.where(np.einsum("qd,qd->q", di, dj) < 0, -1.0, 1.0)
        ki = _cross(di, 2.0 * a[i, 2] + 6.0 * s[:, None] * a[i, 3]) / ni**3
        kj = turn * _cross(dj, 2.0 * a[j, 2] + 6.0 * u[:, None] * a[j, 3]) / nj**3
        same = np.abs(ki - kj) <= 1e-6 * (np.abs(ki) + np.abs(kj) + 1.0 / extent)
    out: NDArray[np.bool_] = tangent & same
    return out


def _turns_back(v: Array, closed: bool) -> bool:
    """Whether two consecutive polyline edges run back over each other."""
    d = np.diff(v, axis=0)
    a, b = (d, np.roll(d, -1, axis=0)) if closed else (d[:-1], d[1:])
    size = np.hypot(a[:, 0], a[:, 1]) * np.hypot(b[:, 0], b[:, 1])
    back = (np.abs(_cross(a, b)) <= 1e-12 * size) & (np.einsum("qd,qd->q", a, b) < 0)
    return bool(back.any())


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
    ``shape`` the segments' :class:`~spline.inflection.Shape` if already known.

    >>> from spline import build
    >>> eight = build([[1, 1], [2, 0], [1, -1], [-1, 1], [-2, 0], [-1, -1]], closed=True)
    >>> found = self_intersections(eight.segments, True, 1e-3, 4.0)
    >>> found.point.round(12).tolist(), found.first.tolist(), found.s.round(12).tolist()
    ([[0.0, 0.0]], [2], [0.5])
    """
    import shapely

    sh = as_shape(segments if shape is None else shape)  # translation-invariant parts only
    origin = segments[0, 0]
    segments = segments - origin  # relative coordinates: translation changes nothing
    k = len(segments)
    li, ls, lu = loops(sh)
    parts = [(li, ls, li, lu)]
    line = flatten(segments, tolerance)
    fresh = np.ones(len(line.points), dtype=bool)
    fresh[1:] = np.any(line.points[1:] != line.points[:-1], axis=1)
    v, seg, s = line.points[fresh], line.segment[fresh], line.s[fresh]
    overlap = bool(reversals(sh).any()) or _turns_back(v, closed)
    if not shapely.LineString(v).is_simple:
        i, si, j, uj, over = _flat_crossings(segments, closed, v, seg, s, extent)
        parts.append((i, si, j, uj))
        overlap = overlap or over
    if not closed and np.hypot(*segments[-1, 3]) <= NEAR * extent:  # back at the start
        parts.append((np.array([0]), np.array([0.0]), np.array([k - 1]), np.array([1.0])))
    i, si, j, uj = (np.concatenate([p[n] for p in parts]) for n in range(4))
    found = _merged(segments, i.astype(np.intp), si, j.astype(np.intp), uj, extent)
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
