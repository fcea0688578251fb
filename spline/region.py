"""Area, bounding box and containment of the control polygon, on the exact Beziers.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` the segment
parameter, ``d`` the control polygon's edge vectors (``d_i`` from point ``i``
to ``i + 1``, the chord of segment ``i``), ``m`` unit tangent directions,
``E`` the extent (bounding box diagonal).

Area: Green's theorem, ``A = 1/2 sum_i int x dy - y dx``, which for a cubic is
``(6 c01 + 3 c02 + c03 + 3 c12 + 3 c13 + 6 c23) / 20`` in the cross products
``c_ab = cross(P_a, P_b)`` of its control points.  They are taken relative to
``segments[0, 0]``: a translation then changes nothing but rounding.  The
area is signed (positive counter-clockwise; for a self-crossing curve the
integral of the winding number).

Containment (closed curves): is every vertex and edge of the control polygon
in the closed region bounded by the curve, within ``CONTAIN`` times the
diagonal of the control points' box?  Vertices are on the curve.  A
self-crossing curve bounds no single region: False.  Otherwise every segment
must keep to the outer side of its own edge (exact: the cubic
``n . (B(s) - P_i)`` in Bernstein form, its maximum from its derivative's
roots; conservative for a segment that dips inside its edge beyond the
edge's ends).  Then:

* a convex polygon is contained (exactly): its interior lies on the inner side
  of every edge, so no segment enters it, and each segment winds around an
  interior point as its edge does, so the curve winds as the polygon;
* otherwise each polygon edge must leave its vertices into the curve's side
  (exact; at a smooth point of the curve that side is a half-plane, so a
  reflex vertex fails unless the curve has a corner there), and the region of
  the flattening (within ``tolerance``), grown by ``tolerance``, must cover
  the polygon: intrusions shallower than about ``tolerance`` are not seen.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .analysis.bounds import bbox as bbox  # re-exported: the report and callers use region.bbox
from .analysis.convexity import angles, angles_xy, direction_rows
from .analysis.crossings import regions_cover
from .analysis.roots import quadratic_roots
from .analysis.shape import Shape, as_shape, shape_of
from .bezier import cross
from .points import Array, Index
from .sample import flatten

Mask = NDArray[np.bool_]

CONTAIN = 1e-9
_W = ((0, 1, 6.0), (0, 2, 3.0), (0, 3, 1.0), (1, 2, 3.0), (1, 3, 3.0), (2, 3, 6.0))


def signed_area(segments: Array | Shape) -> float:
    """Signed area enclosed by a closed curve (positive when counter-clockwise).

    >>> square = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]], [[3, 0], [3, 1], [3, 2], [3, 3]],
    ...                    [[3, 3], [2, 3], [1, 3], [0, 3]], [[0, 3], [0, 2], [0, 1], [0, 0]]])
    >>> signed_area(square + 1e8)
    9.0
    """
    sh = as_shape(segments)
    return float(signed_areas(sh, np.array([0, sh.x.shape[1]]))[0])


def signed_areas(sh: Shape, offsets: Index) -> Array:
    """:func:`signed_area` of each closed curve of a set (curve ``c`` owns segments
    ``offsets[c]:offsets[c + 1]``, at least one), each relative to its own first point."""
    first = np.asarray(offsets[:-1], dtype=np.intp)
    start = np.repeat(first, np.diff(offsets))
    x, y = sh.x - sh.x[0, start], sh.y - sh.y[0, start]
    total, term = np.zeros(x.shape[1]), np.empty(x.shape[1])
    for a, b, w in _W:  # in place: the same sums as written out, fewer temporaries
        np.multiply(x[a], y[b], out=term)
        term -= y[a] * x[b]
        term *= w
        total += term
    out: Array = np.add.reduceat(total, first) / 20.0
    return out


def extent(segments: Array | Shape) -> float:
    """The bounding box diagonal ``E``.

    >>> extent(np.array([[[0, 0], [1, 0], [2, 0], [3, 4]]], dtype=float))
    5.0
    """
    b = bbox(segments)
    return float(np.hypot(b[2] - b[0], b[3] - b[1]))


def _inward(sh: Shape, sign: Array, limit: Array) -> Mask:
    """Per segment, whether it steps further than ``limit`` to the inner side of its own edge
    (``sign`` and ``limit`` per segment).

    ``w(s) = sign cross(d, B(s) - P_i) / |d|`` has Bernstein coefficients
    ``0, w1, w2, 0``; its maximum on [0, 1] is at a root of
    ``w' / 3 = w1 + (2 w2 - 4 w1) s + 3 (w1 - w2) s^2`` (or 0 at the ends).
    It is at most ``3/4 max(w1, w2, 0)`` (``3 u s <= 3/4``), so only segments
    with ``max(w1, w2) > limit`` are solved.
    """
    x, y = sh.x, sh.y
    dx, dy = x[3] - x[0], y[3] - y[0]
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = sign / np.hypot(dx, dy)
    w1 = (dx * (y[1] - y[0]) - dy * (x[1] - x[0])) * scale
    w2 = (dx * (y[2] - y[0]) - dy * (x[2] - x[0])) * scale
    at = np.flatnonzero(np.maximum(w1, w2) > limit)  # NaN (a zero edge) is never solved
    w1, w2 = w1[at], w2[at]
    roots = quadratic_roots(w1, 2.0 * w2 - 4.0 * w1, 3.0 * (w1 - w2))
    top: Array = np.zeros_like(w1)
    for r in (0, 1):
        t = roots[:, r]
        t = np.where((t > 0) & (t < 1), t, 0.0)
        u = 1.0 - t
        top = np.maximum(top, 3.0 * u * t * (u * w1 + t * w2))
    out: Mask = np.zeros(x.shape[1], dtype=bool)
    out[at] = top > limit[at]
    return out


def contains_polygon(
    segments: Array,
    points: Array,
    *,
    simple: bool,
    tolerance: float,
    shape: Shape | None = None,
    area: float | None = None,
) -> bool:
    """Whether the closed curve's region holds its control polygon ``points`` (module notes).

    ``segments[i]`` runs from ``points[i]`` to ``points[i + 1]`` (cyclically);
    ``simple`` says whether the curve is simple, ``tolerance`` is the
    flattening's for the non-convex case; ``shape`` the segments' :class:`Shape`
    and ``area`` their :func:`signed_area` if already known.  :func:`contains_each`
    of a set of one.

    >>> from spline import build
    >>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    >>> c = build(square, closed=True)
    >>> contains_polygon(c.segments, square, simple=True, tolerance=1e-6)
    True
    >>> dart = np.array([[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]])  # reflex at (1, 0.5)
    >>> contains_polygon(build(dart, closed=True).segments, dart, simple=True, tolerance=1e-6)
    False
    >>> contains_polygon(build(dart, closed=True, tension=0).segments, dart, simple=True,
    ...                  tolerance=1e-6)  # tension 0: the curve is the polygon
    True
    """
    if not simple:
        return False
    sh = shape_of(segments) if shape is None else shape
    ends = np.array([0, len(segments)])
    own = np.array([signed_area(sh) if area is None else area])
    return bool(contains_each(segments, sh, ends, np.asarray(points, dtype=np.float64),
                              np.array([True]), np.array([tolerance]), own)[0])  # fmt: skip


def contains_each(
    segments: Array, sh: Shape, offsets: Index, points: Array, simple: Mask, tolerance: Array,
    area: Array,
) -> Mask:  # fmt: skip
    """:func:`contains_polygon` of each closed curve of a set at once.

    Curve ``c`` owns segments ``offsets[c]:offsets[c + 1]`` of ``segments`` (``sh`` their
    :class:`Shape`) and as many ``points``, segment ``i`` running from point ``i`` to the
    next (cyclically); ``simple``, ``tolerance`` and ``area`` (its :func:`signed_area`)
    are per curve.  The control polygon's side is its own orientation (the curve's when
    its area is 0); the tangents at its vertices are measured the way the curve turns.
    Every test is a reduction over the offsets; only the curves left to GEOS are
    flattened one by one, and GEOS judges them in one call (:func:`regions_cover`).
    """
    m = len(offsets) - 1
    first, last = np.asarray(offsets[:-1], dtype=np.intp), np.asarray(offsets[1:], np.intp) - 1
    k = len(points)
    curve = np.repeat(np.arange(m), np.diff(offsets))
    after = np.arange(1, k + 1)
    after[last] = first
    before = np.arange(-1, k - 1)
    before[first] = last
    span = [np.maximum.reduceat(r.max(axis=0), first) - np.minimum.reduceat(r.min(axis=0), first)
            for r in (sh.x, sh.y)]  # fmt: skip
    size = np.hypot(span[0], span[1])  # the control points' box: cheap
    q = points - points[first][curve]
    polygon = np.add.reduceat(cross(q, q[after]), first) / 2.0 if k else np.zeros(0)
    curve_sign = np.where(area >= 0, 1.0, -1.0)
    sign = np.where(polygon == 0, curve_sign, np.sign(polygon))
    inward = np.bincount(curve, _inward(sh, sign[curve], CONTAIN * size[curve]), m) > 0
    d = points[after] - points
    turns = angles(d[before], d)
    flat = np.abs(turns) <= 1e-12
    against = np.bincount(curve, ~flat & (np.sign(turns) != sign[curve]), m) > 0
    total = np.add.reduceat(turns, first) if k else np.zeros(0)
    convex = ~against & (np.abs(np.abs(total) - 2 * np.pi) <= 1e-6)
    ok = simple & ~inward
    out: Mask = ok & convex
    rest = np.flatnonzero(ok & ~convex)
    if not len(rest):
        return out
    sectors = np.bincount(curve, ~_sectors(sh, points, curve_sign[curve], before, after), m) == 0
    rest = rest[sectors[rest]]
    outlines = [flatten(segments[first[c] : last[c] + 1], float(tolerance[c])).points
                for c in rest.tolist()]  # fmt: skip
    polygons = [points[first[c] : last[c] + 1] for c in rest.tolist()]
    out[rest] = regions_cover(outlines, polygons, tolerance[rest])
    return out


def _sectors(sh: Shape, polygon: Array, sign: Array, before: Index, after: Index) -> Mask:
    """Whether both polygon edges at each vertex leave into the curve's side ``(n,)``
    (``sign`` the curve's way of turning at each; ``before`` and ``after`` each vertex's
    neighbours along its polygon).

    Directions are measured the way the curve turns from the tangent leaving the
    vertex: the next edge, then the previous one, must come no later than the tangent
    arriving, reversed.
    """
    lx, ly, rx, ry = direction_rows(sh)
    bx, by = -rx[before], -ry[before]
    nxt, prev = polygon[after] - polygon, polygon[before] - polygon
    tol = 1e-9

    def around(vx: Array, vy: Array) -> Array:
        a = np.mod(sign * angles_xy(lx, ly, vx, vy), 2.0 * np.pi)
        out: Array = np.where(a > 2.0 * np.pi - tol, a - 2.0 * np.pi, a)
        return out

    a_next, a_prev = around(nxt[:, 0], nxt[:, 1]), around(prev[:, 0], prev[:, 1])
    ok: Mask = (a_next <= a_prev + tol) & (a_prev <= around(bx, by) + tol)
    return ok
