"""``cardinal svg --show`` and ``--compare``: the document parsed back with ElementTree.

Expected geometry comes from the paper's construction (``paper_reference``:
Catmull-Rom tangents, natural bias), from Bernstein derivatives of the curve
parsed back from the SVG's own path data, and from ``cardinal check`` and
``cardinal path`` (the overlays only format what the library computes; the
other commands are the independent record of it).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import paper_reference as R
import pytest
from conftest import SAMPLES, bezier_points, invoke, parse_path

SVG = "{http://www.w3.org/2000/svg}"
ALL = "points,polygon,tangents,handles,apex,inflections,intersections,comb"
NAMES = ALL.split(",")
WAVE = "0,0\n1,0\n2,1\n3,1\n4,3\n2,4\n"  # case i and case ii segments, inflections
EIGHT = SAMPLES / "figure8.csv"
HOSTILE = '"><script>alert(1)</script>&amp;'
UNKNOWN = (
    "cardinal: --show: unknown overlay 'x' "
    "(use points, polygon, tangents, handles, apex, inflections, intersections, comb, relaxed, "
    "bounded, kept)"
)


def svg(*args: str, stdin: str | None = None) -> ElementTree.Element:
    run = invoke(["svg", *args], stdin)
    assert run.code == 0, run.err
    return ElementTree.fromstring(run.out)


def group(root: ElementTree.Element, css: str) -> ElementTree.Element:
    found = [g for g in root.iter(SVG + "g") if g.get("class") == css]
    assert len(found) == 1, css
    return found[0]


def ds(element: ElementTree.Element) -> list[str]:
    """The ``d`` of the element's own ``<path>`` children."""
    return [p.attrib["d"] for p in element.findall(SVG + "path")]


def polylines(d: str, y_down: bool = False) -> list[np.ndarray]:
    """``Mx,yLx,y...`` subpaths as ``(m, 2)`` arrays in input coordinates (y up)."""
    out = []
    for piece in d.split("M")[1:]:
        pairs = [q.split(",") for q in piece.rstrip("Z").split("L")]
        xy = np.array(pairs, dtype=float)
        out.append(xy if y_down else xy * [1, -1])
    return out


def centres(d: str, y_down: bool = False) -> np.ndarray:
    """The points after each ``M`` (marks are drawn around them), y up."""
    xy = np.array(re.findall(r"M(-?[\d.]+),(-?[\d.]+)", d), dtype=float).reshape(-1, 2)
    return xy if y_down else xy * [1, -1]


def curve_segments(root: ElementTree.Element) -> np.ndarray:
    d = root.find(f"{SVG}g/{SVG}path").attrib["d"]  # type: ignore[union-attr]
    seg, _, _ = parse_path(d)
    return seg * [1, -1]


def dense_extent(seg: np.ndarray) -> float:
    """The larger side of the curve's box, from 10001 samples per segment."""
    xy = bezier_points(seg, np.linspace(0.0, 1.0, 10001)).reshape(-1, 2)
    return float((xy.max(axis=0) - xy.min(axis=0)).max())


def _bernstein_d1(seg: np.ndarray, s: np.ndarray) -> np.ndarray:
    p0, c1, c2, p1 = (seg[:, None, j] for j in range(4))
    u, s = 1.0 - s[None, :, None], s[None, :, None]
    return 3 * (u * u * (c1 - p0) + 2 * u * s * (c2 - c1) + s * s * (p1 - c2))


def _bernstein_d2(seg: np.ndarray, s: np.ndarray) -> np.ndarray:
    p0, c1, c2, p1 = (seg[:, None, j] for j in range(4))
    u, s = 1.0 - s[None, :, None], s[None, :, None]
    return 6 * (u * (c2 - 2 * c1 + p0) + s * (p1 - 2 * c2 + c1))


def test_every_overlay_is_its_own_group_after_the_curves() -> None:
    root = svg("--show", ALL, stdin=WAVE)
    top = [g.get("class") for g in root.findall(SVG + "g")]
    assert top == [None, *(f"overlay-{n}" for n in NAMES)]  # the curves' group first
    for name in NAMES[:5] + ["comb"]:
        g = group(root, f"overlay-{name}")
        assert ds(g), name
        assert g.get("stroke") and g.get("fill") and float(g.attrib["stroke-width"]) > 0
    assert ds(group(root, "overlay-reflection"))  # inside the apex overlay
    # asking in another order, or twice, draws the same
    again = invoke(["svg", "--show", "comb,apex,points,polygon,handles,tangents,inflections,"
                    "intersections,comb"], WAVE)  # fmt: skip
    assert again.out == invoke(["svg", "--show", ALL], WAVE).out


