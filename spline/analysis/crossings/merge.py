"""Crossings found more than once, merged: one point per place.

Notation: ``(i, s)`` and ``(j, u)`` the branches of a crossing, ``x`` its
point, ``E`` the curve's extent, ``a`` the sine of the angle between the
branches there, ``bar`` how far off Newton's method may have placed it.

A crossing accepted at a residual of ``RESIDUAL * E`` is placed to about
``RESIDUAL * E / a`` along its branches: ``bar = 10 RESIDUAL E / a``, kept
between ``MERGE * E`` and ``JOINT * E``.  Crossings closer than ``MERGE * E``
are one point (a triple point is one point); so are two closer than the
larger of their bars (a tangential touch that several starts converge to at
slightly different places).  The first in ``(i, s)`` order stays.
"""

from __future__ import annotations

import numpy as np

from ...bezier import cross, power, speed
from ...points import Array, Index
from ...sample import positions
from .refine import JOINT, RESIDUAL

MERGE = 1e-9


def expand(count: Index) -> tuple[Index, Index]:
    """``(owner, rank)`` for ``count[i]`` items per owner ``i``: ``rank`` 0, 1, ... within."""
    owner = np.repeat(np.arange(len(count)), count)
    return owner, np.arange(len(owner)) - np.repeat(np.cumsum(count) - count, count)


def _bars(segments: Array, i: Index, s: Array, j: Index, u: Array, extent: Array) -> Array:
    """``bar`` per crossing (module notes)."""
    di = speed(power(segments[i]), s)  # only the segments named
    dj = speed(power(segments[j]), u)
    with np.errstate(invalid="ignore", divide="ignore"):
        sine = np.abs(cross(di, dj)) / (np.hypot(*di.T) * np.hypot(*dj.T))
        bar = np.nan_to_num(10.0 * RESIDUAL / sine, nan=np.inf)
    out: Array = np.clip(bar, MERGE, JOINT) * extent
    return out


def merged(
    segments: Array,
    i: Index,
    s: Array,
    j: Index,
    u: Array,
    extent: float | Array,
    curve: Index | None = None,
) -> tuple[Array, Index, Array, Index, Array]:
    """Crossings ``(x, i, s, j, u)`` sorted by ``(i, s)``, ``i <= j``, merged (module notes).

    ``extent`` is the curve's, or each crossing's; ``curve`` numbers each crossing's curve
    (default: all of one), and crossings of two curves never merge.

    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]], [[1, -1], [1, 0], [1, 0], [1, 1]]], float)
    >>> x, i, s, j, u = merged(seg, np.array([1, 0]), np.array([0.5, 1 / 3]),
    ...                        np.array([0, 1]), np.array([1 / 3, 0.5]), 3.0)
    >>> x.round(12).tolist(), i.tolist(), j.tolist()
    ([[1.0, 0.0]], [0], [1])
    """
    extent = np.broadcast_to(np.asarray(extent, dtype=np.float64), i.shape)
    curve = np.zeros(len(i), dtype=np.intp) if curve is None else curve
    swap = (j < i) | ((j == i) & (u < s))
    i, j = np.where(swap, j, i), np.where(swap, i, j)
    s, u = np.where(swap, u, s), np.where(swap, s, u)
    order = np.lexsort((s, i))
    i, s, j, u, extent, curve = i[order], s[order], j[order], u[order], extent[order], curve[order]
    x = positions(segments, i, s)
    cell = np.round(x / (MERGE * extent)[:, None])
    _, first = np.unique(np.column_stack([curve, cell]), axis=0, return_index=True)
    keep = np.sort(first)
    x, i, s, j, u, extent, curve = (x[keep], i[keep], s[keep], j[keep], u[keep], extent[keep],
                                    curve[keep])  # fmt: skip
    bar = _bars(segments, i, s, j, u, extent)
    wide = np.flatnonzero(bar > MERGE * extent)
    if len(wide):
        by_x = np.argsort(x[:, 0], kind="stable")
        xs = x[by_x, 0]
        lo = np.searchsorted(xs, x[wide, 0] - bar[wide], "left")
        owner, rank = expand(np.searchsorted(xs, x[wide, 0] + bar[wide], "right") - lo)
        q, p = wide[owner], by_x[lo[owner] + rank]
        close = (p != q) & (curve[p] == curve[q]) & (np.hypot(*(x[p] - x[q]).T) <= bar[q])
        drop = np.zeros(len(x), dtype=bool)
        drop[np.maximum(p, q)[close]] = True  # the later of the two in (i, s) order
        x, i, s, j, u = x[~drop], i[~drop], s[~drop], j[~drop], u[~drop]
    return x, i, s, j, u
