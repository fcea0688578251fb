"""cli.write.svgdoc: the document parsed back with ElementTree; ids, viewBox, escaping, options."""

import re
import subprocess
import sys
from fractions import Fraction
from xml.etree import ElementTree

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli.write.pathdata import drawn_bbox, path_data, split_path
from cli.write.svgdoc import (
    COLOURS,
    DrawnCurve,
    SvgOptions,
    curve_ids,
    parse_colour,
    parse_length,
    parse_stroke_width,
    svg_document,
)

SVG = "{http://www.w3.org/2000/svg}"
NCNAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.-]*")
HOSTILE = '"><script>alert(1)</script>'


def square(name="square", size=10.0):
    d = f"M0,0C0,{-size:g} 0,{-size:g} {size:g},{-size:g}C{size:g},0 {size:g},0 0,0Z".encode()
    return DrawnCurve(name, [d], (0.0, -size, size, 0.0))


def parse(doc):
    root = ElementTree.fromstring(doc)
    assert root.tag == SVG + "svg"
    return root


def numbers(text):
    return [Fraction(v) for v in text.split()]


def test_structure_and_defaults():
    doc = svg_document([square()], SvgOptions())
    root = parse(doc)
    assert doc.startswith(b'<?xml version="1.0" encoding="utf-8"?>\n<svg ')
    (group,) = root
    assert group.tag == SVG + "g"
    assert group.get("stroke") == "black" and group.get("fill") == "none"
    assert group.get("stroke-linejoin") == "round" and group.get("stroke-linecap") == "round"
    assert Fraction(group.get("stroke-width")) == Fraction(10, 500)  # 1/500 of the larger side
    (path,) = group
    assert path.tag == SVG + "path" and path.get("id") == "curve-square"
    assert path.get("d") == "M0,0C0,-10 0,-10 10,-10C10,0 10,0 0,0Z"
    assert path.find(SVG + "title").text == "square"
    # margin 1/100 of the side, P = 3 decimals for a side of 10
    assert root.get("viewBox") == "-0.1 -10.1 10.2 10.2"
    assert root.get("width") == "10.2" and root.get("height") == "10.2"


def test_no_automatic_ids_and_no_validator_noise():
    root = parse(svg_document([square("a"), square("b")], SvgOptions()))
    ids = [e.get("id") for e in root.iter() if e.get("id") is not None]
    assert ids == ["curve-a", "curve-b"]
    assert root.find(SVG + "defs") is None


def test_ids_valid_unique_stable():
    names = ["Outline", "outline", "outline-2", "", "a b", "élan", "1st", HOSTILE, "x" * 3]
    ids = curve_ids(names)
    assert ids == curve_ids(list(names))
    assert len(set(ids)) == len(ids)
    assert all(NCNAME.fullmatch(i) and i.startswith("curve-") for i in ids)
    assert ids[:5] == [
        "curve-outline",
        "curve-outline-2",
        "curve-outline-2-2",
        "curve-",
        "curve-a-b",
    ]


@settings(max_examples=100, deadline=None)
@given(st.lists(st.text(max_size=12), min_size=1, max_size=12))
def test_ids_property(names):
    ids = curve_ids(names)
    assert len(set(ids)) == len(ids) == len(names)
    assert all(NCNAME.fullmatch(i) for i in ids)
    assert ids == curve_ids(names)


def test_hostile_names_stay_text():
    names = [HOSTILE, "a & b <c>", "bell\x07 and nul\x00", "</title><g>"]
    doc = svg_document([square(n) for n in names], SvgOptions())
    assert b"<script" not in doc
    titles = [t.text for t in parse(doc).iter(SVG + "title")]
    assert titles[:2] == names[:2] and titles[3] == names[3]
    assert titles[2] == "bell\ufffd and nul\ufffd"  # not XML characters: replaced


@settings(max_examples=100, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6), st.floats(0, 1e5), st.floats(0, 1e5)),
        min_size=1,
        max_size=4,
    ),
    st.one_of(st.none(), st.floats(1e-3, 1e3)),
    st.one_of(st.none(), st.integers(0, 8)),
)
def test_view_box_holds_every_box_and_its_stroke(boxes, width, precision):
    curves = [
        DrawnCurve(f"c{i}", [b"M0,0"], (x, y, x + w, y + h)) for i, (x, y, w, h) in enumerate(boxes)
    ]
    root = parse(svg_document(curves, SvgOptions(stroke_width=width, precision=precision)))
    # a drawing below a unit extent is magnified: the group's scale(k) maps it back
    zoom = Fraction(root[0].get("transform", "scale(1)")[6:-1])
    x, y, w, h = (v / zoom for v in numbers(root.get("viewBox")))
    sw = Fraction(root[0].get("stroke-width"))
    if width is not None:
        assert sw == Fraction(repr(width))
    for c in curves:
        x0, y0, x1, y1 = (Fraction(v) for v in c.bbox)
        assert x <= x0 - sw and y <= y0 - sw and x + w >= x1 + sw and y + h >= y1 + sw


