"""Pieces of Bezier segments with a bound on their distance from their chord.

Notation: ``a`` power coefficients ``(k, 4, 2)`` of ``B(s) = sum_j a_j s^j``,
a piece ``(i, s0, s1)`` the part of segment ``i`` for ``s`` in ``[s0, s1]``,
``h = s1 - s0``, ``e`` its error bound, ``V0, V1, V2`` its hodograph (the
control points of ``B'`` on the piece), ``tol`` the flattening tolerance.

``B'' = 2 a2 + 6 a3 s`` is linear, so its largest length on a piece is at an
end, and linear interpolation between the ends is off by at most
``e = h^2 / 8 max(|B''(s0)|, |B''(s1)|)``: the piece lies in the capsule of
radius ``e`` about its chord.  Its tangents lie in the cone of ``V0 = B'(s0)``,
``V1 = B'(s0) + h/2 B''(s0)``, ``V2 = B'(s1)``, of half-angle ``spread``
about ``angle`` (``pi`` when the cone is wider than a right angle).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ...bezier import horner
from ...gather import rows
from ...points import Array, Index

FLAT = 0.01  # coarse pieces are never cut finer than within this fraction of their arc
COARSE = 0.3  # nor coarser than this (the flattening's pieces are the finest, though)
SPACE = 0.1  # and within this fraction of the spacing of the curve about them, FLAT allowing


def bounds(a: Array, i: Index, s0: Array, s1: Array, segments: Array) -> tuple[Array, Array, Array]:
    """Ends ``p0``, ``p1`` ``(q, 2)`` and error bound ``e`` of the pieces ``(i, s0, s1)``.

    >>> a = np.array([[[0.0, 0.0], [3.0, 0.0], [0.0, 3.0], [0.0, 0.0]]])  # (3s, 3s^2)
    >>> seg = np.array([[[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [3.0, 3.0]]])
    >>> p0, p1, e = bounds(a, np.array([0]), np.array([0.0]), np.array([1.0]), seg)
    >>> p1.tolist(), e.tolist()
    ([[3.0, 3.0]], [0.75])
    """
    ai = rows(a, i)
    return end(ai, segments, i, s0, 0), end(ai, segments, i, s1, 1), errors(ai, s0, s1)


def end(ai: Array, segments: Array, i: Index, s: Array, side: int) -> Array:
    """The point at ``s`` of segments ``i`` (``ai`` their power coefficients) as a piece's
    first (``side`` 0) or last (1) end: a segment's own end is its control point there, as
    in the flattening."""
    own = rows(segments, i)[:, 3 * side]
    out: Array = np.where((s == float(side))[:, None], own, horner(ai, s))
    return out


def errors(ai: Array, s0: Array, s1: Array) -> Array:
    """The error bounds ``e`` of pieces ``[s0, s1]`` of segments with power coefficients
    ``ai`` ``(q, 4, 2)``."""
    h = s1 - s0
    d0 = 2.0 * ai[:, 2] + 6.0 * s0[:, None] * ai[:, 3]
    d1 = d0 + 6.0 * h[:, None] * ai[:, 3]
    top = np.sqrt(np.maximum(np.einsum("qd,qd->q", d0, d0), np.einsum("qd,qd->q", d1, d1)))
    out: Array = h * h / 8.0 * top
    return out


def hodograph(ai: Array, s0: Array, s1: Array) -> Array:
    """The control points ``V0, V1, V2`` ``(q, 3, 2)`` of ``B'`` on the pieces ``[s0, s1]`` of
    segments with power coefficients ``ai`` ``(q, 4, 2)``: ``B'`` on the piece lies in
    their hull.

    >>> a = np.array([[[0.0, 0.0], [3.0, 0.0], [0.0, 3.0], [0.0, 0.0]]])  # (3s, 3s^2)
    >>> hodograph(a, np.array([0.5]), np.array([1.0]))[0].tolist()
    [[3.0, 3.0], [3.0, 4.5], [3.0, 6.0]]
    """
    h = s1 - s0
    d0 = 2.0 * ai[:, 2] + 6.0 * s0[:, None] * ai[:, 3]
    s0c, s1c = s0[:, None], s1[:, None]
    v0 = ai[:, 1] + s0c * (2.0 * ai[:, 2] + 3.0 * s0c * ai[:, 3])
    v2 = ai[:, 1] + s1c * (2.0 * ai[:, 2] + 3.0 * s1c * ai[:, 3])
    out: Array = np.stack([v0, v0 + 0.5 * h[:, None] * d0, v2], axis=1)
    return out


def controls(ai: Array, s0: Array, s1: Array, p0: Array, p1: Array) -> Array:
    """The Bezier control points ``(q, 4, 2)`` of the pieces ``[s0, s1]`` with ends ``p0``,
    ``p1`` (as :func:`end` gives them) of segments with power coefficients ``ai``: the piece
    lies in their hull.

    >>> a = np.array([[[0.0, 0.0], [3.0, 0.0], [0.0, 3.0], [0.0, 0.0]]])  # (3s, 3s^2)
    >>> s0, s1 = np.array([0.0]), np.array([1.0])
    >>> controls(a, s0, s1, np.array([[0.0, 0]]), np.array([[3.0, 3]]))[0].tolist()
    [[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [3.0, 3.0]]
    """
    out: Array = np.empty((len(s0), 4, 2))
    third = (s1 - s0) / 3.0
    for d in (0, 1):  # B'(s) = a1 + s (2 a2 + 3 s a3), a coordinate at a time
        a1, a2, a3 = ai[:, 1, d], 2.0 * ai[:, 2, d], 3.0 * ai[:, 3, d]
        out[:, 0, d], out[:, 3, d] = p0[:, d], p1[:, d]
        out[:, 1, d] = p0[:, d] + third * (a1 + s0 * (a2 + s0 * a3))
        out[:, 2, d] = p1[:, d] - third * (a1 + s1 * (a2 + s1 * a3))
    return out


def hulls_apart(ca: Array, cb: Array, eps: Array) -> NDArray[np.bool_]:
    """Pairs of pieces with control points ``ca``, ``cb`` ``(q, 4, 2)`` (:func:`controls`)
    whose hulls lie on the two sides of a line along one of the chords, more than ``eps``
    apart: the pieces do not meet.

    Two nearly parallel pieces closer than their error bounds (the two strands of a
    hairpin, neighbours in a hatch) are told apart so long before their capsules part.
    The distances from the line are cross products with the chord, not divided by its
    length: ``eps`` is multiplied by it instead.

    >>> arc = np.array([[[0.0, 0], [1, 1], [2, 1], [3, 0]]])
    >>> hulls_apart(arc, arc + [0.0, 0.9], np.array([1e-9])).tolist()
    [False]
    >>> hulls_apart(arc, arc[:, ::-1] + [0.0, 1.1], np.array([1e-9])).tolist()
    [True]
    """
    # coordinate rows (4, q): the passes below read them contiguously
    (ax, ay), (bx, by) = (np.ascontiguousarray(c.transpose(2, 1, 0)) for c in (ca, cb))
    out: NDArray[np.bool_] = np.zeros(len(ca), dtype=bool)
    for (x, y), (ox, oy) in (((ax, ay), (bx, by)), ((bx, by), (ax, ay))):
        dx, dy = x[3] - x[0], y[3] - y[0]
        k = dx * y[0] - dy * x[0]
        # the line's own piece: its ends are on the line (0), its inner points
        c1, c2 = dx * y[1] - dy * x[1] - k, dx * y[2] - dy * x[2] - k
        own_lo, own_hi = np.minimum(np.minimum(c1, c2), 0.0), np.maximum(np.maximum(c1, c2), 0.0)
        c = [dx * oy[j] - dy * ox[j] - k for j in range(4)]
        lo = np.minimum(np.minimum(c[0], c[1]), np.minimum(c[2], c[3]))
        hi = np.maximum(np.maximum(c[0], c[1]), np.maximum(c[2], c[3]))
        reach = eps * np.hypot(dx, dy)
        out |= (own_hi + reach < lo) | (hi + reach < own_lo)
    return out


def cone(a: Array, i: Index, s0: Array, s1: Array) -> tuple[Array, Array, Array]:
    """Hodograph ``v`` ``(q, 3, 2)`` and tangent cone ``angle`` +- ``spread`` of the pieces.

    >>> a = np.array([[[0.0, 0.0], [3.0, 0.0], [0.0, 3.0], [0.0, 0.0]]])  # (3s, 3s^2)
    >>> v, angle, spread = cone(a, np.array([0]), np.array([0.0]), np.array([1.0]))
    >>> v[0].tolist(), spread.round(6).tolist()  # V0 at atan2(1.6, 2.15) from the mean
    ([[3.0, 0.0], [3.0, 3.0], [3.0, 6.0]], [0.639267])
    """
    v = hodograph(rows(a, i), s0, s1)
    norm = np.hypot(v[..., 0], v[..., 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = v / norm[..., None]
    np.copyto(unit, 0.0, where=np.isnan(unit))  # a zero vector (|v| bounds each part: no inf)
    mean = unit[:, 0] + unit[:, 1] + unit[:, 2]
    angle = np.arctan2(mean[:, 1], mean[:, 0])
    off = np.arctan2(unit[..., 1], unit[..., 0]) - angle[:, None]
    off = np.abs((off + np.pi) % (2.0 * np.pi) - np.pi)
    off = np.where(norm > 0, off, 0.0)
    spread = np.maximum(np.maximum(off[:, 0], off[:, 1]), off[:, 2])
    some = (norm[:, 0] > 0) | (norm[:, 1] > 0) | (norm[:, 2] > 0)
    spread = np.where((spread < 0.5 * np.pi) & some, spread, np.pi)
    return v, angle, spread


def coarse_counts(
    segments: Array, a: Array, tol: float | Array, curve: Index | None = None
) -> Index:
    """Pieces per segment: as straight as the segment's surroundings are crowded.

    Each segment is cut into ``m`` equal pieces, ``M = max|B''|`` on it, ``L``
    the mean of its chord and control polygon's length:

    - at most ``ceil(M / (8 FLAT L))``, pieces within ``FLAT`` of their arc,
      and the ``ceil(sqrt(M / (8 tol)))`` pieces of the flattening;
    - at least ``ceil(M / (8 COARSE L))``, and ``ceil(sqrt(M / (8 SPACE d)))``,
      pieces within ``SPACE d`` of their chords, where ``d`` is the spacing of
      the curve about the segment: a grid of square cells of about twice its
      curve's mean ``L`` (the nearest power of two), ``d`` the cell's area over
      the length ``L`` of the curve's segments whose control points' centre
      lies in it.

    Fine pieces keep the pairs few where many strokes run side by side
    (a scribble: a box tree pairs boxes, and a coarse piece's box meets many
    strokes it does not come near); coarse ones keep the pieces few where the
    curve has room about it (10,000 random walks of 20 points: 6.5 million
    pieces at ``FLAT`` everywhere, 0.48 million so).  The answer does not
    depend on the cut (:mod:`spline.analysis.crossings.subdivide` halves on
    to the same rules); ``curve`` ``(k,)`` names each segment's curve (one
    curve without it), whose segments alone set its spacing.

    >>> seg = np.array([[[0, 0], [1, 1], [2, 1], [3, 0]]], dtype=float)
    >>> a = np.array([[[0, 0], [3, 3], [0, -3], [0, 0]]], dtype=float)
    >>> L = (3 + 2 * np.sqrt(2) + 1) / 2  # alone in a cell of side 8 (2 L is 6.8)
    >>> m = max(np.ceil(6 / (8 * COARSE * L)), np.ceil(np.sqrt(6 / (8 * SPACE * 64 / L))))
    >>> coarse_counts(seg, a, 1e-6).tolist() == [m], int(m)
    (True, 1)
    >>> crowd = seg + np.arange(30)[:, None, None] * [0.0, 0.01]  # 30 side by side
    >>> m = np.ceil(np.sqrt(6 / (8 * SPACE * 64 / (30 * L))))
    >>> coarse_counts(crowd, np.repeat(a, 30, axis=0), 1e-6)[:3].tolist(), int(m)
    ([4, 4, 4], 4)
    """
    top = np.maximum(np.hypot(*(2.0 * a[:, 2]).T), np.hypot(*(2.0 * a[:, 2] + 6.0 * a[:, 3]).T))
    legs = np.hypot(*np.diff(segments, axis=1).transpose(2, 0, 1)).sum(axis=1)
    arc = 0.5 * (legs + np.hypot(*(segments[:, 3] - segments[:, 0]).T))
    spacing = _spacing(segments, arc, np.zeros(len(arc), dtype=np.intp) if curve is None else curve)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        finest = np.minimum(_whole(np.ceil(top / (8.0 * FLAT * arc))),
                            _whole(np.ceil(np.sqrt(top / (8.0 * tol)))))  # fmt: skip
        coarsest = np.maximum(_whole(np.ceil(top / (8.0 * COARSE * arc))),
                              _whole(np.ceil(np.sqrt(top / (8.0 * SPACE * spacing)))))  # fmt: skip
    out: Index = np.maximum(np.minimum(finest, coarsest), 1.0).astype(np.intp)
    return out


def _whole(m: Array) -> Array:
    """Counts of pieces, a degenerate segment's (0/0, x/0) one."""
    return np.nan_to_num(m, nan=1.0, posinf=1.0)


def _spacing(segments: Array, arc: Array, curve: Index) -> Array:
    """Each segment's spacing ``d`` (:func:`coarse_counts`): the area of its grid cell over
    the length of its curve's segments there."""
    if not len(curve):
        return np.zeros(0)
    m = int(curve.max()) + 1
    n = np.bincount(curve, minlength=m)
    mean = np.bincount(curve, arc, minlength=m) / np.maximum(n, 1)
    # a power of two: an edit that moves the mean a little leaves the grid where it was
    with np.errstate(divide="ignore", invalid="ignore"):
        side = np.exp2(np.round(np.log2(2.0 * mean)))
    side = np.where((side > 0) & np.isfinite(side), side, 1.0)[curve]
    cell = np.floor(segments.mean(axis=1) / side[:, None])
    order = np.lexsort((cell[:, 1], cell[:, 0], curve))
    key = np.column_stack([curve, cell])[order]
    first = np.concatenate([[True], np.any(key[1:] != key[:-1], axis=1)])
    group = np.cumsum(first) - 1
    length = np.empty(len(arc))
    length[order] = np.bincount(group, arc[order])[group]
    with np.errstate(invalid="ignore", divide="ignore"):
        out: Array = side * side / length
    return out


def split(count: Index) -> tuple[Index, Array, Array]:
    """``(segment, s0, s1)`` of ``count[i]`` equal pieces of each segment ``i``."""
    i = np.repeat(np.arange(len(count)), count)
    rank = np.arange(len(i)) - np.repeat(np.cumsum(count) - count, count)
    m = count[i].astype(float)
    s1 = np.where(rank + 1 == count[i], 1.0, (rank + 1) / m)
    return i, rank / m, s1


def chord_gap(
    p0: Array, p1: Array, q0: Array, q1: Array
) -> tuple[Array, Array, Array, NDArray[np.bool_]]:
    """Distance of the chords ``p0 p1`` and ``q0 q1``, parameters of closest points, parallel.

    >>> z = np.zeros((1, 2))
    >>> d, lam, mu, par = chord_gap(z, z + [2, 0], z + [1, 1], z + [1, -1])
    >>> d.tolist(), lam.tolist(), mu.tolist(), par.tolist()
    ([0.0], [0.5], [0.5], [False])
    """
    dp, dq, w = p1 - p0, q1 - q0, q0 - p0
    den = dp[:, 0] * dq[:, 1] - dp[:, 1] * dq[:, 0]
    np_, nq = np.einsum("qd,qd->q", dp, dp), np.einsum("qd,qd->q", dq, dq)
    parallel = np.abs(den) <= 1e-9 * np.sqrt(np_ * nq)
    with np.errstate(invalid="ignore", divide="ignore"):
        lam = (w[:, 0] * dq[:, 1] - w[:, 1] * dq[:, 0]) / den
        mu = (w[:, 0] * dp[:, 1] - w[:, 1] * dp[:, 0]) / den
    meet = ~parallel & (lam >= 0) & (lam <= 1) & (mu >= 0) & (mu <= 1)
    cross_lam, cross_mu = lam, mu
    best = np.full(len(dp), np.inf)
    lam, mu = np.zeros(len(dp)), np.zeros(len(dp))
    # the closest pair has an end point, or the chords cross: end points first, so that
    # chords meeting at a shared end point name it exactly
    for ends, base, d, nd, flip in ((p0, q0, dq, nq, 0), (p1, q0, dq, nq, 1),
                                    (q0, p0, dp, np_, 2), (q1, p0, dp, np_, 3)):  # fmt: skip
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.einsum("qd,qd->q", ends - base, d) / nd
        t = np.fmin(np.fmax(t, 0.0), 1.0)  # a point chord's 0/0: 0
        gap = ends - base - t[:, None] * d
        dist = np.hypot(gap[:, 0], gap[:, 1])
        better = dist < best
        best = np.where(better, dist, best)
        own = float(flip in (1, 3))
        lam = np.where(better, t if flip >= 2 else own, lam)
        mu = np.where(better, own if flip >= 2 else t, mu)
    inside = meet & (best > 0)
    lam, mu = np.where(inside, cross_lam, lam), np.where(inside, cross_mu, mu)
    return np.where(meet, 0.0, best), lam, mu, parallel
