"""``cardinal path``: every input form, stdin, batches, y flipping, precision, options, goldens.

Expected values come from the independent reference of the paper
(``paper_reference``), from hand computation (tangent-triangle apexes, tension
0, manual bias on collinear points) and from the golden files in
``tests/golden/`` (regenerate: ``UPDATE_GOLDEN=1 .venv/bin/python -m pytest
tests/cli/test_cli_path.py``; see ``tests/conftest.py``).
"""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import paper_reference as R
import pytest
from conftest import (
    SAMPLE_NAMES,
    SAMPLES,
    bezier_points,
    invoke,
    parse_path,
    sample_curves,
    subpaths,
)
from hypothesis import given, settings
from hypothesis import strategies as st

import spline

# an open curve with one case ii segment and distinct coordinates
POINTS = [(0.0, 0.0), (1.0, 2.0), (3.0, 1.0), (4.0, 3.0)]


def write(folder: Path, name: str, data: str | bytes) -> str:
    path = folder / name
    path.write_bytes(data.encode() if isinstance(data, str) else data)
    return str(path)


def reference(points: list[tuple[float, float]], closed: bool, **kw: object) -> np.ndarray:
    segments, _ = R.natural_segments(R.fractions(points), closed, **kw)  # type: ignore[arg-type]
    return np.array(R.as_floats(segments))


def drawn(segments: np.ndarray) -> np.ndarray:
    return segments * np.array([1.0, -1.0])


def nodes(d: str) -> np.ndarray:
    """The points a path passes through: segment starts, and the end when open."""
    segments, closed, _ = parse_path(d)
    return segments[:, 0] if closed else np.concatenate([segments[:, 0], segments[-1:, 3]])


def lines(text: str) -> list[str]:
    assert text.endswith("\n")
    return text[:-1].split("\n")


# ----------------------------------------------------------------------------- input forms

COORDS = "\n".join(f"{x:g},{y:g}" for x, y in POINTS)
GEO_LINE = {"type": "LineString", "coordinates": [list(p) for p in POINTS]}
FORMS = {
    "header.csv": "x,y\n" + COORDS + "\n",
    "bare.csv": COORDS,
    "crlf-bom.csv": "\ufeff# made by hand\r\nx,y\r\n" + COORDS.replace("\n", "\r\n") + "\r\n",
    "extra-columns.csv": "id,x,y,note\n"
    + "\n".join(f"{j},{x:g},{y:g},n{j}" for j, (x, y) in enumerate(POINTS)),
    "tabs.tsv": "x\ty\n" + COORDS.replace(",", "\t"),
    "spaces.txt": "# no header\n" + COORDS.replace(",", "   ") + "\n\n",
    "list.json": json.dumps([list(p) for p in POINTS]),
    "object.json": json.dumps({"points": [list(p) for p in POINTS], "name": "a"}),
    "objects.json": json.dumps([{"points": [list(p) for p in POINTS], "closed": False}]),
    "line.geojson": json.dumps(GEO_LINE),
    "line3d.geojson": json.dumps(
        {"type": "LineString", "coordinates": [[x, y, 7.5] for x, y in POINTS]}
    ),
    "feature.geojson": json.dumps({"type": "Feature", "properties": {}, "geometry": GEO_LINE}),
    "collection.geojson": json.dumps(
        {
            "type": "FeatureCollection",
            "features": [{"type": "Feature", "properties": {"name": "x"}, "geometry": GEO_LINE}],
        }
    ),
}


@pytest.mark.parametrize("name", sorted(FORMS))
def test_every_input_form_gives_the_reference_curve(cli, tmp_path, name):
    run = cli("path", "--precision", "12", write(tmp_path, name, FORMS[name]))
    assert (run.code, run.err) == (0, [])
    segments, closed, _ = parse_path(run.text.strip())
    assert not closed
    np.testing.assert_allclose(segments, drawn(reference(POINTS, False)), atol=1e-12)


def test_every_input_form_gives_the_same_bytes(cli, tmp_path):
    outputs = {cli("path", write(tmp_path, n, text)).out for n, text in FORMS.items()}
    assert len(outputs) == 1


