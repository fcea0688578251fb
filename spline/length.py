"""Arc length of Bezier segments and its inverse, cusps included.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` the segment
parameter, ``v`` the hodograph (velocity): ``B'(s)`` is the quadratic Bezier over
``3 (c1 - p0), 3 (c2 - c1), 3 (p1 - c2)``, stored as rows
``x0, x1, x2, y0, y1, y2`` ``(6, k)``, each segment's scaled by a power of two
to a maximum in [1/2, 1) (exact; no overflow or underflow in the squares).
Only differences of control points enter: a translation changes nothing.

Method.  With ``q = B'_x + i B'_y`` a complex quadratic, the speed is
``|B'(s)| = |q(s)| = |a| |s - r1| |s - r2|``: its only singularities are the
roots ``r`` of ``q`` (a cusp when ``r`` is real) and their conjugates.
Gauss-Legendre with 16 nodes on a piece converges like ``rho^-32``, ``rho``
the Bernstein ellipse of the piece through the nearest root.  A root with
``rho < 3`` on [0, 1] gets breakpoints ``c`` and ``c +- e 4^j``, with
``c = clip(Re r, 0, 1)`` and ``e = |r - c|``, so every piece keeps
``rho >= 3`` (error about 1e-15); for ``e < 1e-7`` the split at ``c`` alone
leaves an error ``O(e^2 log e)``, below 1e-13.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import SplineError

Array = NDArray[np.float64]
Index = NDArray[np.intp]

_X, _WX = np.polynomial.legendre.leggauss(16)
NODES, WEIGHTS = (_X + 1.0) / 2.0, _WX / 2.0  # Gauss-Legendre on [0, 1]
RHO_MIN = 3.0
D_NEGLECT = 1e-7
HUGE = 1e300  # coordinates beyond this could overflow the differences
_REACH = (RHO_MIN + 1.0 / RHO_MIN) / 4.0  # largest |z - 1/2| inside the ellipse
_LEVELS = 4.0 ** np.arange(12)  # D_NEGLECT * 4^12 > 1
_ROUNDS = 60
_BLOCK = 1 << 10  # columns per block: temporaries stay in L2
_GRID = 1 << 40
# (16, 3): a quadratic's Bernstein coefficients to its values at the nodes
_B2 = np.stack([(1.0 - NODES) ** 2, 2.0 * NODES * (1.0 - NODES), NODES**2], axis=1)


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


def checked_segments(segments: ArrayLike) -> Array:
    """The door for segments: finite float64 ``(k, 4, 2)``, ``k >= 1``, ``|x| <= 1e300``.

    >>> checked_segments([[[0, 0], [1, 0], [2, 0], [3, 0]]]).shape
    (1, 4, 2)
    """
    try:
        p = np.asarray(segments, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        text = repr(segments)[:60]
        raise SplineError(f"`segments` must be an array of numbers, got {text}") from exc
    if p.ndim != 3 or p.shape[1:] != (4, 2) or len(p) == 0:
        raise SplineError(f"`segments` must have shape (k, 4, 2) with k >= 1, got {p.shape}")
    if not (-HUGE <= p.min() and p.max() <= HUGE):  # NaN fails too
        at = tuple(int(i) for i in np.argwhere(~(np.abs(p) <= HUGE))[0])
        raise SplineError(f"`segments` must be finite and <= {HUGE:g}, got {p[at]!r} at {at}")
    return np.ascontiguousarray(p)


def _roots(v: Array) -> NDArray[np.complex128]:
    """Roots ``(2, k)`` of ``q = a s^2 + b s + c``, cancellation-free; inf/NaN if absent."""
    z0, z1, z2 = v[0] + 1j * v[3], v[1] + 1j * v[4], v[2] + 1j * v[5]
    a, b, c = z0 - 2.0 * z1 + z2, 2.0 * (z1 - z0), z0
    with np.errstate(all="ignore"):
        sq = np.sqrt(b * b - 4.0 * a * c)
        sq = np.where((b.conj() * sq).real < 0, -sq, sq)
        u = -0.5 * (b + sq)
        return np.stack([u / a, c / u])


def _rho(r: NDArray[np.complex128]) -> Array:
    """Bernstein ellipse parameter of [0, 1] through ``r`` (NaN for infinite ``r``)."""
    with np.errstate(all="ignore"):
        z = 2.0 * r - 1.0
        w = np.sqrt(z * z - 1.0)
        rho: Array = np.maximum(np.abs(z + w), np.abs(z - w))
    return rho


def _suspects(v: Array) -> Index:
    """Segments whose ``q`` may vanish inside the ``rho = 3`` ellipse.

    ``|q(z)| >= |q(1/2)| - |q'(1/2)| R - |a| R^2`` with ``R`` the ellipse's
    reach from ``1/2``: a positive bound rules out a root, in real arithmetic.
    """
    x, y = v[:3], v[3:]
    mid = np.hypot(x[0] + 2.0 * x[1] + x[2], y[0] + 2.0 * y[1] + y[2]) / 4.0
    slope = np.hypot(x[2] - x[0], y[2] - y[0])
    bend = np.hypot(x[0] - 2.0 * x[1] + x[2], y[0] - 2.0 * y[1] + y[2])
    return np.flatnonzero(mid <= 1.01 * (slope * _REACH + bend * _REACH**2))


def _cuts(v: Array) -> tuple[Index, Array]:
    """Interior breakpoints ``(owner, s)``, sorted by owner then ``s``, no repeats."""
    suspect = _suspects(v)
    r = _roots(v[:, suspect]).ravel()
    owner = np.tile(suspect, 2)
    near = _rho(r) < RHO_MIN
    owner, r = owner[near], r[near]
    c = np.clip(r.real, 0.0, 1.0)
    gap = np.abs(r - c)
    graded = gap >= D_NEGLECT
    steps = (gap[graded, None] * _LEVELS).ravel()
    cg = np.repeat(c[graded], len(_LEVELS))
    og = np.repeat(owner[graded], len(_LEVELS))
    cuts = np.concatenate([c, cg + steps, cg - steps])
    who = np.concatenate([owner, og, og])
    # one int64 sort key: owner, then s rounded to 2^-40 (a mesh needs no more)
    grid = np.round(np.clip(cuts, 0.0, 1.0) * _GRID).astype(np.int64)
    inside = (grid > 0) & (grid < _GRID)
    key = np.sort((who[inside] << 40) + grid[inside])
    key = key[np.r_[True, key[1:] != key[:-1]][: len(key)]]
    return key >> 40, (key & (_GRID - 1)) / _GRID


def blossoms(v: Array, owner: Index, a: Array, b: Array) -> Array:
    """Hodograph rows ``(6, q)`` of segment ``owner`` restricted to ``[a, b]``.

    They are the blossoms ``B'(a, a), B'(a, b), B'(b, b)`` of the quadratic
    ``B'``: on ``[a, b]``, ``B'(a + (b - a) u)`` is the Bezier over them in ``u``.

    >>> v = np.array([[3.0], [0.0], [-3.0], [0.0], [3.0], [0.0]])
    >>> blossoms(v, np.array([0]), np.array([0.0]), np.array([0.5])).ravel().tolist()
    [3.0, 1.5, 0.0, 0.0, 1.5, 1.5]
    """
    g = v[:, owner]
    ua, ub = 1.0 - a, 1.0 - b
    w = [(ua * ua, 2.0 * ua * a, a * a), (ua * ub, ua * b + a * ub, a * b)]
    w.append((ub * ub, 2.0 * ub * b, b * b))
    e = np.empty((6, len(a)))
    for j, (w0, w1, w2) in enumerate(w):
        e[j] = w0 * g[0] + w1 * g[1] + w2 * g[2]
        e[j + 3] = w0 * g[3] + w1 * g[4] + w2 * g[5]
    return e


def speed_integrals(e: Array) -> Array:
    """``int_0^1 |sum_j b_j(u) e_j| du`` ``(q,)`` for hodograph rows ``e`` ``(6, q)``.

    16-node Gauss-Legendre; node velocities ``(16, 3) @ (3, q)`` per coordinate.

    >>> speed_integrals(np.array([[3.0]] * 3 + [[4.0]] * 3)).round(12).tolist()
    [5.0]
    """
    x, y = _B2 @ e[:3], _B2 @ e[3:]
    x *= x
    y *= y
    x += y
    out: Array = WEIGHTS @ np.sqrt(x, out=x)
    return out


def integrals(v: Array, owner: Index, a: Array, b: Array) -> tuple[Array, Array]:
    """``int_a^b |B'(s)| ds`` and the end speed ``|B'(b)|``, both ``(q,)`` (trusted input).

    Blocks of columns keep the temporaries in cache.

    >>> v = np.array([[3.0], [3.0], [3.0], [0.0], [0.0], [0.0]])  # x = 3 s
    >>> [x.tolist() for x in integrals(v, np.array([0]), np.array([0.5]), np.array([1.0]))]
    [[1.5], [3.0]]
    """
    out, end = np.empty(len(a)), np.empty(len(a))
    for i in range(0, len(a), _BLOCK):
        j = slice(i, i + _BLOCK)
        e = blossoms(v, owner[j], a[j], b[j])
        out[j] = (b[j] - a[j]) * speed_integrals(e)
        end[j] = np.hypot(e[2], e[5])
    return out, end


def arc_table(segments: ArrayLike) -> ArcTable:
    """Validate ``segments`` and cut them into Gauss pieces with their lengths.

    >>> arc_table([[[0, 0], [1, 1], [0, 1], [1, 0]]]).lo.tolist()  # a cusp at s = 1/2
    [0.0, 0.5]
    """
    return tabulate(checked_segments(segments))


def tabulate(p: Array) -> ArcTable:
    """Kernel of :func:`arc_table` for validated segments ``(k, 4, 2)``."""
    k = len(p)
    v = 3.0 * np.diff(p, axis=1).transpose(2, 1, 0).reshape(6, k)
    scale = np.frexp(np.abs(v).max(axis=0))[1].astype(np.intp)
    v = np.ascontiguousarray(np.ldexp(v, -scale))
    who, cuts = _cuts(v)
    count = np.bincount(who, minlength=k)
    first = np.zeros(k + 1, dtype=np.intp)
    np.cumsum(count + 1, out=first[1:])
    owner = np.repeat(np.arange(k), count + 1)
    lo, hi = np.zeros(first[-1]), np.ones(first[-1])
    cut_first = np.cumsum(count) - count
    at = first[who] + np.arange(len(cuts)) - cut_first[who]
    hi[at], lo[at + 1] = cuts, cuts
    piece = np.ldexp(integrals(v, owner, lo, hi)[0], scale[owner])
    seg = np.add.reduceat(piece, first[:-1])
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