def test_the_curve_is_unchanged_by_overlays_and_comparisons() -> None:
    plain = svg(stdin=WAVE)
    rich = svg("--show", ALL, "--compare", "tension=1,3", stdin=WAVE)
    first = plain.find(f"{SVG}g/{SVG}path")
    assert first is not None
    d = first.attrib["d"]
    assert rich.find(f"{SVG}g/{SVG}path").attrib["d"] == d  # type: ignore[union-attr]
    assert invoke(["path"], WAVE).text == d + "\n"


def test_points_and_polygon_are_the_input() -> None:
    pts = np.array([[float(v) for v in line.split(",")] for line in WAVE.split()])
    for flag, y_down in (("--y-up", False), ("--y-down", True)):
        root = svg("--show", "points,polygon", flag, stdin=WAVE)
        assert np.array_equal(centres(ds(group(root, "overlay-points"))[0], y_down), pts)
        (line,) = polylines(ds(group(root, "overlay-polygon"))[0], y_down)
        assert np.array_equal(line, pts)


def test_apex_lies_on_both_tangent_lines() -> None:
    pts = [tuple(int(v) for v in line.split(",")) for line in WAVE.split()]
    p = R.fractions(pts)
    m = R.catmull_rom_tangents(p, False)
    _, records = R.natural_segments(p)
    case_i = [j for j, r in enumerate(records) if r.case == R.CASE_I]
    root = svg("--show", "apex", "--precision", "10", stdin=WAVE)
    triangles = polylines(ds(group(root, "overlay-apex"))[0])
    assert len(triangles) == len(case_i) == 3
    for (a, apex, b), j in zip(triangles, case_i, strict=True):
        t0, t1 = np.array(m[j], float), np.array(m[j + 1], float)
        assert np.array_equal(a, np.array(p[j], float))
        assert np.array_equal(b, np.array(p[j + 1], float))
        x = apex - a
        y = b - apex
        assert abs(x[0] * t0[1] - x[1] * t0[0]) <= 1e-9 * np.hypot(*t0)  # apex = p0 + x T0
        assert abs(y[0] * t1[1] - y[1] * t1[0]) <= 1e-9 * np.hypot(*t1)  # apex = p1 - y T1
        assert x @ t0 > 0 and y @ t1 > 0
    # the case ii segments' reflected tangent starts at p0 and is T0 mirrored in the chord
    case_ii = [j for j, r in enumerate(records) if r.case in (R.CASE_II, R.CASE_III)]
    paths = ds(group(root, "overlay-reflection"))
    lines = polylines(paths[0])
    assert len(lines) == len(case_ii) == 2
    for (start, end), j in zip(lines, case_ii, strict=True):
        mirrored = np.array(R.mirror(m[j], R.sub(p[j + 1], p[j])), float)
        v = end - start
        assert np.array_equal(start, np.array(p[j], float))
        assert abs(v[0] * mirrored[1] - v[1] * mirrored[0]) <= 1e-8 * np.hypot(*mirrored)
    assert len(centres(paths[1])) == 2  # each S crosses its chord once


def test_handles_end_at_the_bezier_control_points() -> None:
    root = svg("--show", "handles", "--precision", "10", stdin=WAVE)
    seg = curve_segments(root)  # Q segments read back as their cubic control points
    lines_d, squares_d = ds(group(root, "overlay-handles"))
    lines = np.array(polylines(lines_d))
    assert np.allclose(lines[0::2], seg[:, :2], atol=1e-9)
    assert np.allclose(lines[1::2], seg[:, 2:], atol=1e-9)
    assert np.allclose(centres(squares_d), seg[:, 1:3].reshape(-1, 2), atol=1e-9)


