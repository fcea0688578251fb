"""Candidate crossings of pairs of pieces, by subdivision: starts for Newton's method.

Notation: a pair of pieces ``(i, a0, a1)`` and ``(j, b0, b1)`` with ``i < j``
(:mod:`spline.analysis.crossings.pieces`), ``e`` their error bounds, ``tol`` the flattening
tolerance, ``eps`` the slack of the distance tests (``1e-9 E``): both those of
the pair's curve (:mod:`spline.analysis.crossings.layout`).

Each round every pair is judged:

- apart: its chords are farther apart than ``e_A + e_B + eps`` (the capsules
  do not meet), or the pieces' control polygons lie more than ``eps`` apart on
  the two sides of a line along one of the chords (their hulls, which hold
  them, do not meet): dropped.  The second test parts nearly parallel pieces
  closer than their bounds (the strands of a hairpin, the strokes of a hatch)
  at once, where halving them until their capsules parted made 12 of every 13
  pairs judged on a noisy curve;
- lined: both pieces within ``eps`` of one line, their chords overlapping
  along it by more than ``eps`` (:func:`_lined`): each runs the whole common
  stretch, so the curve traces it twice; one start marked parallel (an
  overlap), and the pair is not halved.  Pieces on a line whose points speed
  up and slow down along it have error bounds far from 0, and were halved to
  the tolerance: a line drawn back and forth with uneven turns took
  thousands of pieces a segment;
- on one monotone arc: pieces of neighbouring segments such that the arc from
  the first one's start through their joint to the second one's end is
  monotone along its chord (every hodograph vector has a positive component
  along it): the arc is simple, so the pieces meet at the joint only, and only
  when they end there: dropped.  Pieces near a joint but not ending at it are
  dropped so at once.  A touch closer than ``eps`` on such an arc (a hairpin
  whose strands come within the slack without meeting) is therefore not a
  start: the arc is simple, and whole-segment pieces were dropped so before;
- transversal: both tangent cones narrower than ``SPREAD`` and apart as lines
  by more than the sum of their half-angles plus ``MARGIN``: they cross at most
  once (a second crossing would put the chord between the two crossings in
  both cones), and Newton starts from the chords' closest points once both
  pieces are within ``STRAIGHT`` of their chords' length (before, such a
  pair is halved on: from coarser pieces, a whole segment turning 50
  degrees, Newton's first step could leave the pair, and a crossing at 85
  degrees was lost);
- fine: both pieces within ``tol`` of their chords (what the flattening
  would see; ``FINE tol`` for pieces of neighbouring segments, whose small
  loops through their joint come in pairs), not adjacent, and not
  transversal: halved on until both are within ``GRAZE`` of that bound,
  then a start where the chords meet (within ``eps``).  Starting at ``tol``
  made the answer depend on where the pieces were cut: two arcs crossing
  at a grazing angle near a piece's end need not have meeting chords, and
  two crossings in a lens shorter than the pieces have chords meeting once
  (a 1-degree lens on a 20-point walk gave 0, 1 or 2 of its crossings as
  ``FLAT`` changed).  Below ``tol`` such pairs part after a halving or two
  unless they cross or touch.  Pieces with parallel meeting chords (an
  overlap) start at ``tol``, as before.  Adjacent fine pieces (of neighbouring
  segments, ending at their joint) not on a monotone arc are halved on to
  ``GRAZE`` too, without a start of their own: a loop through the joint
  smaller than they are is inside them, and only their halves, no longer both
  at the joint, can see it.  Neither is halved on when both pieces lie within
  the slack ``eps`` across (their chords and bounds): whatever they hold is one
  point once merged, and a GPS stop of 60 points within 1e-7 of each other made
  nine starts a pair there, 47,752 in all for 5,484 pairs.  ``tol`` is the
  finer of the two segments' own (:meth:`.layout.Layout.pair_tol`);
- otherwise the piece with the larger bound is halved.

Pairs go through in blocks of ``BLOCK``, so memory stays bounded however many
candidates there are.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ...bezier import horner
from ...gather import rows
from ...points import Array, Index
from .layout import Layout
from .pieces import chord_gap, cone, controls, end, errors, hodograph, hulls_apart

Mask = NDArray[np.bool_]

SPREAD = 1.0
MARGIN = 0.02
FINE = 1.0 / 4.0
GRAZE = 1.0 / 256.0
STRAIGHT = 0.02
BLOCK = 1 << 17
ROUNDS = 64
_TINY = np.finfo(np.float64).tiny


class Starts(NamedTuple):
    """Newton starts ``(i, s)``, ``(j, u)`` and whether the pieces' chords were parallel."""

    i: Index
    s: Array
    j: Index
    u: Array
    parallel: Mask


