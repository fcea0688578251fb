"""The input readers: every format and variant, and the exact message of every bad input.

The expected messages are the contract the command-line tests reuse.  Expected
values come from the hand-written inputs, from Python's ``float`` and ``json``
(peer parsers), and from numpy-generated data written out with ``repr``.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli.read import csv as read_csv
from cli.read import json as read_json
from cli.read import model as inputs
from cli.read import read_input
from cli.read.model import (
    MAX_INPUT_BYTES,
    InputCurve,
    InputError,
    ReadOptions,
    check_size,
)


def read(data: bytes | str, source: str = "pts.csv", **options: object) -> list[InputCurve]:
    raw = data.encode() if isinstance(data, str) else data
    return read_input(source, raw, ReadOptions(**options))  # type: ignore[arg-type]


def one(data: bytes | str, source: str = "pts.csv", **options: object) -> InputCurve:
    curves = read(data, source, **options)
    assert len(curves) == 1
    return curves[0]


def error(data: bytes | str, source: str = "pts.csv", **options: object) -> str:
    with pytest.raises(InputError) as info:
        read(data, source, **options)
    text = str(info.value)
    assert "\n" not in text
    return text


TRIANGLE = [[0.0, 0.0], [1.0, 2.0], [3.0, 1.0]]


# ----------------------------------------------------------------------------- CSV


@pytest.mark.parametrize(
    "text",
    [
        "x,y\n0,0\n1,2\n3,1\n",
        "0,0\n1,2\n3,1\n",
        "0,0\n1,2\n3,1",
        "X , Y\n0, 0\n1 ,2\n3,1\n",
        "x\ty\n0\t0\n1\t2\n3\t1\n",
        "x;y\n0;0\n1;2\n3;1\n",
        "0 0\n1   2\n\t3 \t 1\n",
        "\ufeffx,y\r\n0,0\r\n1,2\r\n3,1\r\n",
        "# made by hand\n\nx,y\n0,0\n\n# middle\n1,2  # a trailing comment\n3,1\n",
        "x,y\n0,0\n1.,2e0\n+3,.1E1\n",
        "x,y\n   \n0,0\n1,2\n3,1\n",
    ],
)
def test_csv_variants_give_the_triangle(text: str) -> None:
    c = one(text)
    assert c.points.tolist() == TRIANGLE
    assert c.points.dtype == np.float64
    assert (c.name, c.closed, c.source) == ("pts", False, "pts.csv")
    assert c.tangents is None and c.tension is None and c.bias is None


def test_csv_place_is_the_first_data_line() -> None:
    assert one("# a\nx,y\n0,0\n1,2\n3,1\n").place == "line 3"
    assert one("0,0\n1,2\n").place == "line 1"


def test_csv_columns_by_name_and_number() -> None:
    text = "id,lat,lon\n7,0,5\n8,2,6\n9,1,8\n"
    by_name = one(text, x="LON", y="lat")
    by_number = one(text, x="3", y="2")
    expected = [[5.0, 0.0], [6.0, 2.0], [8.0, 1.0]]
    assert by_name.points.tolist() == expected
    assert by_number.points.tolist() == expected
    # only --x: y is the column named lat, else the first numeric column left
    assert one(text, x="lon").points.tolist() == expected
    plain = "id,a,b\n7,0,5\n8,2,6\n9,1,8\n"
    assert one(plain, x="b").points.tolist() == [[5.0, 7.0], [6.0, 8.0], [8.0, 9.0]]


# (header, rows): each holds the points (lon, lat) = (5, 50), (6, 52), (8, 51)
GEO_HEADERS = [
    ("lat,lon", "50,5\n52,6\n51,8\n"),
    ("LAT,LON", "50,5\n52,6\n51,8\n"),
    ("lon,lat", "5,50\n6,52\n8,51\n"),
    ("Latitude;Longitude", "50;5\n52;6\n51;8\n"),
    ("lng\tlat", "5\t50\n6\t52\n8\t51\n"),
    ("name,long,lat", "a,5,50\nb,6,52\nc,8,51\n"),
    ("northing easting", "50 5\n52 6\n51 8\n"),
    ("id,latitude,elevation,longitude", "1,50,100,5\n2,52,90,6\n3,51,80,8\n"),
]


@pytest.mark.parametrize(("header", "rows"), GEO_HEADERS)
def test_csv_longitude_and_easting_are_x_whatever_the_order(header, rows) -> None:
    assert one(f"{header}\n{rows}").points.tolist() == [[5, 50], [6, 52], [8, 51]]


def test_csv_x_and_y_names_win_over_geographic_ones() -> None:
    text = "lat,lon,x,y\n50,5,0,0\n52,6,1,2\n51,8,3,1\n"
    assert one(text).points.tolist() == [[0, 0], [1, 2], [3, 1]]
    # an explicit --y takes the longitude: x falls back to the first free numeric column
    assert one("lat,lon\n50,5\n52,6\n51,8\n", y="lon").points.tolist() == [
        [50, 5],
        [52, 6],
        [51, 8],
    ]


def test_csv_a_named_pair_wins_over_single_names() -> None:
    """x with y, or a longitude with a latitude: never x from one pair and y from the other."""
    assert one("lat,lon,x\n50,5,9\n52,6,8\n").points.tolist() == [[5, 50], [6, 52]]
    assert one("x,lat\n5,50\n6,52\n").points.tolist() == [[5, 50], [6, 52]]


@pytest.mark.parametrize(
    ("text", "options"), [("x,x\n0,5\n1,6\n", {}), ("x,X,y\n0,5,1\n1,6,2\n", {"x": "x"})]
)
def test_csv_a_name_on_two_columns_is_refused(text, options) -> None:
    assert error(text, **options) == (
        "pts.csv:1: column 'x' appears twice (columns 1 and 2); choose one by number"
    )
    assert one(text, x="2", y="1").points.tolist()[0] == [5, 0]


def test_csv_first_numeric_columns_skip_text_and_special_columns() -> None:
    text = "label,tension,a,b\nstart,1,0,0\nmid,2,1,2\nend,1,3,1\n"
    c = one(text)
    assert c.points.tolist() == TRIANGLE
    assert c.tension is not None and c.tension.tolist() == [1.0, 2.0, 1.0]


def test_csv_other_columns_are_not_validated() -> None:
    c = one("x,y,color,note\n0,0,#f00,nan\n1,2,,inf\n3,1,blue,x y\n")
    assert c.points.tolist() == TRIANGLE


def test_csv_no_header_columns_by_number() -> None:
    assert one("9,0,0\n9,1,2\n9,3,1\n", x="2", y="3").points.tolist() == TRIANGLE


def test_csv_tangents_tension_bias() -> None:
    text = "x,y,tx,ty,tension,bias\n0,0,1,0,2,0.5\n1,2,0,1,3,-0.25\n3,1,1,1,0,0\n"
    c = one(text, need_tangents=True)
    assert c.tangents is not None and c.tangents.tolist() == [[1, 0], [0, 1], [1, 1]]
    assert c.tension is not None and c.tension.tolist() == [2.0, 3.0, 0.0]
    assert c.bias is not None and c.bias.tolist() == [0.5, -0.25, 0.0]
    # without --tangents the tx, ty columns are ignored
    assert one(text).tangents is None


def test_csv_curve_column_groups_rows_in_first_appearance_order() -> None:
    text = 'curve,x,y\n"b, the first",5,5\na,0,0\n"b, the first",6,6\na,1,1\na,2,0\n'
    b, a = read(text)
    assert (b.name, b.points.tolist(), b.place) == ("b, the first", [[5, 5], [6, 6]], "line 2")
    assert (a.name, a.points.tolist(), a.place) == ("a", [[0, 0], [1, 1], [2, 0]], "line 3")


def test_csv_curve_column_with_per_point_columns_and_unnamed_rows() -> None:
    text = "curve,x,y,tension\n,0,0,1\nq,5,5,2\n,1,1,3\nq,6,7,4\n"
    first, second = read(text)
    assert (first.name, first.tension.tolist()) == ("pts", [1.0, 3.0])  # type: ignore[union-attr]
    assert (second.name, second.tension.tolist()) == ("q", [2.0, 4.0])  # type: ignore[union-attr]


def test_csv_hash_inside_quotes_is_not_a_comment() -> None:
    (c,) = read('curve,x,y\n"arm #1",0,0\n"arm #1",1,1 # end\n')
    assert (c.name, c.points.tolist()) == ("arm #1", [[0, 0], [1, 1]])


def test_csv_whitespace_table_with_quoted_names() -> None:
    text = 'curve x y\n"left arm" 0 0\n"left arm" 1 1\nright 2 2\nright 3 2\n'
    assert [c.name for c in read(text)] == ["left arm", "right"]


def test_csv_closing_duplicate_closes_and_is_dropped_everywhere() -> None:
    c = one("x,y,tension,bias\n0,0,1,0.1\n1,2,2,0.2\n3,1,3,0.3\n0,0,4,0.4\n")
    assert c.closed
    assert c.points.tolist() == TRIANGLE
    assert c.tension is not None and c.tension.tolist() == [1.0, 2.0, 3.0]
    assert c.bias is not None and c.bias.tolist() == [0.1, 0.2, 0.3]


def test_closed_option_overrides() -> None:
    text = "0,0\n1,2\n3,1\n0,0\n"
    opened = one(text, closed=False)
    assert not opened.closed and len(opened.points) == 4
    closed = one("0,0\n1,2\n3,1\n", closed=True)
    assert closed.closed and closed.points.tolist() == TRIANGLE


def test_repeated_points_count_as_one() -> None:
    # 3 rows, 2 distinct: fine open; the library drops the repeat
    assert len(one("0,0\n0,0\n1,1\n").points) == 3


# distinct finite points, any magnitude the library takes (+-1e75): what every reader must
# read back exactly (beyond it, each reader says where: test_*_beyond_the_range_*)
COORDINATE = st.floats(min_value=-1e75, max_value=1e75, allow_nan=False, width=64)
POINT_LISTS = st.lists(
    st.tuples(COORDINATE, COORDINATE),
    min_size=2,
    max_size=40,
    unique=True,
)


@settings(max_examples=60, deadline=None)
@given(
    POINT_LISTS,
    st.sampled_from([",", "\t", ";", " "]),
)
def test_csv_round_trip_fast_and_row_by_row(rows: list[tuple[float, float]], delim: str) -> None:
    p = np.array(rows)
    if np.all(p[-1] == p[0]):
        return
    body = "\n".join(f"{a!r}{delim}{b!r}" for a, b in rows) + "\n"
    fast = one(f"x{delim}y\n" + body)
    np.testing.assert_array_equal(fast.points, p)
    # a text column takes the row-by-row path: same numbers
    slow = one(f"x{delim}y{delim}note\n" + body.replace("\n", f"{delim}t\n"))
    np.testing.assert_array_equal(slow.points, p)


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="0123456789.eE+-", max_size=8))
def test_csv_number_grammar_is_pythons_float(cell: str) -> None:
    text = f"x,y\n5,1\n{cell},0\n6,2\n"
    try:
        value = float(cell)
    except ValueError:
        expected = (
            "pts.csv:3:1: empty cell in column 'x'"
            if cell == ""
            else f"pts.csv:3:1: not a number in column 'x': {cell!r}"
        )
        assert error(text) == expected
        return
    if np.isinf(value):
        assert error(text) == f"pts.csv:3:1: number out of range in column 'x': {cell}"
        return
    if abs(value) > 1e75:
        assert error(text) == f"pts.csv:3:1: beyond +-1e+75 in column 'x': {cell}"
        return
    assert one(text).points[1, 0] == value


def test_csv_large_fast_path_matches_numpy() -> None:
    rng = np.random.default_rng(1)
    p = np.round(rng.normal(size=(100_000, 2)) * 1000, 4)
    text = "x,y\n" + "\n".join(f"{a!r},{b!r}" for a, b in p.tolist()) + "\n"
    np.testing.assert_array_equal(one(text).points, p)


# ----------------------------------------------------------------------------- CSV errors


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"", "pts.csv: empty input"),
        (b" \n\r\n\t\n", "pts.csv: empty input"),
        (b"\xef\xbb\xbf", "pts.csv: empty input"),
        (b"# only a comment\n\n", "pts.csv: no data rows (only comments and blank lines)"),
        (b"x,y\n", "pts.csv:1: header only, no data rows"),
        (b"# c\nx,y\n# c\n\n", "pts.csv:2: header only, no data rows"),
        (
            b"x,y\n1,1\n",
            "pts.csv:2: curve 'pts' has 1 distinct point; an open curve needs at least 2",
        ),
        (
            b"1,1\n1,1\n1,1\n",
            "pts.csv:1: curve 'pts' has 1 distinct point; a closed curve needs at least 3",
        ),
        (
            b"0,0\n1,1\n0,0\n",
            "pts.csv:1: curve 'pts' has 2 distinct points; a closed curve needs at least 3",
        ),
        (b"x,y\n0,0\n1,abc\n", "pts.csv:3:2: not a number in column 'y': 'abc'"),
        (b"0 0\n1 1 \n2 x\n", "pts.csv:3:2: not a number in column 2: 'x'"),
        (b"x,y\n0,0\n1,nan\n", "pts.csv:3:2: not a finite number in column 'y': 'nan'"),
        (b"x,y\n0,0\ninf,1\n", "pts.csv:3:1: not a finite number in column 'x': 'inf'"),
        (b"x,y\n0,0\n1,-Infinity\n", "pts.csv:3:2: not a finite number in column 'y': '-Infinity'"),
        (b"x,y\n0,0\n1,1e400\n", "pts.csv:3:2: number out of range in column 'y': 1e400"),
        (b"x,y\n0,0\n1,\n", "pts.csv:3:2: empty cell in column 'y'"),
        (b"x,y\n0,0\n1,1,1\n", "pts.csv:3: 3 fields, expected 2 as on line 1"),
        (b"x,y,z\n0,0,0\n1,1\n", "pts.csv:3: 2 fields, expected 3 as on line 1"),
        (b"0 0\n1 1\n2\n", "pts.csv:3: 1 field, expected 2 as on line 1"),
        (b"x,y\n0,0\n1\t1\n", "pts.csv:3: mixed delimiters: tab here, ',' on line 1"),
        (b"x\ty\n0\t0\n1,1\n", "pts.csv:3: mixed delimiters: ',' here, tab on line 1"),
        (b"0 0\n1,1\n", "pts.csv:2: mixed delimiters: ',' here, spaces on line 1"),
        (b"x,y\n0,0\n1 1\n", "pts.csv:3: mixed delimiters: spaces here, ',' on line 1"),
        (b"x;y\n0;0\n1,1\n", "pts.csv:3: mixed delimiters: ',' here, ';' on line 1"),
        (b"x,y\n0,0\n1,\xff\n", "pts.csv:3: not UTF-8 (byte 0xff at offset 10)"),
        (b"x,y\n0,0\n\xc3(\n", "pts.csv:3: not UTF-8 (byte 0xc3 at offset 8)"),
        (b"x,y\n0,0\n\x00\x01\x02\x03", "pts.csv:3: binary data (NUL byte at offset 8)"),
        (b"x,y\n0,0\n1,2\x003\n", "pts.csv:3: binary data (NUL byte at offset 11)"),
        (
            "x,y\n0,0\n".encode("utf-16"),
            "pts.csv:1: UTF-16 text (byte order mark); save it as UTF-8",
        ),
        (b"x,y\n0,0\n1,1\n", None),
    ],
)
def test_csv_errors(data: bytes, message: str | None) -> None:
    if message is None:
        assert len(one(data).points) == 2
    else:
        assert error(data) == message


@pytest.mark.parametrize(
    ("data", "options", "message"),
    [
        (
            b"x,y\n0,0\n1,1\n",
            {"need_tangents": True},
            "pts.csv:1: given tangents need 'tx' and 'ty' columns",
        ),
        (
            b"0,0\n1,1\n",
            {"need_tangents": True},
            "pts.csv:1: given tangents need 'tx' and 'ty' columns",
        ),
        (
            b"x,y,tx,ty\n0,0,1,0\n1,1,,\n",
            {"need_tangents": True},
            "pts.csv:3:3: empty cell in column 'tx'",
        ),
        (
            b"x,y,tx,ty\n0,0,1,0\n1,1,1,up\n",
            {"need_tangents": True},
            "pts.csv:3:4: not a number in column 'ty': 'up'",
        ),
        (b"x,y,tension\n0,0,1\n1,1,-0.5\n", {}, "pts.csv:3:3: tension must be >= 0, got -0.5"),
        (
            b"x,y,tension\n0,0,nan\n1,1,1\n",
            {},
            "pts.csv:2:3: not a finite number in column 'tension': 'nan'",
        ),
        (b"x,y,bias\n0,0,0.5\n1,1,1\n", {}, "pts.csv:3:3: bias must be in (-1, 1), got 1"),
        (b"x,y,bias\n0,0,-1.0\n1,1,0\n", {}, "pts.csv:2:3: bias must be in (-1, 1), got -1.0"),
        (
            b"x,y\n0,0\n1,1\n",
            {"x": "lon"},
            "pts.csv:1: --x 'lon': no such column (columns 'x', 'y')",
        ),
        (b"0,0\n1,1\n", {"y": "lat"}, "pts.csv:1: --y 'lat': no such column (no header)"),
        (b"x,y\n0,0\n1,1\n", {"x": "3"}, "pts.csv:1: --x 3: no such column (rows have 2)"),
        (b"x,y\n0,0\n1,1\n", {"x": "0"}, "pts.csv:1: --x 0: no such column (rows have 2)"),
        (b"name,x\na,0\nb,1\n", {}, "pts.csv:2: no numeric column for y"),
        (
            b"curve,x,y\na,0,0\na,1,1\nb,2,2\n",
            {"strict": True},  # else left out (test_a_collection_leaves_out_what_cannot_be_built)
            "pts.csv:4: curve 'b' has 1 distinct point; an open curve needs at least 2",
        ),
        (
            b"0,0\n1,1\n",
            {"closed": True},
            "pts.csv:1: curve 'pts' has 2 distinct points; a closed curve needs at least 3",
        ),
    ],
)
def test_csv_column_and_value_errors(data: bytes, options: dict[str, object], message: str) -> None:
    assert error(data, **options) == message


def test_csv_ten_million_identical_lines_fail_fast() -> None:
    data = b"1.5,2\n" * 10_000_000
    assert error(data, "same.csv") == (
        "same.csv:1: curve 'same' has 1 distinct point; a closed curve needs at least 3"
    )
    assert error(b"x,y\n" + data, "same.csv", closed=False) == (
        "same.csv:2: curve 'same' has 1 distinct point; an open curve needs at least 2"
    )
    assert error(b"x,y\n" + b"1,oops\n" * 1_000_000) == (
        "pts.csv:2:2: not a number in column 'y': 'oops'"
    )


LINES = ["1,2", "x,y", "# note", "", "1,a", "3", "1,2,3", "4;5", "1\t2", "0,0 # c", "1, 2"]


@settings(max_examples=150, deadline=None)
@given(
    st.sampled_from([None, *LINES]),
    st.sampled_from(LINES),
    st.integers(3, 6),
    st.booleans(),
    st.sampled_from([None, True, False]),
)
def test_repeated_lines_shortcut_changes_nothing(
    head: str | None, line: str, count: int, newline: bool, closed: bool | None
) -> None:
    text = ("" if head is None else head + "\n") + "\n".join([line] * count)
    text += "\n" if newline else ""

    def outcome() -> object:
        try:
            return [
                (c.name, c.points.tolist(), c.closed, c.place) for c in read(text, closed=closed)
            ]
        except InputError as exc:
            return str(exc)

    shortcut = outcome()
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(read_csv, "_repeated", lambda data: None)
        assert outcome() == shortcut


def test_csv_a_million_columns_fail_fast() -> None:
    wide = b",".join([b"1"] * 1_000_000) + b"\n"
    assert error(wide) == "pts.csv:1: 1000000 fields, more than the limit of 1000"
    assert error(b"x,y\n1,2\n" + wide) == "pts.csv:3: 1000000 fields, expected 2 as on line 1"
    assert error(b" ".join([b"1"] * 5000)) == "pts.csv:1: 5000 fields, more than the limit of 1000"


def test_csv_line_limit(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(read_csv, "MAX_LINES", 10)
    text = "".join(f"{i},{i * i}\n" for i in range(10))
    assert error(text) == "pts.csv: 11 lines, more than the limit of 10"


def test_point_limit(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(inputs, "MAX_POINTS", 3)
    assert error("0,0\n1,1\n2,0\n3,3\n") == "pts.csv: 4 points, more than the limit of 3"


def test_csv_error_at_the_end_of_a_large_file_names_its_line() -> None:
    rows = [f"{i},{i % 7}" for i in range(200_000)]
    rows[-1] = "3,x"
    assert error("x,y\n" + "\n".join(rows)) == "pts.csv:200001:2: not a number in column 'y': 'x'"


def test_messages_quote_and_cut_input_text() -> None:
    cell = "a\x1b[31m" + "z" * 60
    expected = "pts.csv:3:2: not a number in column 'y': " + repr(cell[:40]) + "..."
    assert error(f"x,y\n0,0\n1,{cell}\n") == expected


# ----------------------------------------------------------------------------- JSON


@pytest.mark.parametrize(
    "text",
    [
        "[[0,0],[1,2],[3,1]]",
        "[[0, 0], [1, 2], [3, 1]]",
        "\n [\n  [0.0, 0e0],\n  [1, 2.0],\n  [3, 1E0]\n ]\n",
        "\ufeff[[0,0],[1,2],[3,1]]",
        '{"points": [[0,0],[1,2],[3,1]]}',
        '[{"points": [[0,0],[1,2],[3,1]], "color": "red"}]',
        '{"points": [[0,0],[1,2],[3,1]], "closed": null, "name": ""}',
    ],
)
def test_json_forms_give_the_triangle(text: str) -> None:
    c = one(text, "tri.json")
    assert c.points.tolist() == TRIANGLE
    assert (c.name, c.closed, c.source) == ("tri", False, "tri.json")


def test_json_objects_with_names_closed_and_per_point_arrays() -> None:
    text = json.dumps(
        [
            {
                "name": "a",
                "closed": True,
                "points": TRIANGLE,
                "tension": [1, 2, 3],
                "bias": [0, 0.5, -0.5],
                "tangents": [[1, 0], [0, 1], [1, 1]],
            },
            {"points": [[5, 5], [6, 6]]},
            {"points": [[5, 5], [6, 6], [5, 5]], "closed": False},
        ]
    )
    a, b, c = read(text, "many.json", need_tangents=False)
    assert (a.name, a.closed, a.place) == ("a", True, "$[0]")
    assert a.tension is not None and a.tension.tolist() == [1.0, 2.0, 3.0]
    assert a.bias is not None and a.bias.tolist() == [0.0, 0.5, -0.5]
    assert a.tangents is None
    assert (b.name, b.closed, b.place) == ("many-1", False, "$[1]")
    assert (c.name, c.closed, len(c.points)) == ("many-2", False, 3)
    with_tangents = read(
        json.dumps([{"points": TRIANGLE, "tangents": [[1, 0], [0, 1], [1, 1]]}]),
        need_tangents=True,
    )
    assert with_tangents[0].tangents is not None
    assert with_tangents[0].tangents.tolist() == [[1, 0], [0, 1], [1, 1]]


def test_json_closing_duplicate_and_explicit_closed() -> None:
    looped = one("[[0,0],[1,2],[3,1],[0,0]]", "a.json")
    assert looped.closed and looped.points.tolist() == TRIANGLE
    text = '{"points": [[0,0],[1,2],[3,1],[0,0]], "tension": [1,2,3,4], "closed": true}'
    c = one(text, "a.json")
    assert c.closed and c.tension is not None and c.tension.tolist() == [1.0, 2.0, 3.0]
    assert one(text, "a.json", closed=False).points.tolist() == [*TRIANGLE, [0.0, 0.0]]


def test_names_are_unique_and_stdin_is_named_stdin() -> None:
    text = '[{"name": "a", "points": [[0,0],[1,1]]}, {"name": "a", "points": [[0,0],[1,1]]},'
    text += '{"name": "a-2", "points": [[0,0],[1,1]]}, {"points": [[0,0],[1,1]]}]'
    assert [c.name for c in read(text, "<stdin>")] == ["a", "a-2", "a-2-2", "stdin"]
    assert one("[[0,0],[1,1]]", "<stdin>").source == "<stdin>"
    assert one("[[0,0],[1,1]]", "dir/sub/many.points.json").name == "many.points"


@settings(max_examples=60, deadline=None)
@given(
    POINT_LISTS,
    st.sampled_from([None, 0, 2]),
)
def test_json_round_trip_fast_and_parsed(
    rows: list[tuple[float, float]], indent: int | None
) -> None:
    p = np.array(rows)
    if np.all(p[-1] == p[0]):
        return
    fast = one(json.dumps(p.tolist(), indent=indent), "a.json")
    np.testing.assert_array_equal(fast.points, p)
    parsed = one(json.dumps({"points": p.tolist()}, indent=indent), "a.json")
    np.testing.assert_array_equal(parsed.points, p)


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="0123456789.eE+- ", min_size=1, max_size=8))
def test_json_number_grammar_is_the_json_modules(token: str) -> None:
    text = f"[[5,1],[{token},0],[6,2]]"
    try:
        value = json.loads(text)[1][0]
    except json.JSONDecodeError as exc:
        assert error(text, "a.json") == f"a.json:{exc.lineno}:{exc.colno}: invalid JSON: {exc.msg}"
        return
    if np.isinf(float(value)):
        assert error(text, "a.json") == "a.json: $[1][0]: number out of range"
        return
    if abs(float(value)) > 1e75:
        assert error(text, "a.json") == f"a.json: $[1][0]: beyond +-1e+75: {float(value)!r}"
        return
    assert one(text, "a.json").points[1, 0] == float(value)


def test_json_fast_path_takes_every_json_number_form() -> None:
    values = [1e-05, 1e20, -0.0, 0.5, 100, -1e-300, 5e-324, 1e75, 0, -7]
    text = json.dumps([[v, -v] for v in values]) + "\n"
    assert "e-05" in text and "e+20" in text
    fast = read_json._fast_points(text.encode())
    assert fast is not None
    np.testing.assert_array_equal(fast, [[float(v), -float(v)] for v in values])
    # beyond the library's range: the slow path, which says where
    assert read_json._fast_points(b"[[0,0],[1.7976931348623157e308,1]]") is None
    for bad in (
        "[[01,1]]",
        "[[-01,1]]",
        "[[1.,1]]",
        "[[.5,1]]",
        "[[+1,1]]",
        "[[1e,1]]",
        "[[1 2,1]]",
    ):
        assert read_json._fast_points(bad.encode()) is None


def test_json_large_fast_path_matches_numpy() -> None:
    rng = np.random.default_rng(2)
    p = rng.normal(size=(100_000, 2)) * 1e3
    np.testing.assert_array_equal(one(json.dumps(p.tolist()), "a.json").points, p)


# ----------------------------------------------------------------------------- JSON errors


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[[0,0],[1,1]", "a.json:1:13: invalid JSON: Expecting ',' delimiter"),
        (  # a GeoJSON geometry with its type mistyped: not taken for a curve object
            '{"type": "Polygn", "coordinates": [[[0,0],[1,0],[1,1],[0,0]]]}',
            "a.json: $.type: 'Polygn' is no GeoJSON type, and a curve object has \"points\"",
        ),
        (
            '{"points": [[0,0],\n  [1,1]],\n}',
            "a.json:3:1: invalid JSON: Expecting property name enclosed in double quotes",
        ),
        ("[[0,0],[.5,1]]", "a.json:1:9: invalid JSON: Expecting value"),
        ("[[0,0],[1,1]] [[2,2]]", "a.json:1:15: invalid JSON: Extra data"),
        ('[[0,0],[1,"2"]]', "a.json: $[1][1]: expected a number, got a string '2'"),
        ("[[0,0],[1,true]]", "a.json: $[1][1]: expected a number, got true"),
        ("[[0,0],[1,null]]", "a.json: $[1][1]: expected a number, got null"),
        ("[[0,0],[1,[2]]]", "a.json: $[1][1]: expected a number, got an array"),
        ("[[0,0],[1,NaN]]", "a.json: $[1][1]: not a finite number: NaN"),
        ("[[0,0],[Infinity,1]]", "a.json: $[1][0]: not a finite number: Infinity"),
        ("[[0,0],[1,-Infinity]]", "a.json: $[1][1]: not a finite number: -Infinity"),
        ("[[0,0],[1,1e400]]", "a.json: $[1][1]: number out of range"),
        ("[[0,0],[1,1,1]]", "a.json: $[1]: expected a point [x, y], got 3 values"),
        ("[[0,0],[1]]", "a.json: $[1]: expected a point [x, y], got 1 value"),
        ("[[0,0],{}]", "a.json: $[1]: expected a point [x, y], got an object"),
        ('{"points": {"x": 1}}', "a.json: $.points: expected an array of points, got an object"),
        ('{"point": [[0,0],[1,1]]}', 'a.json: $: expected a curve object with "points"'),
        (
            '[{"points": [[0,0],[1,1]]}, [[2,2],[3,3]]]',
            "a.json: $[1]: expected a curve object, got an array",
        ),
        (
            '{"points": [[0,0],[1,1]], "closed": 1}',
            "a.json: $.closed: expected true or false, got the number 1",
        ),
        (
            '{"points": [[0,0],[1,1]], "name": 7}',
            "a.json: $.name: expected a string, got the number 7",
        ),
        (
            '{"points": [[0,0],[1,1]], "tension": [1]}',
            "a.json: $.tension: expected 2 numbers (one per point), got 1",
        ),
        (
            '{"points": [[0,0],[1,1]], "tension": 2}',
            "a.json: $.tension: expected an array of 2 numbers, got the number 2",
        ),
        (
            '{"points": [[0,0],[1,1]], "tension": [1,-1]}',
            "a.json: $.tension[1]: tension must be >= 0, got -1",
        ),
        (
            '{"points": [[0,0],[1,1]], "tension": [1,"x"]}',
            "a.json: $.tension[1]: expected a number, got a string 'x'",
        ),
        (
            '{"points": [[0,0],[1,1]], "bias": [1.5,0]}',
            "a.json: $.bias[0]: bias must be in (-1, 1), got 1.5",
        ),
        (
            '{"points": [[0,0],[1,1]], "bias": [0,false]}',
            "a.json: $.bias[1]: expected a number, got false",
        ),
        ("[]", "a.json: $: curve 'a' has 0 distinct points; an open curve needs at least 2"),
        (
            '{"points": [[0,0],[1,1],[0,0]]}',
            "a.json: $: curve 'a' has 2 distinct points; a closed curve needs at least 3",
        ),
        ("[" * 100_000, "a.json:1:65: nested deeper than 64 levels"),
        ("[" * 65 + "]" * 65, "a.json:1:65: nested deeper than 64 levels"),
        # 40 x 6 characters reach depth 40, 12 x 7 more depth 64: the 65th opens at column 325
        ('{"a": ' * 40 + '{"b": [' * 30, "a.json:1:325: nested deeper than 64 levels"),
    ],
)
def test_json_errors(text: str, message: str) -> None:
    assert error(text, "a.json") == message


COLLECTIONS = [
    (
        "a.json",
        '[{"points": [[0,0],[1,1]]}, {"name": "b", "points": [[2,2]]}]',
        ["a"],
        ["a.json: $[1]: curve 'b' has 1 distinct point; an open curve needs at least 2"],
    ),
    (
        "pts.csv",
        "curve,x,y\na,0,0\na,1,1\nb,2,2\nc,0,0\nc,3,3\n",
        ["a", "c"],
        ["pts.csv:4: curve 'b' has 1 distinct point; an open curve needs at least 2"],
    ),
    (
        "w.geojson",
        '{"type": "FeatureCollection", "features": ['
        '{"type": "Feature", "properties": {"name": "land"}, "geometry": {"type": "Polygon",'
        ' "coordinates": [[[0,0],[4,0],[4,3],[0,0]], [[1,1],[2,1],[1,1]]]}},'
        '{"type": "Feature", "properties": {"name": "gone"}, "geometry": null}]}',
        ["land"],
        [
            "w.geojson: $.features[0].geometry.coordinates[1]: curve 'land-hole-1' has 2 distinct"
            " points; a closed curve needs at least 3",
            "w.geojson: $.features[1].geometry: curve 'gone': no geometry (null), so no "
            "coordinates",
        ],
    ),
]


@pytest.mark.parametrize(("source", "text", "names", "left_out"), COLLECTIONS)
def test_a_collection_leaves_out_what_cannot_be_built(source, text, names, left_out) -> None:
    curves = read(text, source)
    assert [c.name for c in curves] == names
    assert [str(e) for e in curves.left_out] == left_out  # type: ignore[attr-defined]
    first = left_out[0].replace("curve 'gone': ", "")  # alone, a null geometry has no name
    assert error(text, source, strict=True) == first  # --strict: the first is the error


def test_a_collection_with_nothing_to_build_fails_with_its_first_problem() -> None:
    text = '{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": null},'
    text += ' {"type": "Feature", "geometry": null}]}'
    assert error(text, "n.geojson") == (
        "n.geojson: $.features[0].geometry: curve 'n-1': no geometry (null), so no coordinates"
    )
    alone = '{"type": "Feature", "properties": {}, "geometry": null}'
    assert error(alone, "f.geojson") == (
        "f.geojson: $.geometry: curve 'f': no geometry (null), so no coordinates"
    )


@pytest.mark.parametrize(
    ("text", "options", "message"),
    [
        (
            "[[0,0],[1,1]]",
            {"need_tangents": True},
            'a.json: $: given tangents need curve objects with "tangents"',
        ),
        (
            '{"points": [[0,0],[1,1]]}',
            {"need_tangents": True},
            'a.json: $: given tangents need "tangents"',
        ),
        (
            '{"points": [[0,0],[1,1]], "tangents": [[1,0]]}',
            {"need_tangents": True},
            "a.json: $.tangents: expected 2 tangents, got 1",
        ),
        (
            '{"points": [[0,0],[1,1]], "tangents": [[1,0],[0,"y"]]}',
            {"need_tangents": True},
            "a.json: $.tangents[1][1]: expected a number, got a string 'y'",
        ),
        (
            '{"type": "LineString", "coordinates": [[0,0],[1,1]]}',
            {"input_format": "json"},
            'a.json: $: expected a curve object with "points"',
        ),
        ("[[0,0],[1,1]]", {"input_format": "yaml"}, "a.json: unknown input format 'yaml'"),
        (
            "5",
            {"input_format": "json"},
            "a.json: $: expected an array of points or a curve object, got the number 5",
        ),
        (
            '"points"',
            {"input_format": "json"},
            "a.json: $: expected an array of points or a curve object, got a string 'points'",
        ),
    ],
)
def test_json_option_errors(text: str, options: dict[str, object], message: str) -> None:
    assert error(text, "a.json", **options) == message


def test_json_brackets_inside_strings_do_not_count_as_nesting() -> None:
    name = '[{"\\"' * 100
    text = json.dumps({"name": name, "points": [[0, 0], [1, 1]]})
    assert one(text, "a.json").name == name


def test_json_integer_too_long_is_a_clean_error() -> None:
    message = error("[[1" + "0" * 5000 + ",0],[1,1]]", "a.json")
    assert message.startswith("a.json: invalid JSON: ")


def test_json_array_limit(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(read_json, "MAX_LINES", 3)
    assert error("[[0,0],[1,1],[2,2]]", "a.json") == (
        "a.json: 4 JSON arrays, more than the limit of 3"
    )


# ----------------------------------------------------------------------------- GeoJSON


def geo(value: object, source: str = "map.geojson", **options: object) -> list[InputCurve]:
    return read(json.dumps(value), source, **options)


def test_geojson_linestring_and_3d_positions() -> None:
    (c,) = geo({"type": "LineString", "coordinates": [[0, 0, 9], [1, 2, 9], [3, 1, 9.5]]})
    assert (c.name, c.closed, c.points.tolist()) == ("map", False, TRIANGLE)
    assert c.place == "$.coordinates"


def test_geojson_closed_linestring() -> None:
    (c,) = geo({"type": "LineString", "coordinates": [*TRIANGLE, [0, 0]]})
    assert c.closed and c.points.tolist() == TRIANGLE


def test_geojson_polygon_with_hole() -> None:
    outer = [[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]]
    hole = [[1, 1], [2, 1], [2, 2], [1, 1]]
    feature = {
        "type": "Feature",
        "properties": {"name": "lake"},
        "geometry": {"type": "Polygon", "coordinates": [outer, hole]},
    }
    lake, island = geo(feature)
    assert (lake.name, lake.closed, lake.points.tolist()) == ("lake", True, outer[:-1])
    assert (island.name, island.closed, island.points.tolist()) == ("lake-hole-1", True, hole[:-1])
    assert island.place == "$.geometry.coordinates[1]"


def test_geojson_multi_forms_collections_and_names() -> None:
    square = [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]
    inner = [[0.2, 0.2], [0.4, 0.2], [0.4, 0.4], [0.2, 0.2]]
    collection = {
        "type": "FeatureCollection",
        "features": [
            {
                "type": "Feature",
                "properties": {"name": "roads"},
                "geometry": {
                    "type": "MultiLineString",
                    "coordinates": [TRIANGLE, [[5, 5], [6, 6]]],
                },
            },
            {
                "type": "Feature",
                "properties": {"name": "parks"},
                "geometry": {"type": "MultiPolygon", "coordinates": [[square, inner], [square]]},
            },
            {
                "type": "Feature",
                "properties": None,
                "geometry": {
                    "type": "GeometryCollection",
                    "geometries": [
                        {"type": "LineString", "coordinates": [[0, 0], [1, 1]]},
                        {"type": "Polygon", "coordinates": [square]},
                    ],
                },
            },
            {
                "type": "Feature",
                "properties": {"name": 17},
                "geometry": {"type": "LineString", "coordinates": [[0, 0], [2, 2]]},
            },
        ],
    }
    names = [c.name for c in geo(collection)]
    assert names == [
        "roads",
        "roads-2",
        "parks",
        "parks-hole-1",
        "parks-2",
        "map-1",
        "map-2",
        "17",
    ]
    places = [c.place for c in geo(collection)]
    assert places[1] == "$.features[0].geometry.coordinates[1]"
    assert places[4] == "$.features[1].geometry.coordinates[1][0]"
    assert places[6] == "$.features[2].geometry.geometries[1].coordinates[0]"


def test_geojson_is_detected_only_by_a_geojson_type() -> None:
    # a curve object that happens to have a "type" stays plain JSON
    (c,) = read('{"type": "spline", "points": [[0,0],[1,1]]}', "a.json")
    assert c.name == "a"
    (g,) = read(
        '{"type": "LineString", "coordinates": [[0,0],[1,1]]}', "a.json", input_format="geojson"
    )
    assert g.points.tolist() == [[0, 0], [1, 1]]


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (
            {"type": "Point", "coordinates": [0, 0]},
            "map.geojson: $: a Point has no curve (use LineString or Polygon)",
        ),
        (
            {
                "type": "FeatureCollection",
                "features": [
                    {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}},
                    {
                        "type": "Feature",
                        "geometry": {"type": "MultiPoint", "coordinates": [[0, 0]]},
                    },
                ],
            },  # nothing but points: no curve at all
            "map.geojson: $.features[0].geometry: a Point has no curve (use LineString or Polygon)",
        ),
        ({"type": "LineString"}, 'map.geojson: $: no "coordinates" member (an array)'),
        (
            {"type": "LineString", "coordinates": None},
            'map.geojson: $: expected "coordinates" to be an array, got null',
        ),
        ({"type": "FeatureCollection"}, 'map.geojson: $: no "features" member (an array)'),
        (
            {"type": "LineString", "coordinates": []},
            "map.geojson: $.coordinates: curve 'map': a LineString with no coordinates",
        ),
        (
            {"type": "Polygon", "coordinates": [[]]},
            "map.geojson: $.coordinates[0]: curve 'map' has 0 distinct points; "
            "a closed curve needs at least 3",
        ),
        (
            {"type": "MultiPolygon", "coordinates": [[]]},
            "map.geojson: $.coordinates[0]: curve 'map': a Polygon with no rings",
        ),
        (
            {"type": "Feature", "geometry": None},
            "map.geojson: $.geometry: curve 'map': no geometry (null), so no coordinates",
        ),
        (
            {"type": "FeatureCollection", "features": {}},
            'map.geojson: $: expected "features" to be an array, got an object',
        ),
        (
            {"type": "FeatureCollection", "features": [{"type": "LineString"}]},
            "map.geojson: $.features[0]: expected a Feature, got type 'LineString'",
        ),
        (
            {"type": "GeometryCollection", "geometries": [{"type": "Circle"}]},
            "map.geojson: $.geometries[0]: expected a GeoJSON geometry, got type 'Circle'",
        ),
        (
            {"type": "Feature", "geometry": {"coordinates": []}},
            "map.geojson: $.geometry: expected a GeoJSON geometry, got no type",
        ),
        (
            {"type": "LineString", "coordinates": [[0, 0], ["1", 1]]},
            "map.geojson: $.coordinates[1][0]: expected a number, got a string '1'",
        ),
        (
            {"type": "LineString", "coordinates": [[0, 0], [1]]},
            "map.geojson: $.coordinates[1]: expected a point [x, y, ...], got 1 value",
        ),
        (
            {"type": "LineString", "coordinates": [[0, 0], [1, 1, True]]},
            "map.geojson: $.coordinates[1][2]: expected a number, got true",
        ),
        (
            {"type": "LineString", "coordinates": [[0, 0], [1, float("inf")]]},
            "map.geojson: $.coordinates[1][1]: not a finite number: Infinity",
        ),
        (
            {"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [0, 0]]]},
            "map.geojson: $.coordinates[0]: curve 'map' has 2 distinct points; "
            "a closed curve needs at least 3",
        ),
        (
            {"type": "FeatureCollection", "features": []},
            "map.geojson: $: no curves (an empty collection)",
        ),
        (
            {"type": "GeometryCollection", "geometries": []},
            "map.geojson: $: no curves (an empty collection)",
        ),
        ([[0, 0], [1, 1]], None),
    ],
)
def test_geojson_errors(value: object, message: str | None) -> None:
    if message is None:
        expected = "map.geojson: $: expected a GeoJSON object with a GeoJSON type, got an array"
        assert error(json.dumps(value), "map.geojson", input_format="geojson") == expected
    else:
        assert error(json.dumps(value), "map.geojson") == message


def test_geojson_overflow() -> None:
    text = '{"type": "LineString", "coordinates": [[0, 0], [1, 1e400]]}'
    assert error(text, "map.geojson") == "map.geojson: $.coordinates[1][1]: number out of range"


def test_geojson_has_no_tangents() -> None:
    text = json.dumps({"type": "LineString", "coordinates": [[0, 0], [1, 1]]})
    assert error(text, "map.geojson", need_tangents=True) == (
        'map.geojson: $: GeoJSON has no given tangents (use CSV tx, ty or JSON "tangents")'
    )


# ----------------------------------------------------------------------------- the error type


def test_input_error_formats() -> None:
    assert str(InputError("a.csv", None, "empty input")) == "a.csv: empty input"
    assert str(InputError("a.csv", "3", "m")) == "a.csv:3: m"
    assert str(InputError("a.csv", "3:2", "m")) == "a.csv:3:2: m"
    assert str(InputError("a.csv", "line 3", "m")) == "a.csv:3: m"
    assert str(InputError("a.json", "$.features[0]", "m")) == "a.json: $.features[0]: m"
    assert str(InputError("a.csv", None, "two\nlines")) == "a.csv: two\\nlines"


def test_check_size() -> None:
    check_size("big.csv", MAX_INPUT_BYTES)
    with pytest.raises(InputError) as info:
        check_size("big.csv", MAX_INPUT_BYTES + 1)
    assert str(info.value) == "big.csv: 1073741825 bytes, more than the limit of 1073741824 (1 GiB)"


def test_a_polygon_is_one_unit_its_holes_go_with_its_outer_ring() -> None:
    # one Polygon: its rings are not a collection, so a bad ring fails the input
    bad_outer = (
        '{"type": "Polygon", "coordinates": [[[0,0],[1,0],[0,0]], [[4,4],[6,4],[6,6],[4,4]]]}'
    )
    assert error(bad_outer, "p.geojson") == (
        "p.geojson: $.coordinates[0]: curve 'p' has 2 distinct points; a closed curve needs at "
        "least 3"
    )
    # in a collection the polygon is left out whole: its hole is not drawn as a shape of its own
    line = '{"type": "Feature", "geometry": {"type": "LineString", "coordinates": [[0,0],[1,1]]}}'
    feature = f'{{"type": "Feature", "properties": {{"name": "A"}}, "geometry": {bad_outer}}}'
    curves = read(f'{{"type": "FeatureCollection", "features": [{feature}, {line}]}}', "c.geojson")
    assert [c.name for c in curves] == ["c"]
    assert len(curves.left_out) == 1 and "curve 'A' has 2" in str(curves.left_out[0])  # type: ignore[attr-defined]


def test_empty_and_missing_geometries() -> None:
    line = '{"type": "Feature", "geometry": {"type": "LineString", "coordinates": [[0,0],[1,1]]}}'
    empty = '{"type": "Feature", "geometry": {"type": "LineString", "coordinates": []}}'
    curves = read(f'{{"type": "FeatureCollection", "features": [{line}, {empty}]}}', "e.geojson")
    assert len(curves) == 1 and [str(e) for e in curves.left_out] == [  # type: ignore[attr-defined]
        "e.geojson: $.features[1].geometry.coordinates: curve 'e-2': a LineString with no "
        "coordinates"
    ]
    alone = '{"type": "LineString", "coordinates": []}'
    assert error(alone, "a.geojson") == (
        "a.geojson: $.coordinates: curve 'a': a LineString with no coordinates"
    )
    # a Feature without a geometry member is invalid GeoJSON, met in the wild: read as null
    missing = f'{{"type": "FeatureCollection", "features": [{line}, {{"type": "Feature"}}]}}'
    curves = read(missing, "m.geojson")
    assert len(curves) == 1 and [str(e) for e in curves.left_out] == [  # type: ignore[attr-defined]
        "m.geojson: $.features[1].geometry: curve 'm-2': no geometry member (read as null), so "
        "no coordinates"
    ]
    assert error('{"type": "Feature"}', "m.geojson") == (
        "m.geojson: $.geometry: curve 'm': no geometry member (read as null), so no coordinates"
    )
