"""Whether a curve's flattening turns back, from the few stretches of it that can.

Notation: ``x``, ``y`` the control points' rows ``(4, K)`` of the segments of
a :class:`~.layout.Layout` ``lay``, ``count`` each segment's pieces in the
flattening within its own tolerance (:func:`.outline.piece_counts`).

Two consecutive edges of a flattening run back over each other
(:func:`.outline.turns_back_each`: opposite within ``1e-12``) only where the
curve is not monotone along any direction: if every tangent of a stretch is
within ``arccos(MARGIN)`` of some ``u`` (or zero, at an end), every edge there
is too (an edge is the integral of the tangents of its piece), and two such
edges are neither of zero length nor within ``2 MARGIN`` of opposite.  So
inside a segment whose hodograph's three control points are so, and at a joint
that :func:`.subdivide.curled` calls monotone with that margin, no edge turns
back.  Without the margin a stroke doubling back on itself within ``1e-13`` of
a straight line (collinear points, rounded) had a joint that was monotone
along the sum of its two nearly opposite directions.  The other segments, and
both segments of a joint that may curl, are flattened with one more segment on
each side (monotone, so every edge pair about them is inside the stretch), and
asked as the whole flattening was: the same vertices, the same pairs, the same
answer.  A closed curve whose stretches reach round its seam is asked whole.

The crossing search asks this of the curves that go on to the pairs, which
need no flattening of their own: for 10,000 random walks of 20 points, the
fine flattening of all of them took 1.2 s of a 6.7 s search, and the
stretches are a tenth of it.  Where the stretches would hold most of the
vertices anyway (a noisy circle, whose curvy segments are the ones that may
turn back), the whole flattening is asked, as before.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ...points import Array, Index
from .layout import Layout
from .outline import outlines, turns_back_each
from .subdivide import curled

Mask = NDArray[np.bool_]

#: Tangents within arccos(MARGIN) of one direction: no two edges of theirs within 2 MARGIN of
#: opposite, far from the 1e-12 of turns_back_each
MARGIN = 1e-9
#: Of the vertices of the curves asked, the most that stretches hold before the whole
#: flattening of those curves is made instead (on a noisy circle the curvy segments that
#: may turn back hold most of the vertices, and stretches cost more than the whole)
_MOST = 0.5


def monotone(x: Array, y: Array) -> Mask:
    """Per segment: whether its hodograph's control points ``3 (P[i+1] - P[i])`` are each
    within ``arccos(MARGIN)`` of one direction (or zero), the first two's, the last two's or
    the outer two's bisector, so that every piece's chord is too (module notes).

    >>> x = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]])
    >>> y = np.array([[0.0, 0.0], [1.0, 1.0], [1.0, 1.0], [0.0, 0.0]])
    >>> monotone(x, y).tolist()  # an arch, and a segment that runs back
    [True, False]
    """
    q = [(r[1] - r[0], r[2] - r[1], r[3] - r[2]) for r in (x, y)]
    length = [np.hypot(q[0][i], q[1][i]) for i in range(3)]
    unit = [
        [np.divide(q[d][i], length[i], out=np.zeros_like(length[i]), where=length[i] > 0)
         for i in range(3)]
        for d in (0, 1)
    ]  # fmt: skip
    out: Mask = np.zeros(x.shape[1], dtype=bool)
    for a, b in ((0, 1), (1, 2), (0, 2)):
        ux, uy = unit[0][a] + unit[0][b], unit[1][a] + unit[1][b]
        size = np.hypot(ux, uy)
        ux, uy = (np.divide(c, size, out=np.zeros_like(c), where=size > 0) for c in (ux, uy))
        ok = size > 0
        for i in range(3):  # each within arccos(MARGIN) of u, or zero
            ok &= (unit[0][i] * ux + unit[1][i] * uy >= MARGIN) | (length[i] == 0.0)
        out |= ok
    return out


def turned(x: Array, y: Array, lay: Layout, count: Array, ask: Mask) -> Mask:
    """Per curve, for the curves ``ask``: whether its flattening within each segment's own
    tolerance (``count`` pieces each) has two consecutive edges that run back over each
    other, as :func:`.outline.turns_back_each` of the whole flattening says (module notes).

    >>> from spline.analysis.crossings.layout import layout
    >>> x = np.array([[0.0, 3.0, 5.0], [1.0, 3.5, 6.0], [2.0, 3.5, 7.0], [3.0, 2.0, 8.0]])
    >>> lay = layout(np.array([0, 2, 3]), np.array([False, False]), np.ones(2), np.ones(2), 1e-9)
    >>> turned(x, np.zeros((4, 3)), lay, np.ones(3), np.array([True, True])).tolist()
    [True, False]
    """
    k = x.shape[1]
    m = len(lay.start)
    out: Mask = np.zeros(m, dtype=bool)
    wanted = ask[lay.curve]
    if not wanted.any():
        return out
    first, last = lay.start, lay.start + lay.k - 1
    index = np.arange(k)
    after, before = index + 1, index - 1
    after[last], before[first] = (
        np.where(lay.closed, first, last),
        np.where(lay.closed, last, first),
    )
    may = ~monotone(x, y)
    joint = curled(x, y, lay, count, MARGIN)  # the joint after each segment (not an end's)
    may[joint] = True
    may[after[joint]] = True
    may &= wanted
    if not may.any():
        return out
    stretch = may.copy()  # and one segment more on each side, round a closed curve
    stretch[before[may]] = True
    stretch[after[may]] = True
    whole = lay.closed & stretch[first] & stretch[last]  # across the seam: the whole curve
    stretch |= whole[lay.curve]
    if count[stretch].sum() > _MOST * count[wanted].sum():  # the whole flattening, at once
        stretch, whole = wanted, lay.closed & ask
    at = np.flatnonzero(stretch)
    c = lay.curve[at]
    cut = np.flatnonzero((np.diff(at) != 1) | (c[1:] != c[:-1])) + 1
    begin = np.concatenate([[0], cut]).astype(np.intp)
    sub: Index = np.concatenate([begin, [len(at)]]).astype(np.intp)
    owner = c[begin]
    line, vertex = outlines(x[:, at], y[:, at], lay.own_tol[at], sub, where=False)
    back = turns_back_each(line.points, vertex, whole[owner])
    out[owner[back]] = True
    return out
