"""The geometry report of a curve: plain data, ready to print or dump as JSON.

Notation: ``p`` points, ``s`` segment parameter, ``t`` tension, ``a0, a1`` the
natural magnitudes (before tension) of a segment, ``C`` its chord, ``E`` the
curve's extent (bounding box diagonal).

Everything is computed on the exact Bezier segments; only the search for
self-intersections flattens the curve, by default within ``1e-6 E``
(``DEFAULT_TOLERANCE``), before refining them on the segments.  The area is
the absolute value of the signed area (for a self-crossing curve the integral
of the winding number: a figure eight's two lobes cancel); ``orientation``
gives its sign.  The
report holds Python floats, ints, bools, strings, tuples, lists, dicts and
None only.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from numbers import Real
from typing import TypedDict

import numpy as np

from .bias import CASES, KINDS
from .convexity import convex
from .crossings import self_intersections
from .curve import Curve
from .errors import SplineError
from .inflection import Located, shape_of, special_points
from .length import length
from .region import bbox, contains_polygon, signed_area

DEFAULT_TOLERANCE = 1e-6


class PointInfo(TypedDict):
    """A located point: its segment, parameter and position."""

    segment: int
    s: float
    point: tuple[float, float]


class SegmentInfo(TypedDict):
    """The natural-bias record of one segment."""

    case: str
    degenerate: str | None
    x: float | None
    y: float | None
    b: float
    tension: float


@dataclass(frozen=True)
class Report:
    """The geometry report (see :func:`report`).

    ``points`` and ``segments`` are counts; ``dropped`` the input indices of
    dropped repeated points; ``simple`` is False at a crossing, a touch or an
    overlap (a stretch traced twice, which lists no point); ``inflections``
    and ``cusps`` give ``segment``, ``s`` and ``point``; ``contains_polygon``,
    ``area`` and ``orientation`` are None for an open curve; ``bbox`` is
    ``(xmin, ymin, xmax, ymax)``; ``tolerance`` the flattening's used for the
    crossings; ``segment_info`` one record per segment (:func:`segment_info`).
    """

    closed: bool
    points: int
    segments: int
    dropped: tuple[int, ...]
    convex: bool
    simple: bool
    self_intersections: list[tuple[float, float]]
    inflections: list[PointInfo]
    cusps: list[PointInfo]
    contains_polygon: bool | None
    length: float
    area: float | None
    orientation: str | None
    bbox: tuple[float, float, float, float]
    tolerance: float
    segment_info: list[SegmentInfo]

    def as_dict(self) -> dict[str, object]:
        """The fields as a plain ``dict`` (shallow: the values are already plain)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _points(found: Located) -> list[PointInfo]:
    xy = found.point.tolist()
    return [
        {"segment": i, "s": s, "point": (p[0], p[1])}
        for i, s, p in zip(found.segment.tolist(), found.s.tolist(), xy, strict=True)
    ]


def _maybe(values: np.ndarray) -> list[float | None]:
    """The values as floats, None where not finite (JSON has no NaN or inf)."""
    out: list[float | None] = values.tolist()
    if not np.isfinite(values).all():
        out = [v if v is not None and np.isfinite(v) else None for v in out]
    return out


def segment_info(curve: Curve) -> list[SegmentInfo]:
    """Per segment: natural case, degenerate kind, ``x``, ``y``, bias ``b`` and tension.

    ``b = (a0 - a1) / (a0 + a1)`` (0 when both vanish) and the equivalent manual
    tension ``(t0 a0 + t1 a1) / (2 |C|)``, ``t0``, ``t1`` the tensions at the ends,
    from the natural magnitudes whatever the bias mode; ``x``, ``y`` are None
    where the heuristic's tangent vanishes.

    >>> from spline import build
    >>> info = segment_info(build([[0, 0], [1, 1], [2, 0]]))[0]
    >>> info["case"], info["degenerate"], info["x"], info["y"]
    ('i', None, 0.5, 0.5)
    >>> round(info["b"], 12), round(info["tension"], 12)  # a0 = sqrt(5) / 2, a1 = 1 / 2
    (0.38196601125, 1.144122805635)
    """
    a0, a1 = curve.natural[:, 0], curve.natural[:, 1]
    t0, t1 = curve.tension[curve.start], curve.tension[curve.end]
    chord = curve.points[curve.end] - curve.points[curve.start]
    h = np.hypot(chord[:, 0], chord[:, 1])
    total = a0 + a1
    with np.errstate(invalid="ignore", divide="ignore"):
        b = np.where(total > 0, (a0 - a1) / total, 0.0)
    tension = (t0 * a0 + t1 * a1) / (2.0 * h)
    cases = [CASES[c] for c in curve.case.tolist()]
    kinds = [KINDS[c] for c in curve.kind.tolist()]
    rows = zip(cases, kinds, _maybe(curve.xy[:, 0]), _maybe(curve.xy[:, 1]), b.tolist(),
               tension.tolist(), strict=True)  # fmt: skip
    return [
        {"case": c, "degenerate": k, "x": x, "y": y, "b": bb, "tension": t}
        for c, k, x, y, bb, t in rows
    ]


def _tolerance(tolerance: object, size: float) -> float:
    if tolerance is None:
        return DEFAULT_TOLERANCE * size
    ok = isinstance(tolerance, Real) and not isinstance(tolerance, bool)
    if not ok or not np.isfinite(float(tolerance)) or float(tolerance) <= 0:  # type: ignore[arg-type]
        raise SplineError(f"`tolerance` must be a finite number > 0, got {tolerance!r}")
    return float(tolerance)  # type: ignore[arg-type]


def report(curve: Curve, *, tolerance: float | None = None) -> Report:
    """The geometry report of ``curve``.

    ``tolerance`` is the flattening's for the self-intersection search
    (default ``1e-6`` of the bounding box diagonal).

    >>> from spline import build
    >>> r = report(build([[1, 0], [0, 1], [-1, 0], [0, -1]], closed=True))  # 4 parabolas
    >>> r.convex, r.simple, r.contains_polygon, r.orientation, round(r.area, 6)
    (True, True, True, 'counterclockwise', 3.333333)
    """
    if not isinstance(curve, Curve):
        raise SplineError(f"`curve` must be a spline.Curve, got {type(curve).__name__}")
    seg, closed = curve.segments, curve.closed
    sh = shape_of(seg)
    box = bbox(sh)
    size = float(np.hypot(box[2] - box[0], box[3] - box[1]))
    tol = _tolerance(tolerance, size)
    found = self_intersections(seg, closed, tol, size, shape=sh)
    simple = len(found.point) == 0 and not found.overlap
    area = signed_area(sh) if closed else None
    orientation = None if area is None else "counterclockwise" if area >= 0 else "clockwise"
    contains = None
    if closed:
        contains = contains_polygon(seg, curve.points, simple=simple, tolerance=tol, shape=sh)
    special = special_points(sh)
    bends, stops = special
    return Report(
        closed=closed,
        points=len(curve.points),
        segments=len(seg),
        dropped=curve.dropped,
        convex=convex(sh, closed, special),
        simple=simple,
        self_intersections=[(x, y) for x, y in found.point.tolist()],
        inflections=_points(bends),
        cusps=_points(stops),
        contains_polygon=contains,
        length=length(seg),
        area=None if area is None else abs(area),
        orientation=orientation,
        bbox=(float(box[0]), float(box[1]), float(box[2]), float(box[3])),
        tolerance=tol,
        segment_info=segment_info(curve),
    )
