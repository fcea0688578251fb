"""Self-intersections inside one Bezier segment, in closed form.

Notation: ``a0..a3`` the power coefficients of ``B(s)`` (rows of
:class:`~spline.analysis.shape.Shape`), ``s`` and ``u`` the two parameters of a
crossing, ``S = s + u``, ``P = s u``.

``B(s) = B(u)`` with ``s != u`` divided by ``s - u`` is
``a1 + a2 S + a3 (S^2 - P) = 0``: two linear equations in ``P`` and ``S``
once ``S^2`` is eliminated with the cross product by ``a3``.
"""

from __future__ import annotations

import numpy as np

from ...points import Array, Index
from ..shape import Shape, as_shape
from .refine import NEAR

#: Of its curve's size, the least a loop's arc strays from its crossing to be one
#: (:func:`loops`): a thousandth of the slack, a thousand times the rounding at a cusp.
CUSP = 1e-12
#: and at least this many units in the last place of its control points (their rounding
#: makes loops of about one)
ROUNDING = 64.0


def loops(segments: Array | Shape, floor: Array | None = None) -> tuple[Index, Array, Array]:
    """Self-intersections inside single segments: ``(segment, s, u)`` with ``u < s``.

    ``S = cross(a1, a3) / cross(a3, a2)``, ``P = S^2 + (a3.a1 + S a3.a2) / |a3|^2``,
    and ``s, u`` the roots of ``z^2 - S z + P``, both in [0, 1].

    ``floor`` (per segment; the search gives ``CUSP`` of its curve's size): a loop whose
    arc stays within ``floor`` of its crossing point is a cusp, not a crossing.  At a
    cusp the discriminant is rounding, its root about ``1e-8`` (the square root of the
    cancellation) and so above the parameter test, and the loop it makes about
    ``1e-16`` of the size: of 37 near-cusps of a noisy curve at tension 6, 14 came out
    as loops (8 of them not loops of the curve as stored), and the plain cusp of the
    points ``(0, 0), (1, 1), (3, 0)`` at ``--bias none --tension 3`` was a crossing.  The
    control points' own rounding makes such loops too, of about their last place: the
    floor is at least ``ROUNDING`` units there (the same cusp a thousand units from the
    origin and a hundred times smaller is one still).  Both are far below the loops
    through a short segment that the search must see (a GPS stop: down to about ``1e-9``
    of the size).

    >>> from spline.sample import positions
    >>> seg = np.array([[[0, 0], [2, 2], [-1, 2], [1, 0]]], dtype=float)
    >>> index, s, u = loops(seg)
    >>> index.tolist(), (s + u).round(12).tolist(), positions(seg, index, s).round(12).tolist()
    ([0], [1.0], [[0.5, 0.6]])
    """
    sh = as_shape(segments)
    (x1, x2, x3), (y1, y2, y3) = sh.ax[1:], sh.ay[1:]
    c = x3 * y2 - y3 * x2
    with np.errstate(invalid="ignore", divide="ignore"):
        big = -(x3 * y1 - y3 * x1) / c
    # u >= -1e-12 and s <= 1 + 1e-12 with u <= s need S = s + u in that range:
    # only those segments go on (the same arithmetic, on fewer columns)
    at = np.flatnonzero((big >= -3e-12) & (big <= 2.0 + 3e-12))
    (x1, x2, x3), (y1, y2, y3), c, big = sh.ax[1:, at], sh.ay[1:, at], c[at], big[at]
    n2, n3 = np.hypot(x2, y2), np.hypot(x3, y3)
    with np.errstate(invalid="ignore", divide="ignore"):
        prod = big**2 + (x3 * x1 + y3 * y1 + big * (x3 * x2 + y3 * y2)) / n3**2
        root = np.sqrt(big**2 - 4.0 * prod)
        s, u = 0.5 * (big + root), 0.5 * (big - root)
    ok = (np.abs(c) > 1e-12 * n2 * n3) & (u >= -1e-12) & (s <= 1.0 + 1e-12) & (root > NEAR)
    index = np.flatnonzero(ok)
    seg, s, u = at[index], np.clip(s[index], 0.0, 1.0), np.clip(u[index], 0.0, 1.0)
    if floor is not None and len(seg):  # beyond the floor somewhere on the loop's arc
        a = [sh.ax[:, seg], sh.ay[:, seg]]

        def moved(t: Array) -> Array:  # B(t) - B(0): no rounding at the curve's position
            return np.stack([((r[3] * t + r[2]) * t + r[1]) * t for r in a], axis=-1)

        # the control points' own rounding makes loops of about their last place: a
        # segment far from the origin has its floor there (1e3 away, a curve of 0.03)
        place = np.maximum(np.abs(sh.x[:, seg]).max(axis=0), np.abs(sh.y[:, seg]).max(axis=0))
        least = np.maximum(floor[seg], ROUNDING * np.spacing(place))
        ends = moved(s)
        wide = np.zeros(len(seg), dtype=bool)
        for k in (1, 2, 3):
            wide |= np.hypot(*(moved(u + 0.25 * k * (s - u)) - ends).T) > least
        seg, s, u = seg[wide], s[wide], u[wide]
    return seg, s, u
