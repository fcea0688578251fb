"""Crossings and touches between different curves of one set.

Notation: ``p`` control points ``(k, 4, 2)`` per curve, ``tol`` the
flattening tolerance, ``E`` the set's extent (the diagonal of the union of
the curves' boxes).

Method:

1. each curve is flattened within ``tol`` (:func:`.outline.outline`, the
   vertices know their segment and parameter) and becomes one shapely
   LineString;
2. one ``shapely.STRtree`` of those lines gives the pairs of curves closer
   than ``2 tol`` (``dwithin``): curves far apart cost one box test;
3. the flattenings of each such pair are intersected by GEOS; a pair whose
   flattenings do not meet but come within ``2 tol`` touches, at the middle
   of their shortest line (a touch is what the flattening can see: within
   ``2 tol``); two flattenings that share a stretch (the same vertices: one
   curve drawn twice) give that stretch's two ends, a shared ring one point
   of it;
4. each point is placed on both curves (segment and parameter, from its
   position along the flattening) and refined by Newton's method on
   ``B_a(s) - B_b(u) = 0`` (:func:`.refine.refine_in`); where Newton does not
   converge (a tangential touch, an overlap), the flattening's point stays;
5. points closer than ``MERGE * E`` are one.

Cost: the flattenings (linear in the segments), the tree, and GEOS on the
pairs that come close; curves that stay apart are never looked at twice.

Limits: two curves that run together without the same flattening vertices
(a shared border of two rings, one of them wound the other way) meet at
every vertex in the last bits, and every one of those points is listed; and
where a shared stretch is given by its ends, a third branch crossing it is
not listed there (the pair is, by the stretch).  Where two flattenings
cross, a touch of the same two curves elsewhere (within ``2 tol``, not
crossing) is not reported; where they do not
cross, one touch point is reported for the pair.  Newton runs on the two
curves' segments side by side, so a branch that would step past a closed
curve's last segment stops there, and such a point keeps the flattening's
position (within ``tol``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from ...points import Array, Index, offsets_of
from ..shape import as_shape
from .merge import MERGE  # points of one pair closer than this times E are one
from .outline import Outline
from .outline import outlines as flattened

_SEGMENTS = 1 << 16  # segments of the pairs' rows refined together


class Between(NamedTuple):
    """Two curves of a set (their indices, ``first < second``) that cross or touch, where,
    and the segment of each curve at each point (``on_first``, ``on_second``)."""

    first: int
    second: int
    points: Array
    on_first: Index
    on_second: Index


def between(curves: Sequence[Array], tolerance: float, extent: float) -> list[Between]:
    """The pairs of curves (segments ``(k, 4, 2)`` each) that cross or touch (module notes).

    Every step runs over all pairs at once, but for the placing of points along a curve's
    flattening (curve by curve: each curve's own lengths) and Newton's method (a group of
    pairs at a time: bounded memory).

    >>> a = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]]], dtype=float)
    >>> b = np.array([[[1, -1], [1, 0], [1, 1], [1, 2]]], dtype=float)
    >>> found = between([a, b, b + 5.0], 1e-6, 10.0)
    >>> [(f.first, f.second, f.points.round(12).tolist()) for f in found]
    [(0, 1, [[1.0, 0.0]])]
    """
    import shapely

    if not len(curves):
        return []
    sizes = np.array([len(seg) for seg in curves], dtype=np.intp)
    offsets = offsets_of(sizes)
    segments = np.concatenate(curves)
    sh = as_shape(segments)
    every, at = flattened(sh.x, sh.y, tolerance, offsets)  # every curve's in one pass
    owner = np.repeat(np.arange(len(sizes)), np.diff(at))
    geoms = shapely.linestrings(every.points, indices=owner)
    tree = shapely.STRtree(geoms)
    a, b = tree.query(geoms, predicate="dwithin", distance=2.0 * tolerance)
    keep = a < b
    a, b = a[keep], b[keep]
    points, pair = _meeting(geoms[a], geoms[b])
    if not len(pair):
        return []
    first, second = a[pair], b[pair]
    where = shapely.points(points)
    i, s = _located(every, at, offsets, first, shapely.line_locate_point(geoms[first], where))
    j, u = _located(every, at, offsets, second, shapely.line_locate_point(geoms[second], where))
    x, si, sj = _refined(segments, offsets, a, b, pair, points, i, s, j, u, extent)
    kept = _merged(x, pair, MERGE * extent)
    ends = np.searchsorted(pair[kept], np.arange(len(a) + 1))
    out = []
    for t in np.flatnonzero(np.diff(ends)).tolist():
        rows = kept[ends[t] : ends[t + 1]]
        out.append(Between(int(a[t]), int(b[t]), x[rows], si[rows], sj[rows]))
    return out


def _meeting(g: Any, h: Any) -> tuple[Array, Index]:
    """Where the flattenings of each pair meet: their intersection's points and the two
    ends of every stretch they share, else the middle of their shortest line (they are
    within ``2 tol``); each point's pair."""
    import shapely

    meet = shapely.intersection(g, h)
    empty = shapely.is_empty(meet)
    crossing, pair = _ends(meet[~empty])
    link = shapely.get_coordinates(shapely.shortest_line(g[empty], h[empty])).reshape(-1, 2, 2)
    middle = (link[:, 0] + link[:, 1]) / 2.0
    points = np.concatenate([np.asarray(crossing, dtype=np.float64), middle])
    pairs = np.concatenate([np.flatnonzero(~empty)[pair], np.flatnonzero(empty)])
    order = np.argsort(pairs, kind="stable")  # pair after pair, each in GEOS's order
    return points[order], pairs[order].astype(np.intp)


