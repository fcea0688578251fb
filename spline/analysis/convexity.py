"""Convexity of a curve of Bezier segments, decided on the exact segments.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``), ``s`` the segment
parameter, ``m`` unit tangent directions, ``d`` the closing chord of an open
curve, ``theta`` turning angles (positive turns left).

A closed curve is convex when it is simple and bounds a convex set; an open
one when it and the chord joining its ends do.  Both reduce to one closed
loop whose tangent direction turns one way only, by exactly one full turn
(a locally convex closed curve of total turning ``+-2 pi`` is simple and
convex).  So the curve is convex when:

* no segment has a cusp or an inflection (:mod:`spline.analysis.inflection`);
* the curvature signs of the curved segments agree, and so do the kinks at
  the joints (a joint may turn, as at a point of tension 0, but the same way,
  by less than ``pi``); straight segments and joints within ``ANGLE`` of no
  turning fit either way;
* the total turning, the sum of each segment's turning (the angle from
  ``B'(0)`` to ``B'(1)``, taken the way its curvature turns) and the joints'
  (with the closing chord's two joints for an open curve), is ``+-2 pi``
  within ``TOTAL``.  Equal signs alone would pass a pentagram (``4 pi``).

A zero speed at a segment's end (tension 0) is no cusp: the direction there
is that of the first control point apart from the end one.  A chord joint
turning by ``pi`` (the chord along an end tangent) takes the curve's sign, so
a straight open curve is convex (a segment is a convex set).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..points import Array, Index
from .inflection import Located, special_points
from .shape import Shape, as_shape

ANGLE = 1e-9
TOTAL = 1e-6
APART = 1e-12

Directions = tuple[Array, Array, Array, Array]  # leaving x, y; arriving x, y
Mask = NDArray[np.bool_]


def _arms(sh: Shape) -> list[Array]:
    """Vectors leaving and arriving (unnormalised) and their lengths: ``[ux, uy, n] * 2``."""
    x, y = sh.x, sh.y
    size = np.zeros_like(x[0])
    for j in (1, 2, 3):
        size = np.maximum(size, np.maximum(np.abs(x[j] - x[0]), np.abs(y[j] - y[0])))
    out = []
    for end, near in ((0, (1, 2, 3)), (3, (2, 1, 0))):
        # the first control point apart from the end, last choice the other end
        ux, uy = x[near[2]] - x[end], y[near[2]] - y[end]
        for j in near[1::-1]:
            vx, vy = x[j] - x[end], y[j] - y[end]
            far = np.maximum(np.abs(vx), np.abs(vy)) > APART * size
            ux, uy = np.where(far, vx, ux), np.where(far, vy, uy)
        out += [ux, uy, np.hypot(ux, uy)]
    return out


def direction_rows(sh: Shape) -> Directions:
    """Unit directions leaving and arriving (:func:`end_directions`) as rows ``(k,)``."""
    lx, ly, ln, rx, ry, rn = _arms(sh)
    with np.errstate(invalid="ignore", divide="ignore"):
        return lx / ln, ly / ln, rx / -rn, ry / -rn


def end_directions(segments: Array | Shape) -> Array:
    """Unit tangent directions ``(k, 2, 2)`` leaving ``s = 0`` and arriving at ``s = 1``.

    The direction at ``p0`` is that of the first of ``c1 - p0``, ``c2 - p0``,
    ``p1 - p0`` longer than ``APART`` times the segment's size; at ``p1``,
    the first of ``p1 - c2``, ``p1 - c1``, ``p1 - p0``.

    >>> seg = np.array([[[0, 0], [0, 0], [2, 2], [2, 2]]], dtype=float)
    >>> end_directions(seg).round(6).tolist()
    [[[0.707107, 0.707107], [0.707107, 0.707107]]]
    """
    lx, ly, rx, ry = direction_rows(as_shape(segments))
    return np.stack([np.stack([lx, ly], axis=-1), np.stack([rx, ry], axis=-1)], axis=1)


def angles_xy(ux: Array, uy: Array, vx: Array, vy: Array) -> Array:
    """:func:`angles` from component arrays."""
    out: Array = np.arctan2(ux * vy - uy * vx, ux * vx + uy * vy)
    return out


def angles(u: Array, v: Array) -> Array:
    """Signed angles ``(q,)`` in (-pi, pi] from directions ``u`` to ``v`` ``(q, 2)``.

    >>> angles(np.array([[1.0, 0.0]]), np.array([[0.0, 2.0]])).tolist() == [np.pi / 2]
    True
    """
    return angles_xy(u[:, 0], u[:, 1], v[:, 0], v[:, 1])


def curvature_signs(segments: Array | Shape) -> NDArray[np.int8]:
    """Sign ``(k,)`` of ``cross(B', B'')`` at ``s = 1/2``; 0 for straight segments.

    It is the sign of the whole segment when it has no inflection or cusp.

    >>> seg = np.array([[[0, 0], [1, 1], [2, 1], [3, 0]], [[0, 0], [1, 0], [2, 0], [3, 0]]], float)
    >>> curvature_signs(seg).tolist()
    [-1, 0]
    """
    sh = as_shape(segments)
    c = sh.coef
    sign: NDArray[np.int8] = np.sign(c[0] + 0.5 * c[1] + 0.25 * c[2]).astype(np.int8)
    sign[sh.flat] = 0
    return sign


def segment_turning(segments: Array | Shape) -> Array:
    """Turning angle ``(k,)`` of each segment whose curvature keeps one sign.

    ``phi`` the angle from ``B'(0)`` to ``B'(1)`` in (-pi, pi]; the turning is
    ``phi`` when it has the curvature's sign ``sigma`` (or is 0), else
    ``phi + 2 pi sigma``: a segment with no inflection turns less than ``2 pi``.

    >>> seg = np.array([[[1, 0], [1, 4 / 3], [-1, 4 / 3], [-1, 0]]])  # about half a circle
    >>> round(float(segment_turning(seg)[0] / np.pi), 12)
    1.0
    """
    sh = as_shape(segments)
    return _turning(sh, direction_rows(sh))


def _turning(sh: Shape, dirs: Directions) -> Array:
    phi = angles_xy(*dirs)
    sigma = curvature_signs(sh)
    wrong = (sigma != 0) & (np.sign(phi) != sigma)
    out: Array = np.where(wrong, phi + 2.0 * np.pi * sigma, phi)
    return out


def joint_turning(segments: Array | Shape, closed: bool) -> tuple[Array, Array]:
    """Turning at the joints ``(j,)`` and, for an open curve, at its chord's ends.

    Closed: ``k`` joints, joint ``i`` from segment ``i`` to ``i + 1`` (mod k).
    Open: ``k - 1`` joints, then the two chord joints (one when the ends meet).

    >>> seg = np.array([[[0, 0], [0, 0], [1, 0], [1, 0]], [[1, 0], [1, 0], [1, 1], [1, 1]]], float)
    >>> inner, chord = joint_turning(seg, closed=False)
    >>> (inner / np.pi).round(12).tolist(), (chord / np.pi).round(12).tolist()
    ([0.5], [0.75, 0.75])
    """
    sh = as_shape(segments)
    return _joints(sh, direction_rows(sh), closed)


def _joints(sh: Shape, dirs: Directions, closed: bool) -> tuple[Array, Array]:
    lx, ly, rx, ry = dirs
    if closed:
        return angles_xy(rx, ry, np.roll(lx, -1), np.roll(ly, -1)), np.zeros(0)
    inner = angles_xy(rx[:-1], ry[:-1], lx[1:], ly[1:])
    ends = np.array([0]), np.array([sh.x.shape[1] - 1])
    chord, meet, _ = _chords(sh, *ends, dirs)
    return inner, chord[:1, 0] if meet[0] else chord[:, 0]


def _chords(sh: Shape, first: Index, last: Index, dirs: Directions) -> tuple[Array, Mask, Array]:
    """The turning at the chord joints of open curves (from segment ``first`` to ``last``
    each): ``(2, m)``, end to chord and chord to start, or (the first row) end to start
    where the ends ``meet`` (within ``APART`` of the curve's size); and the chords'
    lengths."""
    lx, ly, rx, ry = dirs
    dx, dy = sh.x[0, first] - sh.x[3, last], sh.y[0, first] - sh.y[3, last]
    span = [np.maximum.reduceat(r.max(axis=0), first) - np.minimum.reduceat(r.min(axis=0), first)
            for r in (sh.x, sh.y)]  # fmt: skip
    meet: Mask = np.maximum(np.abs(dx), np.abs(dy)) <= APART * np.maximum(span[0], span[1])
    h = np.hypot(dx, dy)
    with np.errstate(invalid="ignore", divide="ignore"):
        ux, uy = dx / h, dy / h
        back = angles_xy(rx[last], ry[last], lx[first], ly[first])
        chord = np.stack([np.where(meet, back, angles_xy(rx[last], ry[last], ux, uy)),
                          angles_xy(ux, uy, lx[first], ly[first])])  # fmt: skip
    return chord, meet, h


def convex(
    segments: Array | Shape, closed: bool, special: tuple[Located, Located] | None = None
) -> bool:
    """Whether the curve (with its chord if open) bounds a convex set (module notes).

    ``special``: the inflections and cusps (:func:`spline.analysis.inflection.special_points`)
    if already known.  :func:`convex_each` of a set of one.

    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> from spline import build
    >>> convex(build(square, closed=True).segments, True)
    True
    >>> convex(build(square, closed=True, tension=5).segments, True)
    False
    """
    sh = as_shape(segments)
    bends, stops = special_points(sh) if special is None else special
    count = np.array([len(bends.segment) + len(stops.segment)])
    ends = np.array([0, sh.x.shape[1]])
    return bool(convex_each(sh, ends, np.array([closed]), count)[0])


def convex_each(sh: Shape, offsets: Index, closed: Mask, special: Index) -> Mask:
    """Per curve of a set, whether it (with its chord if open) bounds a convex set
    (module notes), all curves at once.

    ``sh`` holds every curve's segments, curve ``c`` owning ``offsets[c]:offsets[c + 1]``
    (at least one); ``closed`` ``(m,)`` says which are closed and ``special`` ``(m,)``
    counts each one's inflections and cusps.  Per-curve sums and tests are reductions
    over the offsets; a curve's answer does not depend on the others.

    Rounding alone turns a joint: coordinates of size ``X`` (the curve's largest)
    carry an absolute rounding of ``eps X``, which on a control arm of length ``a``
    turns a direction by about ``2 eps X / a``, so a joint whose turning is within
    ``ANGLE + 8 eps X / a`` (``a`` the shorter arm at it) fits either way.  Without
    that an offset of 1e8 makes tangent-continuous joints turn both ways.

    >>> from spline import build
    >>> from spline.analysis.shape import shape_of
    >>> square = build([[0, 0], [1, 0], [1, 1], [0, 1]], closed=True).segments
    >>> dart = build([[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]], closed=True, tension=0).segments
    >>> sh = shape_of(np.concatenate([square, dart, square[:2]]))  # the last: an open arc
    >>> convex_each(sh, np.array([0, 4, 9, 11]), np.array([True, True, False]),
    ...             np.array([0, 0, 0])).tolist()
    [True, False, True]
    """
    m = len(offsets) - 1
    out: Mask = np.zeros(m, dtype=bool)
    if m == 0:
        return out
    k = np.diff(offsets)
    first, last = offsets[:-1], offsets[1:] - 1
    curve = np.repeat(np.arange(m), k)
    lx, ly, left, rx, ry, right = _arms(sh)
    with np.errstate(invalid="ignore", divide="ignore"):
        dirs = lx / left, ly / left, rx / -right, ry / -right
    lx, ly, rx, ry = dirs
    theta = _turning(sh, dirs)
    # joint i: from segment i to the next, a closed curve's last to its first
    after = np.arange(1, len(curve) + 1)
    after[last] = first
    joint = np.ones(len(curve), dtype=bool)
    joint[last[~closed]] = False
    inner = np.where(joint, angles_xy(rx, ry, lx[after], ly[after]), 0.0)
    big = np.maximum(np.abs(sh.x).max(axis=0), np.abs(sh.y).max(axis=0))
    grain = 8.0 * np.finfo(np.float64).eps * np.maximum.reduceat(big, first)
    with np.errstate(divide="ignore"):
        slack = ANGLE + grain[curve] / np.minimum(right, left[after])
    # an open curve's chord joints: end to start when its ends meet, else two
    chord, meet, h = _chords(sh, first, last, dirs)
    with np.errstate(invalid="ignore", divide="ignore"):
        arm = np.where(meet, np.minimum(right[last], left[first]), np.minimum(right[last], h))
        arms = np.stack([arm, np.minimum(h, left[first])])
        slack_chord = ANGLE + grain / arms
    has = np.stack([~closed, ~closed & ~meet])  # the chord joints each curve has
    flat = np.abs(chord) > np.pi - ANGLE
    sign = curvature_signs(sh)
    lit = joint & (np.abs(inner) > slack)
    bend = has & ~flat & (np.abs(chord) > slack_chord)

    def each(mask: Mask) -> Index:
        out: Index = np.bincount(curve[mask], minlength=m)
        return out

    up = each(sign > 0) + each(lit & (inner > 0)) + (bend & (chord > 0)).sum(axis=0)
    down = each(sign < 0) + each(lit & (inner < 0)) + (bend & (chord < 0)).sum(axis=0)
    turn = np.where(down > 0, -1.0, 1.0)
    chord = np.where(has, np.where(flat, turn * np.pi, chord), 0.0)
    total = np.add.reduceat(theta, first) + np.add.reduceat(inner, first) + chord[0] + chord[1]
    folded = each(joint & (np.abs(inner) > np.pi - ANGLE)) > 0
    out = (special == 0) & ~folded & ~((up > 0) & (down > 0))
    out &= np.abs(total - turn * 2.0 * np.pi) <= TOTAL
    return np.asarray(out, dtype=bool)
