"""``cardinal check``: the JSON report's keys and values, the text report, ``--require``, goldens.

Expected values: the samples' known geometry (a convex hexagon, a pentagram
with five crossings in five-fold symmetry, a figure eight crossing at the
origin, point-symmetric S segments inflecting at their centres), and numbers
from the independent reference segments (``paper_reference``) by Gauss-Legendre
quadrature (length, Green's area) and dense sampling (bounding box).
Goldens: ``UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/cli/test_cli_check.py``.
"""

from __future__ import annotations

import json
import math

import numpy as np
import paper_reference as R
import pytest
from conftest import SAMPLE_NAMES, SAMPLES, bezier_points, files_in, invoke, sample_curves
from hypothesis import given, settings
from hypothesis import strategies as st

KEYS = {
    "name": str,
    "source": str,
    "closed": bool,
    "points": int,
    "segments": int,
    "dropped": list,
    "convex": bool,
    "simple": bool,
    "self_intersections": list,
    "overlap": bool,
    "inflections": list,
    "cusps": list,
    "contains_polygon": (bool, type(None)),
    "length": float,
    "area": (float, type(None)),
    "orientation": (str, type(None)),
    "bbox": list,
    "tolerance": float,
    "segment_info": list,
}
SEGMENT_KEYS = {"case", "degenerate", "x", "y", "b", "tension", "bounded"}
CASES = {R.CASE_I: "i", R.CASE_II: "ii", R.CASE_III: "iii", R.DEGENERATE: "degenerate"}


def report(cli, *args: str, stdin: str | None = None) -> list[dict]:
    run = cli("check", "--format", "json", "-q", *args, stdin=stdin)
    assert run.code == 0, run.err
    doc = json.loads(run.text)
    assert list(doc) == ["version", "curves", "intersections", "polygons"]
    assert doc["version"] == 1
    return doc["curves"]


def by_name(curves: list[dict]) -> dict[str, dict]:
    return {c["name"]: c for c in curves}


def gauss(segments: np.ndarray, pieces: int = 64) -> tuple[float, float]:
    """Length and signed area (Green) of Bezier segments: composite 16-point Gauss-Legendre.

    The speed of a flat segment nearly vanishes near its ends: one Gauss rule over the
    whole segment is off by 1e-8 there, so each segment is cut in ``pieces``.
    """
    x, w = np.polynomial.legendre.leggauss(16)
    s = ((np.arange(pieces)[:, None] + (x + 1) / 2) / pieces).ravel()
    w = np.tile(w, pieces) / pieces
    u = 1 - s
    p = bezier_points(segments, s)
    d = 3 * (
        (u * u)[None, :, None] * (segments[:, 1] - segments[:, 0])[:, None]
        + (2 * u * s)[None, :, None] * (segments[:, 2] - segments[:, 1])[:, None]
        + (s * s)[None, :, None] * (segments[:, 3] - segments[:, 2])[:, None]
    )
    length = float((np.hypot(d[..., 0], d[..., 1]) @ w).sum() / 2)
    area = float(((p[..., 0] * d[..., 1] - p[..., 1] * d[..., 0]) @ w).sum() / 4)
    return length, area


def is_point(value: object) -> bool:
    return (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, float) and math.isfinite(v) for v in value)
    )


