"""Pairs of coarse pieces near enough to cross, from a box tree's candidates.

Notation: pieces ``(i, s0, s1)`` of segments with chord ends ``p0``, ``p1``
and error bounds ``e`` (:mod:`spline.analysis.crossings.pieces`), ``q``, ``r`` piece indices of
a candidate pair, ``reach`` how close their chords must come, ``tol`` the
flattening tolerance, ``eps`` the slack ``1e-9 E`` (both the pair's curve's:
:mod:`spline.analysis.crossings.layout`).  Pieces of two curves are never a pair.

Two pieces can cross only if their capsules meet: chords within
``e_q + e_r + eps``.  Two pieces already as fine as :mod:`spline.analysis.crossings.subdivide`
halves them at most (``e <= GRAZE tol``; ``GRAZE FINE tol`` for neighbouring
segments) start Newton's method only where their chords meet, so for them
``reach`` is ``eps``.  The cheap test goes first: a chord wholly on one side of the other's
line, farther than ``reach``; then the exact distance of the chords.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ...gather import rows
from ...points import Array, Index
from .layout import Layout
from .pieces import bounds, chord_gap, split
from .subdivide import FINE, GRAZE

Mask = NDArray[np.bool_]


class Pieces(NamedTuple):
    """Coarse pieces ``(i, s0, s1)`` with chord ends and error bounds."""

    i: Index
    s0: Array
    s1: Array
    p0: Array
    p1: Array
    e: Array


_BLOCK = 1 << 16  # pieces whose bounds are computed together: bounded temporaries


def pieces_of(segments: Array, a: Array, count: Index, want: Mask) -> Pieces:
    """``count`` equal pieces of each segment in ``want`` (``a`` its power coefficients)."""
    i, s0, s1 = split(np.where(want, count, 0))
    n = len(i)
    p0, p1, e = np.empty((n, 2)), np.empty((n, 2)), np.empty(n)
    for lo in range(0, n, _BLOCK):
        at = slice(lo, lo + _BLOCK)
        p0[at], p1[at], e[at] = bounds(a, i[at], s0[at], s1[at], segments)
    return Pieces(i, s0, s1, p0, p1, e)


def _beside(a0: Array, a1: Array, b0: Array, b1: Array, reach: Array) -> Mask:
    """Chords ``b0 b1`` with both ends farther than ``reach`` on one side of line ``a0 a1``."""
    d = a1 - a0
    with np.errstate(invalid="ignore", divide="ignore"):
        n = np.hypot(d[:, 0], d[:, 1])
        c0 = (d[:, 0] * (b0[:, 1] - a0[:, 1]) - d[:, 1] * (b0[:, 0] - a0[:, 0])) / n
        c1 = (d[:, 0] * (b1[:, 1] - a0[:, 1]) - d[:, 1] * (b1[:, 0] - a0[:, 0])) / n
    out: Mask = ((c0 > reach) & (c1 > reach)) | ((c0 < -reach) & (c1 < -reach))
    return out


def near_pairs(
    h: Pieces, q: Index, g: Pieces, r: Index, skip: Mask, lay: Layout
) -> tuple[Index, Index]:
    """The candidates ``(q, r)`` (pieces of ``h`` and ``g``) that may cross (module notes):
    of different segments of one curve, ``r`` not in ``skip``.

    >>> from spline.analysis.crossings.layout import one
    >>> z = np.zeros(2)
    >>> g = Pieces(np.array([0, 2]), z, z + 1, np.array([[0.0, 0], [1, -1]]),
    ...            np.array([[2.0, 0], [1, 1]]), np.array([0.0, 0.0]))
    >>> near_pairs(g, np.array([0, 0]), g, np.array([1, 0]), np.zeros(2, bool),
    ...            one(3, False, 1e-6, 1.0, 1e-9))
    (array([0]), array([1]))
    """
    hi, gi = h.i[q], g.i[r]
    keep = (hi != gi) & ~skip[r] & (lay.curve[hi] == lay.curve[gi])
    q, r, hi, gi = q[keep], r[keep], hi[keep], gi[keep]
    c = lay.curve[hi]
    ap0, ap1, ae = rows(h.p0, q), rows(h.p1, q), h.e[q]
    bp0, bp1, be = rows(g.p0, r), rows(g.p1, r), g.e[r]
    apart = np.abs(hi - gi)
    wrap = lay.closed[c] & (apart == lay.k[c] - 1)
    bar = np.where((apart == 1) | wrap, FINE, 1.0) * lay.pair_tol(hi, gi)
    finest = np.maximum(ae, be) <= GRAZE * bar  # halved no more: they start only if they meet
    eps = lay.eps[c]
    reach = np.where(finest, eps, ae + be + eps)
    at = np.flatnonzero(~_beside(ap0, ap1, bp0, bp1, reach))  # each test on what is left
    ap0, ap1, bp0, bp1, reach = (rows(x, at) for x in (ap0, ap1, bp0, bp1, reach))
    keep = ~_beside(bp0, bp1, ap0, ap1, reach)
    at = at[keep]
    ap0, ap1, bp0, bp1 = (rows(x, keep) for x in (ap0, ap1, bp0, bp1))
    keep = chord_gap(ap0, ap1, bp0, bp1)[0] <= reach[keep]
    return q[at[keep]], r[at[keep]]


Pairs = tuple[Index, Array, Array, Index, Array, Array]  # (i, a0, a1, j, b0, b1)


def ordered(h: Pieces, q: Index, g: Pieces, r: Index) -> Pairs:
    """Piece pairs ``(i, a0, a1, j, b0, b1)`` with the lower segment first."""
    swap = h.i[q] > g.i[r]
    i, j = np.where(swap, g.i[r], h.i[q]), np.where(swap, h.i[q], g.i[r])
    a0, b0 = np.where(swap, g.s0[r], h.s0[q]), np.where(swap, h.s0[q], g.s0[r])
    a1, b1 = np.where(swap, g.s1[r], h.s1[q]), np.where(swap, h.s1[q], g.s1[r])
    return i, a0, a1, j, b0, b1
