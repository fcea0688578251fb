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


def loops(segments: Array | Shape) -> tuple[Index, Array, Array]:
    """Self-intersections inside single segments: ``(segment, s, u)`` with ``u < s``.

    ``S = cross(a1, a3) / cross(a3, a2)``, ``P = S^2 + (a3.a1 + S a3.a2) / |a3|^2``,
    and ``s, u`` the roots of ``z^2 - S z + P``, both in [0, 1].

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
    return at[index], np.clip(s[index], 0.0, 1.0), np.clip(u[index], 0.0, 1.0)
