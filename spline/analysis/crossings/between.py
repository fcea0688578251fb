"""Crossings and touches between different curves of one set.

Notation: ``p`` control points ``(k, 4, 2)`` per curve, ``tol`` the
flattening tolerance, ``E`` the set's extent (the diagonal of the union of
the curves' boxes).

Method:

1. each curve is flattened within ``tol`` (:func:`.outline.outline`, the
   vertices know their segment and parameter) and becomes one shapely
   LineString;
2. one ``shapely.STRtree`` of those lines gives the pairs of curves whose
   flattenings come within ``4 tol`` (``dwithin``: curves within their reach,
   step 6, at most ``2 tol``, have flattenings within ``4 tol``); curves far
   apart cost one box test;
3. segments that two curves of a pair share (the same end points exactly, as
   when both are built through the same input points, and inner control
   points within ``tol``, either way round: a border of two rings wound
   against each other, a hole and the island that fills it) are found by
   sorting the segments by their end points (:func:`_shared`); each run of
   them gives its two ends (a closed curve shared whole: one point of it);
4. the flattenings of each pair are intersected by GEOS, for a pair that
   shares segments each curve's flattening without them against the other's
   whole (:func:`_rests`: the shared flattenings, equal or not in the last
   bits, would cross or overlap all along, and hide a branch crossing the
   stretch); two flattenings that share a stretch give its two ends; a pair
   whose flattenings do not meet gives the middle of their shortest line;
5. each point is placed on both curves (segment and parameter, from its
   position along the flattening);
6. each point is refined by Newton's method on ``B_a(s) - B_b(u) = 0``
   (:func:`.refine.refine_in`); where Newton does not converge (no crossing
   there: a touch, a near miss, an overlap), the two curves' nearest points
   about it are found on the Béziers (:func:`_closest`), and the pair touches
   there when they are within its *reach*: ``2 tol`` scaled from ``E`` to the
   diagonal of the pair's own boxes (:func:`_reach`), so that whether two
   curves touch does not depend on what else the set holds (two islets
   beside a continent are judged at their own size); the point is then the
   middle of the two nearest points, else it is dropped;
7. points closer than ``MERGE * E`` are one.

Cost: the flattenings (linear in the segments), the tree, and GEOS on the
pairs that come close; curves that stay apart are never looked at twice.

Limits: two curves that run together without sharing segments (one built
through other points, or apart by more than ``tol``) meet wherever their
flattenings cross, and every one of those points is listed.  A point where a
branch crosses a shared stretch keeps the flattening's place (Newton has two
equal segments to choose from), and its segment on the branch's curve may be
the stretch's.  Where two flattenings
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
from numpy.typing import NDArray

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
    # a flattening lies within tol of its curve: curves within their reach (at most 2 tol)
    # have flattenings within 4 tol
    a, b = tree.query(geoms, predicate="dwithin", distance=4.0 * tolerance)
    keep = a < b
    a, b = a[keep], b[keep]
    one = _shared(segments, offsets, a, b, tolerance)
    sharing = np.unique(one.pair)
    plain = np.ones(len(a), dtype=bool)
    plain[sharing] = False
    rows = np.flatnonzero(plain)
    points, pair = _meeting(geoms[a[rows]], geoms[b[rows]])
    pair = rows[pair]
    if len(sharing):  # a shared stretch: where the rest of each curve meets the other
        rest_a, rest_b = _rests(every, at, one, a, b, sharing)
        more = [_crossings(rest_a, geoms[b[sharing]]), _crossings(geoms[a[sharing]], rest_b)]
        points = np.concatenate([points, *(m[0] for m in more)])
        pair = np.concatenate([pair, *(sharing[m[1]] for m in more)])
        order = np.argsort(pair, kind="stable")
        points, pair = points[order], pair[order]
    x = np.zeros((0, 2))
    si = sj = np.zeros(0, dtype=np.intp)
    if len(pair):
        first, second = a[pair], b[pair]
        where = shapely.points(points)
        i, s = _located(every, at, offsets, first, shapely.line_locate_point(geoms[first], where))
        j, u = _located(every, at, offsets, second,
                        shapely.line_locate_point(geoms[second], where))  # fmt: skip
        x, si, sj, ok = _refined(segments, offsets, a, b, pair, points, i, s, j, u, extent)
        if not ok.all():  # no crossing there: a touch when the curves come within their reach
            near = np.flatnonzero(~ok)
            ca, cb = a[pair[near]], b[pair[near]]
            gap, mid, gi, gj = _closest(segments, offsets, ca, cb, offsets[ca] + si[near],
                                        offsets[cb] + sj[near], x[near])  # fmt: skip
            touch = gap <= _reach(segments, offsets, a, b, tolerance, extent)[pair[near]]
            x[near[touch]] = mid[touch]
            si[near[touch]] = gi[touch] - offsets[ca[touch]]
            sj[near[touch]] = gj[touch] - offsets[cb[touch]]
            stays = np.ones(len(pair), dtype=bool)
            stays[near[~touch]] = False
            x, si, sj, pair = x[stays], si[stays], sj[stays], pair[stays]
    if len(sharing):
        stretch = _stretch_ends(one, segments, offsets, a, b)
        x, si, sj = (np.concatenate([x, stretch[1]]), np.concatenate([si, stretch[2]]),
                     np.concatenate([sj, stretch[3]]))  # fmt: skip
        pair = np.concatenate([pair, stretch[0]])
        order = np.argsort(pair, kind="stable")  # pair after pair, the crossings first
        x, si, sj, pair = x[order], si[order], sj[order], pair[order]
    if not len(pair):
        return []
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
    within ``4 tol``: whether they touch is the Béziers' to say); each point's pair."""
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