def dense_crossings(name: str, per_segment: int = 400) -> np.ndarray:
    """Self-crossings of the sample's closed reference curve, flattened: all edge pairs."""
    ((points, closed),) = sample_curves(name)
    segments, _ = R.natural_segments(R.fractions(points), closed)
    seg = np.array(R.as_floats(segments))
    p = bezier_points(seg, np.arange(per_segment) / per_segment).reshape(-1, 2)
    a, d = p, np.roll(p, -1, axis=0) - p
    n = len(p)
    i, j = np.triu_indices(n, 2)
    keep = (j - i) % n > 1  # adjacent edges share an end: not a crossing
    if not closed:
        raise AssertionError("closed samples only")
    i, j = i[keep & ((i + n - j) % n > 1)], j[keep & ((i + n - j) % n > 1)]
    den = d[i, 0] * d[j, 1] - d[i, 1] * d[j, 0]
    w = a[j] - a[i]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[:, 0] * d[j, 1] - w[:, 1] * d[j, 0]) / den
        u = (w[:, 0] * d[i, 1] - w[:, 1] * d[i, 0]) / den
    hit = (den != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    found = a[i[hit]] + t[hit, None] * d[i[hit]]
    clusters: list[np.ndarray] = []
    for q in found:  # a crossing near a sample can show up in neighbouring edge pairs
        if not any(np.hypot(*(q - c)) < 1e-3 for c in clusters):
            clusters.append(q)
    return np.array(clusters)


def test_dense_crossings_finds_none_on_the_hexagon():
    assert len(dense_crossings("hexagon.csv", 100)) == 0


# ----------------------------------------------------------------------------- the JSON report


@pytest.mark.parametrize("name", SAMPLE_NAMES)
def test_json_report_keys_and_types(cli, name):
    curves = report(cli, str(SAMPLES / name))
    assert len(curves) == len(sample_curves(name))
    for c in curves:
        assert set(KEYS) <= set(c), set(KEYS) - set(c)
        for key, kind in KEYS.items():
            assert isinstance(c[key], kind), (key, c[key])
        assert c["source"] == str(SAMPLES / name)
        assert all(is_point(q) for q in c["self_intersections"])
        for found in c["inflections"] + c["cusps"]:
            assert set(found) == {"segment", "s", "point"}
            assert isinstance(found["segment"], int) and 0 <= found["segment"] < c["segments"]
            assert isinstance(found["s"], float) and 0 <= found["s"] <= 1
            assert is_point(found["point"])
        assert (c["contains_polygon"] is None) == (not c["closed"])
        assert (c["area"] is None) == (not c["closed"])
        assert len(c["bbox"]) == 4 and all(isinstance(v, float) for v in c["bbox"])
        assert c["bbox"][0] <= c["bbox"][2] and c["bbox"][1] <= c["bbox"][3]
        assert len(c["segment_info"]) == c["segments"]
        for info in c["segment_info"]:
            assert set(info) == SEGMENT_KEYS
            assert info["case"] in {"i", "ii", "iii", "degenerate"}
            assert all(isinstance(info[k], float | None) for k in ("x", "y"))
            assert isinstance(info["b"], float) and isinstance(info["tension"], float)
            assert isinstance(info["bounded"], bool)


@pytest.mark.parametrize("name", SAMPLE_NAMES)
def test_json_report_values_match_the_reference(cli, name):
    curves = report(cli, str(SAMPLES / name))
    for c, (points, closed) in zip(curves, sample_curves(name), strict=True):
        segments, records = R.natural_segments(R.fractions(points), closed)
        seg = np.array(R.as_floats(segments))
        assert (c["closed"], c["points"]) == (closed, len(points))
        assert c["segments"] == len(points) - (0 if closed else 1)
        assert [i["case"] for i in c["segment_info"]] == [CASES[r.case] for r in records]
        length, area = gauss(seg)
        assert c["length"] == pytest.approx(length, rel=1e-9)
        if closed:
            assert c["area"] == pytest.approx(abs(area), rel=1e-9, abs=1e-9)
        dense = bezier_points(seg, np.linspace(0, 1, 4001)).reshape(-1, 2)
        extent = float(np.ptp(dense, axis=0).max())
        box = [*dense.min(axis=0), *dense.max(axis=0)]
        np.testing.assert_allclose(c["bbox"], box, atol=1e-6 * extent)
        assert c["bbox"][0] <= box[0] + 1e-12 and c["bbox"][2] >= box[2] - 1e-12


def test_hexagon_is_convex_simple_and_contains_its_polygon(cli):
    (c,) = report(cli, str(SAMPLES / "hexagon.csv"))
    assert (c["convex"], c["simple"], c["contains_polygon"]) == (True, True, True)
    assert c["self_intersections"] == [] and c["inflections"] == [] and c["cusps"] == []
    assert c["orientation"] == "counterclockwise"  # the points go round anticlockwise
    assert c["dropped"] == []  # the closing duplicate is the reader's, not a repeat


def test_pentagram_has_five_symmetric_crossings(cli):
    (c,) = report(cli, str(SAMPLES / "pentagram.json"))
    assert (c["convex"], c["simple"], c["contains_polygon"]) == (False, False, False)
    crossings = np.array(c["self_intersections"])
    assert crossings.shape == (5, 2)
    radius = np.hypot(*crossings.T)
    angle = np.sort(np.mod(np.degrees(np.arctan2(crossings[:, 1], crossings[:, 0])), 360))
    # a regular pentagram (points at 90 + 72 k degrees, rounded to 4 decimals): the loops
    # cross on the symmetry axes halfway between neighbouring points, at 54 + 72 k degrees
    assert np.ptp(radius) <= 1e-3
    np.testing.assert_allclose(angle, [54, 126, 198, 270, 342], atol=0.05)
    brute = dense_crossings("pentagram.json")
    assert len(brute) == 5
    for q in crossings:
        assert np.hypot(*(brute - q).T).min() <= 2e-5  # the flattening error, 400 per segment


def test_figure_eight_crosses_once_at_the_origin(cli):
    (c,) = report(cli, str(SAMPLES / "figure8.csv"))
    assert c["closed"] and not c["simple"] and not c["convex"]
    (crossing,) = c["self_intersections"]
    assert np.hypot(*crossing) <= 1e-9
    assert np.hypot(*dense_crossings("figure8.csv", 100).T).max() <= 1e-9
    assert c["points"] == 8 and c["dropped"] == []
    # two mirror-image lobes: the signed area cancels
    assert c["area"] == pytest.approx(0.0, abs=1e-9)


def test_zigzag_inflects_at_the_centres_of_its_s_segments(cli):
    (c,) = report(cli, str(SAMPLES / "zigzag.csv"))
    points = np.array([i["point"] for i in c["inflections"]])
    # segments 1 to 3 are point-symmetric about their chord midpoints: inflection at s = 1/2
    np.testing.assert_allclose(points, [[1.5, 1.0], [2.5, 1.0], [3.5, 1.0]], atol=1e-9)
    assert [i["segment"] for i in c["inflections"]] == [1, 2, 3]
    assert [i["s"] for i in c["inflections"]] == pytest.approx([0.5] * 3, abs=1e-9)
    assert not c["convex"] and c["simple"]


def test_collinear_points_are_a_straight_open_curve(cli):
    (c,) = report(cli, str(SAMPLES / "collinear.csv"))
    assert c["length"] == pytest.approx(4.0, rel=1e-12)
    assert c["bbox"] == [0.0, 0.0, 4.0, 0.0]
    assert (c["area"], c["contains_polygon"], c["closed"]) == (None, None, False)
    assert {i["case"] for i in c["segment_info"]} == {"degenerate"}


def test_polygon_with_hole_is_two_curves(cli):
    curves = by_name(report(cli, str(SAMPLES / "ring.geojson")))
    assert list(curves) == ["ring", "ring-hole-1"]
    assert all(c["closed"] and c["convex"] and c["simple"] for c in curves.values())


def unbiased_convex(points: list[tuple[float, float]]) -> bool:
    """Catmull-Rom at tension 1 without bias, densely sampled: curvature of one sign?"""
    p = R.fractions(points)
    m = R.catmull_rom_tangents(p, True)
    n = len(p)
    seg = R.as_floats([R.hermite_to_bezier(p[i], p[(i + 1) % n], m[i], m[(i + 1) % n])
                       for i in range(n)])  # fmt: skip
    dense = bezier_points(np.array(seg), np.linspace(0, 1, 2001)).reshape(-1, 2)
    d = np.diff(np.vstack([dense, dense[:1]]), axis=0)
    turn = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
    big = turn[np.abs(turn) > 1e-12 * np.abs(turn).max()]
    return bool(np.all(big > 0) or np.all(big < 0))


def test_convex_polygon_whose_unbiased_curve_is_not_convex(cli):
    name = "unbiased-nonconvex.csv"
    ((points, _),) = sample_curves(name)
    assert not unbiased_convex(points)
    natural, none = (
        report(cli, str(SAMPLES / name))[0],
        report(cli, "--bias", "none", "--tension", "1", str(SAMPLES / name))[0],
    )
    assert natural["convex"] and not none["convex"]


def test_several_inputs_and_stdin_make_one_report(cli):
    data = (SAMPLES / "hexagon.csv").read_text()
    curves = report(cli, str(SAMPLES / "triangles.json"), "-", stdin=data)
    assert [(c["name"], c["source"]) for c in curves] == [
        ("wide", str(SAMPLES / "triangles.json")),
        ("tall", str(SAMPLES / "triangles.json")),
        ("stdin", "<stdin>"),
    ]


def test_repeated_points_are_reported_and_warned_about(cli):
    source = str(SAMPLES / "repeated.csv")
    run = cli("check", "--format", "json", source)
    assert run.code == 0
    assert run.err == [
        f"cardinal: warning: {source}: curve 'repeated': dropped 2 repeated point(s)"
    ]
    (c,) = json.loads(run.text)["curves"]
    assert c["dropped"] == [2, 5] and c["points"] == 4
    quiet = cli("check", "--format", "json", "-q", source)
    assert quiet.err == [] and quiet.out == run.out


def test_text_report(cli, in_repo):
    run = cli("check", "samples/hexagon.csv")
    assert run.code == 0
    text = run.text.splitlines()
    assert text[0] == "hexagon (samples/hexagon.csv): closed, 6 points, 6 segments"
    fields = {line[:22].strip(): line[22:] for line in text[1:]}
    assert fields["convex"] == fields["simple"] == fields["contains polygon"] == "yes"
    assert fields["self-intersections"] == fields["inflections"] == "none"
    assert fields["cases"] == "i 6, ii 0, iii 0, degenerate 0"
    (c,) = report(cli, "samples/hexagon.csv")
    assert float(fields["length"]) == pytest.approx(c["length"], rel=1e-8)
    open_run = cli("check", "samples/wave.txt").text
    assert "  contains polygon    n/a (open)" in open_run.splitlines()


# ----------------------------------------------------------------------------- --require


def test_require_passes_silently(cli):
    run = cli("check", str(SAMPLES / "hexagon.csv"), "--require", "convex", "--require", "simple",
              "--require", "contains-polygon")  # fmt: skip
    assert (run.code, run.err) == (0, [])


def test_require_failures_exit_1_one_line_each_and_the_report_is_written(cli, tmp_path):
    target = tmp_path / "report.json"
    pentagram, figure8 = str(SAMPLES / "pentagram.json"), str(SAMPLES / "figure8.csv")
    hexagon, wave = str(SAMPLES / "hexagon.csv"), str(SAMPLES / "wave.txt")
    run = cli("check", hexagon, pentagram, figure8, wave, "--format", "json", "-o", str(target),
              "--require", "simple", "--require", "contains-polygon")  # fmt: skip
    assert run.code == 1 and run.out == b""
    assert run.err == [
        f"cardinal: {pentagram}: curve 'pentagram' is not simple",
        f"cardinal: {pentagram}: curve 'pentagram' does not contain its polygon",
        f"cardinal: {figure8}: curve 'figure8' is not simple",
        f"cardinal: {figure8}: curve 'figure8' does not contain its polygon",
        f"cardinal: {wave}: curve 'wave' is open (no polygon to contain)",
    ]
    assert len(json.loads(target.read_text())["curves"]) == 4


def test_require_convex(cli):
    run = cli("check", str(SAMPLES / "zigzag.csv"), "--require", "convex")
    assert run.code == 1
    assert run.err == [f"cardinal: {SAMPLES / 'zigzag.csv'}: curve 'zigzag' is not convex"]


def test_input_error_wins_over_a_failed_requirement(cli, tmp_path):
    empty = tmp_path / "empty.csv"
    empty.write_bytes(b"")
    target = tmp_path / "report.txt"
    run = cli("check", str(SAMPLES / "pentagram.json"), str(empty), "--require", "simple",
              "-o", str(target))  # fmt: skip
    assert (run.code, run.out) == (2, b"")
    assert run.err == [f"cardinal: {empty}: empty input"]
    assert files_in(tmp_path) == ["empty.csv"]


def test_require_is_a_choice(cli):
    run = cli("check", str(SAMPLES / "hexagon.csv"), "--require", "round")
    assert run.code == 2 and run.err == [
        "cardinal: --require: 'round' is not one of 'convex', 'simple', 'contains-polygon', "
        "'disjoint' (see cardinal check --help)"
    ]


# ----------------------------------------------------------------------------- goldens


@pytest.mark.parametrize("name", SAMPLE_NAMES)
def test_check_golden(cli, golden, name, in_repo):
    run = cli("check", "--format", "json", "-q", f"samples/{name}")
    assert run.code == 0
    golden(f"{name}.check.json", run.text)


@pytest.mark.parametrize(
    "options",
    [
        ["--tension", "3"],
        ["--bias", "none", "--tangents", "centripetal"],
        ["--bias", "manual", "--bias-value", "-0.4", "--tangents", "chordal"],
        ["--open"],
    ],
)
def test_curve_options_reach_check_as_they_reach_path(cli, options):
    from conftest import parse_path

    source = str(SAMPLES / "hexagon.csv")
    d = cli("path", source, "--y-down", "--precision", "12", *options).text.strip()
    segments, closed, _ = parse_path(d)
    (c,) = report(cli, source, *options)
    length, area = gauss(segments)
    assert c["closed"] == closed and c["segments"] == len(segments)
    assert c["length"] == pytest.approx(length, rel=1e-9)
    if closed:
        assert c["area"] == pytest.approx(abs(area), rel=1e-9)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=3, max_size=8, unique=True
    ),
    st.booleans(),
)
def test_the_curve_is_no_shorter_than_its_polygon_and_its_box_holds_the_points(rows, closed):
    p = np.array(rows, dtype=np.float64)
    text = "".join(f"{x!r},{y!r}\n" for x, y in p.tolist())
    run = invoke(["check", "--format", "json", "--closed" if closed else "--open"], text)
    assert run.code == 0, run.err
    (c,) = json.loads(run.text)["curves"]
    ring = np.vstack([p, p[:1]]) if closed else p
    chords = float(np.hypot(*np.diff(ring, axis=0).T).sum())
    assert c["length"] >= chords * (1 - 1e-12)
    x0, y0, x1, y1 = c["bbox"]
    assert x0 <= p[:, 0].min() and x1 >= p[:, 0].max()
    assert y0 <= p[:, 1].min() and y1 >= p[:, 1].max()
    assert c["points"] == len(p) and c["closed"] == closed


