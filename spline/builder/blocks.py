"""The build's blocks: the base tangents once, then the natural solve a block at a time.

Notation as in :mod:`spline.builder.curve`.  Whole-array passes over a
million segments run from memory; blocks of :data:`BLOCK` segments keep their
temporaries in cache.  Blocks are independent (each writes its own slice), so
they run in a few threads (:func:`spline.parallel.each_block`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from ..parallel import each_block
from ..points import Array
from . import bias as _bias
from .tangents import tangent_pairs

Window = Callable[[Any, int, int], Any]


def ends_of(n: int, closed: bool, ends: str) -> tuple[Window, Window]:
    """Per-point values at the first and last points of segments ``lo:hi``.

    Slices, no copies; a closed curve's last block wraps around (the only
    small copy).
    """
    if closed:

        def ahead(a: Any, lo: int, hi: int) -> Any:
            return a[lo + 1 : hi + 1] if hi < n else np.concatenate([a[lo + 1 :], a[: hi + 1 - n]])

        return (lambda a, lo, hi: a[lo:hi]), ahead
    s = 1 if ends == "paper" else 0
    return (lambda a, lo, hi: a[s + lo : s + hi]), (lambda a, lo, hi: a[s + lo + 1 : s + hi + 1])


BLOCK = 32768  # segments per block: temporaries of 256 KB, which stay in the L3 cache


class Tangents(NamedTuple):
    """Every segment's base tangents ``(k, 2)`` (leaving, arriving) and the windows that
    give per-point values at each segment's first and last points."""

    leaving: Array
    arriving: Array
    first: Window
    last: Window


def base_tangents(p: Array, closed: bool, heuristic: str, ends: str, m: Array | None) -> Tangents:
    """The heuristic's tangents of the segments that are drawn (``paper`` ends: not the first
    and last)."""
    leaving, arriving = tangent_pairs(p, closed, heuristic, m)
    if not closed and ends == "paper":
        leaving, arriving = leaving[1:-1], arriving[1:-1]
    first, last = ends_of(len(p), closed, ends)
    return Tangents(leaving, arriving, first, last)


def solved(p: Array, tg: Tangents, lo: int, hi: int) -> tuple[Array, Array, _bias.Solved]:
    """Segments ``lo:hi``: their first and last points and the natural solve of their tangents."""
    q0, q1 = tg.first(p, lo, hi), tg.last(p, lo, hi)
    m0, m1 = tg.leaving[lo:hi], tg.arriving[lo:hi]
    dx, dy = q1[:, 0] - q0[:, 0], q1[:, 1] - q0[:, 1]
    # contiguous components: numpy's fast loops need unit strides
    m0x, m0y = np.ascontiguousarray(m0[:, 0]), np.ascontiguousarray(m0[:, 1])
    m1x, m1y = np.ascontiguousarray(m1[:, 0]), np.ascontiguousarray(m1[:, 1])
    return q0, q1, _bias.solve(dx, dy, m0x, m0y, m1x, m1y)


def each(k: int, one: Callable[[int, int], None]) -> None:
    """``one(lo, hi)`` for every block of :data:`BLOCK` of ``k`` segments, in a few threads
    (each block writes its own slice)."""
    each_block(lambda lo: one(lo, min(lo + BLOCK, k)), range(0, k, BLOCK))
