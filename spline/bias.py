"""Bias modes: the magnitudes of the tangents, directions kept.

Notation: ``d`` chord ``p_1 - p_0`` per segment ``(k, 2)``, ``h`` its length,
``m0``/``m1`` the base tangents leaving and arriving ``(k, 2)``, ``e0``/``e1``
their unit directions, ``a0``/``a1`` the magnitudes before tension.

``natural`` (Fletcher and McAllister) solves ``x m0 + y m1 = d``:

* case i, ``x > 0 < y``: the tangent lines meet at the apex ``p_0 + x m0`` of a
  triangle over the chord; ``a0 = x |m0|``, ``a1 = y |m1|``;
* case ii (``x > 0 > y``) and iii (``x < 0 < y``), and ``m0`` parallel to ``m1``
  off the chord: solve again with ``m0`` mirrored in the chord; when both
  ``x'``, ``y'`` > 0, ``a0 = x' |m0|``, ``a1 = y' |m1|``;
* everything else is degenerate: ``a0 = a1 = h / 2``, the limit of case i
  with the apex over the middle of the chord.

Sines below ``EPS`` (relative) count as zero: parallel, or along the chord.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .points import Array

EPS = 1e-10
MODES = ("natural", "none", "manual")
CASES = ("degenerate", "i", "ii", "iii")
KINDS = (None, "collinear", "along-chord", "anti-parallel", "behind", "zero-tangent")
COLLINEAR, ALONG, ANTI, BEHIND, ZERO = 1, 2, 3, 4, 5


class Magnitudes(NamedTuple):
    """Unit directions ``(k, 2)``, magnitudes ``(k,)`` and the natural records."""

    e0: Array
    e1: Array
    a0: Array
    a1: Array
    case: NDArray[np.int8]
    kind: NDArray[np.int8]
    x: Array
    y: Array


def _cross(a: Array, b: Array) -> Array:
    return a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]


def _norm(a: Array) -> Array:
    return np.hypot(a[:, 0], a[:, 1])


def directions(d: Array, m: Array, h: Array) -> tuple[Array, Array]:
    """Unit direction of ``m``, the chord's (``d / h``) where ``m`` is zero; and ``|m|``."""
    n = _norm(m)
    # a tangent this short is zero up to rounding (centripetal hairpins give ~1e-16)
    zero = n <= EPS * h
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        e = m / n[:, None]
    if zero.any():
        e[zero] = d[zero] / h[zero, None]
    return e, n


def _solve(a: Array, b: Array, d: Array) -> tuple[Array, Array, Array]:
    """``x a + y b = d`` by Cramer's rule; ``det`` returned for the caller's test."""
    det = _cross(a, b)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        return _cross(d, b) / det, _cross(a, d) / det, det


def natural(d: Array, m0: Array, m1: Array) -> Magnitudes:
    """Natural-bias magnitudes and records for every segment (vectorised)."""
    h = _norm(d)
    e0, n0 = directions(d, m0, h)
    e1, n1 = directions(d, m1, h)
    u = d / h[:, None]
    sin0 = _cross(e0, u)
    sin1 = _cross(e1, u)
    sin01 = _cross(e0, e1)
    zero = (n0 <= EPS * h) | (n1 <= EPS * h)
    along0, along1 = np.abs(sin0) <= EPS, np.abs(sin1) <= EPS
    parallel = np.abs(sin01) <= EPS
    anti = parallel & (np.einsum("ij,ij->i", e0, e1) < 0)

    x, y, _ = _solve(e0, e1, d)
    case_i = (x > 0) & (y > 0) & ~parallel
    mirrored = 2.0 * np.einsum("ij,ij->i", e0, u)[:, None] * u - e0
    xr, yr, det_r = _solve(mirrored, e1, d)
    s_shape = ((x > 0) & (y < 0)) | ((x < 0) & (y > 0)) | (parallel & ~anti)
    reflected = s_shape & (np.abs(det_r) > EPS) & (xr > 0) & (yr > 0) & ~case_i

    kind = np.full(len(d), BEHIND, dtype=np.int8)
    kind[anti] = ANTI
    kind[along0 | along1] = ALONG
    kind[along0 & along1] = COLLINEAR
    kind[zero] = ZERO
    good = ~zero & ~along0 & ~along1
    case_i &= good
    reflected &= good
    kind[case_i | reflected] = 0

    case = np.zeros(len(d), dtype=np.int8)
    case[case_i] = 1
    # parallel tangents are the limit of both; they are labelled case ii
    case[reflected] = np.where((x < 0) & ~parallel, 3, 2)[reflected]
    a0 = np.where(case_i, x, np.where(reflected, xr, 0.5 * h))
    a1 = np.where(case_i, y, np.where(reflected, yr, 0.5 * h))
    # x and y as multiples of the heuristic's tangents (a = x |m|)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        xs = np.where(n0 > EPS * h, a0 / n0, np.nan)
        ys = np.where(n1 > EPS * h, a1 / n1, np.nan)
    return Magnitudes(e0, e1, a0, a1, case, kind, xs, ys)


def magnitudes(
    mode: str, d: Array, m0: Array, m1: Array, nat: Magnitudes, b: Array
) -> tuple[Array, Array]:
    """Magnitudes before tension for ``mode``; directions are always ``nat.e0``, ``nat.e1``.

    ``none`` keeps the heuristic's ``|m0|``, ``|m1|``; ``manual`` gives
    ``(1 + b) h`` and ``(1 - b) h``; ``natural`` the paper's.
    """
    if mode == "natural":
        return nat.a0, nat.a1
    if mode == "none":
        return _norm(m0), _norm(m1)
    h = _norm(d)
    return (1.0 + b) * h, (1.0 - b) * h
