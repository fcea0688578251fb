"""``cardinal svg``: the document, its frame and styling options, ``--out-dir`` batches.

The document is parsed back with ElementTree.  Expected boxes come from dense
sampling of the independent reference segments (``paper_reference``); the
commands letters from the reference's cases (case i at tension 2 is a
parabola, written ``Q``).
"""

from __future__ import annotations

import functools
import json
import re
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import paper_reference as R
import pytest
from conftest import (
    SAMPLE_NAMES,
    SAMPLES,
    bezier_points,
    files_in,
    parse_path,
    sample_curves,
    subpaths,
)

from cli.write import render as cli_render
from cli.write.pathdata import split_path

SVG = "{http://www.w3.org/2000/svg}"
NCNAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.-]*")
HOSTILE = '"><script>alert(1)</script>&amp;'
COLOUR_HELP = "use a CSS colour name, #rgb, #rrggbb, #rrggbbaa, rgb(r, g, b) with 0-255, or none"
LENGTH_HELP = "use a positive number with an optional unit (px, mm, cm, in, pt, pc, %)"


def parse(document: bytes) -> ElementTree.Element:
    assert document.startswith(b'<?xml version="1.0" encoding="utf-8"?>\n')
    root = ElementTree.fromstring(document)
    assert root.tag == SVG + "svg"
    return root


def paths(root: ElementTree.Element) -> list[ElementTree.Element]:
    return list(root.iter(SVG + "path"))


def inherited(root: ElementTree.Element, element: ElementTree.Element, name: str) -> str | None:
    """A presentation attribute as it applies to ``element`` (its own, else an ancestor's)."""
    parents = {child: parent for parent in root.iter() for child in parent}
    node: ElementTree.Element | None = element
    while node is not None:
        if name in node.attrib:
            return node.attrib[name]
        node = parents.get(node)
    return None


def view_box(root: ElementTree.Element) -> tuple[float, float, float, float]:
    x, y, w, h = (float(v) for v in root.attrib["viewBox"].split())
    return x, y, w, h


def dense_drawn_box(name: str, y_down: bool = False) -> np.ndarray:
    """xmin, ymin, xmax, ymax of every curve of a sample, as drawn (y negated unless y_down)."""
    boxes = []
    for points, closed in sample_curves(name):
        segments, _ = R.natural_segments(R.fractions(points), closed)
        dense = bezier_points(np.array(R.as_floats(segments)), np.linspace(0, 1, 2001))
        dense = dense.reshape(-1, 2) * (1.0 if y_down else np.array([1.0, -1.0]))
        boxes.append([*dense.min(axis=0), *dense.max(axis=0)])
    b = np.array(boxes)
    return np.array([b[:, 0].min(), b[:, 1].min(), b[:, 2].max(), b[:, 3].max()])


# ----------------------------------------------------------------------------- the document


@pytest.mark.parametrize("name", SAMPLE_NAMES)
def test_one_path_per_curve_with_q_for_parabolas_and_z_when_closed(cli, name):
    run = cli("svg", "-q", str(SAMPLES / name))
    assert (run.code, run.err) == (0, [])
    root = parse(run.out)
    elements = paths(root)
    curves = sample_curves(name)
    # a shape (a Polygon, the CSV glyph with a shape column) is one path of all its rings
    shapes = {"glyph-B.csv", "ring.geojson", "iceland.geojson", "italy.geojson"}
    assert len(elements) == (1 if name in shapes else len(curves))
    for element in elements:
        assert (element.attrib.get("fill-rule") == "evenodd") == (name in shapes)
    ds = [sub for element in elements for sub in subpaths(element.attrib["d"])]
    assert len(ds) == len(curves)
    for d, (points, closed) in zip(ds, curves, strict=True):
        p = R.fractions(points)
        _, records = R.natural_segments(p, closed)
        chords = [R.sub(p[(i + 1) % len(p)], p[i]) for i in range(len(records))]
        bounded = [R.bounded(r, d, R.BOUND) is not r for r, d in zip(records, chords, strict=True)]
        _, is_closed, letters = parse_path(d)
        assert is_closed == closed
        # a parabola: case i, unless the bound shortened its tangents
        parabola = [r.case == R.CASE_I and not b for r, b in zip(records, bounded, strict=True)]
        want = ["Q" if q else "C" for q in parabola]
        assert letters == want


