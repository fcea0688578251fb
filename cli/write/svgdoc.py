"""The SVG document: curves as ``<path>`` elements in a fitted viewBox (the one svgwrite user).

Notation: ``bbox`` ``(xmin, ymin, xmax, ymax)`` in drawn coordinates (y down),
``sw`` the stroke width, ``P`` the decimals of the viewBox; path data ``d``
comes ready made from :mod:`cli.write.pathdata`.

svgwrite builds the structure with its validator off (``debug=False``: it costs
seconds on large paths) and without automatic ids (a process-wide counter):
every id is given, derived from the curve name.  The ``d`` values do not go
through svgwrite or ElementTree: each path gets a placeholder and the real
bytes are spliced into the serialised document at the ``<path d="`` markers
(``<`` is always escaped in text and attribute values, so only tags hold
them).  Path data is plain ASCII that needs no escaping, and copying tens of
megabytes through str, escaping and encoding would cost more than the rest.

Defaults make a drawing visible at any scale: black stroke of width 1/500 of
the larger side of the curves' box, no fill, round joins and caps; the margin
is the larger of the stroke width and 1/100 of that side, and the viewBox is
rounded outward, so the stroke always fits.  A fill on a curve split into
several paths is refused: each subpath would be filled on its own.  An open
curve has no inside: under a fill it gets ``fill="none"`` (a renderer would
fill it as if closed by its chord).

Extra groups (:class:`Layer`: overlays, comparisons, a legend) come after the
curves, each a ``<g class="...">`` with its own presentation attributes, path
data (spliced like the curves') and text (escaped by ElementTree).  Their
boxes widen the viewBox but not the size that sets the default stroke
width, the margin and the precision, so adding a layer never restyles the
curves.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any
from xml.etree import ElementTree

import numpy as np
import svgwrite
from svgwrite.data.colors import colornames

from ..names import Unique, quote
from ..numtext.formatter import MAX_PRECISION, default_precision

COLOURS = frozenset(colornames) | {"rebeccapurple"}  # CSS Color 4 named colours
UNITS = ("px", "mm", "cm", "in", "pt", "pc", "%")
_HEX = re.compile(r"#(?:[0-9a-f]{3}|[0-9a-f]{6}|[0-9a-f]{8})")
_RGB = re.compile(r"rgb\(\s*(\d{1,3})\s*,\s*(\d{1,3})\s*,\s*(\d{1,3})\s*\)")
_NUMBER = r"(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?"
_NUMBER_TEXT = re.compile(r"-?(?:\d+\.?\d*|\.\d+)")
_LENGTH = re.compile(rf"({_NUMBER})\s*(px|mm|cm|in|pt|pc|%)?")
MAX_LENGTH_DIGITS = 30  # significant digits of a width or height
LENGTH_RANGE = (Fraction(1, 10**9), Fraction(10**15))  # any real drawing's size, in any unit
# what XML 1.0 forbids, as a short positive class: the negated form of the
# allowed ranges takes 8 ms to compile, on every run of svg
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")
_MARK = b'<path d="'
_NOT_ID = re.compile(r"[^a-z0-9_-]")
_PLACEHOLDER = "M0,0"
_INSIDE = "(the curves)"  # the curves' place in the document's text
_CLASS = re.compile(r"[a-z][a-z0-9-]*(?: [a-z][a-z0-9-]*)*")
LAYER_ATTRIBUTES = frozenset(
    {
        "fill",
        "stroke",
        "stroke-width",
        "stroke-dasharray",
        "stroke-linecap",
        "stroke-linejoin",
        "font-size",
        "font-family",
        "opacity",
    }
)


@dataclass(eq=False)
class DrawnCurve:
    """One curve to draw: its name, its path data chunks and its box as drawn."""

    name: str
    chunks: Sequence[bytes]  # from cli.write.pathdata.split_path: one, or several subpaths
    bbox: tuple[float, float, float, float]  # xmin, ymin, xmax, ymax, y down
    evenodd: bool = False
    """Rings of one shape: ``fill-rule="evenodd"``, so that a fill leaves the holes open."""
    open: bool = False
    """An open curve: it has no inside, so a fill leaves it unfilled (``fill="none"``)."""


@dataclass(eq=False)
class Layer:
    """An extra ``<g>`` after the curves: class, attributes, paths, texts, sub-groups.

    ``texts`` are ``(x, y, text)`` with ``x``, ``y`` already formatted numbers;
    with ``text_scale`` each text is drawn at the origin of ``translate(x,y)
    scale(text_scale)``: librsvg hints glyphs at the font size in user units,
    which garbles fonts below a unit, so a legend sets a large font size and
    scales it down.  ``bbox`` (drawn coordinates) is kept in the viewBox;
    ``title`` names the group.
    """

    css_class: str
    attributes: Sequence[tuple[str, str]] = ()  # names from LAYER_ATTRIBUTES
    paths: Sequence[bytes] = ()
    texts: Sequence[tuple[str, str, str]] = ()
    children: Sequence[Layer] = ()
    bbox: tuple[float, float, float, float] | None = None
    title: str | None = None
    text_scale: str | None = None


@dataclass(eq=False)
class SvgOptions:
    """How to draw: colours, stroke width (None: 1/500 of the box), size, viewBox decimals."""

    stroke: str | None = "black"  # None: the default
    fill: str | None = "none"
    stroke_width: float | None = None
    width: str | None = None  # a length: number and optional unit; None: from the viewBox
    height: str | None = None
    precision: int | None = None  # None: default_precision of the box


def parse_colour(text: str) -> str:
    """A colour for ``stroke`` or ``fill``, normalised, or ValueError.

    Accepted: CSS named colours, ``#rgb``, ``#rrggbb``, ``#rrggbbaa``,
    ``rgb(r, g, b)`` with integers 0-255, and ``none`` (ASCII case ignored).

    >>> parse_colour(" Red "), parse_colour("#A0B"), parse_colour("rgb(0,128, 255)")
    ('red', '#a0b', 'rgb(0, 128, 255)')
    """
    if not isinstance(text, str):
        raise ValueError(f"colour must be a string, got {text!r}")
    c = text.strip().lower()
    if c == "none" or c in COLOURS or _HEX.fullmatch(c):
        return c
    rgb = _RGB.fullmatch(c)
    if rgb and all(int(v) <= 255 for v in rgb.groups()):
        return "rgb({}, {}, {})".format(*(int(v) for v in rgb.groups()))
    raise ValueError(
        f"invalid colour {quote(text)}: use a CSS colour name, #rgb, #rrggbb, #rrggbbaa, "
        "rgb(r, g, b) with 0-255, or none"
    )


def parse_stroke_width(text: str | float) -> float:
    """A stroke width: a positive finite number, at most 1e15 and at least 1e-15, or ValueError.

    >>> parse_stroke_width("0.5")
    0.5
    """
    shown = quote(text) if isinstance(text, str) else repr(text)
    try:
        if isinstance(text, bool):
            raise TypeError
        value = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"stroke width must be a positive number, got {shown}") from None
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"stroke width must be a positive finite number, got {shown}")
    if not 1e-15 <= value <= 1e15:
        raise ValueError(f"stroke width must be from 1e-15 to 1e15, got {shown}")
    return value


def parse_length(text: str) -> str:
    """A width or height: a positive finite number and an optional unit, normalised.

    Units: px, mm, cm, in, pt, pc, %.  The number is rewritten in fixed point.

    >>> parse_length("210mm"), parse_length(" 1.5e2 "), parse_length("50 %")
    ('210mm', '150', '50%')
    """
    m = _LENGTH.fullmatch(text.strip().lower()) if isinstance(text, str) else None
    shown = text[:40] + ("..." if len(text) > 40 else "") if isinstance(text, str) else text
    mantissa, _, exponent = m.group(1).partition("e") if m else ("", "", "")
    digits = mantissa.replace(".", "").strip("0")
    if m is None or not digits:
        raise ValueError(
            f"invalid length {shown!r}: use a positive number with an optional unit "
            f"({', '.join(UNITS)})"
        )
    # judged before any exact arithmetic: 1e-1000000 is ten characters, and its
    # fraction (or a number of a million digits) would take minutes
    value = Fraction(0)
    short = len(mantissa) <= 2 * MAX_LENGTH_DIGITS  # zeros count too: 1000...0e-4990
    if short and len(digits) <= MAX_LENGTH_DIGITS and len(exponent.lstrip("+-")) <= 4:
        value = Fraction(m.group(1))
    if not LENGTH_RANGE[0] <= value <= LENGTH_RANGE[1]:
        raise ValueError(
            f"invalid length {shown!r}: use a number from 1e-9 to 1e15 of at most "
            f"{MAX_LENGTH_DIGITS} digits, with an optional unit ({', '.join(UNITS)})"
        )
    return _exact_text(value) + (m.group(2) or "")


def curve_ids(names: Sequence[str]) -> list[str]:
    """XML ids for curve names: ``curve-`` + the name lowercased, other than [a-z0-9_-] -> '-'.

    Repeats get ``-2``, ``-3``...; the same names always give the same ids.

    >>> curve_ids(["Outline", "outline", "a b", '"><script>'])
    ['curve-outline', 'curve-outline-2', 'curve-a-b', 'curve----script-']
    """
    unique = Unique()
    return [unique("curve-" + _NOT_ID.sub("-", name.lower())) for name in names]


def svg_document(
    curves: Sequence[DrawnCurve], options: SvgOptions, layers: Sequence[Layer] = ()
) -> bytes:
    """The SVG document (UTF-8 bytes) drawing ``curves``: the same input, the same bytes.

    One ``<path>`` per curve with a ``<title>`` holding its name; a curve split
    in chunks becomes a ``<g>`` (id and title) of ``<path>`` elements.  The
    ``layers`` follow, in order (module notes).

    >>> doc = svg_document([DrawnCurve("c", [b"M0,0L10,5"], (0.0, 0.0, 10.0, 5.0))], SvgOptions())
    >>> b'viewBox="-0.1 -0.1 10.2 5.2"' in doc, b'stroke-width="0.02"' in doc
    (True, True)
    """
    opts = _checked_options(options)
    if not curves:
        raise ValueError("`curves` must hold at least one curve, got none")
    _check_curves(curves, opts.fill or "none")
    for layer in layers:
        _check_layer(layer)
    frame = _Frame.fit([c.bbox for c in curves], opts, _layer_boxes(layers))
    drawing = svgwrite.Drawing(size=frame.size, viewBox=frame.view_box, debug=False)
    group = drawing.g(
        fill=opts.fill,
        stroke=opts.stroke,
        stroke_width=frame.stroke_width,
        stroke_linecap="round",
        stroke_linejoin="round",
    )
    if frame.transform is not None:
        group["transform"] = frame.transform
    ids = curve_ids([c.name for c in curves])
    used = Unique(ids)  # part ids come after every curve id: a split never renames a curve
    filled = opts.fill != "none"
    inside = "".join(
        _element_text(drawing, c, cid, used, filled and c.open)
        for c, cid in zip(curves, ids, strict=True)
    )
    drawing.add(group)
    for layer in layers:
        element = _layer_element(drawing, layer)
        if frame.transform is not None:
            element["transform"] = frame.transform
        drawing.add(element)
    chunks = [d for c in curves for d in c.chunks] + [d for x in layers for d in _layer_paths(x)]
    return _spliced(_serialised(drawing, inside), chunks)


def _layer_element(drawing: svgwrite.Drawing, layer: Layer) -> Any:
    """The ``<g>`` of a layer: its paths (placeholders), texts, then its sub-groups."""
    element = drawing.g(class_=layer.css_class)
    for name, value in layer.attributes:
        element[name] = value
    if layer.title is not None:
        element.set_desc(title=_NOT_XML.sub("\ufffd", layer.title))
    for _ in layer.paths:
        element.add(drawing.path(d=_PLACEHOLDER))
    for x, y, text in layer.texts:
        label = drawing.text(_NOT_XML.sub("\ufffd", text))  # escaped by ElementTree
        if layer.text_scale is None:
            label["x"], label["y"] = x, y
        else:
            label["transform"] = f"translate({x},{y}) scale({layer.text_scale})"
        element.add(label)
    for child in layer.children:
        element.add(_layer_element(drawing, child))
    return element


def _layer_paths(layer: Layer) -> list[bytes]:
    """A layer's path data in document order (its own, then its children's)."""
    return [*layer.paths, *(d for child in layer.children for d in _layer_paths(child))]


def _layer_boxes(layers: Sequence[Layer]) -> list[tuple[float, float, float, float]]:
    boxes = [x.bbox for x in layers if x.bbox is not None]
    return boxes + [b for x in layers for b in _layer_boxes(x.children)]


def _check_layer(layer: Layer) -> None:
    if not isinstance(layer, Layer) or not _CLASS.fullmatch(str(layer.css_class)):
        raise ValueError(f"each layer must be a Layer with a lowercase class, got {layer!r}")
    for name, value in layer.attributes:
        if name not in LAYER_ATTRIBUTES or not isinstance(value, str):
            raise ValueError(f"layer {layer.css_class!r}: attribute {name!r} is not allowed")
    for d in layer.paths:
        if not isinstance(d, bytes) or not d.isascii() or b'"' in d or b"<" in d or b"&" in d:
            raise ValueError(f'layer {layer.css_class!r}: path data must be ASCII without " < &')
    numbers = [v for x, y, _ in layer.texts for v in (x, y)] + [layer.text_scale or "1"]
    for v in numbers:
        if not _NUMBER_TEXT.fullmatch(v):
            raise ValueError(f"layer {layer.css_class!r}: text positions must be numbers")
    b = layer.bbox
    if b is not None and (
        len(b) != 4 or not all(math.isfinite(v) for v in b) or b[0] > b[2] or b[1] > b[3]
    ):
        raise ValueError(f"layer {layer.css_class!r}: bbox must be finite (xmin, ymin, xmax, ymax)")
    for child in layer.children:
        _check_layer(child)


def _element_text(
    drawing: svgwrite.Drawing, curve: DrawnCurve, cid: str, used: Unique, unfilled: bool
) -> str:
    """:func:`_element` as ElementTree writes it, one element a line; a curve in one
    ``<path>`` (nearly all) written here, without an element object per curve.
    ``unfilled``: ``fill="none"`` (an open curve under a fill)."""
    if len(curve.chunks) > 1:
        element = _element(drawing, curve, cid, used, unfilled).get_xml()  # type: ignore[attr-defined]
        for e in element.iter():
            if e.tag in ("g", "path"):
                e.tail = "\n"
        return ElementTree.tostring(element, encoding="unicode")
    title = _NOT_XML.sub("\ufffd", curve.name)
    title = title.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    rule = ' fill-rule="evenodd"' if curve.evenodd else ""  # attributes in name order
    rule = ' fill="none"' + rule if unfilled else rule
    return f'<path d="{_PLACEHOLDER}"{rule} id="{cid}"><title>{title}</title></path>\n'


def _element(
    drawing: svgwrite.Drawing, curve: DrawnCurve, cid: str, used: Unique, unfilled: bool
) -> object:
    """A ``<path>`` (or a ``<g>`` of them when split) with the name as its title."""
    if len(curve.chunks) == 1:
        element = drawing.path(d=_PLACEHOLDER, id=cid)
    else:
        element = drawing.g(id=cid)
        for j in range(len(curve.chunks)):
            element.add(drawing.path(d=_PLACEHOLDER, id=used(f"{cid}-part-{j + 1}")))
    if curve.evenodd:
        element["fill-rule"] = "evenodd"
    if unfilled:
        element["fill"] = "none"
    element.set_desc(title=_NOT_XML.sub("\ufffd", curve.name))  # escaped by ElementTree
    return element


def _checked_options(options: SvgOptions) -> SvgOptions:
    if not isinstance(options, SvgOptions):
        raise ValueError(f"`options` must be SvgOptions, got {options!r}")
    p = options.precision
    if p is not None and (
        isinstance(p, bool) or not isinstance(p, int) or not 0 <= p <= MAX_PRECISION
    ):
        raise ValueError(f"`precision` must be None or an int in [0, {MAX_PRECISION}], got {p!r}")
    sw = options.stroke_width
    return SvgOptions(  # a colour left None takes its default
        stroke=parse_colour("black" if options.stroke is None else options.stroke),
        fill=parse_colour("none" if options.fill is None else options.fill),
        stroke_width=None if sw is None else parse_stroke_width(sw),
        width=None if options.width is None else parse_length(options.width),
        height=None if options.height is None else parse_length(options.height),
        precision=p,
    )


def _check_curves(curves: Sequence[DrawnCurve], fill: str) -> None:
    """Each curve's type, path data and box: all at once when all are right (ten thousand
    curves), else curve by curve, so that the first curve at fault is named."""
    fine = all(
        isinstance(c, DrawnCurve) and isinstance(c.name, str) and c.chunks and len(c.bbox) == 4
        and (fill == "none" or len(c.chunks) == 1 or c.open)
        for c in curves
    )  # fmt: skip
    if fine:
        chunks = [d for c in curves for d in c.chunks]
        fine = all(isinstance(d, bytes) for d in chunks) and _plain(b"".join(chunks))
    if fine:
        boxes = [v for c in curves for v in c.bbox]
        fine = all(isinstance(v, int | float) and not isinstance(v, bool) for v in boxes)
        a = np.array(boxes if fine else [], dtype=np.float64).reshape(-1, 4)
        fine = fine and bool(np.isfinite(a).all() and np.all(a[:, :2] <= a[:, 2:]))
    if not fine:
        for curve in curves:
            _check_curve(curve, fill)


def _check_curve(curve: DrawnCurve, fill: str) -> None:
    if not isinstance(curve, DrawnCurve) or not isinstance(curve.name, str):
        raise ValueError(f"each curve must be a DrawnCurve with a str name, got {curve!r}")
    if not curve.chunks:
        raise ValueError(f"curve {quote(curve.name)} has no path data")
    if fill != "none" and len(curve.chunks) > 1 and not curve.open:
        raise ValueError(
            f"a fill needs each curve in one <path>, but curve {quote(curve.name)} is split into "
            f"{len(curve.chunks)} paths (its path data is too long for one attribute)"
        )
    for d in curve.chunks:
        if not isinstance(d, bytes) or not _plain(d):
            raise ValueError(f'curve {quote(curve.name)}: path data must be ASCII without " < &')
    b = curve.bbox
    if (
        len(b) != 4
        or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in b)
        or not all(math.isfinite(v) for v in b)
        or b[0] > b[2]
        or b[1] > b[3]
    ):
        raise ValueError(f"curve {quote(curve.name)}: bbox must be finite (xmin, ymin, xmax, ymax)")


def _plain(d: bytes) -> bool:
    """Path data that needs no escaping: ASCII without ``"``, ``<`` or ``&``."""
    return d.isascii() and b'"' not in d and b"<" not in d and b"&" not in d


