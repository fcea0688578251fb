"""``check``: the library's report per curve, as text or JSON, and ``--require``.

The text needs counts only: it reads the report's arrays (case counts, the
first inflections) and never builds the per-segment records; JSON writes them
(:mod:`cli.write.report_json`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..names import quote, shown_text
from ..numtext.formatter import format_number
from ..pipeline import Built, shown
from ..read.model import InputError

if TYPE_CHECKING:
    from spline.report import Report

REQUIRES = {"convex": "convex", "simple": "simple", "contains-polygon": "contains_polygon"}
SET_REQUIRES = ("disjoint",)  # judged on the set (cli.write.report_set)


@dataclass(frozen=True)
class Checked:
    """One curve's report, with its name, its shown source and ``--keep-simple``'s points."""

    name: str
    source: str
    report: Report
    relaxed: list[dict[str, Any]] | None
    simplified: dict[str, Any] | None = None
    """``--simplify``'s ``kept`` input indices and ``max_deviation`` (None without it)."""
    inputs: int = 0
    """The number of input points."""
    polygon: str | None = None
    """The name of the shape whose ring this curve is (None: not a ring of one)."""
    role: str | None = None
    """``"exterior"`` or ``"interior"`` for a ring."""
    key: int = 0
    """``id`` of the :class:`Built` reported."""


def reports_of(good: Sequence[tuple[str, list[Built]]], errors: list[str]) -> list[Checked]:
    """One report per curve, named, in input order; a failed one's message goes to ``errors``."""
    import gc

    from spline import SplineError
    from spline.report import report, reports

    from ..errors import user_terms

    out = []
    # records built from the reports (JSON) are many small objects with no
    # cycles among them: the cyclic collector would only rescan them
    gc.disable()
    try:
        from .. import progress

        for k, (source, built) in enumerate(good):
            what = built[0].name if len(built) == 1 else f"{len(built)} curves"
            which = f"checking input {k + 1} of {len(good)}, " if len(good) > 1 else "checking "
            progress.now(f"{which}{shown(source)}: {what}", counted=len(good) == 1)
            together: list[Report | None]
            try:  # the whole set in one pass; a refusal is then named curve by curve
                together = list(reports([item.curve for item in built]))
            except SplineError:
                together = [None] * len(built)
            for item, checked in zip(built, together, strict=True):
                relaxed = None if item.relaxed is None else _relaxed(item)
                try:
                    checked = report(item.curve) if checked is None else checked
                except SplineError as exc:
                    where = item.source
                    message = f"curve {quote(item.name)}: {user_terms(str(exc))}"
                    errors.append(str(InputError(where.source, where.place, message)))
                    continue
                simplified = None
                if item.simplified is not None:
                    simplified = {
                        "kept": item.simplified.kept.tolist(),
                        "max_deviation": item.simplified.max_deviation,
                    }
                named = shown_text(shown(source))
                inputs = len(item.source.points)
                unit = item.source.unit
                out.append(Checked(item.name, named, checked, relaxed, simplified, inputs,
                                   None if unit is None else unit.name, item.source.role,
                                   id(item)))  # fmt: skip
    finally:
        gc.enable()
    return out


def _relaxed(item: Built) -> list[dict[str, Any]]:
    """``--keep-simple``'s lowered points: input index and the tension they got."""
    assert item.relaxed is not None
    tension = item.relaxed.tension
    return [{"point": i, "tension": float(tension[i])} for i in item.relaxed.relaxed.tolist()]


def _fields(r: Checked) -> dict[str, Any]:
    fields: dict[str, Any] = {"name": r.name, "source": r.source}
    if r.polygon is not None:
        fields.update(polygon=r.polygon, ring=r.role)
    return fields


def report_bytes(reports: list[Checked], fmt: str, sets: str = "") -> bytes:
    """``{"version": 1, "curves": [...], ...}`` for JSON; aligned lines for text.

    ``sets`` is :mod:`cli.write.report_set`'s part: JSON members after
    ``curves``, or text sections after the curves'.
    """
    if fmt == "json":
        import gc

        from spline.analysis.records import segment_tables

        from .report_json import report_parts, segment_parts_each

        # one compact line per curve; written in pieces, encoded piece by
        # piece: the document exists once, as the bytes returned
        parts = ['{"version": 1, "curves": [\n']
        gc.disable()
        try:
            segments = segment_parts_each(segment_tables([r.report.curve for r in reports]))
            for n, (r, rows) in enumerate(zip(reports, segments, strict=True)):
                extra = {} if r.relaxed is None else {"relaxed": r.relaxed}
                extra.update(r.simplified or {})
                parts += report_parts(_fields(r), r.report, extra, rows)
                parts.append(",\n" if n + 1 < len(reports) else "\n")
        finally:
            gc.enable()
        parts.append("],\n" + sets + "}\n" if sets else "]}\n")
        return b"".join(part.encode() for part in parts)
    return ("".join(_text(r) for r in reports) + sets).encode()


