"""``check --format json``: one compact line per curve, segment records written from arrays.

The line is what ``json.dumps(record, allow_nan=False)`` gives for the
report's plain data (:meth:`spline.report.Report.as_dict`), byte for byte.
Only ``segment_info``, a million records on a million segments, is written
differently: straight from the reports' arrays
(:func:`spline.analysis.records.segment_tables`), column by column, the rows
of every curve at once in blocks, instead of building one dict per segment
for the encoder (10,000 curves of 19 segments: 1.2 s to 0.7 s, and 0.3 s of
tables to 0.16 s).
Its numbers are ``float.__repr__``, as json's encoder writes them (shortest
round trip); NaN ``x``/``y`` become ``null``, as the records have None there.
A non-finite ``b`` or ``tension`` goes through the encoder, which refuses it
(the error the records would give).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

import numpy as np

from spline.analysis.records import SegmentTable, records
from spline.builder.bias import CASES, KINDS
from spline.report import KEYS, Report

_BLOCK = 1 << 16  # rows per block: the strings of one block stay small
# the text of a record before its x, by case and kind
_PREFIX = [f'{{"case": "{c}", "degenerate": {json.dumps(d)}, "x": ' for c in CASES for d in KINDS]
_GLUE = (', "y": ', ', "b": ', ', "tension": ', ', "bounded": ')


def _reprs(values: np.ndarray) -> list[str]:
    """``float.__repr__`` of each value; ``null`` where it is not finite."""
    out = list(map(float.__repr__, values.tolist()))
    for i in np.flatnonzero(~np.isfinite(values)).tolist():
        out[i] = "null"
    return out


def segment_json(table: SegmentTable) -> str:
    """The JSON array of ``segment_info``, as the encoder writes the records.

    >>> from spline import build
    >>> from spline.report import report
    >>> r = report(build([[0, 0], [1, 1], [2, 0]]))
    >>> segment_json(r.table) == json.dumps(r.segment_info)
    True
    """
    return "".join(segment_parts_each([table])[0])


def segment_parts_each(tables: Sequence[SegmentTable]) -> list[list[str]]:
    """:func:`segment_json` of each table, in pieces to join: the rows of all tables are
    written at once, a block of ``_BLOCK`` rows at a time, each block cut by the tables
    (ten thousand curves of twenty segments cost what one curve of their rows costs).

    >>> from spline import build
    >>> from spline.report import report
    >>> both = [report(build(p)).table for p in ([[0, 0], [1, 1]], [[0, 0], [1, 1], [2, 0]])]
    >>> ["".join(parts) for parts in segment_parts_each(both)] == [segment_json(t) for t in both]
    True
    """
    out: list[list[str]] = [[] for _ in tables]
    written = []
    for n, table in enumerate(tables):
        if len(table.case) and np.isfinite(table.b).all() and np.isfinite(table.tension).all():
            written.append(n)
        else:  # the encoder's text, or its refusal
            out[n].append(json.dumps(records(table), allow_nan=False))
    if not written:
        return out
    mine = [tables[n] for n in written]
    sizes = np.array([len(t.case) for t in mine])
    ends = np.cumsum(sizes)
    case, kind = np.concatenate([t.case for t in mine]), np.concatenate([t.kind for t in mine])
    x, y = np.concatenate([t.x for t in mine]), np.concatenate([t.y for t in mine])
    b, tension = np.concatenate([t.b for t in mine]), np.concatenate([t.tension for t in mine])
    bounded = np.concatenate([t.bounded for t in mine])
    k = int(ends[-1])
    prefix = np.array(_PREFIX, dtype=object)[case.astype(np.intp) * len(KINDS) + kind]
    firsts = np.zeros(k, dtype=bool)
    firsts[ends - sizes] = True
    lasts = np.zeros(k, dtype=bool)
    lasts[ends - 1] = True
    for lo in range(0, k, _BLOCK):
        hi = min(lo + _BLOCK, k)
        n = hi - lo
        cells: list[str] = [""] * (11 * n)
        head = prefix[lo:hi]
        first = np.flatnonzero(firsts[lo:hi])
        head[first] = ["[" + h for h in head[first].tolist()]  # a table's first row
        cells[0::11] = head.tolist()
        for j, column in enumerate((x, y, b, tension)):
            cells[2 * j + 1 :: 11] = _reprs(column[lo:hi])
        for j, glue in enumerate(_GLUE):
            cells[2 * j + 2 :: 11] = [glue] * n
        cells[9::11] = np.where(bounded[lo:hi], "true", "false").tolist()
        cells[10::11] = np.where(lasts[lo:hi], "}]", "}, ").tolist()
        # the tables with rows in this block, and their rows' cells
        t0 = int(np.searchsorted(ends, lo, "right"))
        t1 = int(np.searchsorted(ends, hi, "left")) + 1
        cuts = np.clip(np.concatenate([[lo], ends[t0:t1]]), lo, hi) - lo
        for t, c0, c1 in zip(range(t0, t1), cuts[:-1].tolist(), cuts[1:].tolist(), strict=True):
            out[written[t]].append("".join(cells[11 * c0 : 11 * c1]))
    return out


def report_parts(
    fields: dict[str, Any],
    report: Report,
    extra: dict[str, Any],
    segments: list[str] | None = None,
) -> list[str]:
    """``json.dumps`` of ``{**fields, **report.as_dict(), **extra}``, in pieces to join;
    ``segments`` is the report's :func:`segment_parts_each`, when already made.

    >>> from spline import build
    >>> from spline.report import report
    >>> r = report(build([[0, 0], [1, 1], [2, 0]]))
    >>> line = "".join(report_parts({"name": "a"}, r, {"relaxed": []}))
    >>> line == json.dumps({"name": "a", **r.as_dict(), "relaxed": []}, allow_nan=False)
    True
    """
    assert KEYS[-1] == "segment_info"
    head = {**fields, **{key: getattr(report, key) for key in KEYS[:-1]}}
    parts = [json.dumps(head, allow_nan=False)[:-1] + ', "segment_info": ']
    parts += segment_parts_each([report.table])[0] if segments is None else segments
    if extra:
        parts.append(", " + json.dumps(extra, allow_nan=False)[1:-1])
    parts.append("}")
    return parts
