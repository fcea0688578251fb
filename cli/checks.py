"""``check``: the library's report per curve, as text or JSON, and ``--require``."""

from __future__ import annotations

import json
from collections import Counter
from typing import Any

from .pipeline import Built, shown

REQUIRES = {"convex": "convex", "simple": "simple", "contains-polygon": "contains_polygon"}


def reports_of(good: list[tuple[str, list[Built]]]) -> list[dict[str, Any]]:
    """One plain-data report per curve, named, in input order."""
    import gc

    from spline.report import report

    out = []
    # millions of small records and no cycles among them: the cyclic collector
    # would only rescan them again and again while they are built
    gc.disable()
    try:
        for source, built in good:
            for item in built:
                fields = report(item.curve).as_dict()
                if item.relaxed is not None:
                    fields["relaxed"] = _relaxed(item)
                out.append({"name": item.name, "source": shown(source), **fields})
    finally:
        gc.enable()
    return out


def _relaxed(item: Built) -> list[dict[str, Any]]:
    """``--keep-simple``'s lowered points: input index and the tension they got."""
    assert item.relaxed is not None
    tension = item.relaxed.tension
    return [{"point": i, "tension": float(tension[i])} for i in item.relaxed.relaxed.tolist()]


def report_bytes(reports: list[dict[str, Any]], fmt: str) -> bytes:
    """``{"version": 1, "curves": [...]}`` for JSON; aligned lines for text."""
    if fmt == "json":
        # one curve per line: json's C encoder runs only without indent (indent=2
        # took 30 s on a million segment records)
        curves = ",\n".join(json.dumps(r, allow_nan=False) for r in reports)
        return ('{"version": 1, "curves": [\n' + curves + "\n]}\n").encode()
    return "".join(_text(r) for r in reports).encode()


def _yes(value: object) -> str:
    return "n/a (open)" if value is None else ("yes" if value else "no")


def _points(items: list[Any]) -> str:
    if not items:
        return "none"
    shown_items = [f"({p[0]:.6g}, {p[1]:.6g})" for p in items[:8]]
    more = f" and {len(items) - 8} more" if len(items) > 8 else ""
    return f"{len(items)}: " + " ".join(shown_items) + more


def _text(r: dict[str, Any]) -> str:
    cases = Counter(info["case"] for info in r["segment_info"])
    case_text = ", ".join(f"{name} {cases[name]}" for name in ("i", "ii", "iii", "degenerate"))
    area = "n/a (open)" if r["area"] is None else f"{r['area']:.9g}"
    lines = [
        f"{r['name']} ({r['source']}): {'closed' if r['closed'] else 'open'}, "
        f"{r['points']} points, {r['segments']} segments",
        f"  convex              {_yes(r['convex'])}",
        f"  simple              {_yes(r['simple'])}",
        f"  contains polygon    {_yes(r['contains_polygon'])}",
        f"  self-intersections  {_points(r['self_intersections'])}",
        f"  inflections         {_points([i['point'] for i in r['inflections']])}",
        f"  cusps               {_points([c['point'] for c in r['cusps']])}",
        f"  length              {r['length']:.9g}",
        f"  area                {area}",
        "  bbox                " + " ".join(f"{v:.9g}" for v in r["bbox"]),
        f"  cases               {case_text}",
    ]
    if "relaxed" in r:
        lines.append(f"  relaxed             {len(r['relaxed'])} points")
    if r.get("dropped"):
        lines.append(f"  dropped repeats     {len(r['dropped'])}")
    return "\n".join(lines) + "\n"


def failed_requirements(reports: list[dict[str, Any]], require: tuple[str, ...]) -> list[str]:
    """One message per curve and missing property."""
    failures = []
    for r in reports:
        for name in require:
            value = r[REQUIRES[name]]
            if not value:
                what = "is open (no polygon to contain)" if value is None else f"is not {name}"
                if name == "contains-polygon" and value is False:
                    what = "does not contain its polygon"
                failures.append(f"{r['source']}: curve {r['name']!r} {what}")
    return failures