def test_input_format_option_forces_the_reader(cli, tmp_path):
    source = write(tmp_path, "points.dat", json.dumps(GEO_LINE))
    as_geojson = cli("path", "--input-format", "geojson", source)
    assert as_geojson.code == 0
    assert as_geojson.out == cli("path", write(tmp_path, "b.csv", COORDS)).out
    as_json = cli("path", "--input-format", "json", source)
    assert (as_json.code, as_json.err) == (
        2,
        [f'cardinal: {source}: $: expected a curve object with "points"'],
    )


def test_polygon_is_one_line_with_a_subpath_per_ring(cli):
    run = cli("path", str(SAMPLES / "ring.geojson"))
    assert run.code == 0
    (line,) = lines(run.text)
    (outer, outer_closed, _), (hole, hole_closed, _) = (parse_path(d) for d in subpaths(line))
    (outer_p, _), (hole_p, _) = sample_curves("ring.geojson")
    assert outer_closed and hole_closed
    np.testing.assert_allclose(outer[:, 0], drawn(np.array(outer_p)), atol=1e-9)
    np.testing.assert_allclose(hole[:, 0], drawn(np.array(hole_p)), atol=1e-9)
    collection = {
        "type": "FeatureCollection",
        "features": [
            {"type": "Feature", "properties": {"name": "b"}, "geometry": GEO_LINE},
            {
                "type": "Feature",
                "properties": None,
                "geometry": json.load((SAMPLES / "ring.geojson").open())["geometry"],
            },
        ],
    }
    several = cli("path", "--precision", "9", stdin=json.dumps(collection))
    assert several.code == 0
    ring = cli("path", "--precision", "9", str(SAMPLES / "ring.geojson"))
    assert lines(several.text)[1:] == lines(ring.text)
    assert lines(several.text)[0] == lines(cli("path", "--precision", "9", stdin=COORDS).text)[0]


def test_stdin_is_the_default_and_dash(cli):
    data = (SAMPLES / "hexagon.csv").read_bytes()
    from_file = cli("path", str(SAMPLES / "hexagon.csv"))
    assert cli("path", stdin=data).out == from_file.out
    assert cli("path", "-", stdin=data).out == from_file.out


def test_several_inputs_write_one_line_per_curve_in_order(cli):
    names = ["several.csv", "hexagon.csv", "triangles.json", "ring.geojson"]
    run = cli("path", *(str(SAMPLES / n) for n in names), "--precision", "9")
    assert run.code == 0
    expected = [p for n in names for p, _ in sample_curves(n)]
    assert len(lines(run.text)) == 6  # the ring and its hole are one line
    got = [nodes(sub) for d in lines(run.text) for sub in subpaths(d)]
    assert len(got) == len(expected) == 7
    for starts, pts in zip(got, expected, strict=True):
        np.testing.assert_allclose(starts, drawn(np.array(pts)), atol=1e-9)
    # each input on its own gives the same lines
    one_by_one = b"".join(cli("path", str(SAMPLES / n), "--precision", "9").out for n in names)
    assert run.out == one_by_one


# ----------------------------------------------------------------------------- the paper


@pytest.mark.parametrize("name", SAMPLE_NAMES)
def test_samples_match_the_independent_reference(cli, name):
    run = cli("path", "--precision", "12", "-q", str(SAMPLES / name))
    assert run.code == 0
    curves = sample_curves(name)
    got = [sub for d in lines(run.text) for sub in subpaths(d)]  # a shape's rings: one line
    assert len(got) == len(curves)
    for d, (points, closed) in zip(got, curves, strict=True):
        segments, is_closed, _ = parse_path(d)
        assert is_closed == closed
        want = drawn(reference(points, closed))
        np.testing.assert_allclose(segments, want, atol=1e-11 * max(1.0, np.abs(want).max()))


def test_hexagon_q_controls_are_the_tangent_triangle_apexes(cli):
    """Each control point intersects the Catmull-Rom tangent lines, computed here by hand."""
    p = [(Fraction(x), Fraction(y)) for x, y in sample_curves("hexagon.csv")[0][0]]
    n = len(p)
    m = [(p[(i + 1) % n][0] - p[i - 1][0], p[(i + 1) % n][1] - p[i - 1][1]) for i in range(n)]
    apexes = []
    for i in range(n):
        j = (i + 1) % n
        # p_i + u m_i = p_j + v m_j, by Cramer's rule for u
        cx, cy = p[j][0] - p[i][0], p[j][1] - p[i][1]
        det = m[i][0] * -m[j][1] - m[i][1] * -m[j][0]
        u = (cx * -m[j][1] - cy * -m[j][0]) / det
        apexes.append((p[i][0] + u * m[i][0], p[i][1] + u * m[i][1]))
    assert apexes[0] == (Fraction(36, 29), Fraction(-20, 29))  # by hand: u = 8/29
    run = cli("path", "--precision", "12", str(SAMPLES / "hexagon.csv"))
    d = run.text.strip()
    _, closed, letters = parse_path(d)
    assert closed and letters == ["Q"] * 6
    tokens = d.replace("M", " ").replace("Q", " ").replace("Z", " ").split()
    controls = [tuple(float(v) for v in t.split(",")) for t in tokens[1::2]]
    for (qx, qy), (ax, ay) in zip(controls, apexes, strict=True):
        assert abs(qx - float(ax)) <= 5e-13 and abs(qy + float(ay)) <= 5e-13