def _yes(value: object) -> str:
    return "n/a (open)" if value is None else ("yes" if value else "no")


PLACES = 3  # decimals beyond those that keep 1e-4 of the curve's size: 1e-7 of it


def decimals_for(box: Sequence[float]) -> int:
    """The decimals of places in the text report of a curve (or curves) of box ``box``
    ``(xmin, ymin, xmax, ymax)``: within 1e-7 of its diagonal, so that a crossing of a GPS
    trace or of a map in metres at 5e6 is located to its millimetre, not to 6 digits."""
    import math

    from ..numtext.formatter import MAX_PRECISION, default_precision

    size = math.hypot(box[2] - box[0], box[3] - box[1])
    if not math.isfinite(size):
        return 6
    if size > _FIXED:  # fewer than none: 1e-7 of the size is a power of ten above 1
        return PLACES + 4 - math.ceil(math.log10(size))
    return min(default_precision(size) + PLACES, MAX_PRECISION)


_FIXED = 1e15  # beyond this a float's fixed-point text has digits below its precision


def place_text(x: float, decimals: int) -> str:
    """A coordinate in the text report: :func:`format_number` at ``decimals``, or, where
    fixed point would print digits below a float's precision (at 1e70, seventy of them),
    the significant digits those decimals keep (a negative count: tens, hundreds, ...).

    >>> place_text(2.5, 3), place_text(1e70, -63), place_text(1.2345678e70, -63)
    ('2.5', '1e+70', '1.2345678e+70')
    """
    import math

    if abs(x) < _FIXED and decimals >= 0 or not math.isfinite(x) or x == 0:
        return format_number(x, max(decimals, 0))
    digits = math.floor(math.log10(abs(x))) + 1 + decimals
    return format(x, f".{min(max(digits, 1), 17)}g")


def points_text(items: Sequence[Any], count: int, decimals: int) -> str:
    """``count`` points, the first eight of them shown (``items`` holds at least those)."""
    if not count:
        return "none"
    shown_items = [f"({place_text(p[0], decimals)}, {place_text(p[1], decimals)})"
                   for p in items[:8]]  # fmt: skip
    more = f" and {count - 8} more" if count > 8 else ""
    return f"{count}: " + " ".join(shown_items) + more


def _text(c: Checked) -> str:
    from spline.analysis.records import case_counts

    r = c.report
    cases = case_counts(r.curve)
    case_text = ", ".join(f"{name} {cases[name]}" for name in ("i", "ii", "iii", "degenerate"))
    area = "n/a (open)" if r.area is None else f"{r.area:.9g}"
    bends, stops = r.located
    d = decimals_for(r.bbox)
    lines = [
        f"{c.name} ({c.source}): {'closed' if r.closed else 'open'}, "
        f"{r.points} points, {r.segments} segment{'' if r.segments == 1 else 's'}",
        *([f"  ring                {c.role} of {quote(c.polygon)}"] if c.polygon else []),
        f"  convex              {_yes(r.convex)}",
        f"  simple              {_yes(r.simple)}",
        f"  contains polygon    {_yes(r.contains_polygon)}",
        f"  self-intersections  {points_text(r.self_intersections, len(r.self_intersections), d)}",
        *(["  overlap             yes (a stretch traced more than once)"] if r.overlap else []),
        f"  inflections         {points_text(bends.point[:8].tolist(), len(bends.s), d)}",
        f"  cusps               {points_text(stops.point[:8].tolist(), len(stops.s), d)}",
        f"  length              {r.length:.9g}",
        f"  area                {area}",
        "  bbox                " + " ".join(place_text(v, d) for v in r.bbox),
        f"  cases               {case_text}",
    ]
    if r.curve.bound is not None:  # natural bias with a bound: what it did
        n = int(r.curve.bounded.sum())
        lines.append(f"  bounded             {n} segment{'' if n == 1 else 's'}")
    if c.relaxed is not None:
        lines.append(f"  relaxed             {len(c.relaxed)} points")
    if c.simplified is not None:
        lines.append(
            f"  kept                {len(c.simplified['kept'])} of {c.inputs} points, "
            f"max deviation {c.simplified['max_deviation']:.6g}"
        )
    if r.dropped:
        lines.append(f"  dropped repeats     {len(r.dropped)}")
    return "\n".join(lines) + "\n"


def failed_requirements(reports: list[Checked], require: tuple[str, ...]) -> list[str]:
    """One message per curve and missing property."""
    failures = []
    for c in reports:
        for name in require:
            if name in SET_REQUIRES:
                continue
            value = getattr(c.report, REQUIRES[name])
            if not value:
                what = "is open (no polygon to contain)" if value is None else f"is not {name}"
                if name == "contains-polygon" and value is False:
                    what = "does not contain its polygon"
                failures.append(f"{c.source}: curve {quote(c.name)} {what}")
    return failures
