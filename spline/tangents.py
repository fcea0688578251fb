"""Tangent heuristics: per segment, the pair (leaving, arriving) of base tangents.

Notation: ``p`` points ``(n, 2)``, ``d`` chord vectors, ``h`` chord lengths,
``m`` tangents.  Every heuristic returns ``(k, 2, 2)``: ``pairs[i, 0]`` leaves
the segment's first point, ``pairs[i, 1]`` arrives at its last point, both in
the segment's own parameter ``s`` in [0, 1].

Closed curves use periodic neighbours (``k = n``).  Open curves get the
parabola end rule: the end tangent is that of the parabola through the end
point and its neighbour with the heuristic's tangent at the neighbour,
``m_0 = 2 (p_1 - p_0) - m_1``, which for ``catmull-rom`` is
``(-3 p_0 + 4 p_1 - p_2) / 2``.  Two open points get the chord at both ends.
"""

from __future__ import annotations

import numpy as np

from .points import Array

HEURISTICS = ("catmull-rom", "centripetal", "chordal", "bisector", "given")
ALPHA = {"centripetal": 0.5, "chordal": 1.0}


def _neighbours(p: Array, closed: bool) -> tuple[Array, Array, Array]:
    """Previous, current and next point of every point that has both."""
    if closed:
        return np.roll(p, 1, axis=0), p, np.roll(p, -1, axis=0)
    return p[:-2], p[1:-1], p[2:]


def _pairs_from_points(m: Array, closed: bool) -> Array:
    """Pairs from one tangent per point (uniform heuristics)."""
    following = np.roll(m, -1, axis=0) if closed else m[1:]
    leaving = m if closed else m[:-1]
    return np.stack([leaving, following], axis=1)


def _with_parabola_ends(p: Array, interior: Array) -> Array:
    """One tangent per point of an open curve: the interior ones plus the ends."""
    if len(p) == 2:
        d = p[1] - p[0]
        return np.stack([d, d])
    first = 2.0 * (p[1] - p[0]) - interior[0]
    last = 2.0 * (p[-1] - p[-2]) - interior[-1]
    return np.concatenate([first[None], interior, last[None]])


def catmull_rom(p: Array, closed: bool) -> Array:
    """``m_i = (p_{i+1} - p_{i-1}) / 2`` (the paper's eq. 1)."""
    prev, _, nxt = _neighbours(p, closed)
    m = 0.5 * (nxt - prev)
    return _pairs_from_points(m if closed else _with_parabola_ends(p, m), closed)


def bisector(p: Array, closed: bool) -> Array:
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
    return _pairs_from_points(m if closed else _with_parabola_ends(p, m), closed)


def barry_goldman(p: Array, closed: bool, alpha: float) -> Array:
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
        leaving = g * u[:, None]
        arriving = np.roll(g, -1, axis=0) * u[:, None]
        return np.stack([leaving, arriving], axis=1)
    if len(p) == 2:
        return np.stack([d, d], axis=1)
    leaving = np.empty_like(d)
    arriving = np.empty_like(d)
    leaving[1:] = g * u[1:, None]
    arriving[:-1] = g * u[:-1, None]
    leaving[0] = 2.0 * d[0] - arriving[0]
    arriving[-1] = 2.0 * d[-1] - leaving[-1]
    return np.stack([leaving, arriving], axis=1)


def given(m: Array, closed: bool) -> Array:
    """The caller's tangents, ends included; no end rule."""
    return _pairs_from_points(m, closed)


def base_pairs(p: Array, closed: bool, heuristic: str, m: Array | None = None) -> Array:
    """Dispatch on the heuristic's name; ``m`` is used by ``given`` only."""
    if heuristic == "catmull-rom":
        return catmull_rom(p, closed)
    if heuristic == "bisector":
        return bisector(p, closed)
    if heuristic == "given":
        assert m is not None
        return given(m, closed)
    return barry_goldman(p, closed, ALPHA[heuristic])
