"""``--simplify``: every input point within the tolerance of the curve through the kept points.

The distances are checked against an independent one: the real roots of the
quintic ``(B(s) - q) . B'(s)`` (numpy's companion-matrix roots) and the
segment's end points, over every segment of the curve, not only the point's
own.  Douglas-Peucker's counts come from shapely.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
import shapely
from conftest import invoke, sample_curves
from hypothesis import given, settings
from hypothesis import strategies as st

import spline
from spline.nearest import distances
from spline.report import report
from spline.simplify import simplify


def true_distances(segments: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Each point's distance to the whole curve, by the roots of the quintic."""
    p0, c1, c2, p1 = (segments[:, j] for j in range(4))
    a = np.stack([p0, 3 * (c1 - p0), 3 * (p0 - 2 * c1 + c2), p1 - p0 + 3 * (c1 - c2)], 1)
    out = np.full(len(q), np.inf)
    for k in range(len(segments)):
        b = a[k]  # (4, 2): B(s) = sum b_j s^j
        db = b[1:] * np.array([[1.0], [2.0], [3.0]])
        for i, point in enumerate(q):
            x = b.copy()
            x[0] = x[0] - point
            # g(s) = sum_d x_d(s) x_d'(s): the product of the two polynomials, per axis
            P = np.polynomial.polynomial
            g = P.polyadd(P.polymul(x[:, 0], db[:, 0]), P.polymul(x[:, 1], db[:, 1]))
            roots = np.polynomial.polynomial.polyroots(g) if np.any(g) else np.array([])
            s = np.concatenate([[0.0, 1.0], roots[np.abs(roots.imag) < 1e-9].real])
            s = s[(s >= 0) & (s <= 1)]
            pts = np.polynomial.polynomial.polyval(s, b)  # (2, m)
            out[i] = min(out[i], float(np.hypot(*(pts.T - point).T).min()))
    return out


def test_nearest_agrees_with_the_quintic_on_random_segments():
    rng = np.random.default_rng(7)
    seg = rng.normal(size=(300, 4, 2))
    q = rng.normal(size=(300, 2)) * 1.5
    got, s = distances(seg, q)
    want = np.array([true_distances(seg[i : i + 1], q[i : i + 1])[0] for i in range(300)])
    assert (got >= want - 1e-12).all()  # a point of the segment: never nearer than the truth
    close = np.abs(got - want) <= 1e-9 * (1 + want)
    assert close.mean() >= 0.99, close.mean()
    assert ((s >= 0) & (s <= 1)).all()


traces = st.builds(
    lambda n, seed, noise, closed: (
        np.c_[np.linspace(0, 20, n), 3 * np.sin(np.linspace(0, 6, n))]
        + noise * np.random.default_rng(seed).normal(size=(n, 2)),
        closed,
    ),
    st.integers(5, 90),
    st.integers(0, 2**31),
    st.sampled_from([0.0, 0.05, 0.3, 1.0]),
    st.booleans(),
)


@settings(max_examples=60, deadline=None)
@given(traces, st.sampled_from([0.02, 0.1, 0.5]), st.sampled_from(["natural", "none"]))
def test_every_input_point_is_within_the_tolerance(trace, tol, bias):
    points, closed = trace
    r = simplify(points, tol, closed=closed, bias=bias)
    true = true_distances(r.curve.segments, points)
    assert true.max() <= tol * (1 + 1e-9), (true.max(), tol)
    assert (r.deviation >= true - 1e-9).all()  # an upper bound of the truth, point by point
    assert r.max_deviation == pytest.approx(r.deviation.max())
    assert r.max_deviation <= tol
    kept = r.kept.tolist()
    assert kept == sorted(set(kept)) and kept[0] == 0
    if not closed:
        assert kept[-1] == len(points) - 1
    # the curve passes through the kept points, in order
    np.testing.assert_array_equal(r.curve.points, points[r.kept])
    np.testing.assert_array_equal(r.curve.index, r.kept)


