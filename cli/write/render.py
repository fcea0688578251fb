"""``svg`` and ``path``: built curves to path data and SVG documents.

The drawing's extent (for the default precision) and the bounding boxes come
from the library; here they are only passed on.
"""

from __future__ import annotations

from typing import Any

from ..pipeline import Built
from .pathdata import drawn_bbox, path_data, split_path

DEFAULT_SIZE = "800"  # pixels, the larger side, when neither --width nor --height is given


def extent(built: list[Built]) -> float:
    """The larger side of the union of the curves' exact bounding boxes."""
    boxes = [item.bbox for item in built]
    x0 = min(float(b[0]) for b in boxes)
    y0 = min(float(b[1]) for b in boxes)
    x1 = max(float(b[2]) for b in boxes)
    y1 = max(float(b[3]) for b in boxes)
    return max(x1 - x0, y1 - y0)


def path_bytes(item: Built, precision: int, y_down: bool) -> bytes:
    """The whole ``d`` of one curve, never split: what ``svg`` writes."""
    c = item.curve
    return path_data(c.segments, c.quadratic, c.apex, c.closed, precision, y_down)


def svg_options(opts: dict[str, Any]) -> Any:
    """Validated drawing options (colours, widths) before any input is read."""
    from .svgdoc import SvgOptions, parse_colour, parse_length, parse_stroke_width

    def checked(flag: str, parse: Any, value: Any) -> Any:
        try:
            return None if value is None else parse(value)
        except ValueError as exc:
            from ..errors import UsageProblem

            raise UsageProblem(f"{flag}: {exc}") from None

    if opts.get("show") or opts.get("compare"):  # the overlays module only when asked
        from .overlays import parse_compare, parse_show

        checked("--show", parse_show, opts.get("show", ""))
        checked("--compare", parse_compare, opts.get("compare"))
    return SvgOptions(
        stroke=checked("--stroke", parse_colour, opts["stroke"]),
        fill=checked("--fill", parse_colour, opts["fill"]),
        stroke_width=checked("--stroke-width", parse_stroke_width, opts["stroke_width"]),
        width=checked("--width", parse_length, opts["width"]),
        height=checked("--height", parse_length, opts["height"]),
    )


def svg_bytes(built: list[Built], precision: int, opts: dict[str, Any], settings: Any) -> bytes:
    """One SVG document with a path per curve (split when too long for one attribute)."""
    from dataclasses import replace

    from .svgdoc import DrawnCurve, svg_document

    y_down = opts["y_down"]
    drawn = []
    for item in built:
        c = item.curve
        chunks = split_path(c.segments, c.quadratic, c.apex, c.closed, precision, y_down)
        drawn.append(DrawnCurve(item.name, chunks, drawn_bbox(item.bbox, y_down)))
    if settings.width is None and settings.height is None:
        # a document's user units would make a unit-sized drawing a few pixels wide
        wide = max(d.bbox[2] for d in drawn) - min(d.bbox[0] for d in drawn)
        tall = max(d.bbox[3] for d in drawn) - min(d.bbox[1] for d in drawn)
        size = {"width": DEFAULT_SIZE} if wide >= tall else {"height": DEFAULT_SIZE}
        settings = replace(settings, **size)
    layers = _layers(built, drawn, precision, opts, settings)
    return svg_document(drawn, replace(settings, precision=precision), layers)


def _layers(built: list[Built], drawn: list[Any], precision: int, opts: dict[str, Any],
            settings: Any) -> list[Any]:  # fmt: skip
    """Comparisons, overlays, then the legend (cli/write/overlays.py)."""
    if not opts.get("show") and not opts.get("compare"):
        return []
    from .overlays import compare_layers, legend_layer, overlay_layers, parse_compare, parse_show

    names, compare = parse_show(opts.get("show") or ""), parse_compare(opts.get("compare"))
    if not names and not compare:
        return []
    size = extent(built) or 1.0  # a single point: a unit box, as svgdoc
    y_down = opts["y_down"]
    layers = []
    if compare:
        rebuilt = [(s, _rebuilt(built, s, opts)) for s in compare]
        again = [(s, [d for b in bs for d in _chunks(b, precision, y_down)]) for s, bs in rebuilt]
        boxes = [_union([drawn_bbox(b.bbox, y_down) for b in bs]) for _, bs in rebuilt]
        layers += compare_layers(again, size, precision, boxes)
    relaxed = [() if b.relaxed is None else b.relaxed.relaxed for b in built]
    curves = [b.curve for b in built]
    inputs = [None if b.simplified is None else b.source.points for b in built]
    layers += overlay_layers(curves, names, size, precision, y_down, relaxed, inputs)
    if compare:
        # under everything drawn so far: the curves and the overlays that leave their box
        boxes = [d.bbox for d in drawn] + [x.bbox for x in layers if x.bbox is not None]
        box = tuple(f(b[i] for b in boxes) for i, f in enumerate((min, min, max, max)))
        main = opts["bias"] + ("" if opts.get("tension") is None else f", t = {opts['tension']:g}")
        layers.append(legend_layer((main, settings.stroke or "black"), compare, box, size,
                                   precision))  # fmt: skip
    return layers


def _chunks(item: Built, precision: int, y_down: bool) -> list[bytes]:
    c = item.curve
    return split_path(c.segments, c.quadratic, c.apex, c.closed, precision, y_down)


def _union(boxes: list[Any]) -> tuple[float, float, float, float]:
    """The box holding every ``(xmin, ymin, xmax, ymax)`` of ``boxes``."""
    return (
        min(b[0] for b in boxes),
        min(b[1] for b in boxes),
        max(b[2] for b in boxes),
        max(b[3] for b in boxes),
    )


def _rebuilt(built: list[Built], setting: Any, opts: dict[str, Any]) -> list[Built]:
    """The same input curves built again with a comparison's bias or tension."""
    from dataclasses import replace

    from ..commands import curve_options
    from ..pipeline import build_curve

    # the main curves already warned; a simplified curve is compared on its kept points
    base = replace(curve_options(opts, quiet=True), simplify=None)
    sources = [_kept(b) for b in built]
    if setting.bias is not None:
        return [build_curve(s, replace(base, bias=setting.bias)) for s in sources]
    # a tension comparison overrides the input's tension column too
    options = replace(base, tension=setting.tension)
    return [build_curve(replace(s, tension=None), options) for s in sources]


def _kept(item: Built) -> Any:
    """The input curve, or its points that ``--simplify`` kept (and their columns)."""
    from dataclasses import replace

    if item.simplified is None:
        return item.source
    kept = item.simplified.kept

    def rows(a: Any) -> Any:
        return None if a is None else a[kept]

    src = item.source
    return replace(src, points=src.points[kept], tangents=rows(src.tangents),
                   tension=rows(src.tension), bias=rows(src.bias))  # fmt: skip
