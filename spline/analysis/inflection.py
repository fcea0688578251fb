"""Inflections and cusps of Bezier segments, exactly, from the power basis.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` the segment
parameter, ``a0..a3`` the power-basis coefficients of ``B(s)``,
``c_ij = cross(a_i, a_j)``.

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

:class:`~spline.analysis.shape.Shape` (:mod:`spline.analysis.shape`) holds this analysis once,
coordinate-major, for the other geometry modules; their functions take the
segments or their ``Shape``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..points import Array, Index
from .roots import quadratic_roots as quadratic_roots
from .shape import STRAIGHT as STRAIGHT
from .shape import Shape as Shape
from .shape import as_shape
from .shape import shape_of as shape_of

S_EPS = 1e-9
CUSP = 1e-9

Mask = NDArray[np.bool_]


class Located(NamedTuple):
    """Points on the curve: ``segment`` ``(m,)``, ``s`` ``(m,)`` and ``point`` ``(m, 2)``."""

    segment: Index
    s: Array
    point: Array


def numerator(segments: Array | Shape) -> Array:
    """Coefficients ``(k, 3)`` ``[C, B, A]`` of ``cross(B', B'') = C + B s + A s^2``.

    >>> seg = np.array([[[0, 0], [1, 1], [2, -1], [3, 0]]], dtype=float)
    >>> numerator(seg).tolist()
    [[-54.0, 108.0, 0.0]]
    """
    return as_shape(segments).coef.T.copy()


def straight(segments: Array | Shape) -> Mask:
    """Segments ``(k,)`` whose control points are collinear (to ``STRAIGHT``, relative).

    >>> seg = np.array([[[0, 0], [1, 1], [2, 2], [3, 3]], [[0, 0], [1, 1], [2, 0], [3, 3]]], float)
    >>> straight(seg).tolist()
    [True, False]
    """
    return as_shape(segments).flat


def located(sh: Shape, seg: Index, s: Array) -> Located:
    """The points ``B(s)`` of segments ``seg`` (Bernstein form), as :class:`Located`."""
    u = 1.0 - s
    w = (u * u * u, 3.0 * u * u * s, 3.0 * u * s * s, s * s * s)
    px = sum(w[j] * sh.x[j, seg] for j in range(4))
    py = sum(w[j] * sh.y[j, seg] for j in range(4))
    return Located(seg, s, np.stack([px, py], axis=-1).reshape(len(seg), 2))


def _cusp_candidates(sh: Shape) -> Array:
    """Up to three candidate ``s`` ``(3, k)`` per segment for a zero speed (NaN: none)."""
    coef, flat = sh.coef, sh.flat
    out = np.full((3, len(flat)), np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        out[0] = np.where(flat, np.nan, -coef[1] / (2.0 * coef[2]))
        # along a straight segment's line the speed is the scalar quadratic f
        at = np.flatnonzero(flat)
        ax, ay, x, y = sh.ax[:, at], sh.ay[:, at], sh.x[:, at], sh.y[:, at]
        dx, dy = x[3] - x[0], y[3] - y[0]
        h = np.hypot(dx, dy)
        f = [(ax[j] * dx + ay[j] * dy) * (j / h) for j in (1, 2, 3)]
        roots = quadratic_roots(f[0], f[1], f[2])
        vertex = -f[1] / (2.0 * f[2])
    apart = np.abs(roots[:, 0] - roots[:, 1]) > S_EPS
    out[1:, at] = np.where(apart, roots.T, np.nan)
    out[1, at] = np.where(apart, out[1, at], vertex)
    return out


def cusps(segments: Array | Shape) -> Located:
    """Cusps: ``s`` in (0, 1) where the speed ``|B'(s)|`` vanishes (relative ``CUSP``).

    Curved segments have one candidate, the double root ``-c13 / (2 c23)``;
    straight ones the zeros of the speed along their line (a turning back).

    >>> c = cusps(np.array([[[0, 0], [1, 1], [0, 1], [1, 0]]], dtype=float))
    >>> c.segment.tolist(), c.s.tolist(), c.point.tolist()
    ([0], [0.5], [[0.5, 0.75]])
    """
    sh = as_shape(segments)
    cand = _cusp_candidates(sh)
    col, seg = np.nonzero((cand > S_EPS) & (cand < 1.0 - S_EPS))
    s = cand[col, seg]
    ax, ay = sh.ax[:, seg], sh.ay[:, seg]
    vx = ax[1] + s * (2.0 * ax[2] + 3.0 * s * ax[3])
    vy = ay[1] + s * (2.0 * ay[2] + 3.0 * s * ay[3])
    scale = sum(j * np.hypot(ax[j], ay[j]) for j in (1, 2, 3))
    ok = np.hypot(vx, vy) <= CUSP * scale
    seg, s = seg[ok], s[ok]
    order = np.lexsort((s, seg))
    return located(sh, seg[order].astype(np.intp), s[order])


def reversals(segments: Array | Shape) -> Mask:
    """Straight segments ``(k,)`` that turn back along their line (they retrace themselves).

    >>> seg = np.array([[[0, 0], [3, 0], [-2, 0], [1, 0]], [[0, 0], [1, 0], [2, 0], [3, 0]]], float)
    >>> reversals(seg).tolist()
    [True, False]
    """
    sh = as_shape(segments)
    cand = _cusp_candidates(sh)[1:]
    two = ~np.isnan(cand).any(axis=0)
    hit = ((cand > S_EPS) & (cand < 1.0 - S_EPS)).any(axis=0)
    back: Mask = sh.flat & two & hit
    return back


def special_points(segments: Array | Shape) -> tuple[Located, Located]:
    """Inflections and cusps (:func:`inflections`, :func:`cusps`) from one analysis.

    >>> bends, stops = special_points(np.array([[[0, 0], [1, 1], [0, 1], [1, 0]]], float))
    >>> len(bends.s), stops.s.tolist()
    (0, [0.5])
    """
    sh = as_shape(segments)
    found = cusps(sh)
    c, b, a = sh.coef
    # a root in [0, 1] needs the Bernstein coefficients c, c + b/2, c + b + a
    # to change sign: only those segments are solved (the margin, 1e-6 of the
    # coefficients, is far above what rounding moves a root by)
    room = np.abs(c) + np.abs(b) + np.abs(a)
    room *= 1e-6
    b1, b2 = c + 0.5 * b, c + b + a
    low, high = np.minimum(np.minimum(c, b1), b2), np.maximum(np.maximum(c, b1), b2)
    at = np.flatnonzero((low <= room) & (high >= -room) & ~sh.flat)
    no_cusp = np.ones(len(c), dtype=bool)
    no_cusp[found.segment] = False
    c, b, a = sh.coef[:, at]
    roots = quadratic_roots(c, b, a)
    keep = (b * b - 4.0 * a * c > 0) & no_cusp[at]
    inside = (roots > S_EPS) & (roots < 1.0 - S_EPS) & keep[:, None]
    seg, col = np.nonzero(inside)
    s = roots[seg, col]
    seg = at[seg]
    order = np.lexsort((s, seg))
    return located(sh, seg[order].astype(np.intp), s[order]), found


def inflections(segments: Array | Shape) -> Located:
    """Inflections: simple roots in (0, 1) of ``cross(B'(s), B''(s))``.

    Straight segments and segments with a cusp have none (module notes).

    >>> f = inflections(np.array([[[0, 0], [1, 1], [2, -1], [3, 0]]], dtype=float))
    >>> f.segment.tolist(), f.s.tolist(), f.point.tolist()
    ([0], [0.5], [[1.5, 0.0]])
    """
    return special_points(segments)[0]