# ----------------------------------------------------------------------------- coordinates


@pytest.mark.parametrize("name", ["hexagon.csv", "several.csv", "wave.txt"])
def test_y_down_keeps_y_and_the_default_negates_it(cli, name):
    up = cli("path", str(SAMPLES / name))
    down = cli("path", "--y-down", str(SAMPLES / name))
    assert up.code == down.code == 0
    for a, b in zip(lines(up.text), lines(down.text), strict=True):
        sa, ca, la = parse_path(a)
        sb, cb, lb = parse_path(b)
        assert (ca, la) == (cb, lb)
        np.testing.assert_array_equal(sa[..., 0], sb[..., 0])
        np.testing.assert_array_equal(sa[..., 1], -sb[..., 1])
    first = nodes(lines(down.text)[0])
    np.testing.assert_array_equal(first, np.array(sample_curves(name)[0][0]))


def svg_paths(document: bytes) -> list[str]:
    root = ElementTree.fromstring(document)
    return [e.get("d", "") for e in root.iter("{http://www.w3.org/2000/svg}path")]


@pytest.mark.parametrize("name", SAMPLE_NAMES)
@pytest.mark.parametrize("extra", [[], ["--y-down"], ["--precision", "7"], ["--tension", "3"]])
def test_path_prints_exactly_the_d_that_svg_writes(cli, name, extra):
    source = str(SAMPLES / name)
    path = cli("path", "-q", source, *extra)
    svg = cli("svg", "-q", source, *extra)
    assert path.code == svg.code == 0
    assert lines(path.text) == svg_paths(svg.out)


# ----------------------------------------------------------------------------- precision


@pytest.mark.parametrize("precision", [0, 1, 3, 6, 12])
def test_precision_is_the_number_of_decimals_and_rounds_correctly(cli, precision):
    run = cli("path", "--precision", str(precision), str(SAMPLES / "hexagon.csv"))
    d = run.text.strip()
    segments, _, _ = parse_path(d)
    for token in d.replace("M", " ").replace("Q", " ").replace("Z", " ").replace(",", " ").split():
        assert len(token.partition(".")[2]) <= precision
    ((points, closed),) = sample_curves("hexagon.csv")
    want = drawn(reference(points, closed))
    # Q rows are elevated to cubics by the parser: the error grows by at most 4/3
    assert np.abs(segments - want).max() <= 0.5 * 10.0**-precision * 4 / 3 + 1e-12


def test_precision_out_of_range_is_a_usage_error(cli):
    run = cli("path", "--precision", "18", str(SAMPLES / "hexagon.csv"))
    assert run.code == 2 and run.out == b""
    assert run.err == [
        "cardinal: --precision: 18 is not in the range 0<=x<=17 (see cardinal path --help)"
    ]


def extent_of(segments: np.ndarray) -> float:
    """A lower bound of the larger side of the exact bounding box: dense sampling."""
    dense = bezier_points(segments, np.linspace(0.0, 1.0, 257)).reshape(-1, 2)
    return float((dense.max(axis=0) - dense.min(axis=0)).max())


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-1000, 1000), st.integers(-1000, 1000)),
        min_size=3,
        max_size=8,
        unique=True,
    ),
    st.integers(-10, 15),  # extents from 1e-13: smaller ones are refused (17 decimals)
    st.booleans(),
)
def test_default_precision_loses_at_most_1e4_of_the_extent(rows, exponent, closed):
    scale = 10.0**exponent
    p = np.array(rows, dtype=np.float64) * scale / 1000
    text = "".join(f"{x!r},{y!r}\n" for x, y in p.tolist())
    run = invoke(["path", "--closed" if closed else "--open"], text)
    assert run.code == 0, run.err
    got, _, _ = parse_path(run.text.strip())
    exact = spline.build(p, closed=closed).segments * np.array([1.0, -1.0])
    # the parser elevates Q rows (4/3 of the rounding error at most)
    assert np.abs(got - exact).max() <= 1e-4 * extent_of(exact) * 4 / 3


