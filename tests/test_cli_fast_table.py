"""The vectorised table parser: exactly Python's ``float`` on what it takes, None on the rest.

Expected values come from ``float`` on each cell (the peer parser) and from the
row-by-row reader with both fast paths switched off; tricky cells must make
:func:`cli.fast_table.parse` give None, so the messages stay the row-by-row ones.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli import fast_table, read_csv
from cli.inputs import InputError, ReadOptions, read_input


def parsed(text: str, delim: str | None = ",", ncols: int = 2) -> np.ndarray | None:
    data = ("x,y\n" + text).encode()
    return fast_table.parse(data, 4, delim, ncols)


def floats(text: str, delim: str | None = ",") -> np.ndarray:
    rows = [line.strip() for line in text.splitlines() if line.strip()]
    return np.array([[float(c) for c in line.split(delim)] for line in rows])


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.array_equal(a.view(np.int64), b.view(np.int64)))


def outcome(data: bytes, slow: bool = False, **options: object) -> object:
    """The points read, or the message; ``slow``: the row-by-row path only."""
    with pytest.MonkeyPatch.context() as mp:
        if slow:
            mp.setattr(read_csv, "_fast", lambda data, layout: None)
        try:
            curves = read_input("t.csv", data, ReadOptions(**options))  # type: ignore[arg-type]
        except InputError as exc:
            return str(exc)

    def raw(a: np.ndarray | None) -> bytes | None:
        return None if a is None else a.tobytes()

    return [(raw(c.points), raw(c.tension), raw(c.bias), c.closed, c.place) for c in curves]


@st.composite
def tables(draw: st.DrawFn) -> tuple[str, str, int]:
    """A plain table: any signs, one delimiter, one line end; one count of decimals or any."""
    fixed = draw(st.sampled_from([None, 0, 1, 2, 3, 6, 8, 9, 12, "mixed"]))
    ncols = draw(st.integers(1, 4))

    def cell() -> str:
        frac = draw(st.sampled_from([None, 0, 1, 2, 5, 9])) if fixed == "mixed" else fixed
        assert not isinstance(frac, str)
        sign = draw(st.sampled_from(["", "", "-", "+"]))
        whole = draw(
            st.text("0123456789", min_size=0 if frac else 1, max_size=min(5, 15 - (frac or 0)))
        )
        if frac is None:
            return sign + whole
        return sign + whole + "." + draw(st.text("0123456789", min_size=frac, max_size=frac))

    rows = draw(st.integers(1, 30))
    delim = draw(st.sampled_from([",", "\t", ";", " "]))
    newline = draw(st.sampled_from(["\n", "\r\n"]))
    lines = [delim.join(cell() for _ in range(ncols)) for _ in range(rows)]
    end = draw(st.sampled_from(["", newline, newline * 3, " " + newline]))
    return newline.join(lines) + end, delim, ncols


@settings(max_examples=300, deadline=None)
@given(tables(), st.sampled_from([64, 1 << 19]))
def test_plain_tables_parse_to_pythons_floats(table: tuple[str, str, int], block: int) -> None:
    text, delim, ncols = table
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(fast_table, "_BLOCK", block)  # many blocks, or one
        got = parsed(text, None if delim == " " else delim, ncols)
    assert got is not None
    assert same_bits(got, floats(text, None if delim == " " else delim))


@settings(max_examples=100, deadline=None)
@given(tables())
def test_fast_and_row_by_row_reads_agree(table: tuple[str, str, int]) -> None:
    text, delim, ncols = table
    header = delim.join(["x", "y", "tension", "bias"][:ncols]) if ncols > 1 else "y"
    data = (header + "\n" + text).encode()
    x = None if ncols > 1 else "1"
    assert outcome(data, x=x) == outcome(data, slow=True, x=x)


@pytest.mark.parametrize(
    "cell",
    [".5", "5.", "+1", "-0", "-0.000", "+.25", "-.25", "007", ".000000000000001"]
    + ["0.00000000000001", "999999999999999", "-123456.789012345", "0.1", "5"],
)
def test_valid_edge_cells_are_exact(cell: str) -> None:
    text = f"{cell},{cell}\n{cell},{cell}\n"
    got = parsed(text)
    assert got is not None and same_bits(got, floats(text))
    assert np.signbit(got[0, 0]) == cell.startswith("-")


@pytest.mark.parametrize(
    ("cell", "message"),
    [
        ("1e999", "t.csv:3:2: number out of range in column 'y': 1e999"),
        ("1-2", "t.csv:3:2: not a number in column 'y': '1-2'"),
        ("--1", "t.csv:3:2: not a number in column 'y': '--1'"),
        ("+-1", "t.csv:3:2: not a number in column 'y': '+-1'"),
        ("1.2.3", "t.csv:3:2: not a number in column 'y': '1.2.3'"),
        ("1e5e5", "t.csv:3:2: not a number in column 'y': '1e5e5'"),
        ("-", "t.csv:3:2: not a number in column 'y': '-'"),
        (".", "t.csv:3:2: not a number in column 'y': '.'"),
        ("", "t.csv:3:2: empty cell in column 'y'"),
        ("nan", "t.csv:3:2: not a finite number in column 'y': 'nan'"),
        ("1\r2", "t.csv:3:4: carriage return inside a line (old Mac line ends?); use LF or CRLF"),
        ("1;2", "t.csv:3:2: not a number in column 'y': '1;2'"),
    ],
)
def test_tricky_cells_fall_back_with_the_same_message(cell: str, message: str) -> None:
    text = f"0,0\n1,{cell}\n2,2\n"
    assert parsed(text) is None
    data = ("x,y\n" + text).encode()
    assert outcome(data) == message
    assert outcome(data, slow=True) == message


@pytest.mark.parametrize(
    "text",
    [
        "1.5e3,2\n3,4\n",  # an exponent
        "1.5, 2\n3,4\n",  # a space after the delimiter
        "1,2\n\n3,4\n",  # a blank line inside
        "1,2\n# note\n3,4\n",  # a comment line
        "1,2,\n3,4,\n",  # a trailing delimiter
        "1,2\n3,4\r\n5,6\n",  # LF and CRLF mixed
        "1234567890123456,1\n2,3\n",  # 16 digits
        "0.1234567890123456,1.0000000000000000\n",  # 16 decimals
    ],
)
def test_other_tables_fall_back_and_read_the_same(text: str) -> None:
    assert parsed(text) is None
    data = ("x,y\n" + text).encode()
    assert outcome(data, closed=False) == outcome(data, slow=True, closed=False)


@pytest.mark.parametrize(
    "text",
    ["1.5,2.25\n3.5,4.5\n", "1,2.5\n3,4.5\n", "0.1,2.\n.5,-7\n", "1.25,2.5\n3.5,4.75\n"],
)
def test_mixed_decimals_and_integers_parse_exactly(text: str) -> None:
    got = parsed(text)
    assert got is not None and same_bits(got, floats(text))


def test_line_ends_and_final_newline() -> None:
    body = "0.50,1.00\n-2.25,3.75\n4.00,-0.00\n"
    expected = floats(body)
    for text in (body, body.rstrip("\n"), body + "\n\n  \n", body.replace("\n", "\r\n")):
        got = parsed(text)
        assert got is not None and same_bits(got, expected)
    assert parsed(body.replace("\n", "\r\n").rstrip() + "\n") is not None


def test_columns_are_picked_by_name() -> None:
    data = b"bias,y,tension,x\n0.5,1.0,2.0,3.0\n0.0,4.0,0.0,5.0\n-0.5,6.0,1.0,7.0\n"
    (c,) = read_input("t.csv", data, ReadOptions())
    assert c.points.tolist() == [[3.0, 1.0], [5.0, 4.0], [7.0, 6.0]]
    assert c.tension is not None and c.tension.tolist() == [2.0, 0.0, 1.0]
    assert c.bias is not None and c.bias.tolist() == [0.5, 0.0, -0.5]
    bad = b"x,y,bias\n0.0,0.0,0.5\n1.0,1.0,1.0\n"
    assert outcome(bad) == "t.csv:3:3: bias must be in (-1, 1), got 1.0"


def test_large_table_matches_numpy_repr() -> None:
    rng = np.random.default_rng(3)
    p = np.round(rng.normal(size=(200_000, 2)) * 100, 9)
    text = "".join(f"{a:.9f},{b:.9f}\n" for a, b in p.tolist())
    got = parsed(text)
    assert got is not None and same_bits(got, floats(text))
