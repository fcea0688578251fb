"""Gauss-Legendre quadrature of the speed ``|B'(s)|``, cut where the speed nearly vanishes.

Notation: ``v`` the hodograph (velocity): ``B'(s)`` is the quadratic Bezier
over ``3 (c1 - p0), 3 (c2 - c1), 3 (p1 - c2)``, stored as rows
``x0, x1, x2, y0, y1, y2`` ``(6, k)``, each segment's scaled by a power of two
to a maximum in [1/2, 1) (exact; no overflow or underflow in the squares) or,
when every segment's maximum lies within ``2^+-SAFE`` (no square can leave
the normal range either way), not scaled at all: the same numbers.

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

import numpy as np
from numpy.typing import NDArray

from .points import Array, Index

_X, _WX = np.polynomial.legendre.leggauss(16)
NODES, WEIGHTS = (_X + 1.0) / 2.0, _WX / 2.0  # Gauss-Legendre on [0, 1]
RHO_MIN = 3.0
D_NEGLECT = 1e-7
SAFE = 200  # unscaled when every segment's largest |v| is within 2^+-SAFE
_REACH = (RHO_MIN + 1.0 / RHO_MIN) / 4.0  # largest |z - 1/2| inside the ellipse
_LEVELS = 4.0 ** np.arange(12)  # D_NEGLECT * 4^12 > 1
_BLOCK = 1 << 10  # columns per block: temporaries stay in L2
_GRID = 1 << 40
# (16, 3): a quadratic's Bernstein coefficients to its values at the nodes
_B2 = np.stack([(1.0 - NODES) ** 2, 2.0 * NODES * (1.0 - NODES), NODES**2], axis=1)


def hodograph(x: Array, y: Array) -> tuple[Array, Index]:
    """Scaled hodograph rows ``v`` ``(6, k)`` and the exponents ``scale`` ``(k,)``.

    ``x``, ``y`` are the control points' rows ``(4, k)``; the hodograph of
    segment ``i`` is ``v[:, i] * 2^scale[i]``.

    >>> x, y = np.array([[0.0], [1.0], [2.0], [3.0]]), np.zeros((4, 1))
    >>> v, scale = hodograph(x, y)
    >>> v[:, 0].tolist(), scale.tolist()
    ([3.0, 3.0, 3.0, 0.0, 0.0, 0.0], [0])
    """
    k = x.shape[1]
    v = np.empty((6, k))
    np.subtract(x[1:], x[:-1], out=v[:3])
    np.subtract(y[1:], y[:-1], out=v[3:])
    v *= 3.0
    top = np.abs(v[0])
    for row in v[1:]:
        np.maximum(top, np.abs(row), out=top)
    positive = top[top > 0]
    if not len(positive) or (positive.min() >= 2.0**-SAFE and positive.max() <= 2.0**SAFE):
        return v, np.zeros(k, dtype=np.intp)
    scale = np.frexp(top)[1].astype(np.intp)
    return np.ascontiguousarray(np.ldexp(v, -scale)), scale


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
    reach from ``1/2``: a positive bound rules out a root, in real arithmetic
    (with a 1% margin for the rounding of the magnitudes).
    """
    x0, x1, x2, y0, y1, y2 = v
    mx, my = x0 + x2, y0 + y2
    bx, by = mx - 2.0 * x1, my - 2.0 * y1
    mx += 2.0 * x1
    my += 2.0 * y1
    mx *= mx
    my *= my
    mx += my
    mid = np.sqrt(mx, out=mx)
    mid *= 0.25
    sx, sy = x2 - x0, y2 - y0
    sx *= sx
    sy *= sy
    sx += sy
    reach = np.sqrt(sx, out=sx)
    reach *= _REACH
    bx *= bx
    by *= by
    bx += by
    bend = np.sqrt(bx, out=bx)
    reach += bend * _REACH**2
    reach *= 1.01
    return np.flatnonzero(mid <= reach)


def cuts(v: Array) -> tuple[Index, Array]:
    """Interior breakpoints ``(owner, s)``, sorted by owner then ``s``, no repeats."""
    suspect = _suspects(v)
    r = _roots(v[:, suspect]).ravel()
    owner = np.tile(suspect, 2)
    near = _rho(r) < RHO_MIN
    owner, r = owner[near], r[near]
    c = np.clip(r.real, 0.0, 1.0)
    gap = np.abs(r - c)
    graded = gap >= D_NEGLECT
    steps = gap[graded, None] * _LEVELS
    # a step of 1 or more puts both c +- step outside (0, 1): only shorter ones
    short = steps < 1.0
    steps = steps[short]
    cg = np.broadcast_to(c[graded, None], short.shape)[short]
    og = np.broadcast_to(owner[graded, None], short.shape)[short]
    at = np.concatenate([c, cg + steps, cg - steps])
    who = np.concatenate([owner, og, og])
    # one int64 sort key: owner, then s rounded to 2^-40 (a mesh needs no more)
    grid = np.round(np.clip(at, 0.0, 1.0) * _GRID).astype(np.int64)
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

    16-node Gauss-Legendre; node velocities ``(16, 3) @ (3, q)`` per coordinate,
    written out rather than a matrix product: a BLAS kernel's sums depend on how
    many columns it is given (2 or 13 columns give other last bits than 100),
    so a segment's length would depend on its neighbours in the call.  Written
    out, each column is the same sum in the same order, however it is batched.

    >>> speed_integrals(np.array([[3.0]] * 3 + [[4.0]] * 3)).round(12).tolist()
    [5.0]
    """
    b0, b1, b2 = _B2[:, 0:1], _B2[:, 1:2], _B2[:, 2:3]
    x = b0 * e[0]
    x += b1 * e[1]
    x += b2 * e[2]
    y = b0 * e[3]
    y += b1 * e[4]
    y += b2 * e[5]
    x *= x
    y *= y
    x += y
    np.sqrt(x, out=x)
    out: Array = WEIGHTS[0] * x[0]
    for n in range(1, len(WEIGHTS)):
        out += WEIGHTS[n] * x[n]
    return out


def whole_integrals(v: Array) -> Array:
    """``int_0^1 |B'(s)| ds`` ``(k,)`` of every column of ``v``, in cache-sized blocks.

    On ``[0, 1]`` the blossoms are the rows themselves: no restriction needed.
    """
    out = np.empty(v.shape[1])
    for i in range(0, v.shape[1], _BLOCK):
        out[i : i + _BLOCK] = speed_integrals(v[:, i : i + _BLOCK])
    return out


def integrals(v: Array, owner: Index, a: Array, b: Array) -> tuple[Array, Array]:
    """``int_a^b |B'(s)| ds`` and the end speed ``|B'(b)|``, both ``(q,)`` (trusted input).

    Blocks of columns keep the temporaries in cache.

    >>> v = np.array([[3.0], [3.0], [3.0], [0.0], [0.0], [0.0]])  # x = 3 s
    >>> found = integrals(v, np.array([0]), np.array([0.5]), np.array([1.0]))
    >>> [x.round(12).tolist() for x in found]
    [[1.5], [3.0]]
    """
    out, end = np.empty(len(a)), np.empty(len(a))
    for i in range(0, len(a), _BLOCK):
        j = slice(i, i + _BLOCK)
        e = blossoms(v, owner[j], a[j], b[j])
        out[j] = (b[j] - a[j]) * speed_integrals(e)
        end[j] = np.hypot(e[2], e[5])
    return out, end