class _Pairs(NamedTuple):
    """Pairs of pieces ``(i, a0, a1)``, ``(j, b0, b1)`` and their chords' ends ``(q, 4, 2)``:
    ``A(a0), A(a1), B(b0), B(b1)`` (a halved pair's children share three of them)."""

    i: Index
    a0: Array
    a1: Array
    j: Index
    b0: Array
    b1: Array
    ends: Array


def _take(p: _Pairs, at: Index | Mask | slice) -> _Pairs:
    if isinstance(at, slice):
        return _Pairs(p.i[at], p.a0[at], p.a1[at], p.j[at], p.b0[at], p.b1[at], p.ends[at])
    return _Pairs(rows(p.i, at), rows(p.a0, at), rows(p.a1, at), rows(p.j, at), rows(p.b0, at),
                  rows(p.b1, at), rows(p.ends, at))  # fmt: skip


def _joined(parts: list[_Pairs]) -> _Pairs:
    def cat(n: int) -> Array:
        out: Array = np.concatenate([q[n] for q in parts])
        return out

    i, j = cat(0).astype(np.intp), cat(3).astype(np.intp)
    return _Pairs(i, cat(1), cat(2), j, cat(4), cat(5), cat(6).reshape(-1, 4, 2))


def _paired(
    a: Array, seg: Array, pairs: tuple[Index, Array, Array, Index, Array, Array], at: slice
) -> _Pairs:
    """The pairs ``(i, a0, a1, j, b0, b1)`` at ``at`` with their chords' ends."""
    i, a0, a1 = pairs[0][at], pairs[1][at], pairs[2][at]
    j, b0, b1 = pairs[3][at], pairs[4][at], pairs[5][at]
    ai, aj = rows(a, i), rows(a, j)
    ends = np.stack([end(ai, seg, i, a0, 0), end(ai, seg, i, a1, 1),
                     end(aj, seg, j, b0, 0), end(aj, seg, j, b1, 1)], axis=1)  # fmt: skip
    return _Pairs(i, a0, a1, j, b0, b1, ends.reshape(-1, 4, 2))


def joined(parts: list[Starts]) -> Starts:
    """The starts of ``parts`` one after the other."""
    if not parts:
        none = np.zeros(0, dtype=np.intp)
        return Starts(none, np.zeros(0), none, np.zeros(0), np.zeros(0, dtype=bool))
    i = np.concatenate([q.i for q in parts]).astype(np.intp)
    j = np.concatenate([q.j for q in parts]).astype(np.intp)
    s = np.concatenate([q.s for q in parts]).astype(np.float64)
    u = np.concatenate([q.u for q in parts]).astype(np.float64)
    return Starts(i, s, j, u, np.concatenate([q.parallel for q in parts]).astype(bool))


def _monotone(a: Array, p: _Pairs, follows: Mask, around: Mask) -> Mask:
    """Pairs of neighbouring segments (``j`` ``follows`` ``i``, or comes ``around`` a closed
    curve to it) on one arc monotone along its chord: from ``A``'s start through the joint
    to ``B``'s end (or from ``B``'s start round to ``A``'s end), every hodograph vector of
    the arc has a positive component along the chord from its start to its end, so the arc
    is simple and its two pieces meet at most at the joint, when they end there."""
    out: Mask = np.zeros(len(p.i), dtype=bool)
    for route in (0, 1):
        at = np.flatnonzero(around if route else follows)
        if not len(at):
            continue
        e, ones, zeros = rows(p.ends, at), np.ones(len(at)), np.zeros(len(at))
        if route:  # B to the closed curve's end, then A from its start
            va = hodograph(rows(a, p.i[at]), zeros, p.a1[at])
            vb = hodograph(rows(a, p.j[at]), p.b0[at], ones)
            d = e[:, 1] - e[:, 2]
        else:
            va = hodograph(rows(a, p.i[at]), p.a0[at], ones)
            vb = hodograph(rows(a, p.j[at]), zeros, p.b1[at])
            d = e[:, 3] - e[:, 0]
        dots = np.concatenate([np.einsum("qkd,qd->qk", v, d) for v in (va, vb)], axis=1)
        out[at] |= (dots > 0).all(axis=1)
    return out