@pytest.mark.parametrize("name", SAMPLE_NAMES)
def test_viewbox_fits_the_exact_box_plus_a_margin_of_at_least_the_stroke(cli, name):
    root = parse(cli("svg", "-q", str(SAMPLES / name)).out)
    x0, y0, x1, y1 = dense_drawn_box(name)
    extent = max(x1 - x0, y1 - y0)
    sw = float(root.find(SVG + "g").attrib["stroke-width"])  # type: ignore[union-attr]
    assert abs(sw - extent / 500) <= 0.01 * extent / 500  # 3 significant digits
    vx, vy, vw, vh = view_box(root)
    slack = 1e-6 * extent  # dense sampling sees slightly less than the exact box
    assert vx <= x0 - sw + slack and vy <= y0 - sw + slack
    assert vx + vw >= x1 + sw - slack and vy + vh >= y1 + sw - slack
    # and not much more: the margin is max(stroke, 1/100 of the extent), rounded outward
    assert vx >= x0 - 0.02 * extent and vy >= y0 - 0.02 * extent
    assert vx + vw <= x1 + 0.02 * extent and vy + vh <= y1 + 0.02 * extent
    # the size defaults to 800 pixels on the larger side, the other to scale
    w, h = float(root.attrib["width"]), float(root.attrib["height"])
    assert max(w, h) == 800
    assert abs(w / h - vw / vh) <= 1e-5 * vw / vh


def test_y_down_draws_the_input_coordinates(cli):
    root = parse(cli("svg", "--y-down", str(SAMPLES / "hexagon.csv")).out)
    x0, y0, x1, y1 = dense_drawn_box("hexagon.csv", y_down=True)
    vx, vy, vw, vh = view_box(root)
    assert vx < x0 and vy < y0 and vx + vw > x1 and vy + vh > y1
    assert vy + vh < y1 + 0.05 * (y1 - y0)  # not the flipped box
    segments, _, _ = parse_path(paths(root)[0].attrib["d"])
    np.testing.assert_array_equal(segments[:, 0], sample_curves("hexagon.csv")[0][0])


def test_defaults_black_stroke_no_fill_round_joins(cli):
    root = parse(cli("svg", str(SAMPLES / "hexagon.csv")).out)
    (element,) = paths(root)
    assert inherited(root, element, "stroke") == "black"
    assert inherited(root, element, "fill") == "none"
    assert inherited(root, element, "stroke-linejoin") == "round"
    assert inherited(root, element, "stroke-linecap") == "round"


def test_ids_are_valid_unique_stable_and_titles_are_the_names(cli, tmp_path):
    doc = [
        {"name": HOSTILE, "points": [[0, 0], [1, 1]]},
        {"name": "Outline", "points": [[0, 0], [1, 2]]},
        {"name": "outline", "points": [[0, 0], [1, 3]]},
        {"name": "outline", "points": [[0, 0], [1, 4]]},
        {"name": "a\u0001b", "points": [[0, 0], [1, 5]]},
        {"points": [[0, 0], [2, 5]]},
    ]
    source = tmp_path / "shapes.json"
    source.write_text(json.dumps(doc))
    first = cli("svg", str(source))
    assert first.code == 0
    root = parse(first.out)
    assert root.find(f".//{SVG}script") is None and b"<script" not in first.out
    elements = paths(root)
    ids = [e.attrib["id"] for e in elements]
    assert all(NCNAME.fullmatch(i) for i in ids)
    assert len(set(ids)) == len(ids) == 6
    assert ids[1:4] == ["curve-outline", "curve-outline-2", "curve-outline-2-2"]
    titles = [e.find(SVG + "title").text for e in elements]  # type: ignore[union-attr]
    # the reader numbers repeated names; a character XML cannot hold becomes U+FFFD
    assert titles == [HOSTILE, "Outline", "outline", "outline-2", "a\ufffdb", "shapes"]
    assert cli("svg", str(source)).out == first.out  # the same bytes, run after run


@pytest.mark.parametrize("name", SAMPLE_NAMES)
def test_same_input_same_bytes_and_output_file_equals_stdout(cli, tmp_path, name):
    source = str(SAMPLES / name)
    a, b = cli("svg", "-q", source), cli("svg", "-q", source)
    assert a.out == b.out
    target = tmp_path / "out.svg"
    written = cli("svg", "-q", source, "-o", str(target))
    assert (written.code, written.out) == (0, b"")
    assert target.read_bytes() == a.out
    assert files_in(tmp_path) == ["out.svg"]