def test_comb_is_normal_to_the_curve_and_proportional_to_curvature() -> None:
    root = svg("--show", "comb", "--precision", "12", stdin=WAVE)
    seg = curve_segments(root)
    teeth_d, outline_d = ds(group(root, "overlay-comb"))
    teeth = np.array(polylines(teeth_d)).reshape(len(seg), -1, 2, 2)
    s = np.linspace(0.0, 1.0, teeth.shape[1])
    d1, d2 = _bernstein_d1(seg, s), _bernstein_d2(seg, s)
    tooth = teeth[:, :, 1] - teeth[:, :, 0]
    speed = np.hypot(d1[..., 0], d1[..., 1])
    k = (d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]) / speed**3
    length = np.hypot(tooth[..., 0], tooth[..., 1])
    long = length > 1e-3
    cosine = np.einsum("kmi,kmi->km", tooth, d1)[long] / (length * speed)[long]
    assert np.abs(cosine).max() < 1e-8  # normal to the curve at its base
    ratio = length / np.abs(k)
    assert np.allclose(ratio[long], ratio[long][0], rtol=1e-7)  # proportional to curvature
    assert length.max() == pytest.approx(dense_extent(seg) / 10, rel=1e-6)
    assert np.allclose(np.array(polylines(outline_d)), teeth[:, :, 1], atol=1e-12)


def test_tangent_lines_follow_the_catmull_rom_directions() -> None:
    pts = [tuple(int(v) for v in line.split(",")) for line in WAVE.split()]
    m = R.catmull_rom_tangents(R.fractions(pts), False)
    root = svg("--show", "tangents", "--precision", "10", stdin=WAVE)
    lines = polylines(ds(group(root, "overlay-tangents"))[0])
    extent = dense_extent(curve_segments(root))
    assert len(lines) == len(pts)
    for (a, b), q, t in zip(lines, pts, m, strict=True):
        t = np.array(t, float)
        assert np.allclose((a + b) / 2, q, atol=1e-9)
        assert abs((b - a) @ [t[1], -t[0]]) <= 1e-8 * np.hypot(*t) and (b - a) @ t > 0
        assert np.hypot(*(b - a)) == pytest.approx(2 * extent / 25, rel=1e-6)  # E / 12.5


@pytest.mark.parametrize("source", [str(EIGHT), str(SAMPLES / "wave.txt")])
def test_markers_count_the_reports_points(source: str) -> None:
    report = json.loads(invoke(["check", source, "--format", "json"]).out)
    (r,) = report["curves"]
    root = svg(source, "--show", "inflections,intersections")
    for name, key in (("inflections", "inflections"), ("intersections", "self_intersections")):
        found = sum(len(centres(d)) for d in ds(group(root, f"overlay-{name}")))
        assert found == len(r[key]), name
    if source == str(EIGHT):
        assert len(r["self_intersections"]) == 1


def test_compare_draws_each_setting_with_its_own_style_and_a_legend() -> None:
    root = svg("--compare", "tension=1,2,3", stdin=WAVE)
    groups = [group(root, f"compare compare-{j}") for j in (1, 2, 3)]
    styles = {(g.attrib["stroke"], g.attrib["stroke-dasharray"]) for g in groups}
    assert len(styles) == 3
    for g, t in zip(groups, ("1", "2", "3"), strict=True):
        assert g.findtext(SVG + "title") == f"t = {t}"
        (d,) = ds(g)
        assert d + "\n" == invoke(["path", "--tension", t], WAVE).text
    legend = group(root, "legend")
    labels = [t.text for t in legend.iter(SVG + "text")]
    assert labels == ["natural", "t = 1", "t = 2", "t = 3"]
    keys = [g for g in legend.iter(SVG + "g") if g.get("class") == "legend-key"]
    assert [k.get("stroke-dasharray") for k in keys[1:]] == [s[1] for s in
            [(g.attrib["stroke"], g.attrib["stroke-dasharray"]) for g in groups]]  # fmt: skip
    # the legend sits under the curves, inside the viewBox
    x, y, w, h = (float(v) for v in root.attrib["viewBox"].split())
    seg = curve_segments(root)
    bottom = -bezier_points(seg, np.linspace(0, 1, 1001))[..., 1].min()  # drawn, y down
    for t in legend.iter(SVG + "text"):
        tx, ty = (
            float(v) for v in re.findall(r"translate\(([^,]+),([^)]+)\)", t.attrib["transform"])[0]
        )
        assert x <= tx <= x + w and bottom < ty <= y + h  # under the curves, in the view