def apex(p0, m0, p1, m1):
    """The intersection of the tangent lines p0 + u m0 and p1 + v m1 (Cramer's rule)."""
    cx, cy = p1[0] - p0[0], p1[1] - p0[1]
    u = (cx * -m1[1] + cy * m1[0]) / (m0[0] * -m1[1] + m0[1] * m1[0])
    return (p0[0] + u * m0[0], p0[1] + u * m0[1])


def triangle(a, b, c):
    return ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / 2


@pytest.mark.parametrize("name", ["hexagon.csv", "triangles.json", "ring.geojson"])
def test_areas_of_parabola_curves_by_archimedes(cli, name):
    """Every segment is a parabola: the area is the polygon's plus 2/3 of each tangent triangle."""
    from fractions import Fraction

    unbounded = report(cli, "--bound", "none", str(SAMPLES / name))  # the paper's parabolas
    for c, (points, _) in zip(unbounded, sample_curves(name), strict=True):
        p = [(Fraction(x), Fraction(y)) for x, y in points]
        n = len(p)
        m = [(p[(i + 1) % n][0] - p[i - 1][0], p[(i + 1) % n][1] - p[i - 1][1]) for i in range(n)]
        area = sum(triangle(p[0], p[i], p[i + 1]) for i in range(1, n - 1))
        for i in range(n):
            j = (i + 1) % n
            area += Fraction(2, 3) * triangle(p[i], apex(p[i], m[i], p[j], m[j]), p[j])
        assert c["area"] == pytest.approx(float(abs(area)), rel=1e-12)
        assert {i["case"] for i in c["segment_info"]} == {"i"}


