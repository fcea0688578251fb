"""The analysis of Bezier segments that every geometry module shares: :class:`Shape`.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` the segment
parameter, ``a0..a3`` the power-basis coefficients of ``B(s)``,
``c_ij = cross(a_i, a_j)``.

A :class:`Shape` holds, coordinate-major (rows ``(4, k)``, each contiguous),
the control points, the power basis, the curvature numerator
``cross(B', B'') = 2 c12 + 6 c13 s + 6 c23 s^2`` and the straight segments
(:mod:`spline.analysis.inflection` states the decisions).  It is computed once per
report; the geometry functions take the segments or their ``Shape``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..points import Array

STRAIGHT = 1e-12

Mask = NDArray[np.bool_]


class Shape(NamedTuple):
    """Control points ``x``, ``y`` and power coefficients ``ax``, ``ay`` (rows ``(4, k)``),
    the numerator ``coef`` ``(3, k)`` (``C, B, A``) and the ``flat`` mask ``(k,)``."""

    x: Array
    y: Array
    ax: Array
    ay: Array
    coef: Array
    flat: Mask

    def part(self, a: int, b: int) -> Shape:
        """The shape of segments ``a:b`` (views: every field's last axis is the segments')."""
        return self.take(slice(a, b))

    def take(self, at: slice | NDArray[np.intp]) -> Shape:
        """The shape of the segments ``at`` (a slice gives views, indices copies)."""
        return Shape(self.x[:, at], self.y[:, at], self.ax[:, at], self.ay[:, at],
                     self.coef[:, at], self.flat[at])  # fmt: skip


_BLOCK = 1 << 12  # segments per block of the transposition to rows


def _power(x: Array) -> Array:
    p0, c1, c2, p1 = x
    a = np.empty_like(x)
    a[0] = p0
    np.multiply(3.0, c1 - p0, out=a[1])
    np.multiply(3.0, p0 - 2.0 * c1 + c2, out=a[2])
    np.add(p1 - p0, 3.0 * (c1 - c2), out=a[3])
    return a


def _rows(segments: Array) -> tuple[Array, Array]:
    """Control point rows ``x``, ``y`` ``(4, k)``, transposed in cache-sized blocks."""
    k = len(segments)
    x, y = np.empty((4, k)), np.empty((4, k))
    for i in range(0, k, _BLOCK):
        block = segments[i : i + _BLOCK]
        x[:, i : i + _BLOCK] = block[:, :, 0].T
        y[:, i : i + _BLOCK] = block[:, :, 1].T
    return x, y


def shape_of(segments: Array) -> Shape:
    """The analysis of ``segments`` ``(k, 4, 2)``: power basis, numerator, straightness.

    ``a1 = 3 (c1 - p0)``, ``a2 = 3 (p0 - 2 c1 + c2)``, ``a3 = p1 - p0 + 3 (c1 - c2)``.

    >>> sh = shape_of(np.array([[[0, 0], [1, 0], [2, 0], [3, 3]]], dtype=float))
    >>> sh.ax[:, 0].tolist(), sh.ay[:, 0].tolist(), sh.flat.tolist()
    ([0.0, 3.0, 0.0, 0.0], [0.0, 0.0, 0.0, 3.0], [False])
    """
    x, y = _rows(segments)
    ax, ay = _power(x), _power(y)
    coef = np.empty((3, x.shape[1]))
    for row, (i, j), w in zip(coef, ((1, 2), (1, 3), (2, 3)), (2.0, 6.0, 6.0), strict=True):
        np.multiply(ax[i], ay[j], out=row)
        row -= ay[i] * ax[j]
        row *= w
    scale = np.hypot(ax[1], ay[1])
    scale += np.hypot(ax[2], ay[2])
    scale += np.hypot(ax[3], ay[3])
    top = np.abs(coef[0])
    np.maximum(top, np.abs(coef[1]), out=top)
    np.maximum(top, np.abs(coef[2]), out=top)
    limit = STRAIGHT * scale
    limit *= scale
    return Shape(x, y, ax, ay, coef, top <= limit)


def as_shape(curve: Array | Shape) -> Shape:
    """``curve`` itself if it is a :class:`Shape`, else the shape of the segments."""
    return curve if isinstance(curve, Shape) else shape_of(curve)
