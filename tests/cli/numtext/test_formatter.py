"""cli.numtext.formatter: fixed-point text against Python's format and exact decimals."""

import math
from decimal import ROUND_HALF_EVEN, Decimal, localcontext
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli.numtext import formatter
from cli.numtext.formatter import (
    Formatter,
    default_precision,
    default_precisions,
    format_number,
    format_rows,
    row_chunks,
)


def trimmed(text: str) -> str:
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def python_text(x: float, p: int) -> str:
    """The contract: Python's format on the exact binary value, then trimmed."""
    return trimmed(format(x, f".{p}f"))


def decimal_text(x: float, p: int) -> str:
    """An independent reference: exact decimal rounding, half to even."""
    with localcontext() as ctx:
        ctx.prec = 1000  # every digit of a double, and more
        q = Decimal(x).quantize(Decimal(1).scaleb(-p), rounding=ROUND_HALF_EVEN)
    return trimmed(format(q, "f"))


def column(values: list[float], p: int) -> list[str]:
    return format_rows(np.array(values, dtype=float)[:, None], p, [b"\n"]).decode().split("\n")[:-1]


magnitudes = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False),
    st.floats(min_value=-1e4, max_value=1e4),
    st.floats(min_value=-1e-3, max_value=1e-3),
    st.integers(-(2**60), 2**60).map(float),
    st.builds(lambda m, e: m * 10.0**e, st.floats(-10, 10), st.integers(-20, 20)),
)


@settings(max_examples=150, deadline=None)
@given(st.lists(magnitudes, min_size=1, max_size=40), st.integers(0, 17))
def test_rows_equal_python_format(values, p):
    assert column(values, p) == [python_text(x, p) for x in values]


@settings(max_examples=150, deadline=None)
@given(magnitudes, st.integers(0, 17))
def test_python_reference_is_exact_decimal_rounding(x, p):
    assert format_number(x, p) == decimal_text(x, p) == python_text(x, p)


@settings(max_examples=150, deadline=None)
@given(st.integers(-(10**9), 10**9), st.integers(0, 12), st.integers(-2, 2))
def test_near_halfway_products(k, p, step):
    # the float nearest (k + 1/2) 10^-P and its neighbours: the product x 10^P is
    # rounded, within an ulp or two of the half-integer
    x = (k + 0.5) / 10**p
    for _ in range(abs(step)):
        x = float(np.nextafter(x, np.inf if step > 0 else -np.inf))
    assert column([x], p) == [decimal_text(x, p)]


@pytest.mark.parametrize(
    ("x", "p", "text"),
    [
        (0.125, 2, "0.12"),  # exactly halfway: to even
        (0.375, 2, "0.38"),
        (2.5, 0, "2"),
        (3.5, 0, "4"),
        (-2.5, 0, "-2"),
        (0.5, 0, "0"),
        (1e16, 0, "10000000000000000"),
        (1e16, 3, "10000000000000000"),
        (-1e-9, 0, "0"),
        (-1e-9, 3, "0"),
        (-0.0, 6, "0"),
        (5e-324, 6, "0"),
        (0.1, 17, "0.10000000000000001"),
        (1.0, 6, "1"),
        (-12.5, 1, "-12.5"),
        (1234.5678, 2, "1234.57"),
        (0.999995, 5, "0.99999"),  # the binary value is just below the half
        (0.99999999, 6, "1"),  # the rounding carries into the integer part
        (-9.9999999, 3, "-10"),
        (2.0**53, 0, "9007199254740992"),
        (2.0**53 / 10**6, 6, "9007199254.740992"),
        (float(np.nextafter(2.0**52, 0)), 1, "4503599627370495.5"),
        (2.0**70, 1, "1180591620717411303424"),  # beyond the fast path: exact fallback
        (123456789.0, 0, "123456789"),
        (float("nan"), 2, "nan"),
        (float("inf"), 2, "inf"),
        (float("-inf"), 2, "-inf"),
    ],
)
def test_golden_numbers(x, p, text):
    assert column([x], p) == [text]
    assert format_number(x, p) == text