class _Shared(NamedTuple):
    """Segments that two curves of a candidate pair share: ``pair`` (into the candidates),
    and the global numbers of the segment of its first curve and of its second."""

    pair: Index
    on_first: Index
    on_second: Index


def _shared(segments: Array, offsets: Index, a: Index, b: Index, eps: float) -> _Shared:
    """The segments that curves ``a[t]`` and ``b[t]`` share: the same two end points, exactly
    (both curves were built through those points), and inner control points within ``eps``,
    either way round.

    Such segments lie within ``eps`` of each other all along, so the two curves touch
    along them; their flattenings, made each from its own segment, differ in the last
    bits and would cross at every vertex.  Found by sorting the segments by their end
    points, unordered: equal keys only are compared."""
    m = len(offsets) - 1
    curve = np.repeat(np.arange(m), np.diff(offsets))
    involved = np.zeros(m, dtype=bool)
    involved[a] = involved[b] = True
    g = np.flatnonzero(involved[curve])
    none = _Shared(*(np.zeros(0, dtype=np.intp),) * 3)
    if len(g) < 2:
        return none
    p0, p3 = segments[g, 0] + 0.0, segments[g, 3] + 0.0  # -0.0 is 0.0
    swap = (p0[:, 0] > p3[:, 0]) | ((p0[:, 0] == p3[:, 0]) & (p0[:, 1] > p3[:, 1]))
    lo, hi = np.where(swap[:, None], p3, p0), np.where(swap[:, None], p0, p3)
    order = np.lexsort((hi[:, 1], hi[:, 0], lo[:, 1], lo[:, 0]))
    key = np.column_stack([lo, hi])[order]
    equal = (key[1:] == key[:-1]).all(axis=1)
    if not equal.any():
        return none
    group = np.concatenate([[0], np.cumsum(~equal)])  # equal keys: one group
    size = np.bincount(group)
    many = np.flatnonzero(size[group] > 1)  # the sorted rows of groups of two or more
    rows = order[many]
    # rank of each row in its group, and how many of its group follow it: the rows with
    # d or more behind them are, in that count's order, a prefix at every d
    head = np.searchsorted(group[many], group[many])
    behind = size[group[many]] - 1 - (np.arange(len(many)) - head)
    by = np.argsort(-behind, kind="stable")
    left = np.sort(behind)[::-1]
    known = np.unique(a.astype(np.int64) * m + b)  # the candidate pairs, as keys
    found_x, found_y = [], []
    for d in range(1, int(size.max())):  # every two members of a group, d apart
        these = by[: int(np.searchsorted(-left, -d, side="right"))]
        x, y = g[rows[these]], g[rows[these + d]]
        cx, cy = curve[x], curve[y]
        keep = cx != cy
        x, y, cx, cy = x[keep], y[keep], cx[keep], cy[keep]
        flip = cx > cy
        x, y = np.where(flip, y, x), np.where(flip, x, y)  # x on the pair's first curve
        cx, cy = np.minimum(cx, cy), np.maximum(cx, cy)
        wanted = np.isin(cx.astype(np.int64) * m + cy, known)
        x, y = x[wanted], y[wanted]
        px, py = segments[x], segments[y]
        ahead = (np.abs(px - py) <= eps).all(axis=(1, 2))
        back = (np.abs(px - py[:, ::-1]) <= eps).all(axis=(1, 2))
        hit = ahead | back
        found_x.append(x[hit])
        found_y.append(y[hit])
    x, y = np.concatenate(found_x), np.concatenate(found_y)
    if not len(x):
        return none
    pair_key = np.asarray(a, dtype=np.int64) * m + b
    sort = np.argsort(pair_key, kind="stable")
    t = sort[np.searchsorted(pair_key[sort], curve[x].astype(np.int64) * m + curve[y])]
    return _Shared(t.astype(np.intp), x, y)