def test_tiny_drawing_is_magnified_for_librsvg():
    # librsvg draws nothing in a viewBox below about 5e-3: the view is scaled by 10^k
    box = (0.0, 0.0, 2e-6, 1e-6)
    root = parse(svg_document([DrawnCurve("t", [b"M0,0L0.000002,0.000001"], box)], SvgOptions()))
    assert root[0].get("transform") == "scale(1000000)"
    x, y, w, h = numbers(root.get("viewBox"))
    assert w >= 2 and h >= 1  # the view, magnified, is at least the box times 10^6
    assert root.find(f"{SVG}g/{SVG}path").get("d") == "M0,0L0.000002,0.000001"  # data unscaled


def test_single_point_gets_a_unit_box():
    root = parse(svg_document([DrawnCurve("p", [b"M3,4"], (3.0, 4.0, 3.0, 4.0))], SvgOptions()))
    x, y, w, h = numbers(root.get("viewBox"))
    assert w == h > 0 and x < 3 < x + w and y < 4 < y + h


def test_split_curve_becomes_a_group_of_paths():
    seg = np.array([[[i, 0], [i + 0.25, 1], [i + 0.75, 1], [i + 1, 0]] for i in range(40)], float)
    quad, apex = np.zeros(40, bool), np.zeros((40, 2))
    chunks = split_path(seg, quad, apex, False, 2, limit=200)
    assert len(chunks) > 2
    box = drawn_bbox((0.0, 0.0, 40.0, 0.75))
    doc = svg_document([DrawnCurve("wave", chunks, box), square("wave")], SvgOptions())
    root = parse(doc)
    wave, other = root[0]
    assert wave.tag == SVG + "g" and wave.get("id") == "curve-wave"
    assert wave.find(SVG + "title").text == "wave"
    paths = wave.findall(SVG + "path")
    assert [p.get("d").encode() for p in paths] == chunks
    assert [p.get("id") for p in paths] == [
        f"curve-wave-part-{j}" for j in range(1, len(paths) + 1)
    ]
    assert other.get("id") == "curve-wave-2"
    whole = path_data(seg, quad, apex, False, 2)
    assert whole.startswith(chunks[0])


def test_fill_on_a_split_curve_is_refused():
    curve = DrawnCurve("wave", [b"M0,0C1,1 2,1 3,0", b"M3,0C4,1 5,1 6,0"], (0.0, -1.0, 6.0, 0.0))
    with pytest.raises(ValueError, match="fill.*split into 2 paths"):
        svg_document([curve], SvgOptions(fill="red"))
    assert svg_document([curve], SvgOptions())  # without a fill it is fine