def test_rows_prefix_seps_keep_and_precision_per_column():
    v = [[1.5, -2.25, 3.0], [0.0, 10.0, -0.125]]
    assert format_rows(v, 2, [b",", b",", b"\n"]) == b"1.5,-2.25,3\n0,10,-0.12\n"
    assert format_rows(v, [0, 1, 3], [b" ", b" ", b";"], b">") == b">2 -2.2 3;>0 10 -0.125;"
    keep = [[True, False, True], [False, True, False]]
    assert format_rows(v, 2, [b",", b"|", b"\n"], b"R", keep=keep) == b"R1.5,3\nR10|"
    per_row = np.array([[ord("C")], [ord("Q")]], dtype=np.uint8)
    assert format_rows(v, 0, [b",", b" ", b""], per_row) == b"C2,-2 3Q0,10 0"


def test_wide_separators_and_prefix():
    v = [[1.0, 2.0]]
    assert format_rows(v, 3, [b" -- ", b"</end>\r\n"], b"<<row>>") == b"<<row>>1 -- 2</end>\r\n"


def test_empty_and_shapes():
    assert format_rows(np.zeros((0, 2)), 3, [b",", b"\n"]) == b""
    assert format_rows(np.zeros((3, 0)), 3, [], b"x") == b"xxx"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (([1.0, 2.0], 2, [b","]), "2-D"),
        (([[1.0]], 18, [b","]), "precision"),
        (([[1.0]], -1, [b","]), "precision"),
        (([[1.0]], 2.0, [b","]), "precision"),
        (([[1.0]], [1, 2], [b","]), "precision"),
        (([[1.0]], 2, [b",", b","]), "seps"),
        (([[1.0]], 2, [","]), "seps"),
        (([[1.0]], 2, [b"\0"]), "seps"),
        (([[1.0]], 2, [b","], b"\0"), "prefix"),
    ],
)
def test_bad_arguments(args, message):
    with pytest.raises(ValueError, match=message):
        format_rows(*args)


def test_keep_shape_checked():
    with pytest.raises(ValueError, match="keep"):
        format_rows([[1.0, 2.0]], 2, [b",", b""], keep=[[True]])


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(magnitudes, magnitudes, magnitudes), min_size=1, max_size=30),
    st.integers(1, 9),
    st.lists(st.integers(0, 17), min_size=3, max_size=3),
)
def test_blocks_and_splicing_do_not_change_the_text(rows, block, digits):
    v = np.array(rows, dtype=float)
    seps = [b",", b";", b"\n"]
    expected = "".join(
        "".join(python_text(x, p) + s.decode() for x, p, s in zip(r, digits, seps, strict=True))
        for r in rows
    )
    old = formatter.BLOCK
    formatter.BLOCK = block  # blocks of a few numbers: many block boundaries
    try:
        assert format_rows(v, digits, seps).decode() == expected
    finally:
        formatter.BLOCK = old


def test_large_array_matches_python_and_is_deterministic():
    rng = np.random.default_rng(7)
    v = rng.uniform(-1000, 1000, size=(50_000, 2)) * 10.0 ** rng.integers(-6, 6, size=(50_000, 2))
    v[::997] = np.round(v[::997], 3) + 0.0005  # halfway-looking values in many blocks
    text = format_rows(v, 6, [b",", b"\n"])
    assert text == format_rows(v.copy(), 6, [b",", b"\n"])
    expected = "".join(f"{python_text(x, 6)},{python_text(y, 6)}\n" for x, y in v.tolist())
    assert text.decode() == expected


