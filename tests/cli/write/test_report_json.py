"""``check --format json``'s writer: byte for byte what json's encoder makes of the records."""

import json

import numpy as np
import pytest

import spline
from cli.write.report_json import report_parts, segment_json, segment_parts_each
from spline.analysis.records import segment_table, segment_tables
from spline.report import SegmentTable, records, report, segment_info

CURVES = [
    ([[0, 0], [0, 0], [1, 0], [0, 0]], False),  # a zero tangent: x, y NaN -> null
    ([[0, 0], [1, 0], [2, 0], [3, 0]], False),  # collinear: degenerate
    ([[1, 1], [2, 0], [1, -1], [-1, 1], [-2, 0], [-1, -1]], True),  # figure eight
    (np.random.default_rng(4).normal(size=(300, 2)) * 1e-7 + 1e8, True),
]


@pytest.mark.parametrize(("points", "closed"), CURVES)
def test_segment_json_is_the_encoders_text(points, closed):
    c = spline.build(points, closed=closed)
    r = report(c)
    assert segment_json(r.table) == json.dumps(segment_info(c), allow_nan=False)
    assert r.segment_info == segment_info(c)


def test_more_segments_than_a_block():
    theta = np.linspace(0, 2 * np.pi, 70_001)[:-1]
    r = report(spline.build(np.c_[np.cos(theta), np.sin(3 * theta)], closed=True))
    text = segment_json(r.table)
    assert text == json.dumps(records(r.table))
    assert len(json.loads(text)) == 70_000


@pytest.mark.parametrize(("points", "closed"), CURVES)
def test_report_parts_make_the_encoders_line(points, closed):
    r = report(spline.build(points, closed=closed))
    head = {"name": 'a\u00e9"', "source": "x.csv"}
    for extra in ({}, {"relaxed": [{"point": 3, "tension": 1.4}]}):
        want = json.dumps({**head, **r.as_dict(), **extra}, allow_nan=False)
        assert "".join(report_parts(head, r, extra)) == want


def test_non_finite_numbers_are_refused_as_the_encoder_does():
    table = SegmentTable(
        np.array([1], dtype=np.int8), np.array([0], dtype=np.int8), np.array([0.5]),
        np.array([0.5]), np.array([0.0]), np.array([np.inf]), np.array([False]),
    )  # fmt: skip
    with pytest.raises(ValueError, match="Out of range float values"):
        segment_json(table)


def test_the_tables_of_many_curves_are_written_each_as_alone():
    # tables that end on, before and after the block's edge (2^16 rows), and small ones
    theta = np.linspace(0, 2 * np.pi, 65_531, endpoint=False)
    big = (np.c_[np.cos(theta), np.sin(3 * theta)], True)
    curves = [spline.build(p, closed=c) for p, c in [*CURVES, big, CURVES[2], big, *CURVES]]
    tables = [report(c).table for c in curves]
    parts = segment_parts_each(tables)
    assert len(parts) == len(tables)
    for table, got in zip(tables, parts, strict=True):
        assert "".join(got) == json.dumps(records(table), allow_nan=False)


def test_a_non_finite_table_among_many_is_refused():
    good = report(spline.build(CURVES[2][0], closed=True)).table
    bad = good._replace(tension=np.where(np.arange(len(good.b)) == 2, np.nan, good.tension))
    with pytest.raises(ValueError, match="Out of range float values"):
        segment_parts_each([good, bad, good])


def test_the_tables_of_a_set_are_those_of_each_curve_built_alone():
    rng = np.random.default_rng(7)
    points = [rng.normal(size=(n, 2)) for n in (2, 3, 7, 40, 5)]
    closed = [False, True, False, True, False]
    tension = [rng.uniform(0.5, 3, len(p)) for p in points]
    together = spline.build_set(points, closed=closed, tension=tension, bound=1.0)
    alone = [spline.build(p, closed=c, tension=t, bound=1.0)
             for p, c, t in zip(points, closed, tension, strict=True)]  # fmt: skip
    for got, want in zip(segment_tables(list(together.curves)), alone, strict=True):
        for a, b in zip(got, segment_table(want), strict=True):
            np.testing.assert_array_equal(a, b)