def test_no_exponent_or_negative_zero_anywhere(cli):
    run = cli("svg", stdin="0,1e-9\n1e-6,0\n2e-6,1e-9\n")
    root = parse(run.out)
    numbers = " ".join(
        [root.attrib["viewBox"], root.attrib["width"], root.attrib["height"]]
        + [e.attrib["d"] for e in paths(root)]
    )
    for token in re.split(r"[ ,MCQZ]+", numbers):
        if token:
            assert re.fullmatch(r"-?(?:0|[1-9]\d*)(?:\.\d*[1-9])?", token), token
            assert not re.fullmatch(r"-0(\.0*)?", token)


# ----------------------------------------------------------------------------- options


@pytest.mark.parametrize(
    ("stroke", "fill", "want_stroke", "want_fill"),
    [
        ("Red", "none", "red", "none"),
        ("#A0B", "#00ff0080", "#a0b", "#00ff0080"),
        ("rgb(0,128, 255)", "rebeccapurple", "rgb(0, 128, 255)", "rebeccapurple"),
    ],
)
def test_colours(cli, stroke, fill, want_stroke, want_fill):
    root = parse(cli("svg", "--stroke", stroke, "--fill", fill, str(SAMPLES / "hexagon.csv")).out)
    (element,) = paths(root)
    assert inherited(root, element, "stroke") == want_stroke
    assert inherited(root, element, "fill") == want_fill


@pytest.mark.parametrize(
    ("option", "value", "message"),
    [
        ("--stroke", 'red"><script>', f"--stroke: invalid colour 'red\"><script>': {COLOUR_HELP}"),
        ("--stroke", "rgb(256,0,0)", f"--stroke: invalid colour 'rgb(256,0,0)': {COLOUR_HELP}"),
        ("--fill", "#zzz", f"--fill: invalid colour '#zzz': {COLOUR_HELP}"),
        ("--fill", "url(#x)", f"--fill: invalid colour 'url(#x)': {COLOUR_HELP}"),
        (
            "--stroke-width",
            "0",
            "--stroke-width: stroke width must be a positive finite number, got '0'",
        ),
        (
            "--stroke-width",
            "inf",
            "--stroke-width: stroke width must be a positive finite number, got 'inf'",
        ),
        (
            "--stroke-width",
            "thin",
            "--stroke-width: stroke width must be a positive number, got 'thin'",
        ),
        ("--width", "-5", f"--width: invalid length '-5': {LENGTH_HELP}"),
        ("--width", "0", f"--width: invalid length '0': {LENGTH_HELP}"),
        ("--height", "12furlongs", f"--height: invalid length '12furlongs': {LENGTH_HELP}"),
        ("--height", '10" onload="x', f"--height: invalid length '10\" onload=\"x': {LENGTH_HELP}"),
    ],
)
def test_invalid_drawing_options_are_refused_before_anything_is_written(
    cli, tmp_path, option, value, message
):
    target = tmp_path / "out.svg"
    run = cli("svg", str(SAMPLES / "hexagon.csv"), option, value, "-o", str(target))
    assert (run.code, run.out, run.err) == (2, b"", [f"cardinal: {message}"])
    assert files_in(tmp_path) == []


def test_stroke_width_option(cli):
    root = parse(cli("svg", "--stroke-width", "0.25", str(SAMPLES / "hexagon.csv")).out)
    assert root.find(SVG + "g").attrib["stroke-width"] == "0.25"  # type: ignore[union-attr]
    vx, vy, vw, vh = view_box(root)
    x0, y0, x1, y1 = dense_drawn_box("hexagon.csv")
    assert vx <= x0 - 0.25 and vy <= y0 - 0.25 and vx + vw >= x1 + 0.25 and vy + vh >= y1 + 0.25


@pytest.mark.parametrize(
    ("options", "width", "height"),
    [
        (["--width", "400"], "400", None),
        (["--height", "30mm"], None, "30mm"),
        (["--width", "120mm", "--height", "9cm"], "120mm", "9cm"),
        (["--width", "1.5e2"], "150", None),
        (["--width", "50%"], "50%", None),
    ],
)
def test_width_and_height(cli, options, width, height):
    root = parse(cli("svg", *options, str(SAMPLES / "hexagon.csv")).out)
    _, _, vw, vh = view_box(root)
    if width is not None:
        assert root.attrib["width"] == width
    if height is not None:
        assert root.attrib["height"] == height
    if (width is None) != (height is None) and "%" not in "".join(options):  # the other to scale
        w = re.fullmatch(r"([\d.]+)([a-z]*)", root.attrib["width"])
        h = re.fullmatch(r"([\d.]+)([a-z]*)", root.attrib["height"])
        assert w and h and w.group(2) == h.group(2)
        assert abs(float(w.group(1)) / float(h.group(1)) - vw / vh) <= 1e-5 * vw / vh