def curled(x: Array, y: Array, lay: Layout, count: Array, margin: float = 0.0) -> Mask:
    """Per segment of ``lay`` (control points in rows ``x``, ``y`` ``(4, K)``): whether the
    arc through its joint with the next one (the last's with the first, round a closed
    curve), from the first one's last piece to the next one's first, may curl, the pieces
    being ``count`` equal ones of each segment (a flattening's:
    :func:`.outline.piece_counts`).

    A flattening cannot show a loop inside the two edges that meet at a joint (they
    share their vertex).  The arc is simple when it is monotone along some ``u``: every
    tangent on it has a positive component along ``u`` (or zero, at an end).  The
    tangents of a piece lie in the hull of its hodograph's three control points (the
    piece's part of ``3 (P1 - P0), 3 (P2 - P1), 3 (P3 - P2)``), so the test is six dot
    products, with ``u`` the bisector of the two pieces' ways (a corner, a zero tangent
    at the joint, has one); an arc that fails it (a short segment's hook, a cusp turning
    back) is judged by the pairs.  ``margin`` asks more: every tangent at least
    ``margin`` of its length along ``u`` (within ``arccos(margin)`` of it), so that no
    two of them are within ``2 margin`` of opposite (:mod:`.turning`).

    >>> from spline.analysis.crossings.layout import one
    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]], [[3, 0], [4, 0], [4, 1], [3, 1]]],
    ...                dtype=float)  # a straight stroke, then a hook turning back
    >>> x, y, lay = seg[..., 0].T, seg[..., 1].T, one(2, False, 1e-3, 3.0, 1e-9)
    >>> curled(x, y, lay, np.array([1.0, 1.0])).tolist()
    [True, False]
    >>> curled(x, y, lay, np.array([1.0, 8.0])).tolist()
    [False, False]
    """
    k = x.shape[1]
    out: Mask = np.zeros(k, dtype=bool)
    if k < 2:
        return out
    h = 1.0 / np.asarray(count, dtype=np.float64)
    q = [(3.0 * (r[1] - r[0]), 3.0 * (r[2] - r[1]), 3.0 * (r[3] - r[2])) for r in (x, y)]
    last = lay.start + lay.k - 1
    out[:-1] = ~_monotone_at(q, h, slice(0, k - 1), slice(1, k), margin)  # each with the next
    out[last] = False  # a curve's last segment: no next one, but round a closed curve
    wrap = lay.closed & (lay.k >= 2)
    if wrap.any():
        out[last[wrap]] = ~_monotone_at(q, h, last[wrap], lay.start[wrap], margin)
    return out