def test_fewer_points_than_douglas_peucker_on_a_gps_like_trace():
    rng = np.random.default_rng(3)
    t = np.linspace(0, 1, 5000)
    path = np.c_[2000 * t + 300 * np.sin(7 * t), 800 * np.sin(3 * t) + 200 * np.cos(11 * t)]
    trace = path + rng.normal(0, 1.0, path.shape)
    r = simplify(trace, 5.0)
    line = shapely.LineString(trace)
    dp = len(shapely.get_coordinates(shapely.simplify(line, 5.0, preserve_topology=False)))
    assert len(r.kept) < dp, (len(r.kept), dp)
    assert r.max_deviation <= 5.0


def test_per_point_tension_and_given_tangents_follow_the_kept_points():
    p = np.c_[np.arange(30.0), np.sin(np.arange(30.0) / 3)]
    t = np.linspace(0.5, 2.5, 30)
    r = simplify(p, 0.05, tension=t)
    np.testing.assert_array_equal(r.curve.tension, t[r.kept])
    again = spline.build(p[r.kept], tension=t[r.kept])
    np.testing.assert_array_equal(again.segments, r.curve.segments)
    m = np.c_[np.ones(30), np.cos(np.arange(30.0) / 3) / 3]
    g = simplify(p, 0.05, tangents="given", given_tangents=m, bias="none")
    assert true_distances(g.curve.segments, p).max() <= 0.05 * (1 + 1e-9)


def test_repeated_points_and_a_path_back_to_where_it_was():
    # a repeat, and the same place visited twice (kept points must not become neighbours)
    p = np.array([[0, 0], [1, 0], [1, 0], [2, 0], [2, 1], [1, 1], [2, 0], [3, 0], [4, 0]], float)
    r = simplify(p, 0.01)
    assert r.curve.dropped == (2,)
    assert len(r.deviation) == len(p) and r.deviation[2] == r.deviation[1]
    assert true_distances(r.curve.segments, p).max() <= 0.01 * (1 + 1e-9)


@pytest.mark.parametrize("bad", [0, -1, float("nan"), float("inf"), "x"])
def test_a_bad_tolerance_is_refused(bad):
    with pytest.raises(spline.SplineError, match="`tolerance` must be"):
        simplify([[0, 0], [1, 1], [2, 0]], bad)


def test_paper_ends_are_refused():
    with pytest.raises(spline.SplineError, match="parabola"):
        simplify([[0, 0], [1, 1], [2, 0], [3, 1]], 0.1, ends="paper")


def test_keep_simple_keeps_a_simple_polygon_simple():
    (points, closed), *_ = sample_curves("iceland.geojson")
    box = np.ptp(points, axis=0).max()
    tol = 0.01 * box
    plain = simplify(points, tol, closed=closed)
    assert not report(plain.curve).simple  # the case that needs it
    r = simplify(points, tol, closed=closed, keep_simple=True)
    assert report(r.curve).simple and r.relaxed is not None and r.relaxed.polygon_simple
    assert r.max_deviation <= tol
    assert true_distances(r.curve.segments, points[::7]).max() <= tol * (1 + 1e-9)


GPS = "x,y\n" + "".join(
    f"{x:.4f},{y:.4f}\n"
    for x, y in np.c_[np.linspace(0, 100, 400), 10 * np.sin(np.linspace(0, 4, 400))]
    + np.random.default_rng(5).normal(0, 0.05, (400, 2))
)


def test_check_reports_kept_and_max_deviation():
    run = invoke(["check", "--format", "json", "--simplify", "0.2"], GPS)
    assert run.code == 0, run.err
    (c,) = json.loads(run.text)["curves"]
    points = np.loadtxt(GPS.splitlines()[1:], delimiter=",")
    assert c["kept"][0] == 0 and c["kept"][-1] == 399 and c["points"] == len(c["kept"]) < 60
    assert 0 < c["max_deviation"] <= 0.2
    r = simplify(points, 0.2 * 0.99)  # the rest of TOL is the written text's rounding
    assert c["kept"] == r.kept.tolist() and c["max_deviation"] == r.max_deviation
    text = invoke(["check", "--simplify", "0.2"], GPS).text.splitlines()
    assert f"  kept                {len(c['kept'])} of 400 points, max deviation " in "\n".join(
        text
    )
    plain = json.loads(invoke(["check", "--format", "json"], GPS).text)["curves"][0]
    assert "kept" not in plain and "max_deviation" not in plain


