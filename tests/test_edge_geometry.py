"""Geometric edge cases are not errors, and the library stays finite (issue 5).

Collinear and repeated points, hairpins, coordinates of 1e12 and 1e-12, a
million points and points offset by 1e8 give a curve and a report.  The
expected values are hand computations (lengths and areas of straight and
degenerate curves), the same curve unscaled or unshifted, and rounding bounds
derived from the magnitude of the coordinates: a coordinate near ``|o|``
carries an absolute rounding of about ``eps |o|`` (``eps = 2^-52``) in every
operation, so positions may move by a few ``eps |o|``, a length by a few
``eps |o|`` per segment, and an area by a few ``eps |o|`` times the perimeter.

The library properties (hypothesis): :func:`spline.build` on finite input, with
every heuristic and bias mode, open and closed, tension 0 to 6, returns finite
segments that interpolate the points, or refuses too few distinct points; and
natural bias never turns a tangent around.
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Sequence

import numpy as np
import pytest
from click.testing import CliRunner
from conftest import parse_path
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import spline
from cli.main import cardinal

EPS = 2.0**-52


def run(args: Sequence[str], stdin: bytes | None = None) -> tuple[int, bytes, list[str]]:
    """In-process ``cardinal``; numpy warnings count as stderr lines."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = CliRunner().invoke(cardinal, list(args), input=stdin)
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise AssertionError(f"cardinal {' '.join(args)} raised") from result.exception
    return (
        result.exit_code,
        result.stdout_bytes,
        result.stderr.splitlines() + [f"warning: {w.message}" for w in caught],
    )


def table(points: np.ndarray | list[list[float]]) -> bytes:
    """Points as CSV rows, every float written exactly (repr)."""
    return "".join(f"{float(x)!r},{float(y)!r}\n" for x, y in np.asarray(points)).encode()


def report(points: np.ndarray | list[list[float]], *options: str) -> dict:
    code, out, err = run(["check", "--format", "json", *options, "-"], table(points))
    assert code == 0, err
    assert all(e.startswith("cardinal: warning: <stdin>: ") for e in err), err
    (curve,) = json.loads(out)["curves"]
    return curve


def path(points: np.ndarray | list[list[float]], *options: str) -> np.ndarray:
    """The segments that ``cardinal path`` writes, y negated back to the input's."""
    code, out, err = run(["path", *options, "-"], table(points))
    assert (code, err) == (0, []) or code == 0 and all("warning" in e for e in err), err
    segments, _, _ = parse_path(out.decode().strip())
    return segments * np.array([1.0, -1.0])


def finite_report(r: dict) -> None:
    numbers = [r["length"], *r["bbox"]] + ([r["area"]] if r["area"] is not None else [])
    numbers += [v for p in r["self_intersections"] for v in p]
    assert all(math.isfinite(v) for v in numbers), r


# ---------------------------------------------------------------- degenerate


def test_collinear_open_points_are_a_straight_curve() -> None:
    r = report([[0, 0], [1, 0], [3, 0], [4, 0]])
    assert r["length"] == pytest.approx(4.0, rel=1e-12)  # the segment from 0 to 4
    assert r["bbox"] == pytest.approx([0, 0, 4, 0], abs=1e-12)
    assert (r["simple"], r["self_intersections"], r["inflections"]) == (True, [], [])
    seg = path([[0, 0], [1, 0], [3, 0], [4, 0]], "--precision", "9")
    assert np.all(seg[:, :, 1] == 0.0)


def test_collinear_closed_points_fold_back_and_enclose_nothing() -> None:
    r = report([[0, 0], [1, 0], [2, 0], [3, 0]], "--closed")
    finite_report(r)
    assert r["area"] == pytest.approx(0.0, abs=1e-12)
    assert r["bbox"][1] == r["bbox"][3] == 0.0  # it never leaves the line
    assert r["segments"] == 4 and r["convex"] is False


def test_repeated_points_give_the_curve_without_them() -> None:
    with_repeats = [[0, 0], [1, 1], [1, 1], [1, 1], [2, 0], [3, 1], [3, 1]]
    by_hand = [[0, 0], [1, 1], [2, 0], [3, 1]]
    code, _, err = run(["path", "-"], table(with_repeats))
    assert code == 0 and len(err) == 1 and "dropped 3 repeated point(s)" in err[0], err
    np.testing.assert_array_equal(path(with_repeats), path(by_hand))
    assert report(with_repeats)["length"] == report(by_hand)["length"]


