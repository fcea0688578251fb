"""The start of a simplification: Douglas-Peucker on the polyline, and the spans' helpers.

Notation as in :mod:`spline.simplify`.  A span is split at the middle of its
points beyond the limit rather than at the farthest: on noisy data the
farthest point is the worst outlier.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..points import Array, Index


def segment_distances(a: Array, b: Array, q: Array) -> Array:
    """Distance from each ``q`` to the segment from ``a`` to ``b`` (rows ``(m, 2)``)."""
    d = b - a
    w = q - a
    dd = (d * d).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.clip(np.where(dd > 0, (w * d).sum(axis=1) / dd, 0.0), 0.0, 1.0)
    r = w - u[:, None] * d
    out: Array = np.hypot(r[:, 0], r[:, 1])
    return out


def spans(keep: NDArray[np.bool_]) -> tuple[Index, Index]:
    """The kept indices, and the span of every point (the kept point it follows)."""
    idx = np.flatnonzero(keep)
    span = np.cumsum(keep) - 1
    return idx, span


def splits(dev: Array, span: Index, limit: float) -> Index:
    """Per span with points farther than ``limit``, the middle one of those points.

    The middle, not the farthest: on noisy data the farthest point is the
    worst outlier, and a curve through outliers strays again beside them.
    """
    where = np.flatnonzero(dev > limit)
    if not len(where):
        return where
    s = span[where]
    starts = np.flatnonzero(np.concatenate([[True], s[1:] != s[:-1]]))
    ends = np.append(starts[1:], len(s))
    out: Index = where[(starts + ends - 1) // 2]
    return out


def touching(keep: NDArray[np.bool_], p: Array, closed: bool) -> bool:
    """Whether two neighbouring kept points are equal."""
    idx = np.flatnonzero(keep)
    nxt = np.roll(idx, -1) if closed else idx[1:]
    return bool((p[idx[: len(nxt)]] == p[nxt]).all(axis=1).any())


def separated(keep: NDArray[np.bool_], p: Array, closed: bool) -> NDArray[np.bool_]:
    """``keep`` with no two consecutive kept points equal (a path back to where it was).

    The point after the first of two equal kept points differs from it (the
    points are distinct from their neighbours): it is kept too.
    """
    while True:
        idx = np.flatnonzero(keep)
        nxt = np.roll(idx, -1) if closed else idx[1:]
        same = (p[idx[: len(nxt)]] == p[nxt]).all(axis=1)
        if not same.any():
            return keep
        keep[(idx[: len(nxt)][same] + 1) % len(p)] = True


def polyline_start(p: Array, closed: bool, limit: float) -> NDArray[np.bool_]:
    """Douglas-Peucker's split of the polyline within ``limit``, level by level.

    Every span farther than ``limit`` from its chord is split, all spans of a
    level at once, at the middle of its points beyond the limit
    (:func:`splits`) rather than at the farthest.
    """
    n = len(p)
    ext = np.concatenate([p, p[:1]]) if closed else p
    keep = np.zeros(len(ext), dtype=bool)
    keep[0] = keep[-1] = True
    if closed:  # a triangle starts the ring: the first point, the farthest, the farthest off
        far = max(int(np.argmax(np.hypot(*(p - p[0]).T))), 1)
        keep[far] = True
        off = segment_distances(np.broadcast_to(p[0], p.shape), np.broadcast_to(p[far], p.shape), p)
        off[[0, far]] = -1.0
        keep[int(np.argmax(off))] = True
    while True:
        idx, span = spans(keep)
        span = np.minimum(span, len(idx) - 2)
        dev = segment_distances(ext[idx[span]], ext[idx[span + 1]], ext)
        dev[idx] = 0.0
        add = splits(dev, span, limit)
        if not len(add):
            return separated(keep[:n], p, closed)
        keep[add] = True
