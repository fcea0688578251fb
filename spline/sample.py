"""Polylines on Bezier segments: uniform in ``s``, equal arc length, or adaptive.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` the segment
parameter, ``n`` samples per segment, ``D`` the arc-length spacing, ``tol``
the flattening tolerance.  Every polyline records the ``(segment, s)`` of each
point; the last point is ``(k - 1, 1)``, the end of the curve, so a closed
curve's polyline ends at its first point.  Points are evaluated in the
Bernstein form, a convex combination of the control points.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cached_property
from numbers import Integral
from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from .bezier import bernstein
from .errors import SplineError
from .length import locate, tabulate
from .parallel import each_block
from .points import HUGE, Array, Index, checked_curve, positive, segments_array

ROWS = 1024  # segments per matrix product in per_segment
TASK = 16 * ROWS  # segments per task of the thread pool
MAX_POINTS = 2 * 10**7  # about 3.5 GB at the peak of `cardinal sample`: refuse more


class Polyline:
    """Sampled points ``(N, 2)`` with their ``segment`` ``(N,)`` and ``s`` ``(N,)``.

    ``segment`` and ``s`` may be computed on first use (uniform sampling:
    they are as large as the points, and writing them would double its time).
    """

    def __init__(
        self,
        points: Array,
        segment: Index | None = None,
        s: Array | None = None,
        *,
        located: Callable[[], tuple[Index, Array]] | None = None,
    ) -> None:
        self.points = points
        if located is None:
            assert segment is not None and s is not None
            self.__dict__["_located"] = (segment, s)
        else:
            self._locate = located

    @cached_property
    def _located(self) -> tuple[Index, Array]:
        return self._locate()

    @property
    def segment(self) -> Index:
        """Index of the segment of every point."""
        return self._located[0]

    @property
    def s(self) -> Array:
        """Parameter ``s`` in [0, 1] of every point in its segment."""
        return self._located[1]


def positions(segments: Array, index: Index, s: Array) -> Array:
    """Points ``(q, 2)`` of segment ``index[j]`` at ``s[j]`` (trusted input).

    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 3]]], dtype=float)
    >>> positions(seg, np.array([0, 0]), np.array([0.0, 1.0])).tolist()
    [[0.0, 0.0], [3.0, 3.0]]
    """
    b = bernstein(s)
    out: Array = b[:, :1] * segments[index, 0]
    for j in (1, 2, 3):
        out += b[:, j : j + 1] * segments[index, j]
    return out


def _count(n: int, name: str) -> None:
    if n > MAX_POINTS:
        raise SplineError(f"`{name}` asks for {n} points, more than the limit {MAX_POINTS}")


def per_segment(segments: ArrayLike, n: int) -> Polyline:
    """``n`` samples per segment at ``s = j / n``: ``k n + 1`` points.

    One matrix product: ``(k, 8)`` control points times the ``(8, 2n)``
    Bernstein matrix ``kron(B^T, I_2)``, written straight into the output, in
    tasks of :data:`TASK` segments that also check their part of the input
    (the full door, :func:`checked_curve`, runs only when one finds a problem).

    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]], [[3, 0], [4, 0], [5, 0], [6, 0]]])
    >>> line = per_segment(seg, 2)
    >>> line.points[:, 0].tolist(), line.segment.tolist(), line.s.tolist()
    ([0.0, 1.5, 3.0, 4.5, 6.0], [0, 0, 1, 1, 1], [0.0, 0.5, 0.0, 0.5, 1.0])
    """
    p = segments_array(segments)
    if not isinstance(n, Integral) or isinstance(n, bool) or n < 1:
        raise SplineError(f"`n` must be an integer >= 1, got {n!r}")
    k, n = len(p), int(n)
    _count(k * n + 1, "n")
    s = np.arange(n) / n
    basis = np.kron(bernstein(s).T, np.eye(2))
    points = np.empty((k * n + 1, 2))
    rows, out = p.reshape(k, 8), points[:-1].reshape(k, 2 * n)
    tasks = range(0, k, TASK)
    plain = np.zeros(len(tasks), dtype=bool)

    def task(lo: int) -> None:
        hi = min(lo + TASK, k)
        # the door, per task: in range (NaN fails) and joined exactly to the next
        block = rows[lo:hi]
        inside = bool(-HUGE <= block.min() and block.max() <= HUGE)
        nxt = min(hi + 1, k)
        plain[lo // TASK] = inside and np.array_equal(p[lo + 1 : nxt, 0], p[lo : nxt - 1, 3])
        # blocks stay under OpenBLAS's threading threshold: threaded, this
        # small product runs about three times slower on a busy machine
        for a in range(lo, hi, ROWS):
            np.matmul(rows[a : a + ROWS], basis, out=out[a : a + ROWS])

    each_block(task, tasks)
    if not plain.all():  # the whole door: its exact message, or joins within rounding
        checked_curve(p)
    points[-1] = p[-1, 3]
    return Polyline(points, located=lambda: _uniform_located(k, n))


def per_segment_set(segments: ArrayLike, offsets: ArrayLike, n: int) -> list[Polyline]:
    """:func:`per_segment` of every curve of a set, in one product: curve ``j`` is
    ``segments[offsets[j]:offsets[j + 1]]``, its polyline ``k_j n + 1`` points.

    The points are :func:`per_segment`'s, bit for bit: each curve's rows times
    the Bernstein matrix in the same products (BLAS may round a product of one
    row otherwise than a batch, so the shapes are kept); the set saves the
    door, the basis and the Polyline set-up per curve.  A set that fails the
    door (a curve not joined, a coordinate out of range) or passes
    :data:`MAX_POINTS` in all is sampled curve by curve, which gives the first
    curve's exact refusal.

    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]], [[5, 5], [6, 5], [7, 5], [8, 5]]])
    >>> [line.points[:, 0].tolist() for line in per_segment_set(seg, [0, 1, 2], 2)]
    [[0.0, 1.5, 3.0], [5.0, 6.5, 8.0]]
    """
    p = segments_array(segments)
    o = np.asarray(offsets, dtype=np.intp)
    if not isinstance(n, Integral) or isinstance(n, bool) or n < 1:
        raise SplineError(f"`n` must be an integer >= 1, got {n!r}")
    k, n, m = len(p), int(n), len(o) - 1
    if o.ndim != 1 or m < 1 or o[0] != 0 or o[-1] != k or (np.diff(o) < 1).any():
        raise SplineError("`offsets` must rise from 0 to the number of segments, every curve one")
    joined = p[1:, 0] == p[:-1, 3]
    joined[o[1:-1] - 1] = True  # no join between curves
    if not (-HUGE <= p.min() and p.max() <= HUGE and joined.all()) or k * n + m > MAX_POINTS:
        return [per_segment(p[o[j] : o[j + 1]], n) for j in range(m)]
    basis = np.kron(bernstein(np.arange(n) / n).T, np.eye(2))
    rows = p.reshape(k, 8)
    sizes = np.diff(o)
    lines: list[Polyline | None] = [None] * m
    # the curves of one size, at most ROWS segments, in one batched product: per curve the
    # (k, 8) times (8, 2n) product per_segment makes, the same bits (a test)
    for size in np.unique(sizes[sizes <= ROWS]).tolist():
        members = np.flatnonzero(sizes == size)
        batch = max(1, _BATCH // size)
        for cut in range(0, len(members), batch):
            some = members[cut : cut + batch]
            points = np.empty((len(some), size * n + 1, 2))
            out = points[:, :-1].reshape(len(some), size, 2 * n)  # a view: rows of 2n
            assert not out.flags.owndata
            np.matmul(rows[o[some, None] + np.arange(size)], basis, out=out)
            points[:, -1] = p[o[some] + size - 1, 3]
            located = lambda kj=size: _uniform_located(kj, n)  # noqa: E731
            for c, j in enumerate(some.tolist()):
                lines[j] = Polyline(points[c], located=located)
    for j in np.flatnonzero(sizes > ROWS).tolist():  # in blocks of ROWS, as per_segment
        lo, hi = int(o[j]), int(o[j + 1])
        points = np.empty(((hi - lo) * n + 1, 2))
        out = points[:-1].reshape(hi - lo, 2 * n)
        for a in range(lo, hi, ROWS):
            b = min(a + ROWS, hi)
            np.matmul(rows[a:b], basis, out=out[a - lo : b - lo])
        points[-1] = p[hi - 1, 3]
        lines[j] = Polyline(points, located=lambda kj=hi - lo: _uniform_located(kj, n))
    return cast(list[Polyline], lines)


_BATCH = 1 << 16  # segments of curves of one size sampled in one product: bounded temporaries


def _uniform_located(k: int, n: int) -> tuple[Index, Array]:
    """``(segment, s)`` of :func:`per_segment`'s ``k n + 1`` points."""
    segment = np.empty(k * n + 1, dtype=np.intp)
    segment[:-1].reshape(k, n)[:] = np.arange(k)[:, None]
    segment[-1] = k - 1
    ss = np.empty(k * n + 1)
    ss[:-1].reshape(k, n)[:] = np.arange(n) / n
    ss[-1] = 1.0
    return segment, ss


