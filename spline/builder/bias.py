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

Speed: the kernel (:func:`solve`, :func:`records`) works on 1-D component
arrays, so that :mod:`spline.builder.curve` can run it on blocks that stay in cache;
lengths are ``sqrt(x^2 + y^2)`` (a quarter of ``hypot``'s cost), with
``hypot`` for any block where the squares could underflow.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..points import Array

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


_TINY = 1e-290  # below it a sum of squares may have lost precision to underflow


def length(x: Array, y: Array) -> Array:
    """``|(x, y)|`` per element: ``sqrt(x^2 + y^2)``, ``hypot`` where the square underflows.

    Element by element, so that a segment's length never depends on the other
    segments of its block (a set's curves are their single builds' bits).

    >>> length(np.array([3.0, 3e-200]), np.array([4.0, 4e-200])).tolist()
    [5.0, 5e-200]
    """
    s = x * x + y * y
    small = None
    if len(s) and not s.min() >= _TINY:  # zero vectors too: rare, and hypot is exact for them
        small = ~(s >= _TINY)
    out: Array = np.sqrt(s, out=s)
    if small is not None:
        out[small] = np.hypot(x[small], y[small])
    return out


class Solved(NamedTuple):
    """The natural solve of a block: directions, lengths and the case masks."""

    h: Array
    n0: Array
    n1: Array
    e0x: Array
    e0y: Array
    e1x: Array
    e1y: Array
    x: Array  # natural solution in units of e0, e1 (NaN / inf where singular)
    y: Array
    mirror: tuple[NDArray[np.intp], Array, Array]  # reflected segments and their x', y'
    case_i: NDArray[np.bool_]
    reflected: NDArray[np.bool_]
    zero: NDArray[np.bool_]
    along0: NDArray[np.bool_]
    along1: NDArray[np.bool_]
    parallel: NDArray[np.bool_]
    anti: NDArray[np.bool_]


def _unit(
    dx: Array, dy: Array, h: Array, tiny: Array, mx: Array, my: Array
) -> tuple[Array, Array, Array, NDArray[np.bool_]]:
    """Unit direction of ``m``, the chord's (``d / h``) where ``m`` is zero; ``|m|``, zero.

    A tangent no longer than ``tiny = EPS h`` is zero up to rounding
    (centripetal hairpins give ~1e-16).
    """
    n = length(mx, my)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        ex, ey = mx / n, my / n
    zero = n <= tiny
    if zero.any():
        ex[zero] = dx[zero] / h[zero]
        ey[zero] = dy[zero] / h[zero]
    return ex, ey, n, zero


def solve(dx: Array, dy: Array, m0x: Array, m0y: Array, m1x: Array, m1y: Array) -> Solved:
    """The case analysis and both solves, on components ``(k,)`` (trusted input).

    Cramer's rule on ``x e0 + y e1 = d``: ``x = cross(d, e1) / det``, ``y =
    cross(e0, d) / det``, ``det = cross(e0, e1)``; the numerators are ``h``
    times the sines of the tangents with the chord, so the same products
    decide "along the chord".
    """
    h = length(dx, dy)
    tiny = EPS * h
    e0x, e0y, n0, zero = _unit(dx, dy, h, tiny, m0x, m0y)
    e1x, e1y, n1, zero1 = _unit(dx, dy, h, tiny, m1x, m1y)
    zero |= zero1
    top = dx * e1y - dy * e1x  # cross(d, e1) = -h sin1: the numerator of x, mirrored or not
    c0 = e0x * dy - e0y * dx  # cross(e0, d) = h sin0
    along0 = np.abs(c0) <= tiny
    along1 = np.abs(top) <= tiny
    det = e0x * e1y - e0y * e1x
    parallel = np.abs(det) <= EPS
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        x = top / det
        y = c0 / det
    xp, yp = x > 0, y > 0
    bad = zero | along0 | along1
    good = ~bad
    case_i = xp & yp & ~(bad | parallel)
    # case ii (x > 0 > y), iii (x < 0 < y), and parallel tangents off the chord
    s_shape = (xp & (y < 0)) | ((x < 0) & yp)
    anti = parallel
    if parallel.any():
        anti = parallel & (e0x * e1x + e0y * e1y < 0)
        s_shape |= parallel & ~anti
    s_shape &= good
    reflected, mirror = s_shape, _NO_MIRROR
    if s_shape.any():
        reflected, mirror = _mirrored(dx, dy, h, e0x, e0y, e1x, e1y, top, s_shape)
    return Solved(
        h, n0, n1, e0x, e0y, e1x, e1y, x, y, mirror,
        case_i, reflected, zero, along0, along1, parallel, anti,
    )  # fmt: skip


_NO_MIRROR = (np.zeros(0, dtype=np.intp), np.zeros(0), np.zeros(0))


def _mirrored(
    dx: Array,
    dy: Array,
    h: Array,
    e0x: Array,
    e0y: Array,
    e1x: Array,
    e1y: Array,
    top: Array,
    s_shape: NDArray[np.bool_],
) -> tuple[NDArray[np.bool_], tuple[NDArray[np.intp], Array, Array]]:
    """The solve with ``e0`` mirrored in the chord, ``2 (e0 . u) u - e0``.

    Only the S-shaped segments need it, so only they are solved (gathered when
    few, whole-block passes when many: the same values).  Returns the mask of
    the segments it solves with both ``x' > 0``, ``y' > 0``, and those
    segments' indices with their ``x'``, ``y'``.
    """
    i: slice | NDArray[np.intp] = slice(None)  # many: whole-block passes beat gathers
    if 8 * np.count_nonzero(s_shape) <= len(dx):
        i = np.flatnonzero(s_shape)
    sx, sy, sh, ax, ay = dx[i], dy[i], h[i], e0x[i], e0y[i]
    ux, uy = sx / sh, sy / sh
    twice = 2.0 * (ax * ux + ay * uy)
    mx, my = twice * ux - ax, twice * uy - ay
    det_r = mx * e1y[i] - my * e1x[i]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        xi = top[i] / det_r
        yi = (mx * sy - my * sx) / det_r
    ok = (np.abs(det_r) > EPS) & (xi > 0) & (yi > 0)
    reflected = np.zeros(len(dx), dtype=bool)
    if isinstance(i, slice):
        ok &= s_shape
        reflected[:] = ok
        index = np.flatnonzero(ok)
        return reflected, (index, xi[index], yi[index])
    reflected[i] = ok
    return reflected, (i[ok], xi[ok], yi[ok])


def natural_magnitudes(r: Solved) -> tuple[Array, Array]:
    """``a0``, ``a1`` of the natural bias: case i, reflected, else ``h / 2``."""
    half = 0.5 * r.h
    a0 = np.where(r.case_i, r.x, half)
    a1 = np.where(r.case_i, r.y, half)
    index, xr, yr = r.mirror
    if len(index):
        a0[index], a1[index] = xr, yr
    return a0, a1


def bounded(a0: Array, a1: Array, h: Array, bound: float, scale: Array) -> NDArray[np.bool_]:
    """The segments whose larger magnitude exceeds ``bound * h``; ``scale`` gets the factor.

    ``scale`` (1 on entry) becomes ``bound h / max(a0, a1)`` there, the one
    factor for both magnitudes that brings the larger down to the bound.

    >>> s = np.ones(2)
    >>> bounded(np.array([1.0, 6.0]), np.array([1.0, 3.0]), np.array([2.0, 2.0]), 1.5, s), s
    (array([False,  True]), array([1. , 0.5]))
    """
    larger = np.maximum(a0, a1)
    limit = bound * h
    over: NDArray[np.bool_] = larger > limit
    if over.any():
        np.divide(limit, larger, out=scale, where=over)
    return over


class Records(NamedTuple):
    """Per segment: case and kind codes, natural ``x``, ``y`` (units of ``|m|``)."""

    case: NDArray[np.int8]
    kind: NDArray[np.int8]
    xs: Array
    ys: Array


def cases(r: Solved) -> NDArray[np.int8]:
    """The case code of every segment of a solved block: 0 degenerate, 1 i, 2 ii, 3 iii."""
    case = r.case_i.astype(np.int8)
    index = r.mirror[0]
    if len(index):
        # parallel tangents are the limit of both; they are labelled case ii
        case[index] = np.where((r.x[index] < 0) & ~r.parallel[index], 3, 2)
    return case


def records(r: Solved, a0: Array, a1: Array) -> Records:
    """The records of a solved block, given its natural magnitudes."""
    kind = np.full(len(r.h), BEHIND, dtype=np.int8)
    kind[r.anti] = ANTI
    kind[r.along0 | r.along1] = ALONG
    kind[r.along0 & r.along1] = COLLINEAR
    kind[r.zero] = ZERO
    kind[r.case_i | r.reflected] = 0
    case = cases(r)
    tiny = EPS * r.h
    # x and y as multiples of the heuristic's tangents (a = x |m|)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        xs = np.where(r.n0 > tiny, a0 / r.n0, np.nan)
        ys = np.where(r.n1 > tiny, a1 / r.n1, np.nan)
    return Records(case, kind, xs, ys)


def natural(d: Array, m0: Array, m1: Array) -> Magnitudes:
    """Natural-bias magnitudes and records for every segment (vectorised)."""
    r = solve(d[:, 0], d[:, 1], m0[:, 0], m0[:, 1], m1[:, 0], m1[:, 1])
    a0, a1 = natural_magnitudes(r)
    rec = records(r, a0, a1)
    e0 = np.stack([r.e0x, r.e0y], axis=1)
    e1 = np.stack([r.e1x, r.e1y], axis=1)
    return Magnitudes(e0, e1, a0, a1, rec.case, rec.kind, rec.xs, rec.ys)


def mode_magnitudes(mode: str, r: Solved, b: Array) -> tuple[Array, Array]:
    """Magnitudes before tension of a solved block for ``mode``, per segment ``(k,)``.

    ``natural`` the paper's; ``none`` keeps the heuristic's ``|m0|``,
    ``|m1|``; ``manual`` gives ``(1 + b) h`` and ``(1 - b) h``.
    """
    if mode == "natural":
        return natural_magnitudes(r)
    if mode == "none":
        return r.n0, r.n1
    return (1.0 + b) * r.h, (1.0 - b) * r.h


def magnitudes(
    mode: str, d: Array, m0: Array, m1: Array, nat: Magnitudes, b: Array
) -> tuple[Array, Array]:
    """:func:`mode_magnitudes` on whole arrays; directions are always ``nat.e0``, ``nat.e1``."""
    if mode == "natural":
        return nat.a0, nat.a1
    r = solve(d[:, 0], d[:, 1], m0[:, 0], m0[:, 1], m1[:, 0], m1[:, 1])
    return mode_magnitudes(mode, r, b)
