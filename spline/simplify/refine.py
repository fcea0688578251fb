"""Points added back where the curve strays, and each point's deviation from the curve.

Notation as in :mod:`spline.simplify`.  Deviations are measured on the
Bezier segments (:func:`spline.nearest.distances`); a round measures again
only the points whose segment, or one beside it, changed.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..builder.curve import Curve
from ..nearest import distances
from ..points import Array, Index
from .start import separated, spans, splits


def refined(
    keep: NDArray[np.bool_],
    p: Array,
    closed: bool,
    tol: float,
    curve_of: Callable[[Index], tuple[Curve, Any]],
) -> tuple[NDArray[np.bool_], Curve, Any, Array]:
    """Points added back, the middle of every straying span's strays per round, until none strays.

    A round measures again only the points whose segment, or a segment beside
    it, changed (an added point moves its neighbours' tangents, nothing else).
    """
    keep = keep.copy()
    dev = np.full(len(p), np.inf)
    before: tuple[Index, Array] | None = None
    while True:
        idx, span = spans(keep)
        curve, relaxed = curve_of(idx)
        if relaxed is not None and not relaxed.polygon_simple:
            # the kept polygon crosses itself (the input's does not): points back there
            keep = uncrossed(keep, p, closed)
            continue
        seg = curve.segments
        fresh = changed(before, idx, seg, closed)
        k = len(seg)
        stale = fresh[np.minimum(span, k - 1)]
        for step in (-1, 1):
            other = span + step
            other = other % k if closed else np.clip(other, 0, k - 1)
            stale |= fresh[other]
        where = np.flatnonzero(stale)
        dev[where] = deviations(seg, closed, p[where], span[where], tol)
        dev[idx] = 0.0
        add = splits(dev, span, tol)
        if not len(add):
            return keep, curve, relaxed, dev
        before = idx, seg
        keep[add] = True
        keep = separated(keep, p, closed)


def uncrossed(keep: NDArray[np.bool_], p: Array, closed: bool) -> NDArray[np.bool_]:
    """``keep`` with the middle point of every span whose edge of the kept polygon crosses another.

    Spans without a point inside them cannot be split; the others get theirs,
    so that at the latest every point is kept (the input polygon is simple).
    """
    from ..analysis.crossings import crossing_edges

    idx = np.flatnonzero(keep)
    spans = crossing_edges(p[idx], closed)
    ends = np.append(idx[1:], len(p)) if closed else np.append(idx[1:], idx[-1])
    middle = (idx[spans] + ends[spans]) // 2
    inside = middle > idx[spans]
    keep = keep.copy()
    keep[middle[inside] % len(p)] = True
    if not inside.any():  # no span to split: every point of those spans is kept already
        keep[:] = True
    return separated(keep, p, closed)


def changed(
    before: tuple[Index, Array] | None, idx: Index, seg: Array, closed: bool
) -> NDArray[np.bool_]:
    """Per segment: not the same segment, between the same points, as the round before."""
    if before is None:
        return np.ones(len(seg), dtype=bool)
    old_idx, old_seg = before
    ends = np.roll(idx, -1) if closed else idx[1:]
    old_ends = np.roll(old_idx, -1) if closed else old_idx[1:]
    starts = idx[: len(seg)]
    pos = np.minimum(np.searchsorted(old_idx[: len(old_seg)], starts), len(old_seg) - 1)
    same = (old_idx[pos] == starts) & (old_ends[pos] == ends[: len(seg)])
    same &= (old_seg[pos] == seg).all(axis=(1, 2))
    out: NDArray[np.bool_] = ~same
    return out


def deviations(segments: Array, closed: bool, q: Array, span: Index, tol: float = 0.0) -> Array:
    """Each point's distance to the curve: its span's segment, else the nearer of the two beside.

    ``span[i]`` is the segment of point ``q[i]`` (``segments`` ``(k, 4, 2)``).
    The segments beside are measured only for points farther than ``tol``
    from their own (an upper bound within ``tol`` is all that is needed).
    """
    k = len(segments)
    span = np.minimum(span, k - 1)  # an open curve's last point ends the last segment
    best, _ = distances(segments[span], q)
    far = np.flatnonzero(best > tol)
    if not len(far):
        return best
    for step in (-1, 1):
        other = span[far] + step
        other = other % k if closed else np.clip(other, 0, k - 1)
        d, _ = distances(segments[other], q[far])
        best[far] = np.minimum(best[far], d)
    return best