@pytest.mark.parametrize(
    ("points", "options"),
    [
        ([[0, 0], [10, 0], [0, 0.001]], []),  # a hairpin
        ([[0, 0], [10, 0], [0, 0]], ["--open"]),  # straight there and back
        ([[0, 0], [10, 0], [0, 0], [10, 0]], []),  # and there again
        ([[0, 0], [10, 0], [10, 1e-9], [0, 1e-9]], ["--closed"]),  # a thin closed loop
        ([[0, 0], [1, 0], [1e-17, 0]], []),  # back to within 1e-17 of the start
        ([[0, 0], [1e-9, 0], [1, 0], [1 + 1e-9, 1e-9]], []),  # tiny chords next to long ones
    ],
)
@pytest.mark.parametrize("tangents", ["catmull-rom", "centripetal", "chordal", "bisector"])
def test_hairpins_give_a_curve_through_the_points(
    points: list[list[float]], options: list[str], tangents: str
) -> None:
    r = report(points, "--tangents", tangents, *options)
    finite_report(r)
    seg = path(points, "--tangents", tangents, "--precision", "12", *options)
    assert np.isfinite(seg).all()
    ends = np.concatenate([seg[:, 0], seg[-1:, 3]])
    p = np.asarray(points, dtype=float)
    want = p if "--closed" not in options else np.concatenate([p, p[:1]])
    np.testing.assert_allclose(ends, want, atol=1e-12)


# --------------------------------------------------------------------- scale

SHAPES = {
    "hexagon": ([[0, 0], [4, 0], [6, 1.5], [5.5, 4], [2, 5], [-0.5, 2.5]], True),
    "ring": ([[0, 0], [10, 0], [12, 6], [6, 10], [-1, 7]], True),
    "square": ([[0, 0], [1, 0], [1, 1], [0, 1]], True),
    "figure8": ([[0, 0], [1, 1], [2, 0], [1, -1], [0, 0], [-1, 1], [-2, 0], [-1, -1]], True),
    "pentagram": (
        [[0, 1], [0.5878, -0.809], [-0.9511, 0.309], [0.9511, 0.309], [-0.5878, -0.809]],
        True,
    ),
    "zigzag": ([[0, 0], [1, 2], [2, 0], [3, 2], [4, 0], [5, 2]], False),
    "spiral": ([[0, 0], [1, 0], [1, 1], [-1, 1], [-1, -1], [2, -1], [2, 2], [-2, 2]], False),
}
DISCRETE = ("closed", "points", "segments", "convex", "simple", "contains_polygon")


def counts(r: dict) -> tuple[object, ...]:
    cases = tuple(s["case"] for s in r["segment_info"])
    found = tuple(len(r[k]) for k in ("self_intersections", "inflections", "cusps"))
    return (*(r[k] for k in DISCRETE), cases, found)


@pytest.mark.parametrize("scale", [1e12, 1e-12])
@pytest.mark.parametrize("name", sorted(SHAPES))
def test_scaled_coordinates_scale_the_report_and_the_path(name: str, scale: float) -> None:
    points, closed = SHAPES[name]
    flag = "--closed" if closed else "--open"
    p = np.array(points, dtype=float)
    base, big = report(p, flag), report(p * scale, flag)
    assert counts(big) == counts(base)
    assert big["length"] == pytest.approx(base["length"] * scale, rel=1e-12)
    if closed:
        assert big["area"] == pytest.approx(
            base["area"] * scale**2, rel=1e-12, abs=1e-12 * scale**2
        )
    extent = max(base["bbox"][2] - base["bbox"][0], base["bbox"][3] - base["bbox"][1])
    np.testing.assert_allclose(
        big["bbox"], np.array(base["bbox"]) * scale, atol=1e-12 * extent * scale
    )
    # the default precision keeps the path within 1e-4 of the extent, whatever the units
    np.testing.assert_allclose(path(p * scale, flag) / scale, path(p, flag), atol=2e-4 * extent)


