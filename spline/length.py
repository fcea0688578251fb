"""Arc length of Bezier segments and its inverse, cusps included.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` the segment
parameter, ``v`` the hodograph rows of :mod:`spline.quadrature`.  Only
differences of control points enter: a translation changes nothing.

The quadrature (16-point Gauss-Legendre on pieces cut at the speed's
near-roots, about 1e-15 per piece) is :mod:`spline.quadrature`'s; this module
tabulates the pieces of a curve (:class:`ArcTable`) and inverts the running
length by Newton steps inside a bisection bracket.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .errors import SplineError
from .points import Array, Index, checked_segments
from .quadrature import blossoms, cuts, hodograph, integrals, whole_integrals

if TYPE_CHECKING:
    from .analysis.shape import Shape


_ROUNDS = 60


class ArcTable(NamedTuple):
    """Segments cut into Gauss pieces, with their arc lengths.

    Piece ``j`` is ``[lo[j], hi[j]]`` of segment ``owner[j]``, of length
    ``piece[j]``; segment ``i`` owns pieces ``first[i]:first[i+1]`` and has
    length ``segment[i]``; ``cum`` ``(k+1,)`` runs over segments.  ``v`` is
    the hodograph of segment ``i`` times ``2^-scale[i]``.
    """

    v: Array
    scale: Index
    owner: Index
    lo: Array
    hi: Array
    first: Index
    piece: Array
    segment: Array
    cum: Array


def arc_table(segments: ArrayLike) -> ArcTable:
    """Validate ``segments`` and cut them into Gauss pieces with their lengths.

    >>> arc_table([[[0, 0], [1, 1], [0, 1], [1, 0]]]).lo.tolist()  # a cusp at s = 1/2
    [0.0, 0.5]
    """
    return tabulate(checked_segments(segments))


def tabulate(p: Array) -> ArcTable:
    """Kernel of :func:`arc_table` for validated segments ``(k, 4, 2)``."""
    return _table(*hodograph(p[:, :, 0].T, p[:, :, 1].T))


def shape_length(sh: Shape) -> float:
    """:func:`length` of segments already analysed (:class:`~spline.analysis.shape.Shape`).

    >>> from spline.analysis.shape import shape_of
    >>> round(shape_length(shape_of(np.array([[[0, 0], [1, 1], [0, 1], [1, 0]]], float))), 12)
    1.828427124746
    """
    return float(np.cumsum(_each(*hodograph(sh.x, sh.y)))[-1])


_RANKS = 64  # curves of at most this many segments are summed together, a rank at a time


def shape_lengths(sh: Shape, offsets: Index) -> Array:
    """:func:`shape_length` of each curve of a set, ``(m,)``: curve ``c`` owns segments
    ``offsets[c]:offsets[c + 1]`` (at least one); the same numbers (each curve's segment
    lengths added in order, as :func:`numpy.cumsum` adds them).

    >>> from spline.analysis.shape import shape_of
    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]], [[5, 5], [5, 6], [5, 7], [5, 9]]], float)
    >>> shape_lengths(shape_of(seg), np.array([0, 1, 2])).round(12).tolist()
    [3.0, 4.0]
    """
    seg = _each(*hodograph(sh.x, sh.y))
    start = np.asarray(offsets[:-1], dtype=np.intp)
    count = np.diff(offsets)
    out = np.zeros(len(start))
    # short curves a rank at a time, all together; long ones one by one
    short = np.flatnonzero(count <= _RANKS)
    for r in range(int(count[short].max(initial=0))):
        live = short[count[short] > r]
        out[live] += seg[start[live] + r]
    for c in np.flatnonzero(count > _RANKS).tolist():
        out[c] = np.cumsum(seg[start[c] : start[c] + count[c]])[-1]
    return out


class _Lengths(NamedTuple):
    """Segment lengths ``(k,)``, cuts per segment ``(k,)``, and the pieces of the
    segments with cuts: ``owner``, ``lo``, ``hi``, ``piece`` in segment order."""

    segment: Array
    cuts: Index
    owner: Index
    lo: Array
    hi: Array
    piece: Array


_SEGMENTS = 1 << 14  # segments whose lengths are integrated together: bounded temporaries


def _each(v: Array, scale: Index) -> Array:
    """The segment lengths of :func:`_lengths`, ``_SEGMENTS`` segments at a time (each
    segment's length is its own: the same numbers, without the pieces of every segment
    at once; a scribble of a million points has ten million)."""
    k = v.shape[1]
    if k <= _SEGMENTS:
        return _lengths(v, scale).segment
    out = np.empty(k)
    for lo in range(0, k, _SEGMENTS):
        hi = min(lo + _SEGMENTS, k)
        out[lo:hi] = _lengths(np.ascontiguousarray(v[:, lo:hi]), scale[lo:hi]).segment
    return out


def _lengths(v: Array, scale: Index) -> _Lengths:
    """Lengths from hodograph rows ``v`` ``(6, k)`` scaled by ``2^-scale``.

    Segments with no cut are integrated whole, straight from ``v``; the others
    piece by piece through their blossoms, summed in order.
    """
    k = v.shape[1]
    who, at_s = cuts(v)
    count = np.bincount(who, minlength=k)
    split = np.flatnonzero(count)
    n_cuts = count[split]
    owner = np.repeat(split, n_cuts + 1)
    first = np.cumsum(n_cuts + 1) - (n_cuts + 1)
    lo, hi = np.zeros(len(owner)), np.ones(len(owner))
    # cuts come sorted by owner: cut r of a segment ends its piece r
    at = np.repeat(first - (np.cumsum(n_cuts) - n_cuts), n_cuts) + np.arange(len(at_s))
    hi[at], lo[at + 1] = at_s, at_s
    piece = integrals(v, owner, lo, hi)[0]
    whole = count == 0
    seg = np.empty(k)
    seg[whole] = whole_integrals(v[:, whole])
    if scale.any():
        piece = np.ldexp(piece, scale[owner])
        seg[whole] = np.ldexp(seg[whole], scale[whole])
    if len(split):
        seg[split] = np.add.reduceat(piece, first)
    return _Lengths(seg, count, owner, lo, hi, piece)


def _table(v: Array, scale: Index) -> ArcTable:
    """The pieces of hodograph rows ``v`` ``(6, k)`` scaled by ``2^-scale``, and their lengths."""
    seg, count, _, split_lo, split_hi, split_piece = _lengths(v, scale)
    k = len(seg)
    first = np.zeros(k + 1, dtype=np.intp)
    np.cumsum(count + 1, out=first[1:])
    owner = np.repeat(np.arange(k), count + 1)
    lo, hi, piece = np.zeros(first[-1]), np.ones(first[-1]), np.empty(first[-1])
    whole = count == 0
    piece[first[:-1][whole]] = seg[whole]
    at = np.flatnonzero(count[owner])
    lo[at], hi[at], piece[at] = split_lo, split_hi, split_piece
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    return ArcTable(v, scale, owner, lo, hi, first, piece, seg, cum)


def segment_lengths(segments: ArrayLike) -> Array:
    """Arc length ``(k,)`` of each segment, ``int_0^1 |B'(s)| ds``, to about 1e-13.

    >>> segment_lengths([[[0, 0], [1, 0], [2, 0], [3, 0]], [[0, 0], [0, 0], [0, 0], [3, 4]]])
    array([3., 5.])
    """
    return arc_table(segments).segment


def cumulative(segments: ArrayLike) -> Array:
    """Running arc length ``(k+1,)``: ``0``, then ``L_0``, ``L_0 + L_1``, ...

    >>> line = [[[0, 0], [1, 0], [2, 0], [3, 0]], [[3, 0], [3, 1], [3, 2], [3, 3]]]
    >>> cumulative(line).round(12).tolist()
    [0.0, 3.0, 6.0]
    """
    return arc_table(segments).cum


def length(segments: ArrayLike) -> float:
    """Total arc length, ``cumulative(segments)[-1]``.

    >>> round(length([[[0, 0], [1, 1], [0, 1], [1, 0]]]), 12)  # a cusp: 2 sqrt(2) - 1
    1.828427124746
    """
    return float(arc_table(segments).cum[-1])


def parameter_at_length(segments: ArrayLike, lengths: ArrayLike) -> tuple[Index, Array]:
    """The ``(index, s)`` pairs ``(q,)`` at arc lengths ``lengths`` from the start.

    Solves ``cum[i] + int_0^s |B_i'| = L`` by Newton steps kept inside a
    bisection bracket, within the Gauss piece holding ``L``.  ``lengths`` must
    lie in ``[0, length]`` (1e-9 relative slack, clipped); the total maps to
    ``(k - 1, 1)``.

    >>> index, s = parameter_at_length([[[0, 0], [1, 0], [2, 0], [3, 0]]] * 2, [1.5, 4.5])
    >>> index.tolist(), s.round(12).tolist()
    ([0, 1], [0.5, 0.5])
    """
    table = arc_table(segments)
    try:
        target = np.atleast_1d(np.asarray(lengths, dtype=np.float64))
    except (TypeError, ValueError) as exc:
        text = repr(lengths)[:60]
        raise SplineError(f"`lengths` must be an array of numbers, got {text}") from exc
    total = table.cum[-1]
    slack = 1e-9 * total
    bad = ~((target >= -slack) & (target <= total + slack))
    if target.ndim != 1 or bad.any():
        what = f"shape {target.shape}" if target.ndim != 1 else repr(target[bad][0])
        raise SplineError(f"`lengths` must be a (q,) array in [0, {total!r}], got {what}")
    return locate(table, np.clip(target, 0.0, total))


def locate(table: ArcTable, target: Array) -> tuple[Index, Array]:
    """Kernel of :func:`parameter_at_length`: ``target`` ``(q,)`` in ``[0, total]``."""
    k = len(table.segment)
    i = np.clip(np.searchsorted(table.cum, target, side="right") - 1, 0, k - 1)
    rem = target - table.cum[i]
    gp = np.concatenate([[0.0], np.cumsum(table.piece)])
    base = gp[table.first[i]]
    p = np.searchsorted(gp, base + rem, side="right") - 1
    p = np.clip(p, table.first[i], table.first[i + 1] - 1)
    r = np.clip(rem - (gp[p] - base), 0.0, table.piece[p])
    s = _newton(table, p, r)
    s = np.where(rem >= table.segment[i], 1.0, s)
    return i.astype(np.intp), s


def _newton(table: ArcTable, p: Index, r: Array) -> Array:
    """``s`` in piece ``p`` with ``int_lo^s |B'| = r``: Newton inside a bisection bracket."""
    owner, a = table.owner[p], table.lo[p]
    unit = -table.scale[owner]  # work in the scaled hodograph's units
    piece, r = np.ldexp(table.piece[p], unit), np.ldexp(r, unit)
    lo, hi = a.copy(), table.hi[p].copy()
    s = lo + (hi - lo) * _guess(table.v, owner, lo, hi, r, piece)
    tol = 1e-15 * np.ldexp(table.segment[owner], unit)
    live = np.flatnonzero(piece > 0)
    for _ in range(_ROUNDS):
        sl, al = s[live], a[live]
        part, speed = integrals(table.v, owner[live], al, sl)
        f = part - r[live]
        lo[live] = np.where(f <= 0, sl, lo[live])
        hi[live] = np.where(f >= 0, sl, hi[live])
        with np.errstate(all="ignore"):
            step = sl - f / speed
        inside = (step > lo[live]) & (step < hi[live])
        going = (np.abs(f) > tol[live]) & (hi[live] - lo[live] > 1e-16)
        s[live] = np.where(going, np.where(inside, step, 0.5 * (lo[live] + hi[live])), sl)
        live = live[going]
        if len(live) == 0:
            break
    return s


def _guess(v: Array, owner: Index, a: Array, b: Array, r: Array, piece: Array) -> Array:
    """Fraction of ``[a, b]`` where the length ``r`` of ``piece`` is reached, speed linear.

    With end speeds ``va``, ``vb`` and ``f = r / piece``: the root of
    ``(vb - va) x^2 / 2 + va x = f (va + vb) / 2``, cancellation-free.
    """
    va, vb = (np.hypot(*blossoms(v, owner, x, x)[[2, 5]]) for x in (a, b))
    with np.errstate(all="ignore"):
        f = np.where(piece > 0, r / piece, 0.0)
        x = f * (va + vb) / (va + np.sqrt((1.0 - f) * va * va + f * vb * vb))
    return np.where(np.isfinite(x), np.clip(x, 0.0, 1.0), f)