# the README's table of comparison dashes, in units of E / 200
README_DASHES = [(6, 3), (2, 2), (8, 3, 2, 3), (4, 4), (1, 3), (10, 4)]


def test_compare_dashes_are_in_units_of_e_over_200_and_show_in_the_legend() -> None:
    root = svg("--compare", "tension=0.5,1,1.5,2.5,3,3.5", stdin=WAVE)
    extent = dense_extent(curve_segments(root))
    legend = group(root, "legend")
    keys = [g for g in legend.iter(SVG + "g") if g.get("class") == "legend-key"][1:]
    for j, (pattern, key) in enumerate(zip(README_DASHES, keys, strict=True), start=1):
        dashes = [float(v) for v in group(root, f"compare compare-{j}").attrib[
            "stroke-dasharray"].split()]  # fmt: skip
        np.testing.assert_allclose(dashes, np.array(pattern) * extent / 200, rtol=1e-3)
        assert [float(v) for v in key.attrib["stroke-dasharray"].split()] == dashes
        # the key line holds a whole period: every dash and gap of the pattern shows
        (line,) = polylines(ds(key)[0])
        assert np.hypot(*(line[1] - line[0])) >= sum(dashes), j


def test_compare_bias_matches_path_with_that_bias() -> None:
    for bias in ("none", "manual", "natural"):
        root = svg("--compare", bias, stdin=WAVE)
        (d,) = ds(group(root, "compare compare-1"))
        assert d + "\n" == invoke(["path", "--bias", bias], WAVE).text


def test_hostile_names_are_escaped_and_output_is_deterministic(tmp_path: Path) -> None:
    source = tmp_path / "c.json"
    source.write_text(json.dumps([{"name": HOSTILE, "points": [[0, 0], [1, 1], [2, 0], [3, 2]]}]))
    args = ["svg", str(source), "--show", ALL, "--compare", "none"]
    first, second = invoke(args), invoke(args)
    assert first.code == 0 and first.out == second.out
    assert b"<script" not in first.out
    root = ElementTree.fromstring(first.out)
    titles = [t.text for t in root.iter(SVG + "title")]
    assert HOSTILE in titles


@pytest.mark.parametrize(
    "args, line",
    [
        (["--show", "x"], UNKNOWN),
        (["--show", "points,,comb"], UNKNOWN.replace("'x'", "''")),
        (["--compare", "foo"], "cardinal: --compare: use none, natural, manual or "
         "tension=T1,T2,...; got 'foo'"),
        (["--compare", "tension=1,a"], "cardinal: --compare: tension must be a number, got 'a'"),
        (["--compare", "tension=-1"],
         "cardinal: --compare: tension must be a finite number >= 0, got '-1'"),
        (["--compare", "tension=1,2,3,4,5,6,7"], "cardinal: --compare: at most 6 tensions, got 7"),
    ],
)  # fmt: skip
def test_usage_errors(args: list[str], line: str) -> None:
    run = invoke(["svg", *args], WAVE)
    assert run.code == 2 and run.err == [line] and run.out == b""


def test_path_has_no_overlay_options() -> None:
    run = invoke(["path", "--show", "points"], WAVE)
    assert run.code == 2 and run.err == [
        "cardinal: no such option '--show' (see cardinal path --help)"
    ]


@pytest.mark.skipif(shutil.which("rsvg-convert") is None, reason="rsvg-convert not found")
@pytest.mark.parametrize("source", [str(EIGHT), str(SAMPLES / "hexagon.csv")])
def test_figures_render(tmp_path: Path, source: str) -> None:
    target = tmp_path / "f.svg"
    run = invoke(["svg", source, "--show", ALL, "--compare", "tension=1,3,6", "-o", str(target)])
    assert run.code == 0, run.err
    png = tmp_path / "f.png"
    done = subprocess.run(
        ["rsvg-convert", str(target), "-o", str(png)], capture_output=True, timeout=60
    )
    assert done.returncode == 0 and not done.stderr, done.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 1000