def _rests(
    every: Outline, at: Index, one: _Shared, a: Index, b: Index, sharing: Index
) -> tuple[Any, Any]:
    """For each pair of ``sharing``, the flattening of each of its two curves without the
    edges of the segments it shares with the other: ``(len(sharing),)`` MultiLineStrings
    each (empty for a curve shared whole)."""
    import shapely

    order = np.argsort(one.pair, kind="stable")
    cuts = np.searchsorted(one.pair[order], sharing)
    ends = np.searchsorted(one.pair[order], sharing, side="right")
    out = []
    for curves, shared in ((a, one.on_first), (b, one.on_second)):
        edges, owner = [np.zeros((0, 2, 2))], [np.zeros(0, dtype=np.intp)]
        for q, t in enumerate(sharing.tolist()):
            c = int(curves[t])
            lo, hi = int(at[c]), int(at[c + 1])
            mine = shared[order[cuts[q] : ends[q]]]
            rest = lo + np.flatnonzero(~np.isin(every.segment[lo : hi - 1], mine))
            edges.append(np.stack([every.points[rest], every.points[rest + 1]], axis=1))
            owner.append(np.full(len(rest), q))
        e, o = np.concatenate(edges), np.concatenate(owner)
        geoms = np.full(len(sharing), shapely.MultiLineString(), dtype=object)
        if len(e):
            some, o = np.unique(o, return_inverse=True)
            geoms[some] = shapely.multilinestrings(shapely.linestrings(e), indices=o)
        out.append(geoms)
    return out[0], out[1]


def _crossings(g: Any, h: Any) -> tuple[Array, Index]:
    """Where the lines of each pair meet (points, the two ends of a stretch they share),
    and each point's pair: :func:`_meeting` without the touches of lines apart."""
    import shapely

    meet = shapely.intersection(g, h)
    full = np.flatnonzero(~shapely.is_empty(meet))
    points, pair = _ends(meet[full])
    return np.asarray(points, dtype=np.float64).reshape(-1, 2), full[pair].astype(np.intp)