def _ends(meet: Any) -> tuple[Array, Index]:
    """The points of intersections (one per pair), a shared stretch given by its two ends:
    GEOS gives it as a piece per edge of the flattenings, merged here into stretches."""
    import shapely

    parts, of = shapely.get_parts(meet, return_index=True)
    line = shapely.get_type_id(parts) == shapely.GeometryType.LINESTRING
    dots, dot_of = shapely.get_coordinates(parts[~line], return_index=True)
    dot_of = of[~line][dot_of]
    if not line.any():
        return dots, dot_of
    shared, compact = np.unique(of[line], return_inverse=True)  # parts are in pair order
    merged = shapely.line_merge(shapely.multilinestrings(parts[line], indices=compact))
    stretches, which = shapely.get_parts(merged, return_index=True)
    ends = np.stack([shapely.get_coordinates(shapely.get_point(stretches, k)) for k in (0, -1)],
                    axis=1)  # fmt: skip
    ring = (ends[:, 0] == ends[:, 1]).all(axis=1)  # a shared ring: one point of it
    points = np.concatenate([dots, ends[~ring].reshape(-1, 2), ends[ring, 0]])
    owner = np.concatenate([dot_of, np.repeat(shared[which[~ring]], 2), shared[which[ring]]])
    return points, owner


def _located(
    line: Outline, at: Index, offsets: Index, curve: Index, along: Array
) -> tuple[Index, Array]:
    """Segment (within its curve) and parameter of the points ``along`` the flattening of
    their ``curve``; ``line`` holds every curve's flattening, curve ``c`` its vertices
    ``at[c]:at[c + 1]``."""
    seg, par = np.zeros(len(curve), dtype=np.intp), np.zeros(len(curve))
    order = np.argsort(curve, kind="stable")
    cuts = np.searchsorted(curve[order], np.unique(curve), side="right")
    for rows in np.split(order, cuts[:-1]):
        c = int(curve[rows[0]])
        lo, hi = int(at[c]), int(at[c + 1])
        v = line.points[lo:hi]
        d = np.hypot(np.diff(v[:, 0]), np.diff(v[:, 1]))
        lengths = np.concatenate([[0.0], np.cumsum(d)])
        k = np.clip(np.searchsorted(lengths, along[rows], side="right") - 1, 0, len(lengths) - 2)
        span = lengths[k + 1] - lengths[k]
        with np.errstate(invalid="ignore", divide="ignore"):
            f = np.nan_to_num(np.clip((along[rows] - lengths[k]) / span, 0.0, 1.0))
        own, s0 = line.segment[lo:hi][k], line.s[lo:hi][k]
        nxt = line.segment[lo:hi][k + 1]
        s1 = np.where(nxt == own, line.s[lo:hi][k + 1], 1.0)  # the next vertex opens the next
        seg[rows], par[rows] = own - offsets[c], s0 + f * (s1 - s0)
    return seg, par


