"""The crossing search as it was before the coarse-to-fine search: a reference for tests only.

A verbatim copy of the former ``spline.analysis.crossings.self_intersections`` (fine
flattening, ``shapely.node``, noded points paired back to edges, Newton on the
Beziers) with the helpers of ``spline.noding``, ``spline.analysis.crossings.outline`` and
``spline.analysis.crossings.refine`` it used, so that later changes to those modules cannot move
the reference.  Quadratic in the crossings and memory-hungry: small inputs only.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from spline.analysis.inflection import reversals
from spline.analysis.shape import Shape, as_shape
from spline.bezier import bernstein
from spline.bezier import power as power_basis
from spline.bezier import speed as speed_vectors
from spline.points import Array
from spline.sample import MAX_POINTS, flatten, positions

MERGE = 1e-9
RESIDUAL = 1e-12
NEAR = 1e-9
JOINT = 1e-6
ITERATIONS = 60
_CELLS = 16

Index = NDArray[np.intp]


def expand(count: Index) -> tuple[Index, Index]:
    """``(owner, rank)`` for ``count[i]`` items per owner ``i``: ``rank`` 0, 1, ... within."""
    owner = np.repeat(np.arange(len(count)), count)
    return owner, np.arange(len(owner)) - np.repeat(np.cumsum(count) - count, count)


def incident(v: Array, x: Array, eps: float) -> tuple[Index, Index, Array]:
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
    edge, rank = expand(cells[small])
    ny = c1[small, 1] - c0[small, 1] + 1
    e = small[edge]
    want = (c0[e, 0] + rank // ny[edge]) * (span[1] + 1) + c0[e, 1] + rank % ny[edge]
    first, last = np.searchsorted(keys, want, "left"), np.searchsorted(keys, want, "right")
    hit, r = expand(last - first)
    edges, nodes = [e[hit]], [order[first[hit] + r]]
    xs, xorder = np.sort(x[:, 0]), np.argsort(x[:, 0])
    big = np.flatnonzero(cells > _CELLS)
    first = np.searchsorted(xs, lo[big, 0], "left")
    hit, r = expand(np.searchsorted(xs, hi[big, 0], "right") - first)
    edges.append(big[hit])
    nodes.append(xorder[first[hit] + r])
    edge, node = np.concatenate(edges), np.concatenate(nodes)
    d, w = c[edge] - a[edge], x[node] - a[edge]
    with np.errstate(invalid="ignore", divide="ignore"):
        lam = np.clip(np.einsum("qd,qd->q", w, d) / np.einsum("qd,qd->q", d, d), 0.0, 1.0)
    gap = w - lam[:, None] * d
    near = np.hypot(gap[:, 0], gap[:, 1]) <= eps
    return node[near], edge[near], lam[near]


def pairs(node: Index, edge: Index) -> tuple[Index, Index]:
    """All pairs ``(r, q)`` ``r < q`` of incidences at the same node."""
    order = np.lexsort((edge, node))
    node = node[order]
    count = np.searchsorted(node, node, "right") - np.arange(len(node)) - 1
    first, rank = expand(count)
    return order[first], order[first + 1 + rank]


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


def cross(a: Array, b: Array) -> Array:
    """``a_x b_y - a_y b_x`` over the last axis."""
    out: Array = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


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
        det = -cross(di, dj)
        with np.errstate(invalid="ignore", divide="ignore"):
            ds = np.nan_to_num(cross(f, dj) / det)
            du = np.nan_to_num(cross(di, -f) / det)
        i[live], s[live] = _step(segments, closed, i[live], sl + np.clip(ds, -0.5, 0.5))
        j[live], u[live] = _step(segments, closed, j[live], ul + np.clip(du, -0.5, 0.5))
    f = _at(a[i], s) - _at(a[j], u)
    ok = np.hypot(f[:, 0], f[:, 1]) <= RESIDUAL * extent
    return i, s, j, u, ok


def trivial(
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


def osculating(
    segments: Array, i: Index, s: Array, j: Index, u: Array, extent: float
) -> NDArray[np.bool_]:
    """Pairs whose branches share tangent line and curvature: an overlap, not a point."""
    a = power_basis(segments)
    di, dj = speed_vectors(a[i], s), speed_vectors(a[j], u)
    ni, nj = np.hypot(di[:, 0], di[:, 1]), np.hypot(dj[:, 0], dj[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        tangent = np.abs(cross(di, dj)) <= 1e-6 * ni * nj
        turn = np.where(np.einsum("qd,qd->q", di, dj) < 0, -1.0, 1.0)
        ki = cross(di, 2.0 * a[i, 2] + 6.0 * s[:, None] * a[i, 3]) / ni**3
        kj = turn * cross(dj, 2.0 * a[j, 2] + 6.0 * u[:, None] * a[j, 3]) / nj**3
        same = np.abs(ki - kj) <= 1e-6 * (np.abs(ki) + np.abs(kj) + 1.0 / extent)
    out: NDArray[np.bool_] = tangent & same
    return out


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
    ``shape`` the segments' :class:`~spline.analysis.shape.Shape` if already known.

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