def _stretch_ends(
    one: _Shared, segments: Array, offsets: Index, a: Index, b: Index
) -> tuple[Index, Array, Index, Index]:
    """The two ends of every run of consecutive shared segments along the pair's first curve
    (a closed curve's run through its wrap is one), one point of a closed curve shared
    whole: their pairs, points, and segments on each curve."""
    order = np.lexsort((one.on_first, one.pair))
    t, gx, gy = one.pair[order], one.on_first[order], one.on_second[order]
    keep = np.ones(len(t), dtype=bool)
    keep[1:] = (t[1:] != t[:-1]) | (gx[1:] != gx[:-1])  # a segment shared twice: once
    t, gx, gy = t[keep], gx[keep], gy[keep]
    start = np.ones(len(t), dtype=bool)
    start[1:] = (t[1:] != t[:-1]) | (gx[1:] != gx[:-1] + 1)
    runs = np.flatnonzero(start)
    last = np.concatenate([runs[1:], [len(t)]]) - 1
    rt, r0, r1 = t[runs], gx[runs], gx[last]
    lo, hi = offsets[a[rt]], offsets[a[rt] + 1]  # the first curve's segments
    ring = (segments[hi - 1, 3] == segments[lo, 0]).all(axis=1)
    whole = ring & (r0 == lo) & (r1 == hi - 1)
    # a closed curve's run ending at its last segment goes on into its run from the first
    wraps = ring & (r1 == hi - 1) & ~whole
    heads = ring & (r0 == lo) & ~whole
    joined = np.zeros(len(runs), dtype=bool)  # a run whose start is another's wrap
    tail_of = np.full(len(runs), -1)
    if wraps.any():
        head_at = {int(rt[q]): q for q in np.flatnonzero(heads).tolist()}
        for q in np.flatnonzero(wraps).tolist():
            h = head_at.get(int(rt[q]))
            if h is not None:
                joined[h] = True
                tail_of[q] = h
    pts, pr, on_a, on_b = [], [], [], []
    for q in range(len(runs)):
        if joined[q]:
            continue
        pr.append(rt[q])
        if whole[q]:
            pts.append(segments[r0[q], 0])
            on_a.append(r0[q] - lo[q])
            on_b.append(gy[runs[q]] - offsets[b[rt[q]]])
            continue
        end_run = tail_of[q] if tail_of[q] >= 0 else q
        end_seg, end_row = r1[end_run], last[end_run]
        pts += [segments[r0[q], 0], segments[end_seg, 3]]
        pr.append(rt[q])
        on_a += [r0[q] - lo[q], end_seg - lo[q]]
        base = offsets[b[rt[q]]]
        on_b += [gy[runs[q]] - base, gy[end_row] - base]
    return (np.array(pr, dtype=np.intp), np.array(pts, dtype=np.float64).reshape(-1, 2),
            np.array(on_a, dtype=np.intp), np.array(on_b, dtype=np.intp))  # fmt: skip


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
) -> tuple[Array, Index, Index, NDArray[np.bool_]]:  # fmt: skip
    """The points ``at`` refined onto both curves of their pair by Newton (unrefined where it
    fails), their segments on each curve, and where it converged.

    Each pair's two curves are one row of segments, the first's then the second's, as
    if one open curve (a branch stepping past the first's end goes on into the second,
    and is then not taken): the pairs' Newton runs a group of rows at a time, each
    pair's its own."""
    from ...sample import positions
    from .layout import layout
    from .refine import NEAR, refine_in

    x, si, sj = at.copy(), i.copy(), j.copy()
    done = np.zeros(len(at), dtype=bool)  # where Newton converged, each on its own curve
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
        done[at_t] = ok
    return x, si, sj, done


def _reach(
    segments: Array, offsets: Index, a: Index, b: Index, tolerance: float, extent: float
) -> Array:
    """How close each pair's curves come to touch: twice the tolerance, scaled from the
    set's extent to the pair's own (the diagonal of the union of the two curves' exact
    boxes), so that whether two curves touch does not depend on what else the set holds."""
    from ..bounds import bboxes

    box = bboxes(segments, offsets)
    lo = np.minimum(box[a, :2], box[b, :2])
    hi = np.maximum(box[a, 2:], box[b, 2:])
    own = np.hypot(*(hi - lo).T)
    share = np.minimum(own / extent, 1.0) if extent > 0 else np.ones(len(own))
    out: Array = 2.0 * tolerance * share
    return out


