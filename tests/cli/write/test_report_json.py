"""``check --format json``'s writer: byte for byte what json's encoder makes of the records."""

import json

import numpy as np
import pytest

import spline
from cli.write.report_json import report_parts, segment_json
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