def _serialised(drawing: svgwrite.Drawing, inside: str) -> bytes:
    """The document, ``inside`` (the curves' elements, as text) in its first group."""
    root = drawing.get_xml()
    for child in list(root):
        if child.tag == "defs" and len(child) == 0:
            root.remove(child)  # svgwrite always adds an empty <defs>
    for element in root.iter():
        if element.tag in ("g", "path"):
            element.tail = "\n"  # one element a line: readable, diffable
    root[0].text = "\n" + _INSIDE
    text = ElementTree.tostring(root, encoding="unicode")
    # the first: before it, only the root's attributes (numbers) and the group's
    text = text.replace(_INSIDE, inside, 1)
    return ('<?xml version="1.0" encoding="utf-8"?>\n' + text + "\n").encode("utf-8")


def _spliced(document: bytes, chunks: list[bytes]) -> bytes:
    """The document with the path data put in place of the placeholders, in order."""
    parts = document.split(_MARK)
    if len(parts) != len(chunks) + 1:
        raise RuntimeError(f"expected {len(chunks)} paths in the document, found {len(parts) - 1}")
    out = [parts[0]]
    for d, part in zip(chunks, parts[1:], strict=True):
        out += [_MARK, d, part[part.index(b'"') :]]
    return b"".join(out)