def test_triangle_areas_by_hand(cli):
    # wide: polygon 3, each tangent triangle 3 (apexes (3, -1), (9, 1), (-3, 1)): 3 + 3 * 2 = 9
    curves = by_name(report(cli, "--bound", "none", str(SAMPLES / "triangles.json")))
    assert curves["wide"]["area"] == pytest.approx(9.0, rel=1e-12)
    assert curves["tall"]["area"] == pytest.approx(7.5, rel=1e-12)  # 2.5 + 3 * 2/3 * 2.5


@pytest.mark.parametrize("closed", [False, True])
def test_a_stretch_traced_more_than_once_is_reported_as_an_overlap(cli, closed):
    """A line back and forth over one stretch (or a ring traced back on itself) crosses
    nowhere, so it lists no point; it is not simple, and the report says why."""
    rows = "x,y\n" + "0,0\n1,0\n" * 20 + ("0.5,0.000001\n" if closed else "")
    args = ["--closed"] if closed else ["--open"]
    (r,) = report(cli, *args, "-", stdin=rows)
    assert (r["simple"], r["overlap"]) == (False, True)
    text = cli("check", *args, "-", stdin=rows).text.splitlines()
    assert "  simple              no" in text
    assert "  overlap             yes (a stretch traced more than once)" in text
    (r,) = report(cli, "-", stdin="x,y\n0,0\n1,0\n1,1\n")  # a plain curve: no overlap
    assert (r["simple"], r["overlap"]) == (True, False)
    assert not any(
        line.startswith("  overlap")
        for line in cli("check", "-", stdin="x,y\n0,0\n1,0\n1,1\n").text.splitlines()
    )