def test_a_split_curve_is_a_group_of_subpaths_and_refuses_a_fill(cli, monkeypatch):
    # the real limit is 8 MB; a small one shows the same structure
    monkeypatch.setattr(cli_render, "split_path", functools.partial(split_path, limit=60))
    source = str(SAMPLES / "hexagon.csv")
    whole = cli("path", source).text.strip()
    run = cli("svg", source)
    assert run.code == 0
    root = parse(run.out)
    group = root.find(f".//{SVG}g[@id='curve-hexagon']")
    assert group is not None and group.find(SVG + "title").text == "hexagon"  # type: ignore[union-attr]
    parts = [e.attrib["d"] for e in group.iter(SVG + "path")]
    assert len(parts) > 1 and all(len(d) <= 60 for d in parts)
    # every part starts where the previous one ended; together they are the whole curve
    joined = np.concatenate([parse_path(d)[0] for d in parts])
    np.testing.assert_array_equal(joined, parse_path(whole)[0])
    filled = cli("svg", source, "--fill", "red")
    assert filled.code == 2 and filled.out == b""
    assert len(filled.err) == 1 and "fill" in filled.err[0] and "split" in filled.err[0]


# ----------------------------------------------------------------------------- batches


def copy(sample: str, target: Path) -> str:
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_bytes((SAMPLES / sample).read_bytes())
    return str(target)


