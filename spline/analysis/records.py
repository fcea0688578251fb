"""The per-segment natural-bias records of a curve, as arrays and as dicts.

Notation: ``a0, a1`` the natural magnitudes (before tension) of a segment,
``t0, t1`` the tensions at its ends, ``C`` its chord.

:class:`SegmentTable` holds them as arrays ``(k,)``; :func:`records` turns
the table into one plain dict per segment (:class:`SegmentInfo`), which is
what the report's ``segment_info`` and ``check``'s JSON show.  On a million
segments the dicts cost more than the geometry, so they are built only when
asked for.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple, TypedDict

import numpy as np
from numpy.typing import NDArray

from ..builder.bias import CASES, KINDS
from ..builder.curve import Curve
from ..builder.natural import natural_records
from ..points import Array


class SegmentInfo(TypedDict):
    """The natural-bias record of one segment."""

    case: str
    degenerate: str | None
    x: float | None
    y: float | None
    b: float
    tension: float
    bounded: bool


class SegmentTable(NamedTuple):
    """:func:`segment_info` as arrays ``(k,)``: ``case`` and ``kind`` index
    ``spline.builder.bias.CASES`` and ``KINDS``; ``x``, ``y`` NaN where undefined."""

    case: NDArray[np.int8]
    kind: NDArray[np.int8]
    x: Array
    y: Array
    b: Array
    tension: Array
    bounded: NDArray[np.bool_]


def _maybe(values: Array) -> list[float | None]:
    """The values as floats, None where not finite (JSON has no NaN or inf)."""
    out: list[float | None] = values.tolist()
    if not np.isfinite(values).all():
        out = [v if v is not None and np.isfinite(v) else None for v in out]
    return out


def segment_table(curve: Curve) -> SegmentTable:
    """:func:`segment_info` as arrays (:class:`SegmentTable`)."""
    return segment_tables([curve])[0]


def segment_tables(curves: Sequence[Curve]) -> list[SegmentTable]:
    """:func:`segment_table` of each curve, computed over all their segments at once: the
    same arithmetic on the same values, so the same bits (a set's curves are views of one
    solve; per curve only the views are cut).

    >>> from spline import build
    >>> both = [build([[0, 0], [1, 1], [2, 0]]), build([[0, 0], [3, 1], [2, 5]], closed=True)]
    >>> [len(t.case) for t in segment_tables(both)]
    [2, 3]
    """
    if not curves:
        return []
    nat = [natural_records(c) for c in curves]
    k = np.array([len(c.segments) for c in curves])
    n = np.array([len(c.points) for c in curves])
    first = np.repeat(np.cumsum(n) - n, k)  # each segment's curve's first point
    start = np.concatenate([c.start for c in curves]) + first
    end = np.concatenate([c.end for c in curves]) + first
    p = np.concatenate([c.points for c in curves])
    t = np.concatenate([c.tension for c in curves])
    natural = np.concatenate([r.natural for r in nat])
    a0, a1 = natural[:, 0], natural[:, 1]
    t0, t1 = t[start], t[end]
    chord = p[end] - p[start]
    h = np.hypot(chord[:, 0], chord[:, 1])
    total = a0 + a1
    with np.errstate(invalid="ignore", divide="ignore"):
        b = np.where(total > 0, (a0 - a1) / total, 0.0)
    scale = np.concatenate([c.drawing.scale for c in curves])
    tension = (t0 * a0 + t1 * a1) * scale / (2.0 * h)
    xy = np.concatenate([r.xy for r in nat])
    case = np.concatenate([c.case for c in curves])
    kind = np.concatenate([r.kind for r in nat])
    bounded = np.concatenate([c.bounded for c in curves])
    x, y = xy[:, 0], xy[:, 1]
    cuts = np.concatenate([[0], np.cumsum(k)]).tolist()
    return [
        SegmentTable(
            case[lo:hi], kind[lo:hi], x[lo:hi], y[lo:hi], b[lo:hi], tension[lo:hi], bounded[lo:hi]
        )  # fmt: skip
        for lo, hi in zip(cuts[:-1], cuts[1:], strict=True)
    ]


def records(table: SegmentTable) -> list[SegmentInfo]:
    """The table's rows as :class:`SegmentInfo` dicts."""
    cases = [CASES[c] for c in table.case.tolist()]
    kinds = [KINDS[c] for c in table.kind.tolist()]
    rows = zip(cases, kinds, _maybe(table.x), _maybe(table.y), table.b.tolist(),
               table.tension.tolist(), table.bounded.tolist(), strict=True)  # fmt: skip
    return [
        {"case": c, "degenerate": k, "x": x, "y": y, "b": bb, "tension": t, "bounded": u}
        for c, k, x, y, bb, t, u in rows
    ]


def case_counts(curve: Curve) -> dict[str, int]:
    """Segments per natural case, ``{"degenerate": n0, "i": n1, "ii": n2, "iii": n3}``.

    >>> from spline import build
    >>> case_counts(build([[0, 0], [1, 1], [2, 0]]))
    {'degenerate': 0, 'i': 2, 'ii': 0, 'iii': 0}
    """
    counts = np.bincount(curve.case, minlength=len(CASES)).tolist()
    return dict(zip(CASES, counts, strict=False))


def segment_info(curve: Curve) -> list[SegmentInfo]:
    """Per segment: natural case, degenerate kind, ``x``, ``y``, bias ``b``, tension, bounded.

    ``b = (a0 - a1) / (a0 + a1)`` (0 when both vanish) and the equivalent manual
    tension ``(t0 a0 + t1 a1) / (2 |C|)``, ``t0``, ``t1`` the tensions at the ends,
    from the natural magnitudes whatever the bias mode (times the bound's
    factor where natural bias was bounded: the tension the segment is drawn
    with); ``x``, ``y`` are None where the heuristic's tangent vanishes;
    ``bounded`` whether the bound scaled the segment's magnitudes down
    (``build(bound=...)``; always False for ``none`` and ``manual``).

    >>> from spline import build
    >>> info = segment_info(build([[0, 0], [1, 1], [2, 0]]))[0]
    >>> info["case"], info["degenerate"], info["x"], info["y"], info["bounded"]
    ('i', None, 0.5, 0.5, False)
    >>> round(info["b"], 12), round(info["tension"], 12)  # a0 = sqrt(5) / 2, a1 = 1 / 2
    (0.38196601125, 1.144122805635)
    """
    return records(segment_table(curve))