@pytest.mark.parametrize(
    ("extent", "p"),
    [(100.0, 2), (0.5, 4), (1e9, 0), (5000.0, 0), (4999.0, 1), (1.0, 4), (0.0, 17), (1e-30, 17)],
)
def test_default_precision_golden(extent, p):
    assert default_precision(extent) == p


@settings(max_examples=100, deadline=None)
@given(st.floats(min_value=1e-12, max_value=1e12))
def test_default_precision_is_the_fewest_decimals(extent):
    p = default_precision(extent)
    fits = [Fraction(1, 2) / 10**q <= Fraction(1, 10**4) * Fraction(extent) for q in range(18)]
    assert fits[p]
    assert p == 0 or not fits[p - 1]


def test_default_precisions_are_each_sizes_fewest_decimals():
    # the oracle: exact rationals; the sizes: random, and each boundary with its neighbours
    rng = np.random.default_rng(7)
    sizes = (10.0 ** rng.uniform(-19, 12, 3000)).tolist() + [0.0, 5e-324, 1e308]
    for q in range(18):
        edge = float(Fraction(5000, 10**q))
        sizes += [edge, math.nextafter(edge, 0.0), math.nextafter(edge, math.inf)]

    def fewest(size):
        fits = [Fraction(1, 2) / 10**q <= Fraction(1, 10**4) * Fraction(size) for q in range(18)]
        return fits.index(True) if any(fits) else 17

    expected = [fewest(x) for x in sizes]
    assert default_precisions(sizes).tolist() == expected
    assert [default_precision(x) for x in sizes] == expected


@pytest.mark.parametrize("size", [-1.0, float("nan"), float("inf")])
def test_default_precision_refuses(size):
    with pytest.raises(ValueError, match="`size` must be a finite number >= 0"):
        default_precision(size)


# ---------------------------------------------------------- short fields, near halves, pieces


def near_halves(p: int) -> st.SearchStrategy[float]:
    """(k + 1/2) 10^-P and its neighbours: the products the kernels must not trust."""
    return st.builds(
        lambda k, step: (
            float(np.nextafter((k + 0.5) / 10**p, np.inf * step)) if step else (k + 0.5) / 10**p
        ),
        st.integers(-(10 ** (4 - p)), 10 ** (4 - p) - 1),
        st.sampled_from([-1, 0, 1]),
    )


@settings(max_examples=80, deadline=None)
@given(st.data(), st.integers(0, 3), st.sampled_from([[b",", b"\n"], [b" ", b""], [b", ", b"]"]]))
def test_short_fields_and_near_halves_equal_python_format(data, p, seps):
    small = st.floats(min_value=-(10.0 ** (4 - p)) + 1, max_value=10.0 ** (4 - p) - 1)
    values = data.draw(
        st.lists(
            st.tuples(st.one_of(small, near_halves(p), st.just(-0.0)), small),
            min_size=1,
            max_size=40,
        )
    )
    expected = "".join(
        f"{python_text(x, p)}{seps[0].decode()}{python_text(y, p)}{seps[1].decode()}"
        for x, y in values
    )
    assert format_rows(values, p, seps).decode() == expected


