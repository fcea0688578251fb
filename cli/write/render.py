"""``svg`` and ``path``: built curves to path data and SVG documents.

The drawing's size (the larger side of its box: it sets the default
precision) and the bounding boxes come from the library; here they are only
passed on.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..pipeline import Built, whole_set
from .pathdata import (
    MAX_ATTRIBUTE_BYTES,
    drawn_bbox,
    drawn_bboxes,
    path_data,
    set_path_data,
    split_path,
)

if TYPE_CHECKING:
    from ..requests import SvgRequest

DEFAULT_SIZE = "800"  # pixels, the larger side, when neither --width nor --height is given


def drawing_size(built: list[Built]) -> float:
    """The larger side of the union of the curves' exact bounding boxes."""
    boxes = [item.bbox for item in built]
    x0 = min(float(b[0]) for b in boxes)
    y0 = min(float(b[1]) for b in boxes)
    x1 = max(float(b[2]) for b in boxes)
    y1 = max(float(b[3]) for b in boxes)
    return max(x1 - x0, y1 - y0)


def units_of(built: list[Built]) -> list[list[Built]]:
    """The drawing units: a curve alone, or the rings of one unit (a polygon with its
    holes, a MultiPolygon, a shape) together, in order of their first ring."""
    out: list[list[Built]] = []
    where: dict[int, list[Built]] = {}
    for item in built:
        unit = item.source.unit
        if unit is None:
            out.append([item])
        elif id(unit) in where:
            where[id(unit)].append(item)
        else:
            where[id(unit)] = [item]
            out.append(where[id(unit)])
    return out


def unit_name(rings: list[Built]) -> str:
    """A drawing unit's name: its unit's, or its one curve's."""
    unit = rings[0].source.unit
    return rings[0].name if unit is None else unit.name


def path_bytes(item: Built, precision: int, y_down: bool) -> bytes:
    """The whole ``d`` of one curve, never split: what ``svg`` writes."""
    c = item.curve
    return path_data(c.segments, c.quadratic, c.apex, c.closed, precision, y_down)


def paths_of(
    built: list[Built], precision: int, y_down: bool, large: bool = True
) -> dict[int, bytes]:
    """The whole ``d`` of every curve (by ``id`` of its Built): the small curves of a set
    formatted in one pass (:func:`cli.write.pathdata.set_path_data`), a large one alone
    (:func:`path_bytes`; left out without ``large``, for the caller to stream)."""
    done = whole_set(built)
    if done is not None and int(np.diff(done.offsets).max()) <= _SET_SEGMENTS:
        texts = set_path_data(done.segments, done.drawing.quadratic, done.drawing.apex,
                              done.offsets, done.closed, precision, y_down)  # fmt: skip
        return {id(b): d for b, d in zip(built, texts, strict=True)}
    small = [b for b in built if len(b.curve.segments) <= _SET_SEGMENTS]
    alone = [b for b in built if len(b.curve.segments) > _SET_SEGMENTS] if large else []
    out = {id(b): path_bytes(b, precision, y_down) for b in alone}
    if len(small) < 2:
        return out | {id(b): path_bytes(b, precision, y_down) for b in small}
    from spline.points import offsets_of

    curves = [b.curve for b in small]
    sizes = [len(c.segments) for c in curves]
    offsets = offsets_of(sizes)
    texts = set_path_data(
        np.concatenate([c.segments for c in curves]),
        np.concatenate([c.quadratic for c in curves]),
        np.concatenate([c.apex for c in curves]),
        offsets,
        np.array([c.closed for c in curves]),
        precision,
        y_down,
    )
    return out | {id(b): d for b, d in zip(small, texts, strict=True)}


_SET_SEGMENTS = 1 << 14  # a curve of more segments is formatted alone (streamed, not held twice)


def unit_path_bytes(rings: list[Built], paths: dict[int, bytes]) -> bytes:
    """The ``d`` of a drawing unit: its rings' subpaths one after the other."""
    return b"".join(paths[id(item)] for item in rings)


def svg_options(request: SvgRequest) -> Any:
    """Validated drawing options (colours, widths) before any input is read."""
    from .svgdoc import SvgOptions, parse_colour, parse_length, parse_stroke_width

    def checked(flag: str, parse: Any, value: Any) -> Any:
        try:
            return None if value is None else parse(value)
        except ValueError as exc:
            from ..errors import UsageProblem

            raise UsageProblem(f"{flag}: {exc}") from None

    if request.show or request.compare:  # the overlays module only when asked
        from .overlays import parse_compare, parse_show

        checked("--show", parse_show, request.show)
        checked("--compare", parse_compare, request.compare)
    return SvgOptions(
        stroke=checked("--stroke", parse_colour, request.stroke),
        fill=checked("--fill", parse_colour, request.fill),
        stroke_width=checked("--stroke-width", parse_stroke_width, request.stroke_width),
        width=checked("--width", parse_length, request.width),
        height=checked("--height", parse_length, request.height),
    )