def test_determinism_in_and_across_processes():
    curves = [square("a"), square(HOSTILE, 3.5)]
    opts = SvgOptions(stroke="#336699", width="100mm")
    doc = svg_document(curves, opts)
    assert doc == svg_document(curves, opts)
    code = (
        "import sys\n"
        "from cli.write.svgdoc import DrawnCurve, SvgOptions, svg_document\n"
        f"curves = {[(c.name, list(c.chunks), c.bbox) for c in curves]!r}\n"
        "curves = [DrawnCurve(*c) for c in curves]\n"
        "opts = SvgOptions(stroke='#336699', width='100mm')\n"
        "sys.stdout.buffer.write(svg_document(curves, opts))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, check=True).stdout
    assert out == doc


def test_size_options():
    def size(**kw):
        root = parse(
            svg_document([DrawnCurve("r", [b"M0,0"], (0.0, 0.0, 10.0, 5.0))], SvgOptions(**kw))
        )
        return root.get("width"), root.get("height")

    # viewBox 10.2 x 5.2 (margin 0.1)
    assert size() == ("10.2", "5.2")
    assert size(width="102mm") == ("102mm", "52mm")
    assert size(height="5.2in") == ("10.2in", "5.2in")
    assert size(width="3cm", height="1cm") == ("3cm", "1cm")
    assert size(width="100%") == ("100%", None)


@pytest.mark.parametrize(
    ("text", "colour"),
    [
        ("black", "black"),
        ("RebeccaPurple", "rebeccapurple"),
        ("lightgoldenrodyellow", "lightgoldenrodyellow"),
        ("grey", "grey"),
        ("none", "none"),
        ("#FFF", "#fff"),
        ("#00ff7f", "#00ff7f"),
        ("#00ff7f80", "#00ff7f80"),
        ("rgb(255,0,0)", "rgb(255, 0, 0)"),
        (" rgb( 1 , 2 , 3 ) ", "rgb(1, 2, 3)"),
    ],
)
def test_colours_accepted(text, colour):
    assert parse_colour(text) == colour


@pytest.mark.parametrize(
    "text",
    [
        "",
        "blurple",
        "transparent",
        "currentColor",
        "#ff",
        "#ffff",
        "#fffff",
        "#ggg",
        "rgb(256, 0, 0)",
        "rgb(1, 2)",
        "rgb(-1, 2, 3)",
        "red; stroke: blue",
        '"><script>',
        "url(#x)",
    ],
)
def test_colours_refused(text):
    with pytest.raises(ValueError, match="invalid colour") as e:
        parse_colour(text)
    assert "\n" not in str(e.value)


def test_named_colours_are_the_css_list():
    assert len(COLOURS) == 148  # CSS Color 4: 147 SVG 1.1 keywords and rebeccapurple
    assert {"aqua", "cyan", "fuchsia", "magenta", "slategray", "slategrey"} <= COLOURS


def test_colours_left_none_take_the_defaults():
    root = parse(svg_document([square()], SvgOptions(stroke=None, fill=None)))
    assert root[0].get("stroke") == "black" and root[0].get("fill") == "none"


def test_options_are_validated_by_the_document():
    for bad in (
        SvgOptions(stroke="blurple"),
        SvgOptions(fill="#12"),
        SvgOptions(stroke_width=0.0),
        SvgOptions(width="-3mm"),
        SvgOptions(height="10furlongs"),
        SvgOptions(precision=18),
    ):
        with pytest.raises(ValueError):
            svg_document([square()], bad)


@pytest.mark.parametrize(("text", "value"), [("2", 2.0), (" 0.25 ", 0.25), ("1e-3", 1e-3)])
def test_stroke_width_accepted(text, value):
    assert parse_stroke_width(text) == value


@pytest.mark.parametrize("text", ["0", "-1", "nan", "inf", "-inf", "wide", ""])
def test_stroke_width_refused(text):
    with pytest.raises(ValueError, match="stroke width"):
        parse_stroke_width(text)


@pytest.mark.parametrize(
    ("text", "length"),
    [("100", "100"), ("210mm", "210mm"), ("8.5 in", "8.5in"), ("50%", "50%"), ("1E1PX", "10px")],
)
def test_lengths_accepted(text, length):
    assert parse_length(text) == length


@pytest.mark.parametrize("text", ["0", "-5mm", "5 m", "inf", "nan", "mm", "1e999", "5mm;x"])
def test_lengths_refused(text):
    with pytest.raises(ValueError, match="invalid length"):
        parse_length(text)


@pytest.mark.parametrize(
    ("curve", "message"),
    [
        (DrawnCurve("q", [b'M0,0" onload="x'], (0.0, 0.0, 1.0, 1.0)), "ASCII"),
        (DrawnCurve("q", [], (0.0, 0.0, 1.0, 1.0)), "no path data"),
        (DrawnCurve("q", [b"M0,0"], (0.0, 0.0, float("nan"), 1.0)), "bbox"),
        (DrawnCurve("q", [b"M0,0"], (2.0, 0.0, 1.0, 1.0)), "bbox"),
    ],
)
def test_bad_curves(curve, message):
    with pytest.raises(ValueError, match=message):
        svg_document([curve], SvgOptions())


def test_no_curves():
    with pytest.raises(ValueError, match="at least one"):
        svg_document([], SvgOptions())


@pytest.mark.parametrize(
    ("second", "message"),
    [
        (DrawnCurve("bad", [b'M0,0"/><script>'], (0.0, 0.0, 1.0, 1.0)), "'bad': path data must be"),
        (DrawnCurve("bad", ["M0,0L1,1"], (0.0, 0.0, 1.0, 1.0)), "'bad': path data must be"),
        (DrawnCurve("bad", [b"M0,0L1,1"], (0.0, 0.0, float("inf"), 1.0)), "'bad': bbox must be"),
        (DrawnCurve("bad", [b"M0,0L1,1"], (2.0, 0.0, 1.0, 1.0)), "'bad': bbox must be"),
        (DrawnCurve("bad", [b"M0,0L1,1"], (0.0, 0.0, 1.0)), "'bad': bbox must be"),
        (DrawnCurve("bad", [], (0.0, 0.0, 1.0, 1.0)), "'bad' has no path data"),
        (DrawnCurve("bad", [b"M0,0L1,1"], ("0", "0", "1", "1")), "'bad': bbox must be"),
    ],
)
def test_a_bad_curve_among_good_ones_is_named(second, message):
    good = DrawnCurve("good", [b"M0,0L1,1"], (0.0, 0.0, 1.0, 1.0))
    with pytest.raises(ValueError, match=re.escape(message)):
        svg_document([good, second, good], SvgOptions())
    svg_document([good, good], SvgOptions())  # and the good ones alone are drawn


def test_the_first_curve_at_fault_is_named_whatever_its_fault():
    good = DrawnCurve("good", [b"M0,0L1,1"], (0.0, 0.0, 1.0, 1.0))
    boxed = DrawnCurve("boxed", [b"M0,0L1,1"], (0.0, 0.0, float("nan"), 1.0))
    empty = DrawnCurve("empty", [], (0.0, 0.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="'boxed': bbox must be"):
        svg_document([good, boxed, empty], SvgOptions())
    with pytest.raises(ValueError, match="'empty' has no path data"):
        svg_document([good, empty, boxed], SvgOptions())