_POINTS = 1 << 16  # points per block of the non-uniform samplings: temporaries stay small


def _ended(p: Array, index: Index, s: Array) -> Polyline:
    """The polyline through ``(index, s)``, then the curve's end ``(k - 1, 1)``.

    ``index`` and ``s`` have room for the end already (their last entry is
    set here); the points are evaluated in blocks, into one output.
    """
    index[-1], s[-1] = len(p) - 1, 1.0
    points = np.empty((len(index), 2))

    def task(lo: int) -> None:
        hi = lo + _POINTS
        points[lo:hi] = positions(p, index[lo:hi], s[lo:hi])

    each_block(task, range(0, len(index), _POINTS))
    points[-1] = p[-1, 3]
    return Polyline(points, index, s)


def by_spacing(segments: ArrayLike, spacing: float) -> Polyline:
    """Points at arc length ``0, D, 2D, ...`` from the start, then the end.

    The remainder: the last point is always the curve's end, so the final
    interval is in ``(0, D]`` (a remainder below ``1e-9 D`` is absorbed by the
    previous interval rather than making a near-duplicate point).

    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]]], dtype=float)
    >>> by_spacing(seg, 1.25).points[:, 0].round(12).tolist()
    [0.0, 1.25, 2.5, 3.0]
    """
    step = positive(spacing, "spacing")
    p = checked_curve(segments)
    table = tabulate(p)
    total = float(table.cum[-1])
    ratio = (total - 1e-9 * step) / step
    if not ratio < MAX_POINTS:
        raise SplineError(
            f"`spacing` {step!r} asks for {ratio:.3g} points, more than the limit {MAX_POINTS}"
        )
    count = max(int(np.ceil(ratio)), 1)
    index, s = np.empty(count + 1, dtype=np.intp), np.empty(count + 1)

    def task(lo: int) -> None:
        # NB: located in blocks, the arc lengths and the Newton steps stay small
        hi = min(lo + _POINTS, count)
        index[lo:hi], s[lo:hi] = locate(table, np.minimum(step * np.arange(lo, hi), total))

    each_block(task, range(0, count, _POINTS))
    index[0], s[0] = 0, 0.0
    return _ended(p, index, s)