def test_every_command_takes_simplify(tmp_path):
    path = invoke(["path", "--simplify", "0.2"], GPS)
    assert path.code == 0 and path.text.count("C") + path.text.count("Q") < 60
    sample = invoke(["sample", "--simplify", "0.2", "--format", "csv"], GPS)
    assert sample.code == 0
    out = tmp_path / "k.svg"
    assert invoke(["svg", "--simplify", "0.2", "--show", "kept", "-o", str(out)], GPS).code == 0
    svg = out.read_text()
    kept = svg[svg.index('class="overlay-kept"') :]
    inputs = kept[kept.index('class="overlay-kept-input"') :]
    n_kept = len(
        json.loads(invoke(["check", "--format", "json", "--simplify", "0.2"], GPS).text)["curves"][
            0
        ]["kept"]
    )
    marks = kept[: kept.index('class="overlay-kept-input"')]
    assert inputs.count("a") >= 2 * 400 - 1 and marks.count("M") >= n_kept


def written_cubics(text):
    """The Bézier segments of ``cardinal path`` text (absolute M, C, Q, Z; y written down)."""
    import re

    out, here = [], None
    for op, args in re.findall(r"([MCQ])([^MCQZ]*)", text):
        v = np.array([float(x) for x in re.split(r"[ ,]+", args.strip())]).reshape(-1, 2)
        v[:, 1] *= -1
        if op == "M":
            here = v[0]
        elif op == "C":
            out.append([here, v[0], v[1], v[2]])
            here = v[2]
        else:  # a quadratic, raised to a cubic
            q = v[0]
            out.append([here, here + 2 * (q - here) / 3, v[1] + 2 * (q - v[1]) / 3, v[1]])
            here = v[1]
    return np.array(out)


def test_every_input_point_is_within_tol_of_the_curve_as_written():
    # a noisy ring of radius 1,000 at TOL 3: the default decimals are then few, and their
    # rounding (0.07 at one decimal) used to come on top of a curve fitted within TOL
    rng = np.random.default_rng(11)
    a = np.sort(rng.uniform(0, 2 * np.pi, 1000))
    r = 1000 * (1 + 0.05 * np.sin(7 * a)) + rng.normal(0, 2, 1000)
    points = np.c_[r * np.cos(a), r * np.sin(a)]
    text = "x,y\n" + "".join(f"{x:.6f},{y:.6f}\n" for x, y in points)
    for tol in (3.0, 0.7):
        run = invoke(["path", "--simplify", str(tol), "--closed"], text)
        assert run.code == 0, run.err
        seg = written_cubics(run.text)
        k, n = len(seg), len(points)
        d, _ = distances(np.repeat(seg, n, axis=0), np.tile(points, (k, 1)))
        assert d.reshape(k, n).min(axis=0).max() <= tol
    coarse = invoke(["path", "--simplify", "3", "--closed", "--precision", "0"], text)
    assert coarse.code == 0 and coarse.err == [
        "cardinal: warning: --precision 0 moves the curve by up to 0.707, more than the 0.03 "
        "that --simplify 3 leaves it: input points may be 3.68 from the curve as written"
    ]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--simplify", "0"], "--simplify: '0' is not a finite number > 0"),
        (["--simplify", "nan"], "--simplify: 'nan' is not a finite number > 0"),
        (["--simplify", "1", "--ends", "paper"], "--simplify needs --ends parabola"),
    ],
)
def test_simplify_usage_errors(args, message):
    run = invoke(["path", *args], GPS)
    assert run.code == 2 and len(run.err) == 1 and run.err[0].startswith(f"cardinal: {message}"), (
        run.err
    )


def test_a_comparison_is_drawn_through_the_same_kept_points(tmp_path):
    out = tmp_path / "c.svg"
    assert invoke(["svg", "--simplify", "0.2", "--compare", "none", "-o", str(out)], GPS).code == 0
    svg = out.read_text()
    compare = svg[svg.index('class="compare compare-1"') :]
    d = compare[compare.index(' d="') + 4 :]
    d = d[: d.index('"')]
    kept = json.loads(invoke(["check", "--format", "json", "--simplify", "0.2"], GPS).text)
    assert d.count("C") + d.count("Q") == len(kept["curves"][0]["kept"]) - 1