def _monotone_at(q: list[tuple[Array, Array, Array]], h: Array, a: Index | slice,
                 b: Index | slice, margin: float) -> Mask:  # fmt: skip
    """:func:`curled`'s test for the joints from segments ``a`` to ``b`` (hodograph control
    points ``q``, a coordinate's three each; ``h`` each segment's piece, as a parameter)."""
    ha, hb = h[a], h[b]
    ga, gb = 1.0 - ha, 1.0 - hb
    va, vb = [], []
    for q0, q1, q2 in q:  # the last piece [1 - h, 1] of one, the first [0, h] of the other
        a0, a1, a2, b0, b1, b2 = q0[a], q1[a], q2[a], q0[b], q1[b], q2[b]
        va.append((ha * ha * a0 + 2.0 * ha * ga * a1 + ga * ga * a2, ha * a1 + ga * a2, a2))
        vb.append((b0, gb * b0 + hb * b1, gb * gb * b0 + 2.0 * hb * gb * b1 + hb * hb * b2))
    # u: the bisector of the two pieces' ways (each the sum of its hodograph's points), so
    # that a corner (a zero tangent at the joint, as at tension 0) has one too
    way = [[sum(v[0]), sum(v[1])] for v in (va, vb)]
    u = [np.zeros(len(ha)), np.zeros(len(ha))]
    for wx, wy in way:
        n = np.maximum(np.hypot(wx, wy), _TINY)  # a piece with no way adds none
        u[0] += wx / n
        u[1] += wy / n
    ok: Mask = np.ones(len(ha), dtype=bool)
    if margin > 0.0:  # along u within arccos(margin): u of unit length
        size = np.hypot(u[0], u[1])
        ok &= size > 0.0
        u = [np.divide(c, size, out=np.zeros_like(c), where=size > 0.0) for c in u]
    for vx, vy in zip(va[0] + vb[0], va[1] + vb[1], strict=True):
        # a zero tangent at an end: that end only
        ok &= vx * u[0] + vy * u[1] >= (margin * np.hypot(vx, vy) if margin > 0.0 else 0.0)
    for wx, wy in way:
        ok &= wx * u[0] + wy * u[1] > 0.0  # and each piece moves along u
    return ok


def _lined(ca: Array, cb: Array, eps: Array) -> Mask:
    """Pairs of pieces (control points ``ca``, ``cb`` ``(q, 4, 2)``) that both lie within
    ``eps`` of the line of the longer chord, and whose chords overlap along it by more than
    ``eps``: each piece runs the whole of the common stretch of the chords, so the two trace
    it twice (an overlap).  Halving them instead, as pieces whose points speed up and slow
    down along a line are (their bound ``e`` counts that), took thousands of pieces a
    segment on a line drawn back and forth with uneven turns."""
    pa0, pa1, pb0, pb1 = ca[:, 0], ca[:, 3], cb[:, 0], cb[:, 3]
    da, db = pa1 - pa0, pb1 - pb0
    longer = np.einsum("qd,qd->q", da, da) >= np.einsum("qd,qd->q", db, db)
    o = np.where(longer[:, None], pa0, pb0)
    d = np.where(longer[:, None], da, db)
    n = np.hypot(d[:, 0], d[:, 1])
    rel = np.concatenate([ca, cb], axis=1) - o[:, None, :]  # (q, 8, 2)
    across = rel[:, :, 0] * d[:, None, 1] - rel[:, :, 1] * d[:, None, 0]  # distance times n
    flat = (np.abs(across) <= (eps * n)[:, None]).all(axis=1)
    along = np.einsum("qkd,qd->qk", rel, d)  # position along the line times n
    a_lo, a_hi = np.minimum(along[:, 0], along[:, 3]), np.maximum(along[:, 0], along[:, 3])
    b_lo, b_hi = np.minimum(along[:, 4], along[:, 7]), np.maximum(along[:, 4], along[:, 7])
    common = np.minimum(a_hi, b_hi) - np.maximum(a_lo, b_lo)
    out: Mask = (n > 0) & flat & (common > eps * n)
    return out


def _cones(a: Array, p: _Pairs, need: Mask) -> tuple[tuple[Array, Array], ...]:
    """The tangent cones ``(angle, spread)`` (:func:`.pieces.cone`) of both pieces of the
    pairs ``need``; elsewhere cones wider than a right angle."""
    n, at = len(p.i), np.flatnonzero(need)
    out = []
    for i, s0, s1 in ((p.i, p.a0, p.a1), (p.j, p.b0, p.b1)):
        angle, spread = np.zeros(n), np.full(n, np.pi)
        _, angle[at], spread[at] = cone(a, i[at], s0[at], s1[at])
        out.append((angle, spread))
    return tuple(out)