def svg_bytes(
    built: list[Built],
    precision: int,
    request: SvgRequest,
    settings: Any,
    compared: list[tuple[Any, list[Built]]],
) -> bytes:
    """One SVG document with a path per drawing unit (split when too long for one attribute).

    A unit of rings is one ``<path>`` with ``fill-rule="evenodd"``: its
    subpaths are its rings, so a fill leaves its holes open.

    ``compared`` holds each ``--compare`` setting with the curves built with it.
    """
    from dataclasses import replace

    from .svgdoc import DrawnCurve, svg_document

    y_down = request.y_down
    drawn = []
    paths = paths_of(built, precision, y_down, large=False) if len(built) > 1 else {}
    boxes = dict(zip(map(id, built), drawn_bboxes([b.bbox for b in built], y_down), strict=True))
    for rings in units_of(built):
        chunks = [d for item in rings for d in _whole_or_split(item, paths, precision, y_down)]
        if len(rings) > 1 and sum(map(len, chunks)) <= MAX_ATTRIBUTE_BYTES:
            chunks = [b"".join(chunks)]  # one <path>: the holes of its fill stay open
        box = boxes[id(rings[0])] if len(rings) == 1 else union([boxes[id(r)] for r in rings])
        unit = rings[0].source.unit is not None
        shut = all(r.closed for r in rings)  # a shape of open curves has no inside (no curve made)
        drawn.append(DrawnCurve(unit_name(rings), chunks, box, evenodd=unit, open=not shut))
    if settings.width is None and settings.height is None:
        # a document's user units would make a unit-sized drawing a few pixels wide
        wide = max(d.bbox[2] for d in drawn) - min(d.bbox[0] for d in drawn)
        tall = max(d.bbox[3] for d in drawn) - min(d.bbox[1] for d in drawn)
        size = {"width": DEFAULT_SIZE} if wide >= tall else {"height": DEFAULT_SIZE}
        settings = replace(settings, **size)
    layers = _layers(built, drawn, precision, request, settings, compared)
    return svg_document(drawn, replace(settings, precision=precision), layers)


def _layers(built: list[Built], drawn: list[Any], precision: int, request: SvgRequest,
            settings: Any, compared: list[tuple[Any, list[Built]]]) -> list[Any]:  # fmt: skip
    """Comparisons, overlays, then the legend (:mod:`cli.write.overlays`)."""
    if not request.show and not compared:
        return []
    from .overlays import compare_layers, legend_layer, overlay_layers, parse_show

    names, compare = parse_show(request.show), [s for s, _ in compared]
    if not names and not compare:
        return []
    size = drawing_size(built) or 1.0  # a single point: a unit box, as svgdoc
    y_down = request.y_down
    layers = []
    if compare:
        again = [(s, [d for b in bs for d in _chunks(b, precision, y_down)]) for s, bs in compared]
        boxes = [union([drawn_bbox(b.bbox, y_down) for b in bs]) for _, bs in compared]
        layers += compare_layers(again, size, precision, boxes)
    relaxed = [() if b.relaxed is None else b.relaxed.relaxed for b in built]
    curves = [b.curve for b in built]
    inputs = [None if b.simplified is None else b.source.points for b in built]
    layers += overlay_layers(curves, names, size, precision, y_down, relaxed, inputs)
    if compare:
        # under everything drawn so far: the curves and the overlays that leave their box
        boxes = [d.bbox for d in drawn] + [x.bbox for x in layers if x.bbox is not None]
        box = tuple(f(b[i] for b in boxes) for i, f in enumerate((min, min, max, max)))
        curve = request.curve
        main = curve.bias + ("" if curve.tension is None else f", t = {curve.tension:g}")
        layers.append(legend_layer((main, settings.stroke or "black"), compare, box, size,
                                   precision))  # fmt: skip
    return layers


def _whole_or_split(
    item: Built, paths: dict[int, bytes], precision: int, y_down: bool
) -> list[bytes]:
    """The curve's ``d`` in one piece, or split when too long for one attribute (a curve
    alone: :func:`cli.write.pathdata.split_path`, which streams a large one)."""
    d = paths.get(id(item))
    if d is None or len(d) > MAX_ATTRIBUTE_BYTES:
        return _chunks(item, precision, y_down)
    return [d]


def _chunks(item: Built, precision: int, y_down: bool) -> list[bytes]:
    c = item.curve
    return split_path(c.segments, c.quadratic, c.apex, c.closed, precision, y_down)


def union(boxes: list[Any]) -> tuple[float, float, float, float]:
    """The box holding every ``(xmin, ymin, xmax, ymax)`` of ``boxes``."""
    return (
        min(b[0] for b in boxes),
        min(b[1] for b in boxes),
        max(b[2] for b in boxes),
        max(b[3] for b in boxes),
    )