def piece_counts(segments: Array, tol: float | Array) -> Array:
    """Uniform pieces per segment ``(k,)`` for a chord distance ``<= tol`` (trusted).

    On a piece of parameter length ``1/m`` the curve leaves its chord by at
    most ``max|B''| / (8 m^2)``; ``B''`` is linear, so its maximum is at an
    end: ``6 |p0 - 2 c1 + c2|`` or ``6 |c1 - 2 c2 + p1|``.

    >>> piece_counts(np.array([[[0, 0], [1, 1], [2, 1], [3, 0]]], dtype=float), 0.01).tolist()
    [9.0]
    """
    a = segments[:, 0] - 2.0 * segments[:, 1] + segments[:, 2]
    b = segments[:, 1] - 2.0 * segments[:, 2] + segments[:, 3]
    top = 6.0 * np.maximum(np.hypot(a[:, 0], a[:, 1]), np.hypot(b[:, 0], b[:, 1]))
    with np.errstate(over="ignore"):
        m: Array = np.maximum(np.ceil(np.sqrt(top / (8.0 * tol)) * (1.0 + 1e-12)), 1.0)
    return m


def flatten(segments: ArrayLike, tolerance: float) -> Polyline:
    """Adaptive polyline within ``tolerance`` of the exact curve (guaranteed).

    Segment ``i`` gets ``m_i = ceil(sqrt(max|B_i''| / (8 tol)))`` uniform
    pieces (:func:`piece_counts`), so the count grows like ``tol^(-1/2)``.  The
    bound holds both ways (curve to polyline and back), up to rounding of
    the coordinates.

    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]]], dtype=float)
    >>> flatten(seg, 0.1).points.tolist()
    [[0.0, 0.0], [3.0, 0.0]]
    """
    tol = positive(tolerance, "tolerance")
    p = checked_curve(segments)
    m = piece_counts(p, tol)
    total = float(np.sum(m))
    if not total + 1 <= MAX_POINTS:
        raise SplineError(
            f"`tolerance` {tol!r} asks for {total + 1:.3g} points, more than the limit {MAX_POINTS}"
        )
    mi = m.astype(np.intp)
    count = int(mi.sum())
    index, s = np.empty(count + 1, dtype=np.intp), np.empty(count + 1)
    index[:-1] = np.repeat(np.arange(len(p)), mi)
    start = np.cumsum(mi) - mi

    def task(lo: int) -> None:
        hi = min(lo + _POINTS, count)
        i = index[lo:hi]
        s[lo:hi] = (np.arange(lo, hi) - start[i]) / m[i]

    each_block(task, range(0, count, _POINTS))
    return _ended(p, index, s)