def test_out_dir_writes_one_file_per_input_named_after_its_stem(cli, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    a = copy("hexagon.csv", tmp_path / "in" / "hexagon.csv")
    b = copy("triangles.json", tmp_path / "in" / "two.shapes.json")
    run = cli("svg", a, b, "-", "--out-dir", str(out), stdin=(SAMPLES / "wave.txt").read_bytes())
    assert (run.code, run.out, run.err) == (0, b"", [])
    assert files_in(out) == ["hexagon.svg", "stdin.svg", "two.shapes.svg"]
    assert (out / "hexagon.svg").read_bytes() == cli("svg", a).out
    assert (out / "two.shapes.svg").read_bytes() == cli("svg", b).out
    assert len(paths(parse((out / "two.shapes.svg").read_bytes()))) == 2


def test_out_dir_never_writes_outside_the_folder(cli, tmp_path):
    out = tmp_path / "deep" / "out"
    out.mkdir(parents=True)
    odd = copy("hexagon.csv", tmp_path / "deep" / "..hexagon; rm -rf .csv")
    run = cli("svg", odd, "--out-dir", str(out))
    assert run.code == 0
    (written,) = files_in(out)
    assert written.endswith(".svg") and "/" not in written and not written.startswith(".")
    assert files_in(tmp_path / "deep") == ["..hexagon; rm -rf .csv", "out"]


def test_the_second_input_with_a_stem_is_refused_and_the_others_written(cli, tmp_path):
    """Every input is tried: a clash fails the later input alone, on its own line."""
    out = tmp_path / "out"
    out.mkdir()
    a = copy("hexagon.csv", tmp_path / "a" / "shape.csv")
    b = copy("wave.txt", tmp_path / "b" / "shape.txt")
    c = copy("zigzag.csv", tmp_path / "zigzag.csv")
    run = cli("svg", a, b, c, "--out-dir", str(out))
    assert run.code == 2 and run.out == b""
    assert run.err == [f"cardinal: {b}: same output name 'shape.svg' as {a}; rename one input"]
    assert files_in(out) == ["shape.svg", "zigzag.svg"]
    assert (out / "shape.svg").read_bytes() == cli("svg", a).out


def test_a_bad_input_is_reported_and_the_good_ones_are_still_written(cli, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "empty.svg").write_text("old")  # a bad input's old file is left alone
    good = copy("hexagon.csv", tmp_path / "hexagon.csv")
    empty = tmp_path / "empty.csv"
    empty.write_bytes(b"")
    nan = tmp_path / "nan.csv"
    nan.write_bytes(b"x,y\n0,0\n1,nan\n")
    run = cli("svg", str(empty), good, str(nan), "--out-dir", str(out))
    assert run.code == 2
    assert run.err == [
        f"cardinal: {empty}: empty input",
        f"cardinal: {nan}:3:2: not a finite number in column 'y': 'nan'",
    ]
    assert files_in(out) == ["empty.svg", "hexagon.svg"]
    assert (out / "empty.svg").read_text() == "old"


def test_several_inputs_need_out_dir_and_out_dir_excludes_output(cli, tmp_path):
    a, b = str(SAMPLES / "hexagon.csv"), str(SAMPLES / "wave.txt")
    run = cli("svg", a, b)
    assert (run.code, run.out) == (2, b"")
    assert run.err == ["cardinal: several inputs need --out-dir DIR (one SVG per input)"]
    both = cli("svg", a, "--out-dir", str(tmp_path), "-o", str(tmp_path / "x.svg"))
    assert both.err == ["cardinal: use either -o/--output or --out-dir, not both"]
    assert both.code == 2 and files_in(tmp_path) == []


def test_out_dir_is_created_when_missing_and_a_file_there_is_one_line(cli, tmp_path):
    a, b = str(SAMPLES / "hexagon.csv"), str(SAMPLES / "wave.txt")
    deep = tmp_path / "figures" / "svg"  # parents too, as mkdir -p
    run = cli("svg", a, b, "--out-dir", str(deep))
    assert (run.code, run.out, run.err) == (0, b"", [])
    assert files_in(deep) == ["hexagon.svg", "wave.svg"]
    (tmp_path / "file").write_text("not a folder")
    for where in (tmp_path / "file", tmp_path / "file" / "below"):
        bad = cli("svg", a, "--out-dir", str(where))
        assert (bad.code, bad.out) == (2, b"")
        assert len(bad.err) == 1 and bad.err[0].startswith(f"cardinal: {where}: "), bad.err
    assert bad.err[0].endswith("cannot create the folder: Not a directory")
    assert cli("svg", a, "--out-dir", str(tmp_path / "file")).err == [
        f"cardinal: {tmp_path / 'file'}: not a folder"
    ]
    assert files_in(tmp_path) == ["figures", "file"]
    # nothing to write: no folder either
    bad = cli("svg", str(tmp_path / "missing.csv"), "--out-dir", str(tmp_path / "new"))
    assert bad.code == 2 and files_in(tmp_path) == ["figures", "file"]


def test_feature_names_become_titles_and_ids(cli):
    line = {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}
    doc = {
        "type": "FeatureCollection",
        "features": [
            {"type": "Feature", "properties": {"name": "River Thames"}, "geometry": line},
            {"type": "Feature", "properties": {}, "geometry": line},
            {"type": "Feature", "properties": {"name": "lake"}, "geometry": {
                "type": "Polygon",
                "coordinates": [[[0, 0], [4, 0], [4, 4], [0, 0]], [[1, 1], [2, 1], [2, 2], [1, 1]]],
            }},
        ],
    }  # fmt: skip
    root = parse(cli("svg", stdin=json.dumps(doc)).out)
    elements = paths(root)
    titles = [e.find(SVG + "title").text for e in elements]  # type: ignore[union-attr]
    assert titles == ["River Thames", "stdin", "lake"]  # the lake and its hole: one shape
    ids = [e.attrib["id"] for e in elements]
    assert ids == ["curve-river-thames", "curve-stdin", "curve-lake"]
    assert len(subpaths(elements[2].attrib["d"])) == 2
    assert elements[2].attrib["fill-rule"] == "evenodd"


def test_out_dir_refuses_to_overwrite_an_input_inside_it(cli, tmp_path):
    source = tmp_path / "a.svg"
    source.write_text("[[0,0],[1,1],[2,0]]")  # JSON points in a file named .svg
    run = cli("svg", str(source), "--out-dir", str(tmp_path))
    assert (run.code, run.out) == (2, b"")
    assert run.err == [f"cardinal: {source}: refusing to overwrite an input file"]
    assert source.read_text() == "[[0,0],[1,1],[2,0]]" and files_in(tmp_path) == ["a.svg"]


@pytest.mark.parametrize("precision", [0, 1, 5])
def test_precision_rounds_the_viewbox_outward(cli, precision):
    root = parse(cli("svg", "--precision", str(precision), str(SAMPLES / "hexagon.csv")).out)
    for token in root.attrib["viewBox"].split():
        assert len(token.partition(".")[2]) <= precision
    x0, y0, x1, y1 = dense_drawn_box("hexagon.csv")
    sw = float(root.find(SVG + "g").attrib["stroke-width"])  # type: ignore[union-attr]
    vx, vy, vw, vh = view_box(root)
    assert vx <= x0 - sw and vy <= y0 - sw and vx + vw >= x1 + sw and vy + vh >= y1 + sw
    for d in (e.attrib["d"] for e in paths(root)):
        for token in re.split(r"[ ,MCQZ]+", d):
            assert len(token.partition(".")[2]) <= precision