def test_default_precision_holds_for_tiny_extents(cli):
    run = cli("path", stdin="0,0\n1e-20,1e-20\n2e-20,0\n")
    if run.code == 2:  # refusing with one clear line also honours the contract
        assert run.out == b"" and run.err == [
            "cardinal: <stdin>: the drawing's extent 2e-20 is too small for fixed-point output "
            "with at most 17 decimals; scale the input"
        ]
        return
    got, _, _ = parse_path(run.text.strip())
    exact = spline.build([[0, 0], [1e-20, 1e-20], [2e-20, 0]]).segments * np.array([1.0, -1.0])
    assert np.abs(got - exact).max() <= 1e-4 * extent_of(exact) * 4 / 3


def test_huge_coordinates_stay_in_fixed_point(cli):
    run = cli("path", stdin="0,0\n1e20,1e20\n2e20,0\n")
    assert run.text == (
        "M0,0Q50000000000000000000,-100000000000000000000 "
        "100000000000000000000,-100000000000000000000"
        "Q150000000000000000000,-100000000000000000000 200000000000000000000,0\n"
    )


def test_no_negative_zero(cli):
    run = cli("path", "--precision", "3", stdin="0,0.00001\n1,-0.00001\n2,0.00002\n3,0\n")
    assert run.text == "M0,0Q0.5,0 1,0C1.333,0 1.667,0 2,0Q2.5,0 3,0\n"


# ----------------------------------------------------------------------------- curve options


def test_closed_and_open_override_what_the_input_says(cli):
    opened = cli("path", "--open", "--precision", "12", str(SAMPLES / "hexagon.csv"))
    segments, closed, _ = parse_path(opened.text.strip())
    ((points, _),) = sample_curves("hexagon.csv")
    # the closing duplicate is kept: 7 points, 6 segments, ending where it starts
    assert not closed and len(segments) == 6
    want = drawn(reference([*points, points[0]], False))
    np.testing.assert_allclose(segments, want, atol=1e-11)
    shut = cli("path", "--closed", "--precision", "12", str(SAMPLES / "wave.txt"))
    segments, closed, _ = parse_path(shut.text.strip())
    ((points, _),) = sample_curves("wave.txt")
    assert closed and len(segments) == len(points)
    np.testing.assert_allclose(segments, drawn(reference(points, True)), atol=1e-11)


def test_ends_paper_drops_the_end_segments(cli):
    run = cli("path", "--ends", "paper", "--precision", "12", str(SAMPLES / "wave.txt"))
    segments, _, _ = parse_path(run.text.strip())
    ((points, _),) = sample_curves("wave.txt")
    want = drawn(reference(points, False, ends="paper"))
    assert len(segments) == len(points) - 3
    np.testing.assert_allclose(segments, want, atol=1e-11)


def test_given_tangents_from_tx_ty_columns(cli):
    # chord (2, 0), tangents (1, 1) and (1, -1): x = y = 1, apex (1, 1), by hand
    text = "x,y,tx,ty\n0,0,1,1\n2,0,1,-1\n4,0,1,1\n"
    run = cli("path", "--tangents", "given", stdin=text)
    assert run.text == "M0,0Q1,-1 2,0Q3,1 4,0\n"
    # without --tangents given the columns are ignored: the points are collinear
    assert cli("path", stdin=text).text == "M0,0C0.6667,0 1.3333,0 2,0C2.6667,0 3.3333,0 4,0\n"


def test_given_tangents_from_json(cli):
    doc = {"points": [[0, 0], [2, 0], [4, 0]], "tangents": [[1, 1], [1, -1], [1, 1]]}
    run = cli("path", "--tangents", "given", stdin=json.dumps(doc))
    assert run.text == "M0,0Q1,-1 2,0Q3,1 4,0\n"