@dataclass(eq=False)
class _Frame:
    """The viewBox, size and stroke width as text, computed exactly with fractions."""

    view_box: str
    size: tuple[str | None, str | None]
    stroke_width: str
    transform: str | None = None

    @staticmethod
    def fit(
        boxes: list[tuple[float, float, float, float]],
        opts: SvgOptions,
        extra: Sequence[tuple[float, float, float, float]] = (),
    ) -> _Frame:
        # floats compare exactly: the least float is the least Fraction
        x0, y0 = (Fraction(min(b[i] for b in boxes)) for i in (0, 1))
        x1, y1 = (Fraction(max(b[i] for b in boxes)) for i in (2, 3))
        side = max(x1 - x0, y1 - y0) or Fraction(1)  # a single point: a unit box
        if extra:  # layers widen the view, not the side that sets widths and margins
            x0, y0 = (min(v, *(Fraction(b[i]) for b in extra)) for v, i in ((x0, 0), (y0, 1)))
            x1, y1 = (max(v, *(Fraction(b[i]) for b in extra)) for v, i in ((x1, 2), (y1, 3)))
        if opts.stroke_width is None:
            sw = _significant(side / 500, 3)
        else:
            sw = Fraction(repr(opts.stroke_width))
        margin = max(sw, side / 100)
        p = default_precision(float(side)) if opts.precision is None else opts.precision
        scale = 10**p
        left, top = math.floor((x0 - margin) * scale), math.floor((y0 - margin) * scale)
        right, bottom = math.ceil((x1 + margin) * scale), math.ceil((y1 + margin) * scale)
        w, h = Fraction(right - left, scale), Fraction(bottom - top, scale)
        # librsvg draws nothing in a viewBox smaller than about 5e-3: below a unit
        # side the view is magnified by a power of ten and the curves' group
        # scaled to match, so the path data keeps the input's coordinates
        zoom = Fraction(10) ** max(0, -_exponent(side)) if side < 1 else 1
        box = (Fraction(left, scale) * zoom, Fraction(top, scale) * zoom, w * zoom, h * zoom)
        view_box = " ".join(_exact_text(v) for v in box)
        transform = None if zoom == 1 else f"scale({_exact_text(Fraction(zoom))})"
        size = _size(opts.width, opts.height, w * zoom, h * zoom)
        return _Frame(view_box, size, _exact_text(sw), transform)


