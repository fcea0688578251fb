"""Evaluation of cubic Bezier segments: the one home of the formulas every module uses.

Bernstein weights, the power basis and its Horner evaluation, derivatives,
curvature, and the 2-D cross product.

Notation: ``seg`` ``(k, 4, 2)`` control points ``[p0, c1, c2, p1]``, ``s`` the
segment parameter in [0, 1].  Two calling forms, both vectorised:

* ``s`` of shape ``(m,)`` shared by every segment: results ``(k, m, 2)``;
* ``index`` ``(q,)`` and ``s`` ``(q,)`` pairs: results ``(q, 2)``.

The power basis ``B(s) = a0 + a1 s + a2 s^2 + a3 s^3`` is given by
:func:`power` as ``(k, 4, 2)``; :func:`horner` and :func:`speed` evaluate it
at one ``s`` per row.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .points import Array


def cross(a: Array, b: Array) -> Array:
    """``a_x b_y - a_y b_x`` over the last axis.

    >>> cross(np.array([1.0, 0.0]), np.array([0.0, 2.0])).item()
    2.0
    """
    out: Array = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def bernstein(s: Array) -> Array:
    """Cubic Bernstein weights ``(m, 4)``: ``(1-s)^3, 3(1-s)^2 s, 3(1-s) s^2, s^3``.

    >>> bernstein(np.array([0.5])).tolist()
    [[0.125, 0.375, 0.375, 0.125]]
    """
    u = 1.0 - s
    b: Array = np.stack([u * u * u, 3.0 * u * u * s, 3.0 * u * s * s, s * s * s], axis=-1)
    return b


def power(seg: Array) -> Array:
    """Power-basis coefficients ``(k, 4, 2)``: ``B(s) = sum_j a_j s^j``.

    ``a1 = 3 (c1 - p0)``, ``a2 = 3 (p0 - 2 c1 + c2)``, ``a3 = p1 - p0 + 3 (c1 - c2)``.

    >>> power(np.array([[[0, 0], [1, 0], [2, 0], [3, 3]]], dtype=float))[0].tolist()
    [[0.0, 0.0], [3.0, 0.0], [0.0, 0.0], [0.0, 3.0]]
    """
    p0, c1, c2, p1 = seg[:, 0], seg[:, 1], seg[:, 2], seg[:, 3]
    # plain arithmetic: einsum over (k, 4, 2) is several times slower
    return np.stack([p0, 3.0 * (c1 - p0), 3.0 * (p0 - 2.0 * c1 + c2), p1 - p0 + 3.0 * (c1 - c2)], 1)


def horner(a: Array, s: Array) -> Array:
    """``B(s)`` ``(q, 2)`` from power coefficients ``a`` ``(q, 4, 2)``, one ``s`` per row.

    >>> horner(power(np.array([[[0, 0], [1, 0], [2, 0], [3, 3]]], float)), np.ones(1)).tolist()
    [[3.0, 3.0]]
    """
    s2 = s[:, None]
    out: Array = a[:, 0] + s2 * (a[:, 1] + s2 * (a[:, 2] + s2 * a[:, 3]))
    return out


def speed(a: Array, s: Array) -> Array:
    """``B'(s) = a1 + 2 a2 s + 3 a3 s^2`` ``(q, 2)`` from power coefficients ``a`` ``(q, 4, 2)``.

    >>> speed(power(np.array([[[0, 0], [1, 0], [2, 0], [3, 3]]], float)), np.ones(1))
    array([[3., 9.]])
    """
    s2 = s[:, None]
    out: Array = a[:, 1] + s2 * (2.0 * a[:, 2] + 3.0 * s2 * a[:, 3])
    return out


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
    turn = cross(d1, d2)
    size = np.hypot(d1[..., 0], d1[..., 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        k: Array = turn / size**3
    return k
