"""The distance from points to cubic Bezier segments, on the segments themselves.

Notation: ``seg`` ``(m, 4, 2)`` one segment per point ``q`` ``(m, 2)``, ``s``
the segment parameter, ``B(s) = a0 + a1 s + a2 s^2 + a3 s^3`` (power basis,
:func:`spline.bezier.power`).

Method: ``|B(s) - q|`` at ``SAMPLES`` evenly spaced parameters (the ends
included), then Newton's method on ``g(s) = (B(s) - q) . B'(s) = 0`` from the
nearest sample, steps kept inside ``[0, 1]``; where the squared distance is
concave along ``s`` (``g' <= 0``) a Newton step would climb or stall, and a step
of a quarter of the sample spacing downhill is taken instead.  The answer is
the nearer of the sample and the converged point.  Newton used to stall there:
a segment whose end sample is the nearest, arriving at the end after passing
``q`` closer within the last spacing, kept the end (a point 0.0004 from a
closed curve was said to be 0.015 away, its distance to the curve's first
point).  Every answer is the distance to a point of the segment, so it is
never less than the true distance: a point said to be within a tolerance is
within it.  It equals the true distance unless the segment comes nearer still
in a dip narrower than the sample spacing, away from the nearest sample (a
loop smaller than an eighth of the segment folding back towards ``q``); the
tests compare it with the roots of the quintic ``g`` on random segments.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .bezier import power
from .points import Array

SAMPLES = 9
NEWTON = 5
_DOWNHILL = 0.25 / (SAMPLES - 1)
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
    a_rows = (x0, x1, x2, x3, y0, y1, y2, y3)
    best_d2, best_s = _sampled(a_rows, SAMPLES)
    d2, s = _newton(a_rows, best_s)
    nearer = d2 < best_d2
    found_d2, found_s = np.where(nearer, d2, best_d2), np.where(nearer, s, best_s)
    return np.sqrt(found_d2), found_s


def _sampled(rows: tuple[Array, ...], count: int) -> tuple[Array, Array]:
    """The nearest of ``count`` evenly spaced samples (the ends included): squared distance
    and parameter."""
    x0, x1, x2, x3, y0, y1, y2, y3 = rows
    best_d2 = np.full(len(x0), np.inf)
    best_s = np.zeros(len(x0))
    for s in np.linspace(0.0, 1.0, count):
        x = ((x3 * s + x2) * s + x1) * s + x0
        y = ((y3 * s + y2) * s + y1) * s + y0
        d2 = x * x + y * y
        nearer = d2 < best_d2
        best_d2[nearer] = d2[nearer]
        best_s[nearer] = s
    return best_d2, best_s


def _newton(rows: tuple[Array, ...], s: Array) -> tuple[Array, Array]:
    """Newton's method on ``g`` from ``s`` (the power rows, ``q`` taken off ``a0``): the
    squared distance there and the parameter.  Rows that took a step downhill (module
    notes) take ``NEWTON`` more steps: they began where Newton does not converge."""
    s, downhill = _steps(rows, s)
    again = np.flatnonzero(downhill)
    if len(again):
        s[again], _ = _steps(tuple(r[again] for r in rows), s[again])
    x0, x1, x2, x3, y0, y1, y2, y3 = rows
    x = ((x3 * s + x2) * s + x1) * s + x0
    y = ((y3 * s + y2) * s + y1) * s + y0
    return x * x + y * y, s


def _steps(rows: tuple[Array, ...], s: Array) -> tuple[Array, NDArray[np.bool_]]:
    """``NEWTON`` steps from ``s``, and which rows took one downhill."""
    x0, x1, x2, x3, y0, y1, y2, y3 = rows
    downhill = np.zeros(len(s), dtype=bool)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for _ in range(NEWTON):
            x = ((x3 * s + x2) * s + x1) * s + x0
            y = ((y3 * s + y2) * s + y1) * s + y0
            vx = (3.0 * x3 * s + 2.0 * x2) * s + x1
            vy = (3.0 * y3 * s + 2.0 * y2) * s + y1
            g = x * vx + y * vy
            dg = vx * vx + vy * vy + x * (6.0 * x3 * s + 2.0 * x2) + y * (6.0 * y3 * s + 2.0 * y2)
            # where the squared distance is concave along s, Newton would climb or stall:
            # a step of a quarter of the sample spacing downhill instead
            concave = ~(dg > 0) & (g != 0)
            downhill |= concave
            step = np.where(concave, np.sign(g) * _DOWNHILL, g / dg)
            s = np.clip(s - np.nan_to_num(step), 0.0, 1.0)
    return s, downhill
