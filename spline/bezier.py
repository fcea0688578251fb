"""Evaluation of cubic Bezier segments: positions, derivatives, curvature.

Notation: ``seg`` ``(k, 4, 2)`` control points ``[p0, c1, c2, p1]``, ``s`` the
segment parameter in [0, 1].  Two calling forms, both vectorised:

* ``s`` of shape ``(m,)`` shared by every segment: results ``(k, m, 2)``;
* ``index`` ``(q,)`` and ``s`` ``(q,)`` pairs: results ``(q, 2)``.

The power basis ``B(s) = a0 + a1 s + a2 s^2 + a3 s^3`` is given by
:func:`power` as ``(k, 4, 2)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .points import Array


def power(seg: Array) -> Array:
    """Power-basis coefficients ``(k, 4, 2)``: ``B(s) = sum_j a_j s^j``."""
    p0, c1, c2, p1 = seg[:, 0], seg[:, 1], seg[:, 2], seg[:, 3]
    # plain arithmetic: einsum over (k, 4, 2) is several times slower
    return np.stack([p0, 3.0 * (c1 - p0), 3.0 * (p0 - 2.0 * c1 + c2), p1 - p0 + 3.0 * (c1 - c2)], 1)


def _basis(s: Array, order: int) -> Array:
    """Rows ``[s^0, s^1, s^2, s^3]`` differentiated ``order`` times, ``(m, 4)``."""
    s = np.asarray(s, dtype=np.float64)
    one, zero = np.ones_like(s), np.zeros_like(s)
    if order == 0:
        rows = [one, s, s * s, s * s * s]
    elif order == 1:
        rows = [zero, one, 2.0 * s, 3.0 * s * s]
    else:
        rows = [zero, zero, 2.0 * one, 6.0 * s]
    return np.stack(rows, axis=-1)


def _eval(seg: Array, s: ArrayLike, order: int, index: ArrayLike | None) -> Array:
    basis = _basis(np.asarray(s, dtype=np.float64), order)
    out: Array
    if index is None:
        out = np.asarray(np.einsum("mj,kjd->kmd", basis, power(seg)), dtype=np.float64)
    else:
        idx: NDArray[np.intp] = np.asarray(index, dtype=np.intp)
        a = power(seg[idx])  # only the segments asked for
        out = (basis[:, :, None] * a).sum(axis=1)
    return out


def point(seg: Array, s: ArrayLike, index: ArrayLike | None = None) -> Array:
    """Positions ``B(s)``.

    >>> import numpy as np
    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]]], dtype=float)
    >>> point(seg, [0.5]).tolist()
    [[[1.5, 0.0]]]
    """
    return _eval(seg, s, 0, index)


def derivative(seg: Array, s: ArrayLike, index: ArrayLike | None = None) -> Array:
    """First derivatives ``B'(s)``."""
    return _eval(seg, s, 1, index)


def second_derivative(seg: Array, s: ArrayLike, index: ArrayLike | None = None) -> Array:
    """Second derivatives ``B''(s)``."""
    return _eval(seg, s, 2, index)


def curvature(seg: Array, s: ArrayLike, index: ArrayLike | None = None) -> Array:
    """Signed curvature ``cross(B', B'') / |B'|^3`` (positive turns left); inf at a cusp."""
    d1 = derivative(seg, s, index)
    d2 = second_derivative(seg, s, index)
    cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
    speed = np.hypot(d1[..., 0], d1[..., 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        k: Array = cross / speed**3
    return k