def _round(a: Array, seg: Array, lay: Layout, p: _Pairs, last: bool) -> tuple[_Pairs, Starts]:
    """One round of judgement (module notes): the pairs to halve again, and the starts."""
    ai, aj = rows(a, p.i), rows(a, p.j)
    ea, eb = errors(ai, p.a0, p.a1), errors(aj, p.b0, p.b1)
    pa0, pa1, pb0, pb1 = p.ends[:, 0], p.ends[:, 1], p.ends[:, 2], p.ends[:, 3]
    eps = lay.eps[lay.curve[p.i]]
    grow = (ea + eb + eps)[:, None]  # boxes first: cheap, and most halves are far apart
    box = np.all((np.minimum(pa0, pa1) <= np.maximum(pb0, pb1) + grow)
                 & (np.minimum(pb0, pb1) <= np.maximum(pa0, pa1) + grow), axis=1)  # fmt: skip
    at = np.flatnonzero(box)
    p, ea, eb, eps, ai, aj = _take(p, at), ea[at], eb[at], eps[at], rows(ai, at), rows(aj, at)
    pa0, pa1, pb0, pb1 = (np.ascontiguousarray(p.ends[:, k]) for k in range(4))
    gap, lam, mu, parallel = chord_gap(pa0, pa1, pb0, pb1)
    at = np.flatnonzero(gap <= ea + eb + eps)
    # then the control polygons, which part nearly parallel pieces long before the capsules
    ca = controls(rows(ai, at), p.a0[at], p.a1[at], rows(pa0, at), rows(pa1, at))
    cb = controls(rows(aj, at), p.b0[at], p.b1[at], rows(pb0, at), rows(pb1, at))
    close = ~hulls_apart(ca, cb, eps[at])
    at, ca, cb = at[close], rows(ca, close), rows(cb, close)
    p, ea, eb = _take(p, at), ea[at], eb[at]
    pa0, pa1, pb0, pb1 = (np.ascontiguousarray(p.ends[:, k]) for k in range(4))
    gap, lam, mu, parallel, eps = gap[at], lam[at], mu[at], parallel[at], eps[at]
    lined = _lined(ca, cb, eps)  # a stretch traced twice on one line: an overlap, at once
    c = lay.curve[p.i]
    closed, k, tol = lay.closed[c], lay.k[c], lay.pair_tol(p.i, p.j)
    follows, around = lay.neighbours(p.i, p.j)
    next_to = follows & (p.a1 == 1.0) & (p.b0 == 0.0)
    wrap = around & (p.a0 == 0.0) & (p.b1 == 1.0)
    la, lb = np.hypot(*(pa1 - pa0).T), np.hypot(*(pb1 - pb0).T)
    straight = (ea <= STRAIGHT * la) & (eb <= STRAIGHT * lb)
    near = ~_monotone(a, p, follows, around)
    # the cones judge straight pieces only (transversal)
    (angle_a, spread_a), (angle_b, spread_b) = _cones(a, p, straight & near)
    turn = np.abs((angle_a - angle_b + 0.5 * np.pi) % np.pi - 0.5 * np.pi)
    narrow = (spread_a < SPREAD) & (spread_b < SPREAD)
    across = near & ~(next_to | wrap) & narrow & (turn > spread_a + spread_b + MARGIN)
    across &= straight
    meet = gap <= eps
    # neighbouring segments go on below the tolerance: two small loops through a joint
    bar = np.where((p.j - p.i == 1) | (closed & (p.j - p.i == k - 1)), FINE * tol, tol)
    fine = near & ~(across & meet) & (((ea <= bar) & (eb <= bar)) | last)
    # fine pieces that do not cross transversally: halved on (each error bound down to
    # GRAZE of the tolerance) before they start, unless their chords are parallel (an
    # overlap): a grazing crossing may sit near a piece's end, where the chords miss,
    # and two may sit in a lens shorter than the pieces, where the chords meet once
    graze = fine & ~(next_to | wrap) & ~(meet & parallel) & (not last)
    graze &= np.maximum(ea, eb) > GRAZE * bar
    # and so are fine pieces that meet at their joint and curl there (not monotone): a
    # loop through the joint smaller than they are is inside them
    graze |= fine & (next_to | wrap) & (not last) & (np.maximum(ea, eb) > GRAZE * bar)
    # but not two pieces both within the slack across: what they hold merges into a point
    graze &= (la + 2.0 * ea > eps) | (lb + 2.0 * eb > eps)
    start = (across & meet) | (fine & ~(next_to | wrap) & meet & ~graze) | lined
    parallel = parallel | lined
    found = Starts(
        p.i[start],
        p.a0[start] + lam[start] * (p.a1[start] - p.a0[start]),
        p.j[start],
        p.b0[start] + mu[start] * (p.b1[start] - p.b0[start]),
        parallel[start] & ~(across & meet)[start],
    )
    more = ((near & ~(across & meet) & ~fine) | graze) & ~lined
    halve_a = ea >= eb
    q = _take(p, more)
    ha = halve_a[more]
    ma, mb = 0.5 * (q.a0 + q.a1), 0.5 * (q.b0 + q.b1)
    # the halved piece's new end: the children's one new chord end
    which, m = np.where(ha, q.i, q.j), np.where(ha, ma, mb)
    aw = rows(a, which)
    inner = np.flatnonzero(ha), np.flatnonzero(~ha)
    left_ends, right_ends = q.ends.copy(), q.ends.copy()
    point = horner(aw, m)
    for side, part in ((0, inner[0]), (2, inner[1])):
        w, at, new = which[part], m[part, None], rows(point, part)
        left_ends[part, side + 1] = np.where(at == 1.0, rows(seg[:, 3], w), new)  # as end()
        right_ends[part, side] = np.where(at == 0.0, rows(seg[:, 0], w), new)
    left = _Pairs(q.i, q.a0, np.where(ha, ma, q.a1), q.j, q.b0, np.where(ha, q.b1, mb),
                  left_ends)  # fmt: skip
    right = _Pairs(q.i, np.where(ha, ma, q.a0), q.a1, q.j, np.where(ha, q.b0, mb), q.b1,
                   right_ends)  # fmt: skip
    return _joined([left, right]), found


