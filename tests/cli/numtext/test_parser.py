"""The vectorised table parser: exactly Python's ``float`` on what it takes, None on the rest.

Expected values come from ``float`` on each cell (the peer parser) and from the
row-by-row reader with both fast paths switched off; tricky cells must make
:func:`cli.numtext.parser.parse` give None, so the messages stay the row-by-row ones.
"""

from __future__ import annotations

from decimal import Decimal
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli.numtext import parser, powers
from cli.read import csv as read_csv
from cli.read import read_input
from cli.read.model import InputError, ReadOptions


def parsed(text: str, delim: str | None = ",", ncols: int = 2) -> np.ndarray | None:
    data = ("x,y\n" + text).encode()
    return parser.parse(data, 4, delim, ncols)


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
        mp.setattr(parser, "BLOCK", block)  # many blocks, or one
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
    + ["0.00000000000001", "999999999999999", "-123456.789012345", "0.1", "5"]
    + ["1234567890123456", "0.1234567890123456", "1.0000000000000000", "1e5", "-0e10"]
    + ["0e-999", "-1e-999", "5.E-1", "+.5e+1", "00012.5e-0003", "1E22", "1e23"]
    + ["9007199254740993", "1.7976931348623157e308", "2.2250738585072011e-308", "5e-324"],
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
        ("-1.5e309", "t.csv:3:2: number out of range in column 'y': -1.5e309"),
        ("1.8e308", "t.csv:3:2: number out of range in column 'y': 1.8e308"),
        ("1e", "t.csv:3:2: not a number in column 'y': '1e'"),
        ("1e+", "t.csv:3:2: not a number in column 'y': '1e+'"),
        ("e5", "t.csv:3:2: not a number in column 'y': 'e5'"),
        (".e5", "t.csv:3:2: not a number in column 'y': '.e5'"),
        ("1E+-5", "t.csv:3:2: not a number in column 'y': '1E+-5'"),
        ("1e5.5", "t.csv:3:2: not a number in column 'y': '1e5.5'"),
        ("1e5-", "t.csv:3:2: not a number in column 'y': '1e5-'"),
        ("1x5", "t.csv:3:2: not a number in column 'y': '1x5'"),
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
        "1.5, 2\n3,4\n",  # a space after the delimiter
        "1,2\n\n3,4\n",  # a blank line inside
        "1,2\n# note\n3,4\n",  # a comment line
        "1,2,\n3,4,\n",  # a trailing delimiter
        "1,2\n3,4\r\n5,6\n",  # LF and CRLF mixed
        "1e12345,1\n2,3\n",  # five exponent digits
        "1e-5-,1\n2,3\n",  # a sign after the exponent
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


# --- exponents and up to 19 significant digits: what repr, %.18e and %g write

HARD = [
    "9007199254740993",  # 2^53 + 1: a tie, to even
    "9007199254740995",
    "2.2250738585072011e-308",  # the old Java/PHP hang, just below the least normal
    "2.2250738585072012e-308",
    "1.7976931348623157e308",  # the largest double
    "1.7976931348623158e308",  # still rounds down to it
    "5e-324",
    "2.4703282292062327e-324",  # just below half the least subnormal: 0
    "2.4703282292062328e-324",  # just above: the least subnormal
    "8.589973e9",
    "0.1",
    "1e23",  # a tie between two doubles
    "8.98846567431158e307",
    "4.9406564584124654e-324",
    "1.00000000000000011102230246251565404236316680908203125",  # long: too wide, float()
    "7.038531e-26",
    "9214843084008499",
    "0.30000000000000004",
    "1.2345678901234567e-300",
    "123456789012345678e-9",
]
FORMATS = [repr, "{:.18e}".format, "{:.17g}".format, "{:g}".format, "{:.15g}".format]


@st.composite
def numbers(draw: st.DrawFn) -> str:
    """One finite number as a table would hold it: a formatted float, digits, or a hard case."""
    kind = draw(st.integers(0, 3))
    if kind == 0:
        x = draw(st.floats(allow_nan=False, allow_infinity=False))
        token = str(draw(st.sampled_from(FORMATS))(x))
        return token if np.isfinite(float(token)) else repr(x)  # %g of the largest: inf
    if kind == 1:
        # random 1-19 digit mantissas (leading zeros too), a dot anywhere, any exponent
        digits = draw(st.text("0123456789", min_size=1, max_size=19))
        dot = draw(st.integers(0, len(digits) + 1))
        mantissa = digits if dot > len(digits) else digits[:dot] + "." + digits[dot:]
        sign = draw(st.sampled_from(["", "-", "+"]))
        if draw(st.booleans()):
            e = draw(st.integers(-340, 320))
            mark = draw(st.sampled_from(["e", "E"])) + draw(
                st.sampled_from(["", "+"]) if e >= 0 else st.just("")
            )
            mantissa += mark + str(e)
        token = sign + mantissa
        return token if np.isfinite(float(token)) else sign + digits
    if kind == 2:
        # near a halfway point between two doubles: their exact mean to 16-20 digits
        x = draw(st.floats(min_value=1e-300, max_value=1e300))
        mid = (Decimal(x) + Decimal(float(np.nextafter(x, np.inf)))) / 2
        return format(mid, f".{draw(st.integers(15, 19))}e")
    return str(draw(st.sampled_from(HARD)))


