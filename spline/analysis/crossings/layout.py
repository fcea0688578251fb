"""Which curve of a set each segment belongs to, and that curve's own constants.

Notation: ``K`` segments of ``m`` curves, curve ``c`` owning the segments
``start[c]:start[c] + count[c]`` (global indices), ``E`` a curve's extent,
``tol`` its flattening tolerance, ``eps = NEAR E``.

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


class Layout(NamedTuple):
    """Per segment ``curve`` ``(K,)``; per curve ``start``, segment count ``k``, ``closed``,
    ``tol``, ``extent`` and ``eps`` ``(m,)``."""

    curve: Index
    start: Index
    k: Index
    closed: Mask
    tol: Array
    extent: Array
    eps: Array

    def local(self, i: Index) -> Index:
        """Segment ``i``'s index within its own curve."""
        out: Index = i - self.start[self.curve[i]]
        return out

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
    return Layout(curve, start, count, np.asarray(closed, dtype=bool),
                  np.asarray(tol, dtype=np.float64), extent, near * extent)  # fmt: skip


def one(k: int, closed: bool, tol: float, extent: float, near: float) -> Layout:
    """The :class:`Layout` of a single curve of ``k`` segments."""
    return layout(np.array([0, k]), np.array([closed]), np.array([tol]), np.array([extent]), near)