def _size(
    width: str | None, height: str | None, w: Fraction, h: Fraction
) -> tuple[str | None, str | None]:
    """``width`` and ``height``: as given, or from the viewBox (one given: the other to scale)."""
    if width is None and height is None:
        return _exact_text(w), _exact_text(h)
    if width is not None and height is not None:
        return width, height
    given = width if width is not None else height
    assert given is not None
    m = _LENGTH.fullmatch(given)
    assert m is not None  # parse_length made it
    if m.group(2) == "%":
        return width, height  # a percentage keeps the other side to the viewer
    ratio = h / w if width is not None else w / h
    other = _exact_text(_significant(Fraction(m.group(1)) * ratio, 6)) + (m.group(2) or "")
    return (width, other) if width is not None else (other, height)


def _exponent(x: Fraction) -> int:
    """``floor(log10(x))`` of ``x > 0``, exactly (a float log10 underflows below 1e-308)."""
    e = math.floor(math.log10(x.numerator) - math.log10(x.denominator))
    while Fraction(10) ** e > x:
        e -= 1
    while Fraction(10) ** (e + 1) <= x:
        e += 1
    return e


def _significant(x: Fraction, digits: int) -> Fraction:
    """``x > 0`` rounded to ``digits`` significant digits (half to even)."""
    e = _exponent(x) - digits + 1
    return Fraction(round(x / Fraction(10) ** e)) * Fraction(10) ** e


def _exact_text(x: Fraction) -> str:
    """Fixed-point text of a fraction with a finite decimal expansion, every digit kept."""
    d = x.denominator
    twos = (d & -d).bit_length() - 1
    fives, rest = 0, d >> twos
    while rest % 5 == 0:
        fives, rest = fives + 1, rest // 5
    if rest != 1:
        raise ValueError(f"{x} has no finite decimal expansion")
    k = max(twos, fives)
    digits = str(abs(x.numerator) * (10**k // d)).rjust(k + 1, "0")
    whole, frac = digits[: len(digits) - k], digits[len(digits) - k :].rstrip("0")
    return ("-" if x < 0 else "") + whole + ("." + frac if frac else "")
