"""Position lists parsed at once (:mod:`cli.read.coordinates`) read as ``json.loads`` reads them.

The reference is the standard library: every list replaced in the skeleton
must hold, bit for bit, the floats of ``json.loads``'s list, and everything
else of the document must be what ``json.loads`` gives; a whole read
(:func:`cli.read.read_input`) must give the same curves, or the same message,
as a read with the lists left to ``json.loads``.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cli.read import coordinates, read_input
from cli.read import json as read_json
from cli.read.coordinates import Parsed
from cli.read.model import InputError, ReadOptions


def same_value(fast: object, slow: object) -> None:
    """``fast`` (with :class:`Parsed` lists) is ``slow`` (``json.loads``'s), floats bit for bit."""
    if isinstance(fast, Parsed):
        assert isinstance(slow, list) and slow and all(isinstance(p, list) for p in slow)
        want = np.array(slow, dtype=np.float64)
        assert want.shape == fast.array.shape
        assert (want.view(np.uint64) == fast.array.view(np.uint64)).all(), (slow, fast.array)
    elif isinstance(fast, dict):
        assert isinstance(slow, dict) and list(fast) == list(slow)
        for k in fast:
            same_value(fast[k], slow[k])
    elif isinstance(fast, list):
        assert isinstance(slow, list) and len(fast) == len(slow)
        for f, s in zip(fast, slow, strict=True):
            same_value(f, s)
    else:
        assert type(fast) is type(slow) and fast == slow


def parsed(text: str) -> read_json.Doc:
    data = text.encode()
    return read_json.parse("t.json", data, text, fast=False)


def slow(text: str) -> object:
    return read_json.parse("t.json", text.encode(), text, fast=False, at_once=False).value


def outcome(text: str, at_once: bool, **options: Any) -> object:
    """What ``read_input`` gives: the curves' names, points and closing, or the message."""
    split = coordinates.split
    try:
        if not at_once:
            coordinates.split = lambda data, pos: None  # type: ignore[assignment]
        curves = read_input("t.geojson", text.encode(), ReadOptions(**options))
    except InputError as exc:
        return str(exc)
    finally:
        coordinates.split = split  # type: ignore[assignment]
    return [(c.name, c.closed, c.points.tolist(), np.signbit(c.points).tolist()) for c in curves]


# numbers as JSON writes them, and as people do
_INTS = st.integers(-(10**20), 10**20).map(str)
_FLOATS = st.floats(allow_nan=False, allow_infinity=False).map(repr)
_FORMS = st.sampled_from(
    ["0", "-0", "0.0", "-0.0", "1E5", "1e+5", "1e-5", "-1.5e-300", "5e-324",
     "1.7976931348623157e308", "2.5", "-12.125", "0.1", "123456789.123456789", "1e0", "-1e-0",
     "0e0", "10", "100.5e2"]
)  # fmt: skip
_NUMBERS = st.one_of(_INTS, _FLOATS, _FORMS)
_SPACE = st.sampled_from(["", " ", "\n", "\t", "\r\n  "])


@st.composite
def positions(draw: st.DrawFn, size: int | None = None) -> str:
    """A position list's text, with the spacing JSON allows."""
    c = size or draw(st.integers(2, 3))
    n = draw(st.integers(1, 6))
    rows = []
    for _ in range(n):
        nums = [draw(_NUMBERS) for _ in range(c)]
        rows.append("[" + draw(_SPACE) + ("," + draw(_SPACE)).join(nums) + draw(_SPACE) + "]")
    return "[" + draw(_SPACE) + (draw(_SPACE) + "," + draw(_SPACE)).join(rows) + "]"


_STRINGS = st.sampled_from(['"a"', '"[[1,2],[3,4]]"', '"x\\"[[1, 2]]\\" y"', '"\\\\"', '"]"'])


@st.composite
def geometries(draw: st.DrawFn) -> str:
    kind = draw(st.sampled_from(["LineString", "MultiLineString", "Polygon", "MultiPolygon"]))
    c = draw(st.integers(2, 3))
    if kind == "LineString":
        coords = draw(positions(c))
    elif kind in ("MultiLineString", "Polygon"):
        coords = "[" + ",".join(draw(st.lists(positions(c), min_size=1, max_size=3))) + "]"
    else:
        polys = draw(
            st.lists(st.lists(positions(c), min_size=1, max_size=2), min_size=1, max_size=2)
        )
        coords = "[" + ",".join("[" + ",".join(p) + "]" for p in polys) + "]"
    return f'{{"type": "{kind}", "coordinates": {coords}}}'


@st.composite
def collections(draw: st.DrawFn) -> str:
    features = []
    for _ in range(draw(st.integers(1, 4))):
        props = {"name": draw(_STRINGS)}
        if draw(st.booleans()):
            props["extra"] = draw(st.one_of(positions(), _STRINGS, _NUMBERS))
        body = ", ".join(f'"{k}": {v}' for k, v in props.items())
        features.append(
            f'{{"type": "Feature", "properties": {{{body}}}, "geometry": {draw(geometries())}}}'
        )
    return '{"type": "FeatureCollection", "features": [' + ", ".join(features) + "]}"


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(collections())
def test_lists_parsed_at_once_are_json_loads_lists(text: str) -> None:
    doc = parsed(text)
    assert doc.lists, text  # every collection drawn has at least one list to take
    same_value(doc.value, slow(text))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(collections(), st.data())
def test_a_read_is_the_read_of_json_loads_even_of_broken_text(
    text: str, data: st.DataObject
) -> None:
    """Cut, doubled or changed bytes: the same curves or the same message either way."""
    b = bytearray(text.encode())
    for _ in range(data.draw(st.integers(0, 3))):
        at = data.draw(st.integers(0, len(b) - 1))
        how = data.draw(st.sampled_from(["drop", "double", "swap"]))
        if how == "drop":
            del b[at]
        elif how == "double":
            b.insert(at, b[at])
        else:
            b[at] = ord(data.draw(st.sampled_from(list('[],.-+eE0159 "{}:n'))))
    mutated = b.decode("utf-8", "replace")
    assert outcome(mutated, True) == outcome(mutated, False)


@pytest.mark.parametrize(
    "number",
    [".5", "5.", "05", "-05", "00", "+5", "1 2", "1.e5", "- 1", "1e", "-", "1e5.5", "1.2.3",
     "1e5e5", "0x10", "1_0", "1e400", "-1e400", "NaN", "Infinity", "-Infinity", "true", "null",
     '"1"', "1" * 5000, "1." + "5" * 2000, "1--2", "1e+-5", "5-", "--5", "[5]", "{}", ""]
)  # fmt: skip
def test_numbers_json_refuses_or_reads_differently_are_left_to_it(number: str) -> None:
    """Forms that ``float()`` (or numpy) takes and JSON does not, and forms JSON reads apart."""
    text = f'{{"type": "LineString", "coordinates": [[0, 0], [{number}, 1], [2, 0]]}}'
    assert outcome(text, True) == outcome(text, False)
    try:
        doc = parsed(text)
    except InputError:
        return  # not JSON: the same message, above
    if doc.lists is not None:  # taken at once: then as json.loads reads it
        same_value(doc.value, slow(text))


def test_minus_zero_is_an_integer_zero_but_minus_zero_point_zero_keeps_its_sign() -> None:
    text = '{"type": "LineString", "coordinates": [[-0, -0.0], [1e-0, -1e-0], [-0E0, 2]]}'
    doc = parsed(text)
    assert doc.lists is not None
    got = doc.lists[0].array
    np.testing.assert_array_equal(np.signbit(got), [[False, True], [False, True], [True, False]])
    assert got.tolist() == [[0.0, -0.0], [1.0, -1.0], [-0.0, 2.0]]


def test_lists_in_strings_and_properties_are_not_curves() -> None:
    text = json.dumps(
        {"type": "Feature", "properties": {"name": 'a "[[9, 9], [8, 8]]"', "box": [[0, 0], [5, 5]]},
         "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1], [2, 0]]}}
    )  # fmt: skip
    doc = parsed(text)
    assert doc.lists is not None and len(doc.lists) == 2  # the geometry's and the property's
    same_value(doc.value, slow(text))
    assert outcome(text, True) == outcome(text, False)
    assert outcome(text, True)[0][2] == [[0, 0], [1, 1], [2, 0]]  # type: ignore[index]


def test_a_position_list_where_a_geometry_wants_another_says_what_json_loads_would() -> None:
    text = '{"type": "Polygon", "coordinates": [[0, 0], [1, 1], [2, 0], [0, 0]]}'
    assert outcome(text, True) == outcome(text, False)
    assert "expected" in str(outcome(text, True))


@pytest.mark.parametrize(
    "coords",
    ["[[1, 2], [3, 4, 5]]", "[[1, 2], []]", "[[1], [2]]", "[[1, 2], [[3, 4]]]", "[[1, 2], {}]",
     "[[1, 2] [3, 4]]", "[[1, 2],, [3, 4]]", "[[1, 2], [3, 4],]", "[[1,, 2]]", "[[1, 2,]]",
     "[[,1, 2]]", "[, [1, 2]]", "[[1, 2]], [[3, 4]]", "[[1, 2], [3, true]]", "[[1, 2], 3]",
     "[0, [1, 2]]", "[[1, 2], 3, [4, 5]]"]
)  # fmt: skip
def test_uneven_or_broken_lists(coords: str) -> None:
    text = f'{{"type": "MultiPoint", "x": 1, "coordinates": {coords}, "y": [[0, 1], [2, 3]]}}'
    for t in (text, text.replace("MultiPoint", "LineString")):
        assert outcome(t, True) == outcome(t, False)


def test_nan_anywhere_leaves_everything_to_json_loads() -> None:
    text = (
        '{"type": "Feature", "properties": {"name": "NaN"}, '
        '"geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}}'
    )
    assert parsed(text).lists is None
    assert outcome(text, True) == outcome(text, False)


def test_many_curves_are_parsed_at_once_into_one_list_each() -> None:
    rng = np.random.default_rng(4)
    lines = [rng.normal(size=(int(rng.integers(2, 30)), 2)).round(int(rng.integers(0, 17)))
             for _ in range(500)]  # fmt: skip
    text = json.dumps(
        {"type": "FeatureCollection", "features": [
            {"type": "Feature", "properties": {"name": f"r{i}"},
             "geometry": {"type": "LineString", "coordinates": p.tolist()}}
            for i, p in enumerate(lines)]}
    )  # fmt: skip
    doc = parsed(text)
    assert doc.lists is not None and len(doc.lists) == len(lines)
    for got, want in zip(doc.lists, lines, strict=True):
        assert (got.array.view(np.uint64) == want.view(np.uint64)).all()
    assert outcome(text, True) == outcome(text, False)


@pytest.mark.parametrize("fmt", ["auto", "json", "geojson"])
def test_a_byte_order_mark_left_in_the_text_is_refused_as_json_loads_refuses_it(fmt: str) -> None:
    """One mark is the file's and dropped; a second is text, and json.loads refuses text
    that starts with one (json.loads of bytes would drop it: the skeleton is parsed as text)."""
    for body in (b"[[0,0],[1,1]]", b'{"type":"LineString","coordinates":[[0,0],[1,1],[2,0]]}'):
        data = b"\xef\xbb\xbf\xef\xbb\xbf" + body
        text = data.decode("utf-8")
        assert outcome(text, True, input_format=fmt) == outcome(text, False, input_format=fmt)
        with pytest.raises(InputError, match="BOM"):
            read_json.parse("t.json", data[3:], text[1:], fast=False)


def test_a_list_holding_a_string_is_left_and_the_others_are_still_taken() -> None:
    text = json.dumps(
        {"type": "Feature", "properties": {"p": [[1, "a"]], "q": [[2, True]], "name": "x" * 1000},
         "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1], [2, 0]]}}
    )  # fmt: skip
    doc = parsed(text)
    assert doc.lists is not None and len(doc.lists) == 1  # the geometry's: taken
    same_value(doc.value, slow(text))
    assert outcome(text, True) == outcome(text, False)
