"""Tangent heuristics: per segment, the pair (leaving, arriving) of base tangents.

Notation: ``p`` points ``(n, 2)``, ``d`` chord vectors, ``h`` chord lengths,
``m`` tangents.  Every heuristic returns ``(leaving, arriving)``, each
``(k, 2)``: ``leaving[i]`` leaves the segment's first point, ``arriving[i]``
arrives at its last point, both in the segment's own parameter ``s`` in [0, 1].

Closed curves use periodic neighbours (``k = n``).  Open curves get the
parabola end rule: the end tangent is that of the parabola through the end
point and its neighbour with the heuristic's tangent at the neighbour,
``m_0 = 2 (p_1 - p_0) - m_1``, which for ``catmull-rom`` is
``(-3 p_0 + 4 p_1 - p_2) / 2``.  Two open points get the chord at both ends.
"""

from __future__ import annotations

import numpy as np

from ..parallel import each_block
from ..points import Array

HEURISTICS = ("catmull-rom", "centripetal", "chordal", "bisector", "given")
ALPHA = {"centripetal": 0.5, "chordal": 1.0}


def _neighbours(p: Array, closed: bool) -> tuple[Array, Array, Array]:
    """Previous, current and next point of every point that has both."""
    if closed:
        return np.roll(p, 1, axis=0), p, np.roll(p, -1, axis=0)
    return p[:-2], p[1:-1], p[2:]


def _pairs_from_points(m: Array, closed: bool) -> tuple[Array, Array]:
    """(leaving, arriving) from one tangent per point (uniform heuristics).

    Both are views of one array (closed: the tangents with the first repeated
    at the end).
    """
    if closed:
        ext = np.empty((2, len(m) + 1)).T  # component-major: see catmull_rom
        ext[:-1] = m
        ext[-1] = m[0]
        return ext[:-1], ext[1:]
    return m[:-1], m[1:]


def _parabola_ends(p: Array, m: Array) -> Array:
    """Fill the end tangents of an open curve's ``m`` (interior rows set)."""
    if len(p) == 2:
        m[:] = p[1] - p[0]
        return m
    m[0] = 2.0 * (p[1] - p[0]) - m[1]
    m[-1] = 2.0 * (p[-1] - p[-2]) - m[-2]
    return m


PART = 1 << 16  # the least points per part of the tangent computation


def _halves(p: Array, out: Array) -> None:
    """``out[i] = (p[i + 2] - p[i]) / 2`` for the interior, in blocks side by side."""
    k = len(out)
    step = max(k // 4 + 1, PART)

    def part(lo: int) -> None:
        hi = min(lo + step, k)
        np.subtract(p[lo + 2 : hi + 2], p[lo:hi], out=out[lo:hi])
        out[lo:hi] *= 0.5

    each_block(part, range(0, k, step))


def catmull_rom(p: Array, closed: bool) -> tuple[Array, Array]:
    """``m_i = (p_{i+1} - p_{i-1}) / 2`` (the paper's eq. 1)."""
    n = len(p)
    # component-major storage ((2, n) transposed): the kernel reads each
    # component of a block as a contiguous run
    if closed:  # one row more: the first tangent again, so that no roll copies
        ext = np.empty((2, n + 1)).T
        _halves(p, ext[1 : n - 1])
        ext[0] = 0.5 * (p[1] - p[-1])
        ext[n - 1] = 0.5 * (p[0] - p[-2])
        ext[n] = ext[0]
        return ext[:n], ext[1:]
    m = np.empty((2, n)).T
    _halves(p, m[1:-1])
    return _pairs_from_points(_parabola_ends(p, m), closed)


def bisector(p: Array, closed: bool) -> tuple[Array, Array]:
    """Direction of the sum of the unit chords, length the mean chord length."""
    prev, cur, nxt = _neighbours(p, closed)
    d_in, d_out = cur - prev, nxt - cur
    h_in = np.hypot(d_in[:, 0], d_in[:, 1])[:, None]
    h_out = np.hypot(d_out[:, 0], d_out[:, 1])[:, None]
    u = d_in / h_in + d_out / h_out
    norm = np.hypot(u[:, 0], u[:, 1])[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        # the sum of two unit vectors is at least 1e-10 unless the chords reverse
        m = np.where(norm > 1e-10, u * (0.5 * (h_in + h_out) / norm), 0.0)
    if closed:
        return _pairs_from_points(m, closed)
    full = np.empty_like(p)
    full[1:-1] = m
    return _pairs_from_points(_parabola_ends(p, full), closed)


def barry_goldman(p: Array, closed: bool, alpha: float) -> tuple[Array, Array]:
    """Non-uniform Catmull-Rom with knot intervals ``h^alpha``.

    The tangent at ``p_i`` in the global parameter is
    ``d_{i-1}/u_{i-1} - (p_{i+1} - p_{i-1})/(u_{i-1} + u_i) + d_i/u_i``; a segment
    scales it by its own interval ``u_i``, so neighbouring segments differ.
    """
    d = np.roll(p, -1, axis=0) - p if closed else p[1:] - p[:-1]
    u = np.hypot(d[:, 0], d[:, 1]) ** alpha
    if closed:
        d_in, u_in, d_out, u_out = np.roll(d, 1, axis=0), np.roll(u, 1), d, u
    else:
        d_in, u_in, d_out, u_out = d[:-1], u[:-1], d[1:], u[1:]
    g = d_in / u_in[:, None] - (d_in + d_out) / (u_in + u_out)[:, None] + d_out / u_out[:, None]
    if closed:
        return g * u[:, None], np.roll(g, -1, axis=0) * u[:, None]
    if len(p) == 2:
        return d, d.copy()
    leaving = np.empty_like(d)
    arriving = np.empty_like(d)
    leaving[1:] = g * u[1:, None]
    arriving[:-1] = g * u[:-1, None]
    leaving[0] = 2.0 * d[0] - arriving[0]
    arriving[-1] = 2.0 * d[-1] - leaving[-1]
    return leaving, arriving


def given(m: Array, closed: bool) -> tuple[Array, Array]:
    """The caller's tangents, ends included; no end rule."""
    return _pairs_from_points(m, closed)


def tangent_pairs(
    p: Array, closed: bool, heuristic: str, m: Array | None = None
) -> tuple[Array, Array]:
    """Per segment, the base tangents leaving and arriving, each ``(k, 2)``.

    Dispatch on the heuristic's name; ``m`` is used by ``given`` only.  The
    two arrays may be views of one per-point array.
    """
    if heuristic == "catmull-rom":
        return catmull_rom(p, closed)
    if heuristic == "bisector":
        return bisector(p, closed)
    if heuristic == "given":
        assert m is not None
        return given(m, closed)
    return barry_goldman(p, closed, ALPHA[heuristic])


def base_pairs(p: Array, closed: bool, heuristic: str, m: Array | None = None) -> Array:
    """The pairs stacked, ``(k, 2, 2)``: ``[:, 0]`` leaving, ``[:, 1]`` arriving."""
    return np.stack(tangent_pairs(p, closed, heuristic, m), axis=1)
