"""A deliberately plain reference of the paper's construction, for tests only.

Written from the specification (Fletcher and McAllister, natural bias), not
from ``spline/``: Catmull-Rom tangents with the parabola end rule, the natural
bias (cases i to iii and the degenerate rule), per-point tension and the
Hermite to Bezier conversion.  One Python loop per segment, ``math`` only.

Notation: ``p`` points, ``m`` tangents, ``d`` chord vectors, ``h`` chord
lengths, ``s`` segment parameter, ``t`` tension.  Vectors are tuples.

The arithmetic is generic: with ``fractions.Fraction`` inputs every
non-degenerate segment is computed exactly (the natural tangents ``x T0`` and
``y T1`` and the reflection of ``T0`` in the chord need no square root); only
the degenerate rule (magnitude ``|d| / 2``) falls back to floats.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any, NamedTuple

Num = Any  # float or Fraction
Vec = tuple[Num, Num]
Segment = tuple[Vec, Vec, Vec, Vec]

EPS = Fraction(1, 10**10)  # relative sine below which directions count as equal

DEGENERATE, CASE_I, CASE_II, CASE_III = 0, 1, 2, 3


class Natural(NamedTuple):
    """Natural-bias result for one segment, before tension.

    ``note`` flags the configurations the specification singles out:
    ``"parallel"`` (same-direction tangents, the case ii limit),
    ``"reflected-singular"`` (the mirrored solve has no solution),
    ``"behind"`` (a solve gave two negative multipliers), or ``""``.
    """

    case: int
    m0: Vec
    m1: Vec
    note: str


def sub(a: Vec, b: Vec) -> Vec:
    return (a[0] - b[0], a[1] - b[1])


def add(a: Vec, b: Vec) -> Vec:
    return (a[0] + b[0], a[1] + b[1])


def mul(k: Num, a: Vec) -> Vec:
    return (k * a[0], k * a[1])


def dot(a: Vec, b: Vec) -> Num:
    return a[0] * b[0] + a[1] * b[1]


def cross(a: Vec, b: Vec) -> Num:
    return a[0] * b[1] - a[1] * b[0]


def _nearly_parallel(a: Vec, b: Vec) -> bool:
    """``|sin(a, b)| <= EPS``, without a square root (exact for fractions)."""
    c = cross(a, b)
    return bool(c * c <= EPS * EPS * dot(a, a) * dot(b, b))


def _solve(a: Vec, b: Vec, d: Vec) -> tuple[Num, Num] | None:
    """``x a + y b = d`` by Cramer's rule, None when singular."""
    det = cross(a, b)
    if det == 0 or _nearly_parallel(a, b):
        return None
    return cross(d, b) / det, cross(a, d) / det


def mirror(m: Vec, d: Vec) -> Vec:
    """``m`` reflected in the line along ``d``: ``2 (m.d / d.d) d - m``."""
    return sub(mul(2 * dot(m, d) / dot(d, d), d), m)


def _half_chord(d: Vec, m: Vec) -> Vec:
    """The degenerate tangent: direction of ``m`` (of ``d`` if ``m`` is zero), length ``|d|/2``."""
    h = math.hypot(float(d[0]), float(d[1]))
    e = m if (m[0] != 0 or m[1] != 0) else d
    n = math.hypot(float(e[0]), float(e[1]))
    return (0.5 * h * float(e[0]) / n, 0.5 * h * float(e[1]) / n)


def _degenerate(d: Vec, m0: Vec, m1: Vec, note: str = "") -> Natural:
    return Natural(DEGENERATE, _half_chord(d, m0), _half_chord(d, m1), note)


def natural_pair(d: Vec, m0: Vec, m1: Vec) -> Natural:
    """Natural tangents ``(x m0, y m1)`` for a segment with chord ``d``.

    Case i: ``x m0 + y m1 = d`` with ``x, y > 0``.  Cases ii (``x > 0 > y``)
    and iii (``x < 0 < y``), and same-direction parallel tangents: solve again
    with ``m0`` mirrored in the chord; keep it when both multipliers are > 0.
    Everything else is degenerate: both magnitudes ``|d| / 2``.
    """
    hh = dot(d, d)
    if dot(m0, m0) <= EPS * EPS * hh or dot(m1, m1) <= EPS * EPS * hh:
        return _degenerate(d, m0, m1)
    if _nearly_parallel(m0, d) or _nearly_parallel(m1, d):
        return _degenerate(d, m0, m1)
    parallel = _nearly_parallel(m0, m1)
    if parallel and dot(m0, m1) < 0:
        return _degenerate(d, m0, m1)
    if not parallel:
        xy = _solve(m0, m1, d)
        assert xy is not None
        x, y = xy
        if x > 0 and y > 0:
            return Natural(CASE_I, mul(x, m0), mul(y, m1), "")
        if x < 0 and y < 0:
            return _degenerate(d, m0, m1, "behind")
        case = CASE_II if x > 0 else CASE_III
    else:
        case = CASE_II
    reflected = _solve(mirror(m0, d), m1, d)
    if reflected is None:
        return _degenerate(d, m0, m1, "reflected-singular")
    xr, yr = reflected
    if xr > 0 and yr > 0:
        return Natural(case, mul(xr, m0), mul(yr, m1), "parallel" if parallel else "")
    return _degenerate(d, m0, m1, "behind")