def test_the_text_report_locates_points_at_the_curves_own_scale(cli):
    """Points and box in the text are within 1e-7 of the curve's size, so a crossing of a
    trace in metres near 5e6 is read to its millimetre (6 digits said (5e+06, 4e+06)); the
    JSON's crossing, rounded to those decimals, is what the text says."""
    data = "x,y\n5000000.1,4000000.1\n5000000.9,4000000.2\n5000000.5,4000000.9\n5000000.4,4000000\n"
    text = invoke(["check"], data).text
    (crossing,) = json.loads(invoke(["check", "--format", "json"], data).text)["curves"][0][
        "self_intersections"
    ]
    x, y = crossing
    line = next(v for v in text.splitlines() if v.startswith("  self-intersections"))

    # the box is about 1.4 across: 0.5e-(4 + 3) of it takes 7 decimals
    def seven(v):  # 7 decimals, trailing zeros dropped
        return f"{v:.7f}".rstrip("0").rstrip(".")

    assert line == f"  self-intersections  1: ({seven(x)}, {seven(y)})"
    assert abs(float(line.split("(")[1].split(",")[0]) - x) <= 1e-6
    box = next(v for v in text.splitlines() if v.startswith("  bbox")).split()[1:]
    assert box[0] == "5000000.1" and box[1] == "4000000"


def test_the_text_report_shows_huge_places_by_their_significant_digits():
    curve = '{"type":"LineString","coordinates":[[1e70,1e70],[2e70,3e70],[3e70,1e70]]}'
    run = invoke(["check", "-"], curve)
    # fixed point printed 1e70 as its 71 digits, the last 54 of them below its precision
    assert "  bbox                1e+70 1e+70 3e+70 3e+70" in run.text.splitlines()