def test_tiny_and_huge_coordinates_keep_the_guarantee():
    t = np.linspace(0, 1, 50)
    p = np.c_[t, 0.2 * np.sin(6 * t)]
    unit = simplify(p, 1e-3)
    for k in (1e-170, 1e70):
        r = simplify(p * k, 1e-3 * k)
        # squared distances of 1e-170 underflow: the count must not collapse to the ends
        assert len(r.kept) >= len(unit.kept) - 2 and 0 < r.max_deviation <= 1e-3 * k
        true = true_distances(r.curve.segments / k, p)
        assert true.max() <= 1e-3 * (1 + 1e-9)


def test_a_loop_back_to_the_start_and_repeats_at_the_end():
    square = [[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]]
    for tol in (0.01, 1.0, 10.0):  # its two ends never become neighbours
        r = simplify(square, tol)
        assert r.kept[0] == 0 and r.kept[-1] == 4
        assert true_distances(r.curve.segments, np.array(square, float)).max() <= tol * (1 + 1e-9)
    assert simplify([[0, 0], [1, 0], [0, 0]], 0.1).kept.tolist() == [0, 1, 2]
    r = simplify([[0, 0], [1, 0], [2, 1], [2, 1]], 0.1)  # the last row repeats
    assert r.kept.tolist() == [0, 1, 3] and r.curve.dropped == (2,)
    ring = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], float)  # a closing copy
    assert simplify(ring, 0.1, closed=True).deviation.tolist() == [0.0] * 5


def test_the_written_path_keeps_the_tolerance_too():
    big = "x,y\n" + "".join(
        f"{1000 * x:.4f},{100 * np.sin(x):.4f}\n" for x in np.linspace(0, 6, 300)
    )
    run = invoke(["path", "--simplify", "0.001"], big)
    # rounding to P decimals moves a point by 0.5 sqrt(2) 10^-P: at most a tenth of TOL
    decimals = max(
        len(v.split(".")[1]) if "." in v else 0 for v in re.findall(r"[0-9.]+", run.text)
    )
    assert 0.5 * 2**0.5 * 10.0**-decimals <= 0.0001


def test_the_deviation_is_the_distance_to_the_whole_curve():
    """A scribble of 40 random points comes back by its own points: each point's deviation
    is its distance to the whole curve, not to the segment of its span (0.333 before for
    the largest, which the curve passes at 0.114).  Expected: the least distance to a
    dense sampling of the curve, refined by nothing (4000 points a segment: within 1e-5)."""
    from spline.sample import per_segment
    from spline.simplify import simplify

    p = np.random.default_rng(7).uniform(0, 10, (40, 2))
    r = simplify(p, 0.5, closed=False)
    dense = per_segment(r.curve.segments, 4000).points
    truth = np.sqrt(((p[:, None, :] - dense[None]) ** 2).sum(-1)).min(axis=1)
    assert np.abs(r.deviation - truth).max() < 1e-5
    assert abs(r.max_deviation - truth.max()) < 1e-5


def test_a_distance_where_newton_stalls_on_a_concave_stretch():
    """The closed curve through 0,0 / 0.93,-0.002 / 1,0.002 passes the dropped point
    0.015,0.001 at 0.00044 near the end of its last segment, whose end sample (0.015 away)
    is the nearest one, and where the squared distance is concave: Newton stalled there
    (a newcomer's trial: max deviation 0.0150 for 0.00044).  Expected: the quintic's."""
    p = np.array([[0, 0], [0.015, 0.001], [0.93, -0.002], [1, 0.002]], dtype=float)
    r = simplify(p, 0.1, closed=True)
    assert r.kept.tolist() == [0, 2, 3]
    truth = true_distances(r.curve.segments, p)
    assert truth[1] == pytest.approx(0.00044257, rel=1e-4)
    assert r.max_deviation == pytest.approx(truth.max(), rel=1e-9)
    np.testing.assert_allclose(r.deviation, truth, rtol=1e-9, atol=1e-15)


def test_the_package_is_the_function_too():
    import spline

    a = np.linspace(0, np.pi, 200)
    points = np.c_[np.cos(a), np.sin(a)]
    called = spline.simplify(points, 1e-3, closed=False)  # the call the issue gives
    assert np.array_equal(called.kept, spline.simplify.simplify(points, 1e-3).kept)
    assert called.max_deviation <= 1e-3 and isinstance(called, spline.simplify.Simplified)