def test_tension_column_per_point(cli):
    # tension 0 everywhere: zero tangents, straight segments with controls on the ends
    run = cli("path", stdin="x,y,tension\n0,0,0\n1,1,0\n2,0,0\n")
    assert run.text == "M0,0C0,0 1,-1 1,-1C1,-1 2,0 2,0\n"
    text = "x,y,tension\n" + "".join(
        f"{x:g},{y:g},{t}\n" for (x, y), t in zip(POINTS, "1302", strict=True)
    )
    got, _, _ = parse_path(cli("path", "--precision", "12", stdin=text).text.strip())
    want = drawn(reference(POINTS, False, tension=[1, 3, 0, 2]))
    np.testing.assert_allclose(got, want, atol=1e-11)
    # the column wins over --tension
    assert cli("path", "--tension", "5", stdin=text).out == cli("path", stdin=text).out


def test_tension_option(cli):
    got, _, _ = parse_path(cli("path", "--tension", "3", "--precision", "12", stdin=COORDS).text)
    np.testing.assert_allclose(got, drawn(reference(POINTS, False, tension=3)), atol=1e-11)


def test_bias_column_with_manual_bias(cli):
    # collinear points, directions (1, 0), t = 1, h = 1: |m_i| = 1 + b, |m'_j| = 1 - b
    text = "x,y,bias\n0,0,0.5\n1,0,-0.5\n2,0,0\n"
    run = cli("path", "--bias", "manual", stdin=text)
    assert run.text == "M0,0C0.5,0 0.8333,0 1,0C1.1667,0 1.5,0 2,0\n"
    value = cli("path", "--bias", "manual", "--bias-value", "0.5", stdin="0,0\n1,0\n2,0\n")
    assert value.text == "M0,0C0.5,0 0.8333,0 1,0C1.5,0 1.8333,0 2,0\n"


def test_bias_none_uses_plain_cardinal_tangents(cli):
    # t = 1, no bias: m_1 = (P2 - P0) / 2 = (1, 0); the parabola end m_0 = 2 (P1 - P0) - m_1
    run = cli("path", "--bias", "none", "--precision", "12", stdin="0,0\n1,1\n2,0\n")
    segments, _, _ = parse_path(run.text.strip())
    want = [[0, 0], [1 / 3, 2 / 3], [2 / 3, 1], [1, 1]]
    np.testing.assert_allclose(segments[0], drawn(np.array(want)), atol=1e-12)


# ----------------------------------------------------------------------------- goldens


@pytest.mark.parametrize("name", SAMPLE_NAMES)
def test_path_golden(cli, golden, name, in_repo):
    run = cli("path", "-q", f"samples/{name}")
    assert run.code == 0
    golden(f"{name}.path.txt", run.text)


def test_columns_by_name_and_number(cli):
    text = "id,lat,lon\n7,0,5\n8,2,6\n9,1,8\n"
    expected = "M5,0Q5.25,-1.75 6,-2Q6.75,-2.25 8,-1\n"  # the points (5, 0), (6, 2), (8, 1)
    assert cli("path", "--x", "lon", "--y", "lat", stdin=text).text == expected
    assert cli("path", "--x", "3", "--y", "2", stdin=text).text == expected
    want = drawn(reference([(5, 0), (6, 2), (8, 1)], False))
    got, _, _ = parse_path(
        cli("path", "--x", "lon", "--y", "lat", "--precision", "12", stdin=text).text
    )
    np.testing.assert_allclose(got, want, atol=1e-12)


def test_multi_geometries_give_a_line_per_line_and_one_per_multipolygon(cli):
    square = [[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]]
    hole = [[1, 1], [2, 1], [2, 2], [1, 1]]
    doc = {
        "type": "GeometryCollection",
        "geometries": [
            {
                "type": "MultiLineString",
                "coordinates": [[list(p) for p in POINTS], [[5, 5], [6, 7]]],
            },
            {"type": "MultiPolygon", "coordinates": [[square, hole], [square]]},
        ],
    }
    run = cli("path", "--precision", "9", stdin=json.dumps(doc))
    got = lines(run.text)
    assert len(got) == 3  # two lines, then the MultiPolygon as one path of three rings
    rings = subpaths(got[2])
    assert [parse_path(d)[1] for d in [*got[:2], *rings]] == [False, False, True, True, True]
    np.testing.assert_allclose(nodes(got[0]), drawn(np.array(POINTS)))
    np.testing.assert_allclose(nodes(rings[1]), drawn(np.array(hole[:-1], dtype=float)))
    assert rings[0] == rings[2]
