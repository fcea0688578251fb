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
   ``2 tol``); two flattenings that share a stretch give that stretch's
   vertices;
4. each point is placed on both curves (segment and parameter, from its
   position along the flattening) and refined by Newton's method on
   ``B_a(s) - B_b(u) = 0`` (:func:`.refine.refine`); where Newton does not
   converge (a tangential touch, an overlap), the flattening's point stays;
5. points closer than ``MERGE * E`` are one.

Cost: the flattenings (linear in the segments), the tree, and GEOS on the
pairs that come close; curves that stay apart are never looked at twice.

Limits: where two flattenings cross, a touch of the same two curves
elsewhere (within ``2 tol``, not crossing) is not reported; where they do not
cross, one touch point is reported for the pair.  Newton runs on the two
curves' segments side by side, so a branch that would step past a closed
curve's last segment stops there, and such a point keeps the flattening's
position (within ``tol``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from ...points import Array, Index, offsets_of
from ..shape import as_shape
from .merge import MERGE  # points of one pair closer than this times E are one
from .outline import Outline
from .outline import outlines as flattened
from .refine import refine


class Between(NamedTuple):
    """Two curves of a set (their indices, ``first < second``) that cross or touch, where,
    and the segment of each curve at each point (``on_first``, ``on_second``)."""

    first: int
    second: int
    points: Array
    on_first: Index
    on_second: Index


def _located(line: Outline, lengths: Array, at: Array) -> tuple[Index, Array]:
    """Segment and parameter on the curve of the points ``at`` along the flattening."""
    v = np.clip(np.searchsorted(lengths, at, side="right") - 1, 0, len(lengths) - 2)
    span = lengths[v + 1] - lengths[v]
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.nan_to_num(np.clip((at - lengths[v]) / span, 0.0, 1.0))
    seg, s0 = line.segment[v], line.s[v]
    nxt = line.segment[v + 1]
    s1 = np.where(nxt == seg, line.s[v + 1], 1.0)  # the next vertex opens the next segment
    return seg.astype(np.intp), s0 + f * (s1 - s0)


def _lengths(points: Array) -> Array:
    d = np.hypot(np.diff(points[:, 0]), np.diff(points[:, 1]))
    return np.concatenate([[0.0], np.cumsum(d)])


def between(curves: Sequence[Array], tolerance: float, extent: float) -> list[Between]:
    """The pairs of curves (segments ``(k, 4, 2)`` each) that cross or touch (module notes).

    >>> a = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]]], dtype=float)
    >>> b = np.array([[[1, -1], [1, 0], [1, 1], [1, 2]]], dtype=float)
    >>> found = between([a, b, b + 5.0], 1e-6, 10.0)
    >>> [(f.first, f.second, f.points.round(12).tolist()) for f in found]
    [(0, 1, [[1.0, 0.0]])]
    """
    import shapely

    if not len(curves):
        return []
    sizes = [len(seg) for seg in curves]
    offsets = offsets_of(sizes)
    sh = as_shape(np.concatenate(curves))
    every, at = flattened(sh.x, sh.y, tolerance, offsets)  # every curve's in one pass
    owner = np.repeat(np.arange(len(sizes)), np.diff(at))
    geoms = shapely.linestrings(every.points, indices=owner)
    outlines = [
        Outline(every.points[a:b], every.segment[a:b] - offsets[c], every.s[a:b])
        for c, (a, b) in enumerate(zip(at[:-1].tolist(), at[1:].tolist(), strict=True))
    ]
    tree = shapely.STRtree(geoms)
    a, b = tree.query(geoms, predicate="dwithin", distance=2.0 * tolerance)
    keep = a < b
    a, b = a[keep], b[keep]
    out = []
    for i, j in zip(a.tolist(), b.tolist(), strict=True):
        points = _meeting(geoms[i], geoms[j])
        if len(points) == 0:
            continue
        x, si, sj = _refined(curves[i], curves[j], outlines[i], outlines[j], geoms[i], geoms[j],
                             points, extent)  # fmt: skip
        keep = _merged(x, MERGE * extent)
        out.append(Between(i, j, x[keep], si[keep], sj[keep]))
    return out


def _meeting(g: object, h: object) -> Array:
    """Where two flattenings meet: their intersection's vertices, else the middle of their
    shortest line (they are within ``2 tol``)."""
    import shapely

    meet = shapely.intersection(g, h)
    if not shapely.is_empty(meet):
        return np.asarray(shapely.get_coordinates(meet), dtype=np.float64)
    link = np.asarray(shapely.get_coordinates(shapely.shortest_line(g, h)), dtype=np.float64)
    middle: Array = link.mean(axis=0, keepdims=True)
    return middle


def _refined(
    p: Array, q: Array, lp: Outline, lq: Outline, gp: object, gq: object, at: Array, extent: float
) -> tuple[Array, Index, Index]:
    """The points ``at`` refined onto both curves by Newton (unrefined where it fails), and
    their segments on each curve."""
    import shapely

    where = shapely.points(at)
    i, s = _located(lp, _lengths(lp.points), shapely.line_locate_point(gp, where))
    j, u = _located(lq, _lengths(lq.points), shapely.line_locate_point(gq, where))
    both = np.concatenate([p, q])  # one array: refine's segment numbers index it
    k = len(p)
    i2, s2, j2, u2, ok = refine(both, False, i, s, j + k, u, extent)
    ok &= (i2 < k) & (j2 >= k)  # each branch still on its own curve
    from ...sample import positions

    found = positions(both, i2, s2)
    return np.where(ok[:, None], found, at), np.where(ok, i2, i), np.where(ok, j2 - k, j)


def _merged(points: Array, eps: float) -> Index:
    """The rows of the points without repeats (equal on a grid of ``eps``), in order."""
    if len(points) < 2 or eps <= 0.0:
        return np.arange(len(points))
    _, first = np.unique(np.round(points / eps), axis=0, return_index=True)
    return np.sort(first)


def meeting(lines: Sequence[Array], closed: Sequence[bool]) -> set[tuple[int, int]]:
    """The pairs ``(a, b)``, ``a < b``, of polylines (points ``(n, 2)``; ``closed`` ones
    join their last point to their first) that cross or touch."""
    import shapely

    geoms = np.array([shapely.linestrings(np.concatenate([p, p[:1]]) if c else p)
                      for p, c in zip(lines, closed, strict=True)], dtype=object)  # fmt: skip
    a, b = shapely.STRtree(geoms).query(geoms, predicate="intersects")
    return {(i, j) for i, j in zip(a.tolist(), b.tolist(), strict=True) if i < j}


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