def _closest(
    segments: Array, offsets: Index, ca: Index, cb: Index, gi: Index, gj: Index, x: Array
) -> tuple[Array, Array, Index, Index]:
    """Near ``x``, the nearest points of curves ``ca`` and ``cb`` (about their global segments
    ``gi``, ``gj``): their distance, its middle, and the two segments.

    Each point is projected in turn onto the other curve (:func:`spline.nearest.distances`
    on the segment and its two neighbours, round a closed curve's seam too), then
    Newton's method on the gradient of half the squared distance, ``(A - B) . A' = 0``
    and ``(A - B) . B' = 0``, takes the pair of parameters to the least distance, where
    projecting alone crawls (two curves nearly parallel: a tangency); a step is kept
    only where it brings the points nearer.  Every distance is one between points of
    the two curves, never less than the curves' own."""
    from ...bezier import horner, power, speed
    from ...nearest import distances
    from ...sample import positions

    lo_a, hi_a, lo_b, hi_b = offsets[ca], offsets[ca + 1] - 1, offsets[cb], offsets[cb + 1] - 1
    ring_a = (segments[hi_a, 3] == segments[lo_a, 0]).all(axis=1)
    ring_b = (segments[hi_b, 3] == segments[lo_b, 0]).all(axis=1)

    def project(q: Array, g: Index, lo: Index, hi: Index, ring: Any) -> tuple[Index, Array]:
        best_d, best_g, best_s = np.full(len(q), np.inf), g.copy(), np.zeros(len(q))
        for step in (-1, 0, 1):
            h = g + step
            h = np.where(
                h < lo, np.where(ring, hi, lo), np.where(h > hi, np.where(ring, lo, hi), h)
            )
            d, t = distances(segments[h], q)
            nearer = d < best_d
            best_d[nearer], best_g[nearer], best_s[nearer] = d[nearer], h[nearer], t[nearer]
        return best_g, best_s

    gi, s = project(x, gi, lo_a, hi_a, ring_a)
    gj, u = project(positions(segments, gi, s), gj, lo_b, hi_b, ring_b)
    for _ in range(3):
        gi, s = project(positions(segments, gj, u), gi, lo_a, hi_a, ring_a)
        gj, u = project(positions(segments, gi, s), gj, lo_b, hi_b, ring_b)
    pa, pb = power(segments[gi]), power(segments[gj])

    def bend(c: Array, t: Array) -> Array:  # B'' = 2 a2 + 6 a3 s
        out: Array = 2.0 * c[:, 2] + 6.0 * t[:, None] * c[:, 3]
        return out

    gap = np.hypot(*(horner(pa, s) - horner(pb, u)).T)
    with np.errstate(all="ignore"):
        for _ in range(12):
            da, dda, db, ddb = speed(pa, s), bend(pa, s), speed(pb, u), bend(pb, u)
            r = horner(pa, s) - horner(pb, u)
            fs, fu = (r * da).sum(axis=1), -(r * db).sum(axis=1)
            hss = (da * da).sum(axis=1) + (r * dda).sum(axis=1)
            huu = (db * db).sum(axis=1) - (r * ddb).sum(axis=1)
            hsu = -(da * db).sum(axis=1)
            det = hss * huu - hsu * hsu
            s2 = np.clip(s - (huu * fs - hsu * fu) / det, 0.0, 1.0)
            u2 = np.clip(u - (hss * fu - hsu * fs) / det, 0.0, 1.0)
            new = np.hypot(*(horner(pa, s2) - horner(pb, u2)).T)
            better = new < gap  # NaN (a singular step) is not
            s, u, gap = np.where(better, s2, s), np.where(better, u2, u), np.where(better, new, gap)
    on_a, on_b = positions(segments, gi, s), positions(segments, gj, u)
    gap = np.hypot(*(on_a - on_b).T)
    return gap, (on_a + on_b) / 2.0, gi, gj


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