def _refined(
    segments: Array, offsets: Index, a: Index, b: Index, pair: Index, at: Array,
    i: Index, s: Array, j: Index, u: Array, extent: float,
) -> tuple[Array, Index, Index]:  # fmt: skip
    """The points ``at`` refined onto both curves of their pair by Newton (unrefined where it
    fails), and their segments on each curve.

    Each pair's two curves are one row of segments, the first's then the second's, as
    if one open curve (a branch stepping past the first's end goes on into the second,
    and is then not taken): the pairs' Newton runs a group of rows at a time, each
    pair's its own."""
    from ...sample import positions
    from .layout import layout
    from .refine import NEAR, refine_in

    x, si, sj = at.copy(), i.copy(), j.copy()
    sizes = np.diff(offsets)
    # pairs a group at a time, about _SEGMENTS segments of rows each: bounded memory
    group = np.cumsum(sizes[a] + sizes[b]) // _SEGMENTS
    cuts = np.flatnonzero(np.diff(group)) + 1
    for t in np.split(np.arange(len(a)), cuts):
        ka, kb = sizes[a[t]], sizes[b[t]]
        base = offsets_of(ka + kb)  # each pair's row of segments
        ends = np.ravel(np.column_stack([a[t], b[t]]))
        rows = np.concatenate([np.arange(offsets[c], offsets[c + 1]) for c in ends.tolist()])
        both = segments[rows]
        n = len(t)
        lay = layout(base, np.zeros(n, dtype=bool), np.ones(n), np.full(n, extent), NEAR)
        at_t = np.flatnonzero((pair >= t[0]) & (pair <= t[-1]))  # the group's points
        local = pair[at_t] - t[0]
        mid = base[local] + ka[local]  # where the second curve begins
        i2, s2, j2, u2, ok = refine_in(both, lay, base[local] + i[at_t], s[at_t],
                                       mid + j[at_t], u[at_t])  # fmt: skip
        ok &= (i2 < mid) & (j2 >= mid)  # each branch still on its own curve
        found = positions(both, i2, s2)
        x[at_t] = np.where(ok[:, None], found, at[at_t])
        si[at_t] = np.where(ok, i2 - base[local], i[at_t])
        sj[at_t] = np.where(ok, j2 - mid, j[at_t])
    return x, si, sj


def _merged(points: Array, pair: Index, eps: float) -> Index:
    """The rows of the points without repeats within their pair (equal on a grid of
    ``eps``), in order."""
    if eps <= 0.0:
        return np.arange(len(points))
    cells = np.column_stack([pair.astype(np.float64), np.round(points / eps)])
    _, first = np.unique(cells, axis=0, return_index=True)
    out: Index = np.sort(first)
    return out


def meeting(lines: Sequence[Array], closed: Sequence[bool]) -> set[tuple[int, int]]:
    """The pairs ``(a, b)``, ``a < b``, of polylines (points ``(n, 2)``; ``closed`` ones
    join their last point to their first) that cross or touch."""
    import shapely

    geoms = np.array([shapely.linestrings(np.concatenate([p, p[:1]]) if c else p)
                      for p, c in zip(lines, closed, strict=True)], dtype=object)  # fmt: skip
    a, b = shapely.STRtree(geoms).query(geoms, predicate="intersects")
    return {(i, j) for i, j in zip(a.tolist(), b.tolist(), strict=True) if i < j}


