"""Convexity of a curve of Bezier segments, decided on the exact segments.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` the segment
parameter, ``m`` unit tangent directions, ``d`` the closing chord of an open
curve, ``theta`` turning angles (positive turns left).

A closed curve is convex when it is simple and bounds a convex set; an open
one when it and the chord joining its ends do.  Both reduce to one closed
loop whose tangent direction turns one way only, by exactly one full turn
(a locally convex closed curve of total turning ``+-2 pi`` is simple and
convex).  So the curve is convex when:

* no segment has a cusp or an inflection (:mod:`spline.inflection`);
* the curvature signs of the curved segments agree, and so do the kinks at
  the joints (a joint may turn, as at a point of tension 0, but the same way,
  by less than ``pi``); straight segments and joints within ``ANGLE`` of no
  turning fit either way;
* the total turning, the sum of each segment's turning (the angle from
  ``B'(0)`` to ``B'(1)``, taken the way its curvature turns) and the joints'
  (with the closing chord's two joints for an open curve), is ``+-2 pi``
  within ``TOTAL``.  Equal signs alone would pass a pentagram (``4 pi``).

A zero speed at a segment's end (tension 0) is no cusp: the direction there
is that of the first control point apart from the end one.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .inflection import numerator_of, power_basis, special_points, straight_of
from .points import Array

ANGLE = 1e-9
TOTAL = 1e-6
APART = 1e-12


def _unit(v: Array) -> Array:
    n = np.hypot(v[..., 0], v[..., 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        u: Array = v / n[..., None]
    return u


def end_directions(segments: Array) -> Array:
    """Unit tangent directions ``(k, 2, 2)`` leaving ``s = 0`` and arriving at ``s = 1``.

    The direction at ``p0`` is that of the first of ``c1 - p0``, ``c2 - p0``,
    ``p1 - p0`` longer than ``APART`` times the segment's size; at ``p1``,
    the first of ``p1 - c2``, ``p1 - c1``, ``p1 - p0``.

    >>> seg = np.array([[[0, 0], [0, 0], [2, 2], [2, 2]]], dtype=float)
    >>> end_directions(seg).round(6).tolist()
    [[[0.707107, 0.707107], [0.707107, 0.707107]]]
    """
    p0, c1, c2, p1 = (segments[:, j] for j in range(4))
    size = np.abs(segments - p0[:, None]).max(axis=(1, 2))
    out = np.empty((len(segments), 2, 2))
    for end, options in ((0, (c1 - p0, c2 - p0, p1 - p0)), (1, (p1 - c2, p1 - c1, p1 - p0))):
        chosen = options[2]
        for v in options[1::-1]:
            far = np.abs(v).max(axis=1) > APART * size
            chosen = np.where(far[:, None], v, chosen)
        out[:, end] = _unit(chosen)
    return out


def angles(u: Array, v: Array) -> Array:
    """Signed angles ``(q,)`` in (-pi, pi] from directions ``u`` to ``v`` ``(q, 2)``.

    >>> angles(np.array([[1.0, 0.0]]), np.array([[0.0, 2.0]])).tolist() == [np.pi / 2]
    True
    """
    cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    dot = u[:, 0] * v[:, 0] + u[:, 1] * v[:, 1]
    out: Array = np.arctan2(cross, dot)
    return out


def curvature_signs(segments: Array) -> NDArray[np.int8]:
    """Sign ``(k,)`` of ``cross(B', B'')`` at ``s = 1/2``; 0 for straight segments.

    It is the sign of the whole segment when it has no inflection or cusp.

    >>> seg = np.array([[[0, 0], [1, 1], [2, 1], [3, 0]], [[0, 0], [1, 0], [2, 0], [3, 0]]], float)
    >>> curvature_signs(seg).tolist()
    [-1, 0]
    """
    a = power_basis(segments)
    c = numerator_of(a)
    mid = c[:, 0] + 0.5 * c[:, 1] + 0.25 * c[:, 2]
    sign = np.sign(mid).astype(np.int8)
    sign[straight_of(a, c)] = 0
    return sign


def segment_turning(segments: Array) -> Array:
    """Turning angle ``(k,)`` of each segment whose curvature keeps one sign.

    ``phi`` the angle from ``B'(0)`` to ``B'(1)`` in (-pi, pi]; the turning is
    ``phi`` when it has the curvature's sign ``sigma`` (or is 0), else
    ``phi + 2 pi sigma``: a segment with no inflection turns less than ``2 pi``.

    >>> seg = np.array([[[1, 0], [1, 4 / 3], [-1, 4 / 3], [-1, 0]]])  # about half a circle
    >>> round(float(segment_turning(seg)[0] / np.pi), 12)
    1.0
    """
    m = end_directions(segments)
    phi = angles(m[:, 0], m[:, 1])
    sigma = curvature_signs(segments)
    wrong = (sigma != 0) & (np.sign(phi) != sigma)
    out: Array = np.where(wrong, phi + 2.0 * np.pi * sigma, phi)
    return out


def joint_turning(segments: Array, closed: bool) -> tuple[Array, Array]:
    """Turning at the joints ``(j,)`` and, for an open curve, at its chord's ends.

    Closed: ``k`` joints, joint ``i`` from segment ``i`` to ``i + 1`` (mod k).
    Open: ``k - 1`` joints, then the two chord joints (one when the ends meet).

    >>> seg = np.array([[[0, 0], [0, 0], [1, 0], [1, 0]], [[1, 0], [1, 0], [1, 1], [1, 1]]], float)
    >>> inner, chord = joint_turning(seg, closed=False)
    >>> (inner / np.pi).round(12).tolist(), (chord / np.pi).round(12).tolist()
    ([0.5], [0.75, 0.75])
    """
    m = end_directions(segments)
    arrive, leave = m[:, 1], m[:, 0]
    if closed:
        return angles(arrive, np.roll(leave, -1, axis=0)), np.zeros(0)
    inner = angles(arrive[:-1], leave[1:])
    d = segments[0, 0] - segments[-1, 3]
    size = np.abs(segments - segments[0, 0]).max()
    if np.abs(d).max() <= APART * size:
        return inner, angles(arrive[-1:], leave[:1])
    u = _unit(d[None])
    return inner, np.concatenate([angles(arrive[-1:], u), angles(u, leave[:1])])


def convex(segments: Array, closed: bool) -> bool:
    """Whether the curve (with its chord if open) bounds a convex set (module notes).

    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> from spline import build
    >>> convex(build(square, closed=True).segments, True)
    True
    >>> convex(build(square, closed=True, tension=5).segments, True)
    False
    """
    bends, stops = special_points(segments)
    if len(bends.segment) or len(stops.segment):
        return False
    theta = segment_turning(segments)
    inner, chord = joint_turning(segments, closed)
    if (np.abs(inner) > np.pi - ANGLE).any():
        return False
    flat = np.abs(chord) > np.pi - ANGLE
    signs = np.concatenate(
        [
            curvature_signs(segments),
            np.sign(inner[np.abs(inner) > ANGLE]),
            np.sign(chord[~flat & (np.abs(chord) > ANGLE)]),
        ]
    )
    if (signs > 0).any() and (signs < 0).any():
        return False
    turn = -1.0 if (signs < 0).any() else 1.0
    chord = np.where(flat, turn * np.pi, chord)
    total = float(theta.sum() + inner.sum() + chord.sum())
    return abs(total - turn * 2.0 * np.pi) <= TOTAL