# -------------------------------------------------------------------- offset

OFFSET = np.array([1e8, -3e7])


def shifted(name: str) -> tuple[np.ndarray, np.ndarray, str]:
    """The points shifted by OFFSET, and the same points (as rounded) back at the origin.

    ``(p + o) - o`` is exact (Sterbenz), so both inputs are the same shape and
    only the computation at magnitude ``|o|`` differs.
    """
    points, closed = SHAPES[name]
    q = np.array(points, dtype=float) + OFFSET
    return q, q - OFFSET, "--closed" if closed else "--open"


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_an_offset_of_1e8_moves_neither_the_shape_nor_the_numbers(name: str) -> None:
    q, p, flag = shifted(name)
    o = float(np.hypot(*OFFSET))
    near, far = report(p, flag), report(q, flag)
    k, length = near["segments"], near["length"]
    assert abs(far["length"] - length) <= 4 * EPS * o * k
    if near["area"] is not None:  # the perimeter is the length
        assert abs(far["area"] - near["area"]) <= 4 * EPS * o * length
    shift = np.concatenate([OFFSET, OFFSET])
    np.testing.assert_allclose(
        np.array(far["bbox"]) - shift, near["bbox"], rtol=0, atol=4 * EPS * o
    )
    got = sorted(map(tuple, np.array(far["self_intersections"]).reshape(-1, 2) - OFFSET))
    want = sorted(map(tuple, np.array(near["self_intersections"]).reshape(-1, 2)))
    np.testing.assert_allclose(np.array(got).reshape(-1, 2), np.array(want).reshape(-1, 2),
                               atol=64 * EPS * o)  # fmt: skip
    # the exact Beziers, printed with 7 decimals: rounding 5e-8, and a few eps |o|
    seg_far = path(q, flag, "--precision", "7") - OFFSET
    np.testing.assert_allclose(seg_far, path(p, flag, "--precision", "7"), atol=1e-7 + 8 * EPS * o)


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_an_offset_of_1e8_keeps_every_property_of_the_report(name: str) -> None:
    q, p, flag = shifted(name)
    assert counts(report(q, flag)) == counts(report(p, flag))


# --------------------------------------------------------------------- size


def test_a_million_points() -> None:
    n = 1_000_000
    a = np.arange(n) * (2.0 * np.pi / n)
    xy = np.column_stack([np.rint(1e7 * np.cos(a)), np.rint(1e7 * np.sin(a))]).astype(np.int64)
    data = ("%d,%d\n" * n % tuple(xy.ravel().tolist())).encode()
    code, out, err = run(["path", "--closed", "--precision", "0", "-"], data)
    assert (code, err) == (0, [])
    assert out.startswith(b"M10000000,0") and out.endswith(b"Z\n") and out.count(b"\n") == 1
    assert out.count(b"C") + out.count(b"Q") == n  # one segment per point


# ------------------------------------------------------------ library properties

HEURISTICS = ["catmull-rom", "centripetal", "chordal", "bisector", "given"]
MODES = ["natural", "none", "manual"]
COORD = st.floats(-1e6, 1e6, allow_nan=False)


@st.composite
def point_sets(draw: st.DrawFn) -> np.ndarray:
    """Random points, sometimes with repeats, collinear runs or hairpins, at several scales."""
    n = draw(st.integers(2, 10))
    p = draw(hnp.arrays(np.float64, (n, 2), elements=COORD))
    kind = draw(st.sampled_from(["random", "repeat", "collinear", "hairpin", "grid"]))
    if kind == "repeat":
        i, j = draw(st.integers(0, n - 1)), draw(st.integers(0, n - 1))
        p[i] = p[j]
    elif kind == "collinear":
        t = draw(hnp.arrays(np.float64, n, elements=st.floats(-10, 10)))
        p = p[0] + t[:, None] * (p[-1] - p[0])
    elif kind == "hairpin" and n >= 3:
        p[2::2] = p[0]
    elif kind == "grid":
        p = np.round(p / 1e5)
    return p * draw(st.sampled_from([1e-12, 1e-6, 1.0, 1e6]))


