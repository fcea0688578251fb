"""Inflections and cusps of Bezier segments, exactly, from the power basis.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` the segment
parameter, ``a1, a2, a3`` the power-basis coefficients of ``B(s)``
(:func:`spline.bezier.power`), ``c_ij = cross(a_i, a_j)``.

The curvature's numerator is a quadratic in ``s``:
``cross(B', B'') = 2 c12 + 6 c13 s + 6 c23 s^2``.  An inflection is a simple
root in (0, 1) (the sign changes); a cusp is a zero of ``B'``, where that
quadratic has a double root at ``s = -c13 / (2 c23)``.

Decisions about near-zero coefficients:

* a segment is *straight* when every coefficient of the quadratic is below
  ``STRAIGHT * (|a1| + |a2| + |a3|)^2``: its control points are collinear to
  rounding.  It has no inflection; its cusps are the zeros of the speed
  along its line (the curve stops, and turns back unless the zero is double);
* a parabola (``a3 = 0``, so ``c13 = c23 = 0``) keeps the sign of ``c12``:
  rounding leaves ``c13, c23`` tiny, which sends both roots far outside
  [0, 1], so no inflection is reported;
* roots within ``S_EPS`` of 0 or 1 belong to the joints, not to the segment;
* a cusp is a zero of the speed within ``CUSP`` of ``|a1| + 2|a2| + 3|a3|``
  (the speed's scale).  A cubic with a cusp has no inflection (the double
  root uses up the quadratic), so a cusp's segment reports none.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .points import Array
from .sample import positions

STRAIGHT = 1e-12
S_EPS = 1e-9
CUSP = 1e-9

Index = NDArray[np.intp]


class Located(NamedTuple):
    """Points on the curve: ``segment`` ``(m,)``, ``s`` ``(m,)`` and ``point`` ``(m, 2)``."""

    segment: Index
    s: Array
    point: Array


def _cross(a: Array, b: Array) -> Array:
    out: Array = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def power_basis(segments: Array) -> Array:
    """Power-basis coefficients ``(k, 4, 2)`` ``a0..a3`` of ``B(s) = sum_j a_j s^j``.

    ``a1 = 3 (c1 - p0)``, ``a2 = 3 (p0 - 2 c1 + c2)``, ``a3 = p1 - p0 + 3 (c1 - c2)``.

    >>> power_basis(np.array([[[0, 0], [1, 0], [2, 0], [3, 3]]], dtype=float))[0].tolist()
    [[0.0, 0.0], [3.0, 0.0], [0.0, 0.0], [0.0, 3.0]]
    """
    p0, c1, c2, p1 = segments[:, 0], segments[:, 1], segments[:, 2], segments[:, 3]
    a = np.empty_like(segments)
    a[:, 0] = p0
    a[:, 1] = 3.0 * (c1 - p0)
    a[:, 2] = 3.0 * (p0 - 2.0 * c1 + c2)
    a[:, 3] = (p1 - p0) + 3.0 * (c1 - c2)
    return a


def speed_vectors(a: Array, s: Array) -> Array:
    """``B'(s) = a1 + 2 a2 s + 3 a3 s^2`` ``(q, 2)`` from power coefficients ``a`` ``(q, 4, 2)``.

    >>> a = power_basis(np.array([[[0, 0], [1, 0], [2, 0], [3, 3]]], dtype=float))
    >>> speed_vectors(a, np.array([1.0])).tolist()
    [[3.0, 9.0]]
    """
    s2 = s[:, None]
    out: Array = a[:, 1] + s2 * (2.0 * a[:, 2] + 3.0 * s2 * a[:, 3])
    return out


def numerator_of(a: Array) -> Array:
    """:func:`numerator` from the power coefficients ``a`` ``(k, 4, 2)``."""
    c12, c13, c23 = _cross(a[:, 1], a[:, 2]), _cross(a[:, 1], a[:, 3]), _cross(a[:, 2], a[:, 3])
    return np.stack([2.0 * c12, 6.0 * c13, 6.0 * c23], axis=1)


def straight_of(a: Array, coef: Array) -> NDArray[np.bool_]:
    """:func:`straight` from the power coefficients and :func:`numerator_of`."""
    scale = np.hypot(a[:, 1:, 0], a[:, 1:, 1]).sum(axis=1)
    flat: NDArray[np.bool_] = np.abs(coef).max(axis=1) <= STRAIGHT * scale**2
    return flat


def numerator(segments: Array) -> Array:
    """Coefficients ``(k, 3)`` ``[C, B, A]`` of ``cross(B', B'') = C + B s + A s^2``.

    ``C = 2 c12``, ``B = 6 c13``, ``A = 6 c23`` with ``c_ij = cross(a_i, a_j)``.

    >>> seg = np.array([[[0, 0], [1, 1], [2, -1], [3, 0]]], dtype=float)
    >>> numerator(seg).tolist()
    [[-54.0, 108.0, 0.0]]
    """
    return numerator_of(power_basis(segments))


def straight(segments: Array) -> NDArray[np.bool_]:
    """Segments ``(k,)`` whose control points are collinear (to ``STRAIGHT``, relative).

    >>> seg = np.array([[[0, 0], [1, 1], [2, 2], [3, 3]], [[0, 0], [1, 1], [2, 0], [3, 3]]], float)
    >>> straight(seg).tolist()
    [True, False]
    """
    a = power_basis(segments)
    return straight_of(a, numerator_of(a))


def quadratic_roots(c: Array, b: Array, a: Array) -> Array:
    """Real roots ``(k, 2)`` of ``c + b s + a s^2`` without cancellation; NaN if none.

    ``q = -(b + sign(b) sqrt(b^2 - 4ac)) / 2``, roots ``q / a`` and ``c / q``; a
    vanishing ``a`` leaves the linear root ``-c / b`` and an infinite one.

    >>> quadratic_roots(np.array([2.0]), np.array([-3.0]), np.array([1.0])).tolist()
    [[2.0, 1.0]]
    """
    disc = b * b - 4.0 * a * c
    with np.errstate(invalid="ignore", divide="ignore"):
        q = -0.5 * (b + np.where(b < 0, -1.0, 1.0) * np.sqrt(disc))
        roots = np.stack([q / a, c / q], axis=1)
    roots[disc < 0] = np.nan
    return roots


def _pick(roots: Array, keep: NDArray[np.bool_]) -> tuple[Index, Array]:
    """``(segment, s)`` of the roots ``(k, r)`` inside (S_EPS, 1 - S_EPS) where ``keep``."""
    inside = (roots > S_EPS) & (roots < 1.0 - S_EPS) & keep[:, None]
    seg, col = np.nonzero(inside)
    s = roots[seg, col]
    order = np.lexsort((s, seg))
    return seg[order].astype(np.intp), s[order]


def _located(segments: Array, seg: Index, s: Array) -> Located:
    return Located(seg, s, positions(segments, seg, s))


class _Shape(NamedTuple):
    a: Array
    coef: Array
    flat: NDArray[np.bool_]


def _shape(segments: Array) -> _Shape:
    a = power_basis(segments)
    coef = numerator_of(a)
    return _Shape(a, coef, straight_of(a, coef))


def _cusp_candidates(segments: Array, sh: _Shape) -> Array:
    """Up to three candidate ``s`` ``(k, 3)`` per segment for a zero speed (NaN: none)."""
    coef, flat, a = sh.coef, sh.flat, sh.a
    out = np.full((len(segments), 3), np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        out[:, 0] = np.where(flat, np.nan, -coef[:, 1] / (2.0 * coef[:, 2]))
        # along a straight segment's line the speed is the scalar quadratic f
        d = segments[:, 3] - segments[:, 0]
        u = d / np.hypot(d[:, 0], d[:, 1])[:, None]
        f = np.einsum("kjd,kd->kj", a[:, 1:], u) * np.array([1.0, 2.0, 3.0])
        roots = quadratic_roots(f[:, 0], f[:, 1], f[:, 2])
        vertex = -f[:, 1] / (2.0 * f[:, 2])
    apart = np.abs(roots[:, 0] - roots[:, 1]) > S_EPS
    out[:, 1:] = np.where((flat & apart)[:, None], roots, np.nan)
    out[:, 1] = np.where(flat & ~apart, vertex, out[:, 1])
    return out


def _cusps(segments: Array, sh: _Shape) -> Located:
    cand = _cusp_candidates(segments, sh)
    seg, col = np.nonzero((cand > S_EPS) & (cand < 1.0 - S_EPS))
    s = cand[seg, col]
    sub = sh.a[seg]
    v = speed_vectors(sub, s)
    n = np.hypot(sub[:, 1:, 0], sub[:, 1:, 1])
    ok = np.hypot(v[:, 0], v[:, 1]) <= CUSP * (n[:, 0] + 2.0 * n[:, 1] + 3.0 * n[:, 2])
    seg, s = seg[ok], s[ok]
    order = np.lexsort((s, seg))
    return _located(segments, seg[order].astype(np.intp), s[order])


def cusps(segments: Array) -> Located:
    """Cusps: ``s`` in (0, 1) where the speed ``|B'(s)|`` vanishes (relative ``CUSP``).

    Curved segments have one candidate, the double root ``-c13 / (2 c23)``;
    straight ones the zeros of the speed along their line (a turning back).

    >>> seg = np.array([[[0, 0], [1, 1], [0, 1], [1, 0]]], dtype=float)
    >>> c = cusps(seg)
    >>> c.segment.tolist(), c.s.tolist(), c.point.tolist()
    ([0], [0.5], [[0.5, 0.75]])
    """
    return _cusps(segments, _shape(segments))


def reversals(segments: Array) -> NDArray[np.bool_]:
    """Straight segments ``(k,)`` that turn back along their line (they retrace themselves).

    >>> seg = np.array([[[0, 0], [3, 0], [-2, 0], [1, 0]], [[0, 0], [1, 0], [2, 0], [3, 0]]], float)
    >>> reversals(seg).tolist()
    [True, False]
    """
    sh = _shape(segments)
    cand = _cusp_candidates(segments, sh)[:, 1:]
    two = ~np.isnan(cand).any(axis=1)
    hit = ((cand > S_EPS) & (cand < 1.0 - S_EPS)).any(axis=1)
    back: NDArray[np.bool_] = sh.flat & two & hit
    return back


def special_points(segments: Array) -> tuple[Located, Located]:
    """Inflections and cusps together (one analysis of the segments)."""
    sh = _shape(segments)
    found = _cusps(segments, sh)
    coef = sh.coef
    roots = quadratic_roots(coef[:, 0], coef[:, 1], coef[:, 2])
    simple = coef[:, 1] ** 2 - 4.0 * coef[:, 0] * coef[:, 2] > 0
    keep = simple & ~sh.flat
    keep[found.segment] = False
    seg, s = _pick(roots, keep)
    return _located(segments, seg, s), found


def inflections(segments: Array) -> Located:
    """Inflections: simple roots in (0, 1) of ``cross(B'(s), B''(s))``.

    Straight segments and segments with a cusp have none (module notes).

    >>> seg = np.array([[[0, 0], [1, 1], [2, -1], [3, 0]]], dtype=float)
    >>> f = inflections(seg)
    >>> f.segment.tolist(), f.s.tolist(), f.point.tolist()
    ([0], [0.5], [[1.5, 0.0]])
    """
    return special_points(segments)[0]