@pytest.mark.parametrize("p", [0, 1, 2, 3])
def test_every_short_number_and_its_half(p):
    # every value with four significant digits at P decimals, and the halves between them
    k = np.arange(-9999, 10000)
    values = np.concatenate([k / 10**p, (k + 0.5) / 10**p, -(k + 0.5) / 10**p])
    text = format_rows(values[:, None], p, [b"\n"]).decode()
    assert text.split("\n")[:-1] == [python_text(x, p) for x in values.tolist()]


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(magnitudes, magnitudes, magnitudes), min_size=1, max_size=30),
    st.integers(0, 3),
    st.lists(st.booleans(), min_size=90, max_size=90),
)
def test_row_prefixes_and_dropped_fields(rows, p, drops):
    # per-row prefixes with an empty last separator: each prefix is written at the end of the
    # row before (cli.numtext.blocks); dropped fields lose their separator
    v = np.array(rows, dtype=float)
    seps = [b",", b" ", b""]
    letters = [b"CQ"[i % 2] for i in range(len(v))]
    prefix = np.array(letters, dtype=np.uint8)[:, None]
    keep = np.array(drops[: v.size]).reshape(v.shape) | (np.arange(3) == 0)
    expected = "".join(
        chr(letter)
        + "".join(
            python_text(x, p) + s.decode() for x, s, k in zip(r, seps, kept, strict=True) if k
        )
        for letter, r, kept in zip(letters, v.tolist(), keep, strict=True)
    )
    assert format_rows(v, p, seps, prefix, keep=keep).decode() == expected


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-99, 99), st.floats(-99, 99)), min_size=1, max_size=40),
    st.integers(1, 7),
    st.integers(1, 9),
)
def test_pieces_and_blocks_give_the_text_of_one_call(rows, block, piece):
    v = np.array(rows, dtype=float)
    seps = [b",", b"\n"]
    whole = "".join(f"{python_text(x, 3)},{python_text(y, 3)}\n" for x, y in rows).encode()
    old = formatter.BLOCK
    formatter.BLOCK = block  # a few numbers per block: many block boundaries
    try:
        chunks = [bytes(c) for c in row_chunks(v, 3, seps)]
        made = Formatter(3, seps)
        pieces = b"".join(made.text(v[i : i + piece]) for i in range(0, len(v), piece))
    finally:
        formatter.BLOCK = old
    assert b"".join(chunks) == pieces == format_rows(v, 3, seps) == whole
    assert len(chunks) == -(-len(v) // max(1, block // 2))  # one chunk per block


def test_formatter_refuses_bad_settings():
    with pytest.raises(ValueError, match="seps"):
        Formatter(2, [b",", b"\0"])
    with pytest.raises(ValueError, match="precision"):
        Formatter([1, 2, 3], [b",", b""])
    with pytest.raises(ValueError, match="columns"):
        Formatter(2, [b",", b""]).text([[1.0, 2.0, 3.0]])


# ----------------------------------------------------------------------------- repeated rows

near_values = st.builds(
    lambda base, k, p: (base, base + k * 10.0**-p / 4, p),
    st.floats(-1e6, 1e6, allow_nan=False),
    st.integers(-6, 6),
    st.integers(0, 9),
)


@settings(max_examples=300, deadline=None)
@given(near_values)
def test_equal_text_is_decided_as_the_decimal_text_is(case):
    a, b, p = case
    got = formatter.equal_text([a, a + 0.0], [b, a], p).tolist()
    assert got == [decimal_text(a, p) == decimal_text(b, p), True]


def test_equal_text_at_ties_and_signs():
    # 0.125 -> 0.12 (half to even), 0.135 is above its tie in binary -> 0.14; -0.004 -> 0
    assert formatter.equal_text(
        [0.125, 0.135, -0.004, 0.5], [0.12, 0.13, 0.0, -0.5], 2
    ).tolist() == [
        True,
        False,
        True,
        False,
    ]
    assert formatter.equal_text([0.5], [-0.5], 0).tolist() == [True]  # "0" and "-0" -> "0"
    assert formatter.equal_text([2.0**60], [2.0**60 + 2.0**8], 3).tolist() == [False]


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.tuples(st.integers(-30, 30), st.integers(-30, 30)), min_size=1, max_size=40),
    st.integers(0, 3),
)
def test_repeated_rows_are_the_rows_whose_text_repeats(steps, p):
    xy = np.cumsum(np.array(steps, dtype=float) * 10.0**-p / 7, axis=0) + 0.123
    text = [(decimal_text(x, p), decimal_text(y, p)) for x, y in xy]
    want = [j > 0 and text[j] == text[j - 1] for j in range(len(text))]
    assert formatter.repeated_rows(xy, p).tolist() == want