def catmull_rom_tangents(p: Sequence[Vec], closed: bool) -> list[Vec]:
    """``T_i = (P_{i+1} - P_{i-1}) / 2``; open ends by the parabola rule.

    Open: ``T_0 = 2 (P_1 - P_0) - T_1`` and ``T_{n-1} = 2 (P_{n-1} - P_{n-2}) - T_{n-2}``;
    two points get the chord at both ends.
    """
    n = len(p)
    if closed:
        return [mul(Fraction(1, 2), sub(p[(i + 1) % n], p[i - 1])) for i in range(n)]
    if n == 2:
        d = sub(p[1], p[0])
        return [d, d]
    inner = [mul(Fraction(1, 2), sub(p[i + 1], p[i - 1])) for i in range(1, n - 1)]
    first = sub(mul(2, sub(p[1], p[0])), inner[0])
    last = sub(mul(2, sub(p[-1], p[-2])), inner[-1])
    return [first, *inner, last]


def hermite_to_bezier(p0: Vec, p1: Vec, m0: Vec, m1: Vec) -> Segment:
    """``H(s) [p0, p1, m0, m1]`` as the Bezier ``[p0, p0 + m0/3, p1 - m1/3, p1]``."""
    third = Fraction(1, 3)
    return (p0, add(p0, mul(third, m0)), sub(p1, mul(third, m1)), p1)


def segment_starts(n: int, closed: bool, ends: str = "parabola") -> list[int]:
    """First point of every segment: ``n`` closed, ``n - 1`` open, ``n - 3`` for ``paper``."""
    if closed:
        return list(range(n))
    if ends == "paper":
        return list(range(1, n - 2))
    return list(range(n - 1))


BOUND = 2  # the README's default bound on natural magnitudes, in chords


def bounded(nat: Natural, d: Vec, bound: Num | None) -> Natural:
    """Both tangents scaled by ``bound |d| / max(|m0|, |m1|)`` when that is below 1."""
    if bound is None:
        return nat
    larger = max(dot(nat.m0, nat.m0), dot(nat.m1, nat.m1))
    limit = bound * bound * dot(d, d)
    if larger <= limit:
        return nat
    k = Fraction(math.sqrt(float(limit) / float(larger)))
    return nat._replace(m0=mul(k, nat.m0), m1=mul(k, nat.m1))


def natural_segments(
    p: Sequence[Vec],
    closed: bool = False,
    tension: Num | Sequence[Num] = 2,
    tangents: Sequence[Vec] | None = None,
    ends: str = "parabola",
    bound: Num | None = BOUND,
) -> tuple[list[Segment], list[Natural]]:
    """Bezier segments of the natural-bias curve, and each segment's :class:`Natural`.

    ``tangents`` overrides the Catmull-Rom heuristic (one tangent per point).
    ``tension`` is a number or one per point; it scales both tangents at its point.
    ``bound``: the README's bound (None: the paper's unbounded rule); the
    records keep the unbounded tangents.
    """
    n = len(p)
    m = list(tangents) if tangents is not None else catmull_rom_tangents(p, closed)
    t = list(tension) if isinstance(tension, Sequence) else [tension] * n
    segments: list[Segment] = []
    records: list[Natural] = []
    for i in segment_starts(n, closed, ends):
        j = (i + 1) % n
        nat = natural_pair(sub(p[j], p[i]), m[i], m[j])
        records.append(nat)
        nat = bounded(nat, sub(p[j], p[i]), bound)
        segments.append(hermite_to_bezier(p[i], p[j], mul(t[i], nat.m0), mul(t[j], nat.m1)))
    return segments, records


def fractions(points: Sequence[Sequence[Any]]) -> list[Vec]:
    """Points as exact fractions (floats are converted exactly)."""
    return [(Fraction(x), Fraction(y)) for x, y in points]


def as_floats(segments: Sequence[Segment]) -> list[list[list[float]]]:
    """Segments as nested float lists, shape ``(k, 4, 2)``."""
    return [[[float(c) for c in q] for q in seg] for seg in segments]
