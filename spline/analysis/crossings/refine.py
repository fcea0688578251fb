"""Newton refinement of crossing candidates on the exact Beziers, and their judgement.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``(i, s)`` and
``(j, u)`` the two branches of a candidate crossing (segment and parameter),
``g = i + s`` a point's global parameter, ``E`` the curve's extent.

:func:`refine` runs Newton's method on ``B_i(s) - B_j(u) = 0`` for every pair
at once (a branch leaving its segment moves to the next one) and accepts a
pair at a residual below ``RESIDUAL * E``.  :func:`trivial` and
:func:`osculating` then sort out what a converged pair means: the same point
named twice (a joint), or a stretch traced twice (an overlap); the module
notes of :mod:`spline.analysis.crossings` give the rules.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...bezier import cross, horner, power, speed
from ...points import Array, Index
from ...sample import positions
from .layout import Layout, one

RESIDUAL = 1e-12
NEAR = 1e-9
JOINT = 1e-6
ITERATIONS = 60


def _step(lay: Layout, i: Index, s: Array) -> tuple[Index, Array]:
    """Move parameters that left [0, 1] to the neighbouring segment of their curve (around a
    closed curve; clamped at an open curve's ends)."""
    c = lay.curve[i]
    first, k, closed = lay.start[c], lay.k[c], lay.closed[c]
    up, down = s > 1.0, s < 0.0
    i = i + up - down
    s = s - up + down
    ends = np.where(i > first + k - 1, 1.0, np.where(i < first, 0.0, s))
    return (np.where(closed, first + (i - first) % k, np.clip(i, first, first + k - 1)),
            np.where(closed, s, ends))  # fmt: skip


def refine(
    segments: Array, closed: bool, i: Index, s: Array, j: Index, u: Array, extent: float
) -> tuple[Index, Array, Index, Array, NDArray[np.bool_]]:
    """Newton's method on ``B_i(s) - B_j(u) = 0`` for every pair; ``ok`` where it converged.

    >>> seg = np.array([[[-1, -1], [0, 0], [0, 0], [1, 1]], [[-1, 1], [0, 0], [0, 0], [1, -1]]],
    ...                dtype=float)
    >>> i, s, j, u, ok = refine(seg, False, np.array([0]), np.array([0.4]), np.array([1]),
    ...                         np.array([0.7]), 3.0)
    >>> s.round(12).tolist(), u.round(12).tolist(), ok.tolist()
    ([0.5], [0.5], [True])
    """
    return refine_in(segments, one(len(segments), closed, 1.0, extent, NEAR), i, s, j, u)


BLOCK = 1 << 16  # pairs refined together: bounded temporaries, the same answers


def refine_in(
    segments: Array, lay: Layout, i: Index, s: Array, j: Index, u: Array
) -> tuple[Index, Array, Index, Array, NDArray[np.bool_]]:
    """:func:`refine` of pairs of segments of the curves of ``lay``, each its curve's,
    ``BLOCK`` pairs at a time (each pair's iteration is its own)."""
    a = power(segments)
    if len(i) <= BLOCK:
        return _refine(a, lay, i, s, j, u)
    parts = [_refine(a, lay, i[lo : lo + BLOCK], s[lo : lo + BLOCK], j[lo : lo + BLOCK],
                     u[lo : lo + BLOCK]) for lo in range(0, len(i), BLOCK)]  # fmt: skip

    def cat(n: int) -> Any:
        return np.concatenate([p[n] for p in parts])

    return cat(0), cat(1), cat(2), cat(3), cat(4)


def _refine(
    a: Array, lay: Layout, i: Index, s: Array, j: Index, u: Array
) -> tuple[Index, Array, Index, Array, NDArray[np.bool_]]:
    i, j, s, u = i.copy(), j.copy(), s.astype(float), u.astype(float)
    extent = lay.extent[lay.curve[i]]
    live = np.arange(len(i))
    for _ in range(ITERATIONS):
        ai, aj, sl, ul = a[i[live]], a[j[live]], s[live], u[live]
        f = horner(ai, sl) - horner(aj, ul)
        done = np.hypot(f[:, 0], f[:, 1]) <= 1e-2 * RESIDUAL * extent[live]
        if done.all():
            break
        live, f, ai, aj, sl, ul = live[~done], f[~done], ai[~done], aj[~done], sl[~done], ul[~done]
        di, dj = speed(ai, sl), speed(aj, ul)
        det = -cross(di, dj)
        with np.errstate(invalid="ignore", divide="ignore"):
            ds = np.nan_to_num(cross(f, dj) / det)
            du = np.nan_to_num(cross(di, -f) / det)
        i[live], s[live] = _step(lay, i[live], sl + np.clip(ds, -0.5, 0.5))
        j[live], u[live] = _step(lay, j[live], ul + np.clip(du, -0.5, 0.5))
    f = horner(a[i], s) - horner(a[j], u)
    ok = np.hypot(f[:, 0], f[:, 1]) <= RESIDUAL * extent
    return i, s, j, u, ok


def trivial(
    segments: Array, lay: Layout, i: Index, s: Array, j: Index, u: Array
) -> NDArray[np.bool_]:
    """Pairs naming one point twice, or meeting within ``JOINT * E`` of their shared joint
    (``i`` and ``j`` of one curve of ``lay``)."""
    c = lay.curve[i]
    first, k, closed, extent = lay.start[c], lay.k[c], lay.closed[c], lay.extent[c]
    li, lj = i - first, j - first
    gap = np.abs((li + s) - (lj + u))
    gap = np.where(closed, np.minimum(gap, k - gap), gap)
    lo, hi = np.minimum(li, lj), np.maximum(li, lj)
    joint = np.where(hi - lo == 1, hi, np.where(closed & (lo == 0) & (hi == k - 1), 0, -1))
    # a closed curve of two segments has two joints: the one at the start of segment 0
    # where the lower segment's branch is near its start
    low = np.where(li <= lj, s, u)
    joint = np.where(closed & (k == 2) & (low < 0.5), 0, joint)
    near = positions(segments, i, s) - segments[np.where(joint >= 0, first + joint, i), 0]
    close = (joint >= 0) & (np.hypot(near[:, 0], near[:, 1]) <= JOINT * extent)
    close &= gap <= 1e-3  # both branches just beside the joint
    same: NDArray[np.bool_] = (gap <= NEAR) | close
    return same


def osculating(
    segments: Array, i: Index, s: Array, j: Index, u: Array, extent: float | Array
) -> NDArray[np.bool_]:
    """Pairs whose branches share tangent line and curvature: an overlap, not a point
    (``extent`` the curve's, or each pair's)."""
    a = power(segments)
    di, dj = speed(a[i], s), speed(a[j], u)
    ni, nj = np.hypot(di[:, 0], di[:, 1]), np.hypot(dj[:, 0], dj[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        tangent = np.abs(cross(di, dj)) <= 1e-6 * ni * nj
        turn = np.where(np.einsum("qd,qd->q", di, dj) < 0, -1.0, 1.0)
        ki = cross(di, 2.0 * a[i, 2] + 6.0 * s[:, None] * a[i, 3]) / ni**3
        kj = turn * cross(dj, 2.0 * a[j, 2] + 6.0 * u[:, None] * a[j, 3]) / nj**3
        same = np.abs(ki - kj) <= 1e-6 * (np.abs(ki) + np.abs(kj) + 1.0 / extent)
    out: NDArray[np.bool_] = tangent & same
    return out