def meeting_edges(
    lines: Sequence[Array], closed: Sequence[bool], apart: set[tuple[int, int]]
) -> set[tuple[int, int]]:
    """``(curve, edge)`` of every edge of the polylines ``lines`` (points ``(n, 2)``;
    ``closed`` ones join their last point to their first; edge ``e`` leaves point ``e``)
    that meets another polyline, but for the pairs ``(a, b)``, ``a < b``, in ``apart``.

    >>> a = np.array([[0, 0], [1, 0], [2, 0]], float)
    >>> b = np.array([[1.5, -1], [1.5, 1]], float)
    >>> sorted(meeting_edges([a, b, b + 5], [False, False, False], set()))
    [(0, 1), (1, 0)]
    >>> meeting_edges([a, b], [False, False], {(0, 1)})
    set()
    """
    import shapely

    if not len(lines):
        return set()
    a_pts, b_pts, owner, number = [], [], [], []
    for j, (q, c) in enumerate(zip(lines, closed, strict=True)):
        nxt = np.roll(q, -1, axis=0) if c else q[1:]
        a_pts.append(q[: len(nxt)])
        b_pts.append(nxt)
        owner.append(np.full(len(nxt), j))
        number.append(np.arange(len(nxt)))
    a, b = np.concatenate(a_pts), np.concatenate(b_pts)
    who, edge = np.concatenate(owner), np.concatenate(number)
    geoms = shapely.linestrings(np.stack([a, b], axis=1))
    i, k = shapely.STRtree(geoms).query(geoms, predicate="intersects")
    other = who[i] != who[k]
    i, k = i[other], k[other]
    out: set[tuple[int, int]] = set()
    for x, y in zip(i.tolist(), k.tolist(), strict=True):
        one, two = int(who[x]), int(who[y])
        if (min(one, two), max(one, two)) not in apart:
            out.add((one, int(edge[x])))
    return out


def inside(rings: Sequence[Array | None], probes: Array) -> set[tuple[int, int]]:
    """The pairs ``(a, j)``, ``a != j``: probe ``j`` ``(m, 2)`` lies inside ring ``a`` (its
    points ``(n, 2)``, closing implied; None: not a ring)."""
    import shapely

    which = [a for a, r in enumerate(rings) if r is not None and len(r) >= 3]
    if not which:
        return set()
    polygons = np.array([shapely.Polygon(rings[a]) for a in which], dtype=object)
    polygons = shapely.make_valid(polygons)
    j, k = shapely.STRtree(polygons).query(shapely.points(probes), predicate="within")
    return {(which[b], i) for i, b in zip(j.tolist(), k.tolist(), strict=True) if which[b] != i}


def polygon_problem(
    rings: Sequence[Array], parts: Sequence[int], exterior: Sequence[bool]
) -> str | None:
    """Why the polygon of these closed rings (points ``(n, 2)`` each, flattenings) is not
    valid, in shapely's words (``Self-intersection``, ``Hole lies outside shell``, ``Nested
    shells``, ...), or None when it is.  ``parts`` numbers each ring's polygon, ``exterior``
    says which ring is its outline (one per part)."""
    import shapely

    polygons = []
    for k in sorted(set(parts)):
        shell = [r for r, p, e in zip(rings, parts, exterior, strict=True) if p == k and e]
        holes = [r for r, p, e in zip(rings, parts, exterior, strict=True) if p == k and not e]
        if len(shell) != 1:
            return "a polygon without one outline"
        polygons.append(shapely.Polygon(shell[0], holes))
    shape = polygons[0] if len(polygons) == 1 else shapely.MultiPolygon(polygons)
    if shapely.is_valid(shape):
        return None
    return str(shapely.is_valid_reason(shape)).split("[")[0].strip()