def test_layers_widen_the_view_but_keep_the_curves_style() -> None:
    from cli.write.svgdoc import DrawnCurve, Layer, SvgOptions, svg_document

    curve = DrawnCurve("c", [b"M0,0L10,5"], (0.0, 0.0, 10.0, 5.0))
    plain = ElementTree.fromstring(svg_document([curve], SvgOptions()))
    layer = Layer("overlay-x", (("stroke", "red"),), [b"M0,0L20,30"], bbox=(0.0, 0.0, 20.0, 30.0))
    wide = ElementTree.fromstring(svg_document([curve], SvgOptions(), [layer]))
    assert plain.attrib["viewBox"] == "-0.1 -0.1 10.2 5.2"  # margin: 1/100 of the extent 10
    assert wide.attrib["viewBox"] == "-0.1 -0.1 20.2 30.2"  # the same margin around the layer
    assert wide[0].attrib["stroke-width"] == plain[0].attrib["stroke-width"] == "0.02"
    assert ds(group(wide, "overlay-x")) == ["M0,0L20,30"]


@pytest.mark.parametrize(
    "layer, message",
    [
        (dict(css_class="Bad Class"), "lowercase class"),
        (dict(css_class="x", attributes=(("onload", "x"),)), "attribute 'onload' is not allowed"),
        (dict(css_class="x", paths=[b'M0,0"/>']), "path data must be ASCII"),
        (dict(css_class="x", texts=[("1", "2);x", "a")]), "text positions must be numbers"),
        (dict(css_class="x", bbox=(0.0, 0.0, float("nan"), 1.0)), "bbox must be finite"),
    ],
)
def test_layers_are_checked(layer: dict, message: str) -> None:
    from cli.write.svgdoc import DrawnCurve, Layer, SvgOptions, svg_document

    curve = DrawnCurve("c", [b"M0,0L10,5"], (0.0, 0.0, 10.0, 5.0))
    with pytest.raises(ValueError, match=re.escape(message)):
        svg_document([curve], SvgOptions(), [Layer(**layer)])


def test_a_tiny_drawing_scales_its_overlays_with_its_curves() -> None:
    tiny = "".join(f"{float(a) / 1000},{float(b) / 1000}\n" for a, b in
                   (line.split(",") for line in WAVE.split()))  # fmt: skip
    root = svg("--show", "points", "--compare", "none", stdin=tiny)
    zoom = root.find(SVG + "g").get("transform")  # type: ignore[union-attr]
    assert zoom == "scale(1000)"
    for css in ("overlay-points", "compare compare-1", "legend"):
        assert group(root, css).get("transform") == zoom
    pts = centres(ds(group(root, "overlay-points"))[0])
    assert np.allclose(pts * 1000, [[float(v) for v in q.split(",")] for q in WAVE.split()])


def test_long_overlay_path_data_is_cut_before_a_move() -> None:
    from cli.write.overlays import _chunked

    d = b"M0,0L1,1M2,2L3,3M4,4L5,5"
    assert _chunked(d, 16) == [b"M0,0L1,1M2,2L3,3", b"M4,4L5,5"]
    assert _chunked(d, 9) == [b"M0,0L1,1", b"M2,2L3,3", b"M4,4L5,5"]
    assert _chunked(b"", 9) == []
    with pytest.raises(ValueError, match="longer than 4 bytes"):
        _chunked(d, 4)


def test_a_closed_polygon_returns_to_its_first_point() -> None:
    root = svg("--show", "polygon", stdin="0,0\n4,0\n4,3\n0,0\n")
    (line,) = polylines(ds(group(root, "overlay-polygon"))[0])
    assert line.tolist() == [[0, 0], [4, 0], [4, 3], [0, 0]]


def test_compared_curves_fit_in_the_view_box(tmp_path):
    # t = 6 reaches far above the main (t = 2) curve: the cusp at the apex's mirror image
    data = tmp_path / "c.csv"
    data.write_text("x,y,tx,ty\n0,0,1,2\n4,0,1,-1\n")
    run = invoke(["svg", str(data), "--tangents", "given", "--compare", "tension=6"])
    root = ElementTree.fromstring(run.out)
    x, y, w, h = (float(v) for v in root.get("viewBox").split())
    # hand value: the t = 6 segment's control points are 2A - P0, 2A - P1 with the
    # apex A = (4/3, 8/3); its cusp B(1/2) = (P0 + 3 c1 + 3 c2 + P1) / 8 = (1, 4) (y up)
    assert y <= -4.0 and x <= 1.0 <= x + w
