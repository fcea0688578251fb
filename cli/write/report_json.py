"""``check --format json``: one compact line per curve, segment records written from arrays.

The line is what ``json.dumps(record, allow_nan=False)`` gives for the
report's plain data (:meth:`spline.report.Report.as_dict`), byte for byte.
Only ``segment_info``, a million records on a million segments, is written
differently: straight from the report's arrays (``Report.table``), column by
column, in blocks, instead of building one dict per segment for the encoder.
Its numbers are ``float.__repr__``, as json's encoder writes them (shortest
round trip); NaN ``x``/``y`` become ``null``, as the records have None there.
A non-finite ``b`` or ``tension`` goes through the encoder, which refuses it
(the error the records would give).
"""

from __future__ import annotations

import json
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
    return "".join(_segment_parts(table))


def _segment_parts(table: SegmentTable) -> list[str]:
    """:func:`segment_json` in pieces of a block each (joined once, at the very end)."""
    k = len(table.case)
    if not (np.isfinite(table.b).all() and np.isfinite(table.tension).all()) or k == 0:
        return [json.dumps(records(table), allow_nan=False)]
    prefix = np.array(_PREFIX, dtype=object)[table.case.astype(np.intp) * len(KINDS) + table.kind]
    blocks = ["["]
    for lo in range(0, k, _BLOCK):
        rows = slice(lo, lo + _BLOCK)
        n = len(prefix[rows])
        cells: list[str] = [""] * (11 * n)
        cells[0::11] = prefix[rows].tolist()
        columns = (table.x, table.y, table.b, table.tension)
        for j, column in enumerate(columns):
            cells[2 * j + 1 :: 11] = _reprs(column[rows])
        for j, glue in enumerate(_GLUE):
            cells[2 * j + 2 :: 11] = [glue] * n
        cells[9::11] = np.where(table.bounded[rows], "true", "false").tolist()
        cells[10::11] = ["}, "] * n
        if lo + n == k:
            cells[-1] = "}]"
        blocks.append("".join(cells))
    return blocks


def report_parts(fields: dict[str, Any], report: Report, extra: dict[str, Any]) -> list[str]:
    """``json.dumps`` of ``{**fields, **report.as_dict(), **extra}``, in pieces to join.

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
    parts += _segment_parts(report.table)
    if extra:
        parts.append(", " + json.dumps(extra, allow_nan=False)[1:-1])
    parts.append("}")
    return parts
