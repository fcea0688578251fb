"""``svg --show`` and ``--compare``: the overlays' geometry as SVG layers, and their options.

Notation: ``p`` points, ``S`` the drawing's size (the larger side of its box), ``P`` the precision
(decimals); the geometry comes from :mod:`spline.overlay` in curve
coordinates (y up) and is only formatted here: y negated unless ``y_down``,
numbers by :func:`cli.numtext.formatter.format_rows`.

Each overlay is one ``<g class="overlay-NAME">`` (with a ``<path>`` per
curve and kind of mark) after the curves, styled by presentation attributes
that CSS overrides: :data:`STYLES` (colours) and sizes relative to ``E``
(:data:`spline.overlay.SIZES`).  A comparison is ``<g class="compare
compare-J">`` with the colour and dash of :data:`PALETTE` (dash lengths in
units of ``E / 200``); the legend, ``<g class="legend">``, sits under the
curves and the viewBox grows to hold it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from ..names import quote
from ..numtext.formatter import format_number, format_rows
from .pathdata import MAX_ATTRIBUTE_BYTES
from .svgdoc import Layer

OVERLAYS = (
    "points",
    "polygon",
    "tangents",
    "handles",
    "apex",
    "inflections",
    "intersections",
    "comb",
    "relaxed",
    "bounded",
    "kept",
)
BIASES = ("none", "natural", "manual")
LEGEND_FONT = 10  # the legend's font size before its scale (see cli.write.svgdoc.Layer)
STYLES = {  # stroke, fill of each overlay
    "points": ("none", "#222222"),
    "polygon": ("#888888", "none"),
    "tangents": ("#1f77b4", "none"),
    "handles": ("#7f7f7f", "none"),
    "apex": ("#2ca02c", "none"),
    "reflection": ("#ff7f0e", "none"),
    "inflections": ("#d62728", "none"),
    "intersections": ("#9467bd", "none"),
    "comb": ("#17becf", "none"),
    "relaxed": ("#e377c2", "none"),
    "bounded": ("#ff7f0e", "none"),
    "kept": ("#2ca02c", "none"),
}
WIDER = {"bounded": 3.0}  # overlays drawn wider than a line: a bounded segment over the curve
# the comparisons' colour and dash pattern (in units of E / 200), in order
PALETTE = (
    ("#d62728", (6, 3)),
    ("#1f77b4", (2, 2)),
    ("#2ca02c", (8, 3, 2, 3)),
    ("#9467bd", (4, 4)),
    ("#ff7f0e", (1, 3)),
    ("#8c564b", (10, 4)),
)


class Setting(NamedTuple):
    """One comparison: its legend label, bias and tension (None: the command line's)."""

    label: str
    bias: str | None
    tension: float | None


def parse_show(text: str) -> tuple[str, ...]:
    """The overlays named in ``--show`` (comma-separated), in drawing order, or ValueError.

    >>> parse_show("comb, points"), parse_show("")
    (('points', 'comb'), ())
    """
    names = [n.strip() for n in text.split(",")] if text.strip() else []
    for name in names:
        if name not in OVERLAYS:
            raise ValueError(f"unknown overlay {quote(name)} (use {', '.join(OVERLAYS)})")
    return tuple(n for n in OVERLAYS if n in names)


def parse_compare(text: str | None) -> tuple[Setting, ...]:
    """``--compare``: a bias (none, natural, manual) or ``tension=T1,T2,...``, or ValueError.

    >>> parse_compare("none"), parse_compare("tension=1, 2.50")[1]
    ((Setting(label='none', bias='none', tension=None),), Setting(label='t = 2.5', ...))
    """
    if text is None:
        return ()
    word = text.strip()
    if word in BIASES:
        return (Setting(word, word, None),)
    key, eq, values = word.partition("=")
    if key.strip() != "tension" or not eq:
        raise ValueError(f"use none, natural, manual or tension=T1,T2,...; got {quote(text)}")
    items = values.split(",")
    if len(items) > len(PALETTE):
        raise ValueError(f"at most {len(PALETTE)} tensions, got {len(items)}")
    settings = []
    for item in items:
        try:
            t = float(item)
        except ValueError:
            raise ValueError(f"tension must be a number, got {quote(item.strip())}") from None
        if not np.isfinite(t) or t < 0:
            raise ValueError(f"tension must be a finite number >= 0, got {quote(item.strip())}")
        settings.append(Setting(f"t = {format_number(t, 6)}", None, t))
    if len(settings) > len(PALETTE):
        raise ValueError(f"at most {len(PALETTE)} tensions, got {len(settings)}")
    return tuple(settings)


def _drawn(p: Any, y_down: bool) -> Any:
    """Rows of x, y pairs as drawn: every second column negated unless ``y_down``."""
    out = np.array(p, dtype=np.float64).reshape(len(p), -1)
    if not y_down:
        out[:, 1::2] *= -1.0
    return out


def _lines(p: Any, precision: int, y_down: bool, closed: bool = False) -> bytes:
    """Polylines ``(q, m, 2)`` as ``Mx,yLx,y...`` (``Z`` each when closed)."""
    if len(p) == 0:
        return b""
    m = np.asarray(p).shape[1]
    seps = [b",", b"L"] * m
    seps[-1] = b"Z" if closed else b""
    return format_rows(_drawn(p, y_down), precision, seps, b"M")


def _polyline(p: Any, precision: int, y_down: bool, closed: bool) -> bytes:
    """One long polyline ``(m, 2)``, a row per point (one row of ``2m`` columns is slow)."""
    rows = _drawn(p, y_down)
    head = format_rows(rows[:1], precision, [b",", b""], b"M")
    return head + format_rows(rows[1:], precision, [b",", b""], b"L") + (b"Z" if closed else b"")


def _marks(p: Any, shape: bytes, precision: int, y_down: bool) -> bytes:
    """Centres ``(q, 2)`` each followed by the relative path ``shape`` drawn around it."""
    if len(p) == 0:
        return b""
    return format_rows(_drawn(p, y_down), precision, [b",", shape], b"M")


def _circle(r: float, precision: int) -> bytes:
    a, d, m = (format_number(v, precision + 2) for v in (r, 2 * r, -r))
    return f"m{m},0a{a},{a} 0 1 0 {d},0a{a},{a} 0 1 0 -{d},0".encode()


def _square(h: float, precision: int) -> bytes:
    a, d, m = (format_number(v, precision + 2) for v in (h, 2 * h, -h))
    return f"m{m},{m}h{d}v{d}h-{d}z".encode()


def _geometry(c: Any, name: str, looks: dict[str, float], relaxed: Any, marks: Any) -> Any:
    """What overlay ``name`` draws of curve ``c``, computed once for its paths and its box.

    ``marks`` is the curve's ``(inflections, intersections)``, when asked for.
    """
    from spline import overlay

    if name == "relaxed":
        return overlay.relaxed_points(c, relaxed)
    if name == "polygon":
        return overlay.polygon(c)
    if name == "tangents":
        return overlay.tangent_lines(c, looks["size"])
    if name == "handles":
        return overlay.handles(c)
    if name == "apex":
        return overlay.apex_triangles(c), overlay.reflections(c)
    if name in ("inflections", "intersections"):
        return marks[name == "intersections"]
    if name == "comb":
        return overlay.comb(c, looks["size"])
    return None  # bounded, kept, points: the curve's own arrays


def _paths(
    curves: Sequence[Any], name: str, shapes: Sequence[Any], looks: dict[str, float], p: int,
    yd: bool,
) -> list[bytes]:  # fmt: skip
    """The path data of overlay ``name`` for every curve (empty paths dropped).

    (kept: the input points are the layer's child, see _inputs)
    """
    out: list[bytes] = []
    for c, shape in zip(curves, shapes, strict=True):
        if name == "bounded":
            out.append(_cubics(c.segments[c.bounded], p, yd))
        elif name == "kept":
            out.append(_marks(c.points, _circle(looks["marker"], p), p, yd))
        elif name == "relaxed":
            out.append(_marks(shape, _circle(looks["marker"], p), p, yd))
        elif name == "points":
            out.append(_marks(c.points, _circle(looks["point"], p), p, yd))
        elif name == "polygon":
            out.append(_polyline(shape, p, yd, False))
        elif name == "tangents":
            out.append(_lines(shape, p, yd))
        elif name == "handles":
            lines, controls = shape
            out += [_lines(lines, p, yd), _marks(controls, _square(looks["handle"], p), p, yd)]
        elif name == "apex":
            out.append(_lines(shape[0], p, yd, closed=True))
        elif name in ("inflections", "intersections"):
            out.append(_marks(shape, _circle(looks["marker"], p), p, yd))
        elif name == "comb":
            out.append(_lines(np.stack([shape.base, shape.tip], 2).reshape(-1, 2, 2), p, yd))
            out.append(_lines(shape.tip, p, yd))
    return [piece for d in out for piece in _chunked(d)]


def _cubics(seg: Any, precision: int, y_down: bool) -> bytes:
    """Segments ``(q, 4, 2)`` each as ``Mx,yCx,y x,y x,y``."""
    if len(seg) == 0:
        return b""
    seps = [b",", b"C", b",", b" ", b",", b" ", b",", b""]
    return format_rows(_drawn(seg.reshape(len(seg), 8), y_down), precision, seps, b"M")


def _chunked(d: bytes, limit: int = MAX_ATTRIBUTE_BYTES) -> list[bytes]:
    """Path data cut before an ``M`` into pieces of at most ``limit`` bytes (librsvg's limit)."""
    pieces = []
    while len(d) > limit:
        cut = d.rfind(b"M", 1, limit + 1)
        if cut <= 0:
            raise ValueError(f"one overlay mark is longer than {limit} bytes")
        pieces.append(d[:cut])
        d = d[cut:]
    return [*pieces, d] if d else pieces


def _reflections(found: Sequence[Any], looks: dict[str, float], p: int, yd: bool) -> Layer:
    """The apex overlay's child: each curve's reflected tangents and where they cross."""
    stroke, _ = STYLES["reflection"]
    paths = [_lines(r.line, p, yd) for r in found]
    paths += [_marks(r.crossing, _circle(looks["marker"], p), p, yd) for r in found]
    width = format_number(looks["line"], p + 2)
    attrs = (("stroke", stroke), ("fill", "none"), ("stroke-width", width))
    return Layer("overlay-reflection", attrs, [piece for d in paths for piece in _chunked(d)])


def _inputs(inputs: Sequence[Any], looks: dict[str, float], p: int, yd: bool) -> Layer:
    """Every input point of the simplified curves, small and grey, under the kept ones."""
    paths = [_marks(q, _circle(0.3 * looks["point"], p), p, yd) for q in inputs if q is not None]
    attrs = (("stroke", "none"), ("fill", "#999999"))
    return Layer("overlay-kept-input", attrs, [piece for d in paths for piece in _chunked(d)])


def overlay_layers(
    curves: Sequence[Any],
    names: Sequence[str],
    size: float,
    precision: int,
    y_down: bool,
    relaxed: Sequence[Any] = (),
    inputs: Sequence[Any] = (),
) -> list[Layer]:
    """One ``overlay-NAME`` layer per overlay in ``names``, over every curve.

    ``relaxed``: per curve, the input indices ``--keep-simple`` relaxed (for
    ``relaxed``); ``inputs``: per curve, its input points when ``--simplify``
    dropped some, else None (``kept`` draws them small under the kept ones).
    """
    from spline import overlay

    looks = {**overlay.sizes(size), "size": size}
    width = format_number(looks["line"], precision + 2)
    marked = {"inflections", "intersections"} & set(names)
    # the report, once per curve, for both mark overlays
    marks = overlay.marked_points_each(curves) if marked else [None] * len(curves)
    layers = []
    for name in names:
        stroke, fill = STYLES[name]
        if name in ("inflections", "intersections", "relaxed", "kept"):
            fill = stroke
        wide = format_number(WIDER[name] * looks["line"], precision + 2) if name in WIDER else width
        attrs = [("stroke", stroke), ("fill", fill), ("stroke-width", wide)]
        shapes = [_geometry(c, name, looks, relaxed[i] if i < len(relaxed) else (), marks[i])
                  for i, c in enumerate(curves)]  # fmt: skip
        children = []
        if name == "apex":
            children = [_reflections([s[1] for s in shapes], looks, precision, y_down)]
        if name == "kept":
            children = [_inputs(inputs, looks, precision, y_down)]
        layers.append(
            Layer(
                f"overlay-{name}",
                attrs,
                _paths(curves, name, shapes, looks, precision, y_down),
                children=children,
                bbox=_box(name, shapes, y_down),
            )  # fmt: skip
        )
    return layers


def _box(name: str, shapes: Sequence[Any], y_down: bool) -> Any:
    """The drawn box of the marks that can leave the curves' box (tangents, handles, apexes...)."""
    from spline import overlay

    from .pathdata import drawn_bbox

    if name == "tangents":
        ends = list(shapes)
    elif name == "comb":
        ends = [teeth.tip for teeth in shapes]
    elif name == "handles":
        ends = [controls for _, controls in shapes]
    elif name == "apex":
        ends = [triangles for triangles, _ in shapes]
        ends += [reflection.line for _, reflection in shapes]
    else:
        return None
    return drawn_bbox(overlay.bounds(np.concatenate([e.reshape(-1, 2) for e in ends])), y_down)


def _dash(pattern: Sequence[int], unit: float, precision: int) -> str:
    return " ".join(format_number(v * unit, precision + 2) for v in pattern)


def compare_layers(
    drawn: Sequence[tuple[Setting, Sequence[bytes]]],
    size: float,
    precision: int,
    boxes: Sequence[Any] = (),
) -> list[Layer]:
    """A ``compare compare-J`` layer per setting: its curves' path data in :data:`PALETTE` style.

    ``boxes``: per setting, the drawn box of its curves, so the viewBox holds them.
    """
    from spline import overlay

    looks = overlay.sizes(size)
    width = format_number(looks["compare"], precision + 2)
    layers = []
    for j, (setting, paths) in enumerate(drawn):
        colour, pattern = PALETTE[j]
        attrs = (
            ("stroke", colour),
            ("fill", "none"),
            ("stroke-width", width),
            ("stroke-dasharray", _dash(pattern, looks["dash"], precision)),
        )
        box = boxes[j] if j < len(boxes) else None
        layers.append(
            Layer(f"compare compare-{j + 1}", attrs, paths, title=setting.label, bbox=box)
        )
    return layers


def legend_layer(
    main: tuple[str, str], settings: Sequence[Setting], box: Any, size: float, precision: int
) -> Layer:
    """The legend under ``box``: the main curve's ``(label, colour)``, then each comparison."""
    from spline import overlay

    labels = [main[0], *(s.label for s in settings)]
    rows = overlay.legend_rows(box, len(labels), max(len(t) for t in labels), size)
    looks = overlay.sizes(size)
    width = format_number(looks["compare"], precision + 2)
    styles = [(main[1], ()), *PALETTE[: len(settings)]]
    children = []
    for j, (label, (colour, pattern)) in enumerate(zip(labels, styles, strict=True)):
        attrs = [("stroke", colour), ("fill", "none"), ("stroke-width", width)]
        if pattern:
            attrs.append(("stroke-dasharray", _dash(pattern, looks["dash"], precision)))
        key = Layer("legend-key", attrs, [_lines(rows.keys[j : j + 1], precision, True)])
        x, y = (format_number(v, precision + 2) for v in rows.anchors[j])
        scale = format_number(rows.size / LEGEND_FONT, precision + 4)
        texts = [(x, y, label)]
        children.append(
            Layer("legend-row", (("fill", "black"),), (), texts, [key], text_scale=scale)
        )
    font = (("font-size", str(LEGEND_FONT)), ("font-family", "sans-serif"))
    return Layer("legend", font, children=children, bbox=rows.bbox)