def bits_of(tokens: list[str]) -> np.ndarray:
    return np.array([float(t) for t in tokens]).view(np.uint64)


@settings(max_examples=300, deadline=None)
@given(
    st.lists(numbers(), min_size=1, max_size=60),
    st.integers(1, 3),
    st.sampled_from([",", "\t", " "]),
    st.sampled_from(["\n", "\r\n"]),
    st.sampled_from([64, 1 << 19]),
)
def test_formatted_floats_parse_to_pythons_floats_bit_for_bit(
    tokens: list[str], ncols: int, delim: str, newline: str, block: int
) -> None:
    tokens = tokens * ncols  # whole rows
    rows = [delim.join(tokens[i : i + ncols]) for i in range(0, len(tokens), ncols)]
    text = newline.join(rows) + newline
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(parser, "BLOCK", block)
        got = parsed(text, None if delim == " " else delim, ncols)
    assert got is not None, text
    assert np.array_equal(got.ravel().view(np.uint64), bits_of(tokens))


@pytest.mark.parametrize("token", HARD)
def test_hard_cases_are_pythons_floats(token: str) -> None:
    for cell in (token, "-" + token):
        got = parsed(f"{cell},1e-05\n0.5,{cell}\n")
        assert got is not None
        assert np.array_equal(got.ravel().view(np.uint64), bits_of([cell, "1e-05", "0.5", cell]))


@settings(max_examples=100, deadline=None)
@given(st.lists(numbers(), min_size=2, max_size=40))
def test_exponent_tables_read_as_row_by_row(tokens: list[str]) -> None:
    tokens = tokens[: len(tokens) // 2 * 2]
    data = (
        "x,y\n" + "".join(f"{a},{b}\n" for a, b in zip(tokens[::2], tokens[1::2], strict=True))
    ).encode()
    assert outcome(data, closed=False) == outcome(data, slow=True, closed=False)


def test_savetxt_and_repr_files_parse_exactly(tmp_path: Path) -> None:
    rng = np.random.default_rng(7)
    p = rng.normal(size=(20_000, 2)) * 10.0 ** rng.integers(-30, 30, size=(20_000, 2))
    p[:5] = [[0.0, -0.0], [1.0, 0.5], [1e-5, 1e16], [5e-324, 1e-310], [1.5e308, -2.5]]
    for fmt in ("%.18e", "%.17g", "%g"):
        path = tmp_path / "p.csv"
        np.savetxt(path, p, delimiter=",", fmt=fmt, header="x,y", comments="")
        data = path.read_bytes()
        got = parser.parse(data, 4, ",", 2)
        tokens = data.decode().split()[1:]
        assert got is not None
        assert np.array_equal(got.ravel().view(np.uint64), bits_of(",".join(tokens).split(",")))
    text = "".join(f"{a!r},{b!r}\n" for a, b in p.tolist())
    got = parsed(text)
    assert got is not None and np.array_equal(got.view(np.uint64), p.view(np.uint64))


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 2**64 - 1), st.integers(-400, 400)), min_size=1))
def test_scale_is_exact_where_sure(cases: list[tuple[int, int]]) -> None:
    m = np.array([c[0] for c in cases], np.uint64)
    e = np.array([c[1] for c in cases], np.int64)
    x, unsure = powers.scale(m, e)
    want = bits_of([f"{a}e{b}" for a, b in cases])
    assert np.array_equal(x.view(np.uint64)[~unsure], want[~unsure])


def test_scale_is_sure_of_nearly_every_common_value() -> None:
    rng = np.random.default_rng(11)
    x = rng.normal(size=10_000) * 10.0 ** rng.integers(-200, 200, size=10_000)
    tokens = [f"{v:.18e}" for v in np.abs(x).tolist()]
    m = np.array([int(t[0] + t[2:20]) for t in tokens], np.uint64)
    e = np.array([int(t[21:]) - 18 for t in tokens], np.int64)
    got, unsure = powers.scale(m, e)
    assert np.count_nonzero(unsure) <= 2  # only a power of two or a true near-tie
    assert np.array_equal(got[~unsure].view(np.uint64), np.abs(x)[~unsure].view(np.uint64))