def lunes_holding(segments: Array, q: Array) -> NDArray[np.bool_]:
    """Per segment ``(k, 4, 2)``, whether the lune between it and its chord (the segment,
    then the chord back) holds the point ``q``: where a closed curve's region reaches
    beyond its control polygon, it does so in such lunes, so a point outside the polygon
    that the curve holds lies in the lune of the segment whose bulge holds it.

    >>> bulge = np.array([[[0, 0], [1, 1], [2, 1], [3, 0]], [[3, 0], [2, 0], [1, 0], [0, 0]]])
    >>> lunes_holding(bulge.astype(float), np.array([1.5, 0.5])).tolist()
    [True, False]
    """
    import shapely

    from ...bezier import bernstein

    outline = np.einsum("sj,kjd->ksd", bernstein(np.linspace(0.0, 1.0, 33)), segments)
    out: NDArray[np.bool_] = np.asarray(
        shapely.contains_xy(shapely.polygons(outline), float(q[0]), float(q[1])), dtype=bool
    )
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


def polygon_problems(
    rings: Sequence[Array], unit: Index, parts: Sequence[int] | Index,
    exterior: Sequence[bool] | NDArray[np.bool_], m: int,
) -> list[str | None]:  # fmt: skip
    """Why each of ``m`` polygons of closed rings (points ``(n, 2)`` each, flattenings) is
    not valid, in shapely's words (``Self-intersection``, ``Hole lies outside shell``,
    ``Nested shells``, ...), or None when it is, all at once: ring ``r`` belongs to polygon
    ``unit[r]`` (each polygon has a ring), as part ``parts[r]`` of it, its outline where
    ``exterior[r]``.

    A polygon of one part is judged as a Polygon, of several as a MultiPolygon of its
    parts in the order of their numbers, each part's holes in the rings' order; a part
    without exactly one outline is ``a polygon without one outline``.  The rings,
    polygons and multipolygons are made and judged by GEOS in one call each.

    >>> square = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
    >>> polygon_problems([square, square + 9, square / 2 + 1, square], np.array([0, 0, 1, 2]),
    ...                  [0, 0, 0, 0], [True, False, True, False], 3)
    ['Hole lies outside shell', None, 'a polygon without one outline']
    """
    import shapely

    unit = np.asarray(unit, dtype=np.intp)
    part = np.asarray(parts, dtype=np.int64)
    outline = np.asarray(exterior, dtype=bool)
    out: list[str | None] = [None] * m
    if not len(rings):
        return out
    # each (polygon, part): its rings with the outline first, the holes in order after
    order = np.lexsort((np.arange(len(rings)), ~outline, part, unit))
    key = np.column_stack([unit[order], part[order]])
    head = np.ones(len(order), dtype=bool)
    head[1:] = (key[1:] != key[:-1]).any(axis=1)
    group = np.cumsum(head) - 1  # the parts, numbered in that order
    shells = np.bincount(group, outline[order].astype(np.intp))
    wrong = np.zeros(m, dtype=bool)
    wrong[unit[order][head][shells != 1]] = True
    for u in np.flatnonzero(wrong).tolist():
        out[u] = "a polygon without one outline"
    keep = ~wrong[unit[order]]
    order, group, head = order[keep], group[keep], head[keep]
    if not len(order):
        return out
    group = np.cumsum(head) - 1
    sizes = np.array([len(rings[r]) for r in order.tolist()], dtype=np.intp)
    points = np.concatenate([rings[r] for r in order.tolist()])
    lines = shapely.linearrings(points, indices=np.repeat(np.arange(len(order)), sizes))
    polygons = shapely.polygons(lines, indices=group)
    owner = unit[order][head]  # each part's polygon
    many = np.bincount(owner, minlength=m) > 1
    shapes = np.empty(m, dtype=object)
    one = ~many[owner]
    shapes[owner[one]] = polygons[one]
    if many.any():
        several = np.flatnonzero(many[owner])
        which, compact = np.unique(owner[several], return_inverse=True)
        shapes[which] = shapely.multipolygons(polygons[several], indices=compact)
    judged = np.flatnonzero(np.bincount(owner, minlength=m) > 0)
    bad = judged[~shapely.is_valid(shapes[judged])]
    for u, why in zip(bad.tolist(), shapely.is_valid_reason(shapes[bad]).tolist(), strict=True):
        out[u] = str(why).split("[")[0].strip()
    return out