def distinct(p: np.ndarray, closed: bool) -> int:
    """Points left after dropping consecutive repeats (and the wrap-around ones)."""
    kept = [q for i, q in enumerate(p.tolist()) if i == 0 or q != p[i - 1].tolist()]
    if closed:
        while len(kept) > 1 and kept[-1] == kept[0]:
            kept.pop()
    return len(kept)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    point_sets(),
    st.booleans(),
    st.sampled_from(HEURISTICS),
    st.sampled_from(MODES),
    st.sampled_from(["parabola", "paper"]),
    st.data(),
)
def test_build_is_finite_interpolates_and_natural_bias_keeps_directions(
    p: np.ndarray, closed: bool, tangents: str, bias: str, ends: str, data: st.DataObject
) -> None:
    n = len(p)
    per_point = data.draw(st.booleans())
    tension = (
        data.draw(hnp.arrays(np.float64, n, elements=st.floats(0, 6)))
        if per_point
        else data.draw(st.floats(0, 6))
    )
    kwargs: dict[str, object] = {"tension": tension}
    if bias == "manual":
        kwargs["bias_value"] = data.draw(
            hnp.arrays(np.float64, n, elements=st.floats(-0.999, 0.999))
        )
    if tangents == "given":
        kwargs["given_tangents"] = data.draw(hnp.arrays(np.float64, (n, 2), elements=COORD))
    k = distinct(p, closed)
    too_few = k < (3 if closed else 2) or (not closed and ends == "paper" and k < 4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the command line's concern (cli_bugs.md), not this
        try:
            c = spline.build(
                p,
                closed=closed,
                tangents=tangents,
                bias=bias,
                ends=ends,
                **kwargs,  # type: ignore[arg-type]
            )
        except spline.SplineError:
            assert too_few
            return
    assert not too_few
    seg = c.segments
    assert np.isfinite(seg).all()
    assert len(c.points) == k
    np.testing.assert_array_equal(seg[:, 0], c.points[c.start])
    np.testing.assert_array_equal(seg[:, 3], c.points[c.end])
    if bias == "natural":
        leaving = np.einsum("kd,kd->k", seg[:, 1] - seg[:, 0], c.directions[:, 0])
        arriving = np.einsum("kd,kd->k", seg[:, 3] - seg[:, 2], c.directions[:, 1])
        assert (leaving >= 0).all() and (arriving >= 0).all()


@pytest.mark.parametrize("closed", [True, False])
def test_build_refuses_or_stays_finite_at_the_top_of_the_float_range(closed: bool) -> None:
    big = np.finfo(np.float64).max / 2
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            c = spline.build([[big, big], [-big, -big], [big, -big]], closed=closed)
        except spline.SplineError:
            return
    assert np.isfinite(c.segments).all()


@pytest.mark.parametrize("scale", [1e-170, 1e-300])
@pytest.mark.parametrize("tangents", ["catmull-rom", "centripetal", "bisector"])
def test_tiny_coordinates_build_the_scaled_curve(scale: float, tangents: str) -> None:
    """Squares of such coordinates underflow: the lengths fall back to hypot.

    Scaling by a power of two is exact, so the segments are the unit curve's
    times the scale, up to rounding.
    """
    unit = _wobbly_circle()
    factor = 2.0 ** np.round(np.log2(scale))  # exact scaling
    small = spline.build(unit * factor, closed=True, tangents=tangents)
    big = spline.build(unit, closed=True, tangents=tangents)
    np.testing.assert_array_equal(small.case, big.case)
    np.testing.assert_allclose(small.segments, big.segments * factor, rtol=1e-12, atol=0)


def test_subnormal_coordinates_still_give_a_finite_interpolating_curve() -> None:
    """At 2^-1060 a coordinate keeps 14 bits: no comparison with the unit curve."""
    p = _wobbly_circle() * 2.0**-1060
    c = spline.build(p, closed=True)
    assert np.isfinite(c.segments).all()
    np.testing.assert_array_equal(c.segments[:, 0], c.points)


def _wobbly_circle() -> np.ndarray:
    rng = np.random.default_rng(11)
    t = np.sort(rng.uniform(0, 2 * np.pi, 40))
    return np.c_[np.cos(t), np.sin(t)] * (1 + 0.3 * rng.uniform(size=40)[:, None])
