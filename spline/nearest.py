"""The distance from points to cubic Bezier segments, on the segments themselves.

Notation: ``seg`` ``(m, 4, 2)`` one segment per point ``q`` ``(m, 2)``, ``s``
the segment parameter, ``B(s) = a0 + a1 s + a2 s^2 + a3 s^3`` (power basis,
:func:`spline.bezier.power`).

Method: ``|B(s) - q|`` at ``SAMPLES`` evenly spaced parameters (the ends
included), then Newton's method on ``g(s) = (B(s) - q) . B'(s) = 0`` from the
nearest sample, steps kept inside ``[0, 1]``; the answer is the nearer of the
sample and the converged point.  Every answer is the distance to a point of
the segment, so it is never less than the true distance: a point said to be
within a tolerance is within it.  It equals the true distance unless the
segment comes nearer still in a dip narrower than the sample spacing, away
from the nearest sample (a loop smaller than an eighth of the segment
folding back towards ``q``); the tests compare it with the roots of the
quintic ``g`` on random segments.
"""

from __future__ import annotations

import numpy as np

from .bezier import power
from .points import Array

SAMPLES = 9
NEWTON = 5
SAFE = 400  # |coordinates| within 2^+-400: squares neither underflow nor overflow


def distances(seg: Array, q: Array) -> tuple[Array, Array]:
    """``|B_i(s_i) - q_i|`` at the nearest ``s_i`` found, and ``s_i``; ``(m,)`` each.

    >>> line = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]]], dtype=float)
    >>> d, s = distances(line, np.array([[1.5, 2.0]]))
    >>> d.round(12).tolist(), s.round(12).tolist()
    ([2.0], [0.5])
    """
    big = max(float(np.abs(seg).max(initial=0.0)), float(np.abs(q).max(initial=0.0)))
    exponent = int(np.frexp(big)[1]) if big > 0 else 0
    if not -SAFE <= exponent <= SAFE:  # squares would underflow or overflow: scale by 2^-e
        scale = float(np.ldexp(1.0, -exponent))
        d, s = distances(seg * scale, q * scale)
        return d / scale, s
    a = power(seg)  # (m, 4, 2), as components: unit strides for numpy's fast loops
    x0, x1, x2, x3 = (np.ascontiguousarray(a[:, j, 0]) for j in range(4))
    y0, y1, y2, y3 = (np.ascontiguousarray(a[:, j, 1]) for j in range(4))
    x0 = x0 - q[:, 0]
    y0 = y0 - q[:, 1]
    best_d2 = np.full(len(q), np.inf)
    best_s = np.zeros(len(q))
    for s in np.linspace(0.0, 1.0, SAMPLES):
        x = ((x3 * s + x2) * s + x1) * s + x0
        y = ((y3 * s + y2) * s + y1) * s + y0
        d2 = x * x + y * y
        nearer = d2 < best_d2
        best_d2[nearer] = d2[nearer]
        best_s[nearer] = s
    s = best_s.copy()
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for _ in range(NEWTON):
            x = ((x3 * s + x2) * s + x1) * s + x0
            y = ((y3 * s + y2) * s + y1) * s + y0
            vx = (3.0 * x3 * s + 2.0 * x2) * s + x1
            vy = (3.0 * y3 * s + 2.0 * y2) * s + y1
            g = x * vx + y * vy
            dg = vx * vx + vy * vy + x * (6.0 * x3 * s + 2.0 * x2) + y * (6.0 * y3 * s + 2.0 * y2)
            step = np.where(dg > 0, g / dg, 0.0)
            s = np.clip(s - np.nan_to_num(step), 0.0, 1.0)
    x = ((x3 * s + x2) * s + x1) * s + x0
    y = ((y3 * s + y2) * s + y1) * s + y0
    d2 = x * x + y * y
    nearer = d2 < best_d2
    return np.sqrt(np.where(nearer, d2, best_d2)), np.where(nearer, s, best_s)
