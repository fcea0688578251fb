"""Which curve of a set each segment belongs to, and that curve's own constants.

Notation: ``K`` segments of ``m`` curves, curve ``c`` owning the segments
``start[c]:start[c] + count[c]`` (global indices), ``E`` a curve's extent,
``tol`` its flattening tolerance, ``eps = NEAR E``, ``own_tol`` each segment's
own tolerance (:func:`localised`).

The crossing search runs over every segment of a set at once; everything it
judges about a pair (neighbours, the wrap of a closed curve, the tolerance,
the slack) is the pair's curve's, looked up here by segment.  A pair whose
segments belong to two curves is never a self-intersection.  With one curve
the arithmetic is that of scalars: the same bits.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ...points import Array, Index

Mask = NDArray[np.bool_]


SHORT = 1.0 / 8.0  # a segment's tolerance is at most this fraction of a neighbour's chord
FLOOR = 1.0 / 1024.0  # and at least this fraction of its curve's
ALLOW = float(1 << 16)  # flattening vertices a curve may gain so, or as many as it has
MOST = 1e7  # and no more than this in all (the flattening's limit is twice that)


class Layout(NamedTuple):
    """Per segment ``curve`` and ``own_tol`` ``(K,)``; per curve ``start``, segment count
    ``k``, ``closed``, ``tol``, ``extent`` and ``eps`` ``(m,)``."""

    curve: Index
    start: Index
    k: Index
    closed: Mask
    tol: Array
    extent: Array
    eps: Array
    own_tol: Array

    def pair_tol(self, i: Index, j: Index) -> Array:
        """The tolerance of pairs of segments ``i``, ``j``: the finer of their own."""
        out: Array = np.minimum(self.own_tol[i], self.own_tol[j])
        return out

    def local(self, i: Index) -> Index:
        """Segment ``i``'s index within its own curve."""
        out: Index = i - self.start[self.curve[i]]
        return out

    def curves(self, lo: int, hi: int) -> Layout:
        """The layout of curves ``lo:hi`` alone, their segments numbered from 0.

        >>> lay = layout(np.array([0, 2, 5]), np.array([False, True]), np.ones(2), np.ones(2), 1.0)
        >>> sub = lay.curves(1, 2)
        >>> sub.curve.tolist(), sub.start.tolist(), sub.k.tolist(), sub.closed.tolist()
        ([0, 0, 0], [0], [3], [True])
        """
        a = int(self.start[lo]) if lo < len(self.start) else len(self.curve)
        b = int(self.start[hi]) if hi < len(self.start) else len(self.curve)
        return Layout(self.curve[a:b] - lo, self.start[lo:hi] - a, self.k[lo:hi],
                      self.closed[lo:hi], self.tol[lo:hi], self.extent[lo:hi],
                      self.eps[lo:hi], self.own_tol[a:b])  # fmt: skip

    def neighbours(self, i: Index, j: Index) -> tuple[Mask, Mask]:
        """``(next_to, wrap)`` for pairs of one curve with ``i < j``: ``j`` follows ``i``, or
        ``i`` is a closed curve's first segment and ``j`` its last."""
        c = self.curve[i]
        first, k = self.start[c], self.k[c]
        wrap = self.closed[c] & (i == first) & (j == first + k - 1)
        return j == i + 1, wrap


def layout(offsets: Index, closed: Mask, tol: Array, extent: Array, near: float) -> Layout:
    """The :class:`Layout` of ragged ``offsets`` ``(m + 1,)`` (``near``: the slack's factor).

    >>> lay = layout(np.array([0, 2, 5]), np.array([False, True]), np.ones(2), np.ones(2), 1e-9)
    >>> lay.curve.tolist(), lay.local(np.array([1, 4])).tolist()
    ([0, 0, 1, 1, 1], [1, 2])
    """
    start = np.asarray(offsets[:-1], dtype=np.intp)
    count = np.diff(offsets).astype(np.intp)
    curve = np.repeat(np.arange(len(count), dtype=np.intp), count)
    extent = np.asarray(extent, dtype=np.float64)
    tol = np.asarray(tol, dtype=np.float64)
    return Layout(curve, start, count, np.asarray(closed, dtype=bool), tol, extent,
                  near * extent, tol[curve])  # fmt: skip


def localised(lay: Layout, segments: Array) -> Layout:
    """``lay`` with each segment's own tolerance: its curve's, finer beside a short segment.

    A point repeated within less than the tolerance (a GPS receiver standing
    still) makes a segment shorter than it, and the segments about that one
    can loop through it at its own size: a flattening within the curve's
    tolerance, and pieces halved to it, are too coarse to see that loop.  So a
    segment's tolerance is at most ``SHORT`` of the shortest chord of itself
    and its neighbours on its curve (round a closed one), and at least
    ``FLOOR`` of its curve's: a pair of segments is judged at the finer of
    theirs (:meth:`Layout.pair_tol`).  Away from short segments it is the
    curve's, bit for bit, and so it is all along a curve whose flattening the
    finer tolerances would give more than ``ALLOW`` vertices and more than it
    has, or more than ``MOST`` in all (:func:`spline.report.crossing_tolerance`
    keeps the flattening within a budget: a million-point scribble with 5% of
    its points repeated went from 7.8 to 24 million vertices, past the
    flattening's limit).  A random walk of 12 steps with one point repeated
    gains up to 23,000.

    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]], [[3, 0], [3, 0], [3, 0], [3, 1e-3]],
    ...                 [[3, 1e-3], [4, 0], [5, 0], [6, 0]], [[6, 0], [7, 0], [8, 0], [9, 0]]],
    ...                dtype=float)
    >>> localised(one(4, False, 1e-3, 9.0, 1e-9), seg).own_tol.tolist()
    [0.000125, 0.000125, 0.000125, 0.001]
    """
    chord = np.hypot(*(segments[:, 3] - segments[:, 0]).T)
    before, after = chord.copy(), chord.copy()  # the neighbours' chords (its own at an end)
    before[1:], after[:-1] = chord[:-1], chord[1:]
    first, last = lay.start, lay.start + lay.k - 1
    before[first] = np.where(lay.closed, chord[last], chord[first])
    after[last] = np.where(lay.closed, chord[first], chord[last])
    shortest = np.minimum(np.minimum(before, after), chord)
    tol = lay.tol[lay.curve]
    own = np.minimum(tol, np.maximum(SHORT * shortest, FLOOR * tol))
    finer = np.flatnonzero(own < tol)
    if len(finer):  # within the flattening's budget (ALLOW, MOST), or the curve's tol
        from .outline import piece_counts

        base = piece_counts(segments[:, :, 0].T, segments[:, :, 1].T, tol)
        fine = piece_counts(segments[finer, :, 0].T, segments[finer, :, 1].T, own[finer])
        more = np.bincount(lay.curve[finer], fine - base[finer], minlength=len(lay.start))
        total = np.add.reduceat(base, lay.start) + 1.0
        over = (more > np.maximum(total, ALLOW)) | (total + more > MOST)
        own = np.where(over[lay.curve], tol, own)
    return lay._replace(own_tol=own)


def one(k: int, closed: bool, tol: float, extent: float, near: float) -> Layout:
    """The :class:`Layout` of a single curve of ``k`` segments."""
    return layout(np.array([0, k]), np.array([closed]), np.array([tol]), np.array([extent]), near)