def starts(
    a: Array,
    seg: Array,
    lay: Layout,
    pairs: tuple[Index, Array, Array, Index, Array, Array],
    progress: Callable[[float], None] | None = None,
) -> Starts:
    """Newton starts for the piece pairs ``(i, a0, a1, j, b0, b1)``, ``i < j``, each of one
    curve of ``lay`` (module notes).

    ``a`` are the power coefficients ``(k, 4, 2)`` of all ``seg``.

    >>> from spline.bezier import power
    >>> from spline.analysis.crossings.layout import one
    >>> seg = np.array([[[-1, 0], [-1 / 3, 0], [1 / 3, 0], [1, 0]],  # a straight Z
    ...                 [[1, 0], [2 / 3, -1 / 3], [1 / 3, -2 / 3], [0, -1]],
    ...                 [[0, -1], [0, -1 / 3], [0, 1 / 3], [0, 1]]])
    >>> a, whole, zero = power(seg), np.ones(1), np.zeros(1)
    >>> found = starts(a, seg, one(3, False, 1e-6, 1.0, 1e-9),
    ...                (np.array([0]), zero, whole, np.array([2]), zero, whole))
    >>> found.s.tolist(), found.u.tolist(), found.parallel.tolist()
    ([0.5], [0.5], [False])
    """
    total = len(pairs[0])
    out: list[Starts] = []
    for first in range(0, total, BLOCK):
        block = _paired(a, seg, pairs, slice(first, first + BLOCK))
        out.append(_halved(a, seg, lay, block))
        if progress is not None:
            progress(min(first + BLOCK, total) / max(total, 1))
    return joined(out)


def _halved(a: Array, seg: Array, lay: Layout, p: _Pairs) -> Starts:
    """The starts of the pairs ``p``, judged and halved round after round."""
    out: list[Starts] = []
    for rounds in range(ROUNDS):
        while len(p.i) > BLOCK:  # a crowd of pairs: finish a block of it first
            out.append(_halved(a, seg, lay, _take(p, slice(0, BLOCK))))
            p = _take(p, slice(BLOCK, None))
        p, found = _round(a, seg, lay, p, rounds == ROUNDS - 1)
        out.append(found)
        if not len(p.i):
            break
    return joined(out)
