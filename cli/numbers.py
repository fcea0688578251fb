"""Fixed-point decimal text for arrays of floats, built with numpy, no call per number.

Notation: ``v`` the values ``(N, c)`` (``N`` rows of ``c`` fields), ``P`` the
precision (decimals kept), ``a = |v|``, ``n = floor(a)`` the integer part and
``r = rint((a - n) 10^P)`` the fraction digits as an integer; a *quad* is four
bytes of text held in one uint32.  Rows are often points ``p``.

The text of a number is ``format(v, f".{P}f")`` (correctly rounded, ties to
even, on the exact binary value), with trailing fraction zeros and a trailing
``.`` removed and ``-0`` written ``0``: :func:`format_number` is that reference,
one number at a time.  The array path splits ``a`` exactly into ``n + f`` and
rounds ``y = f 10^P``; that product is itself rounded (relative error <= 2^-53),
so the few products within ``y 2^-51`` of a half-integer, the values with
``a >= 2^52`` and the non-finite ones are formatted by :func:`format_number`
and spliced in.  Non-finite values come out as Python spells them (``nan``,
``inf``, ``-inf``); callers that need valid SVG or CSV check finiteness first.

Technique: every row is a fixed run of quads, digits looked up four at a time;
bytes a number does not use (leading and trailing zeros, the '.' of an integer,
a '+' sign) are NUL, and ``bytes.translate`` deletes them, so separators
and prefixes must not hold NUL bytes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

MAX_PRECISION = 17
_BLOCK = 1 << 15  # numbers per block: hides numpy's per-call cost, keeps temporaries small
_FAST_LIMIT = 2.0**52  # below it float division by 10^e and floor are exact on integers
_NEAR_HALF = 2.0**-51  # 4x the product's rounding error bound, 2^-53 relative

Bytes = NDArray[np.uint8]
Mask = NDArray[np.bool_]
Quads = NDArray[np.uint32]
Floats = NDArray[np.float64]


def _lookup(
    blank_lead: bool, blank_trail: bool, keep_last: bool = False, dot: bool = False
) -> Quads:
    """The text of 0000..9999 as quads (in memory order), some zeros blanked to NUL."""
    d = np.arange(10000)[:, None] // np.array([1000, 100, 10, 1]) % 10
    text = d + ord("0")
    nonzero = np.cumsum(d != 0, axis=1) > 0
    if blank_lead:
        text[~nonzero & ~(keep_last & (np.arange(4) == 3))] = 0
    if blank_trail:
        text[(np.cumsum((d != 0)[:, ::-1], axis=1) == 0)[:, ::-1]] = 0
    if dot:  # byte 0 is a leading zero of values below 1000: it becomes the '.'
        text[:, 0] = np.where(text[:, 1:].any(axis=1), ord("."), 0)
    out: Quads = text.astype(np.uint8).view(np.uint32).ravel()
    return out


class _Tables(NamedTuple):
    int_lead: Quads
    int_units: Quads
    frac: Quads
    frac_dot: Quads


@lru_cache(maxsize=1)
def _tables() -> _Tables:
    """The digit tables, built on first use (a few ms that start-up need not pay).

    Indexed by ``g + 10000 z``: ``z = 0`` the four digits in full, ``z = 1`` with
    the zeros blanked that no other digit needs (integers: no nonzero digit
    before them; fractions: none after).
    """
    full = _lookup(False, False)
    return _Tables(
        np.concatenate([full, _lookup(True, False)]),
        np.concatenate([full, _lookup(True, False, keep_last=True)]),
        np.concatenate([full, _lookup(False, True)]),
        np.concatenate([_lookup(False, False, dot=True), _lookup(False, True, dot=True)]),
    )


_MINUS = np.frombuffer(b"-\0\0\0", dtype=np.uint32)[0]


def format_number(x: float, precision: int) -> str:
    """One number as text: the exact reference the array path must equal.

    >>> format_number(0.125, 2), format_number(-1e-9, 3), format_number(2.50, 3)
    ('0.12', '0', '2.5')
    """
    text = format(float(x), f".{precision}f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def default_precision(extent: float) -> int:
    """Fewest decimals whose rounding loses at most 1e-4 of ``extent``.

    The smallest ``P`` with ``0.5 10^-P <= 1e-4 extent`` (decided exactly on the
    binary value), clamped to ``[0, 17]``; ``extent = 0`` gives 17.

    >>> default_precision(100.0), default_precision(0.5), default_precision(1e9)
    (2, 4, 0)
    """
    if not np.isfinite(extent) or extent < 0:
        raise ValueError(f"`extent` must be a finite number >= 0, got {extent!r}")
    from fractions import Fraction  # only here: it costs start-up (decimal)

    exact = Fraction(float(extent))
    for p in range(MAX_PRECISION + 1):
        if exact * 10**p >= 5000:
            return p
    return MAX_PRECISION


def format_rows(
    values: ArrayLike,
    precision: int | Sequence[int],
    seps: Sequence[bytes],
    prefix: bytes | Bytes = b"",
    *,
    keep: ArrayLike | None = None,
) -> bytes:
    """Rows of numbers as text: ``prefix + f(v0) + seps[0] + ... + f(v_c-1) + seps[c-1]``.

    Parameters
    ----------
    values : (N, c) array_like of float
    precision : int or c ints
        Decimals ``P`` in ``[0, 17]``, for every column or per column; trailing
        zeros are trimmed.
    seps : c bytes
        The bytes written after each field (no NUL bytes).
    prefix : bytes or (N, L) uint8 array
        Written at the start of every row; an array gives each row its own.
    keep : (N, c) bool array_like, optional
        Fields to write; a dropped field loses its separator too.

    Examples
    --------
    >>> format_rows([[1.5, -2.0], [0.25, 1e-9]], 1, [b",", b"\\n"])
    b'1.5,-2\\n0.2,0\\n'
    >>> format_rows([[1, 2, 3]], 0, [b",", b" ", b""], b"Q", keep=[[True, False, True]])
    b'Q1,3'
    >>> format_rows([[1 / 3, 2 / 3]], [1, 3], [b" ", b""])
    b'0.3 0.667'
    """
    v, digits, keep_arr, prefix_arr = _checked(values, precision, seps, prefix, keep)
    groups = [(p, [j for j, d in enumerate(digits) if d == p]) for p in sorted(set(digits))]
    pieces: list[bytes | bytearray] = []
    step = max(1, _BLOCK // max(1, v.shape[1]))
    for lo in range(0, len(v), step):
        hi = lo + step
        block = _Block(v[lo:hi], digits, groups, tuple(seps))
        block_keep = None if keep_arr is None else keep_arr[lo:hi]
        block_prefix = prefix_arr if prefix_arr.shape[0] == 1 else prefix_arr[lo:hi]
        pieces.append(_block(block, block_prefix, block_keep))
    return b"".join(pieces)


def _checked(
    values: ArrayLike,
    precision: int | Sequence[int],
    seps: Sequence[bytes],
    prefix: bytes | Bytes,
    keep: ArrayLike | None,
) -> tuple[Floats, tuple[int, ...], Mask | None, Bytes]:
    """Validate at the door; everything after trusts these shapes."""
    v = np.asarray(values, dtype=np.float64)
    if v.ndim != 2:
        raise ValueError(f"`values` must be a 2-D (N, c) array, got shape {v.shape}")
    digits = _precisions(precision, v.shape[1])
    if len(seps) != v.shape[1] or not all(isinstance(s, bytes) and 0 not in s for s in seps):
        raise ValueError(f"`seps` must be {v.shape[1]} bytes without NUL, got {seps!r}")
    prefix_arr = np.asarray(prefix)
    if isinstance(prefix, bytes):
        prefix_arr = np.frombuffer(prefix, dtype=np.uint8)[None, :]
    elif prefix_arr.dtype != np.uint8 or prefix_arr.ndim != 2 or len(prefix_arr) != len(v):
        raise ValueError(f"`prefix` must be bytes or an (N, L) uint8 array, got {prefix!r}")
    if (prefix_arr == 0).any():
        raise ValueError("`prefix` must not hold NUL bytes")
    keep_arr = None if keep is None else np.asarray(keep, dtype=bool)
    if keep_arr is not None and keep_arr.shape != v.shape:
        raise ValueError(f"`keep` must have the shape {v.shape} of `values`, got {keep_arr.shape}")
    return v, digits, keep_arr, prefix_arr


def _precisions(precision: int | Sequence[int], columns: int) -> tuple[int, ...]:
    """Decimals per column, each an int in [0, 17]."""
    digits: tuple[object, ...] = (precision,) * columns
    if isinstance(precision, Sequence | np.ndarray):
        digits = tuple(precision)
    out = []
    for p in digits:
        if isinstance(p, bool) or not isinstance(p, int | np.integer):
            raise ValueError(f"`precision` must be an int or {columns} ints, got {precision!r}")
        if not 0 <= p <= MAX_PRECISION:
            raise ValueError(f"`precision` must be in [0, {MAX_PRECISION}], got {p}")
        out.append(int(p))
    if len(out) != columns:
        raise ValueError(f"`precision` must be an int or {columns} ints, got {precision!r}")
    return tuple(out)


class _Block(NamedTuple):
    v: Floats  # (N, c) values
    digits: tuple[int, ...]  # decimals per column
    groups: list[tuple[int, list[int]]]  # columns by precision
    seps: tuple[bytes, ...]


@dataclass(frozen=True)
class _Layout:
    """A field's quads: ``[sign, integer digits...][., fraction digits..., separator]``.

    The sign and the '.' sit in bytes that are always leading zeros of their
    quad; each separator takes the last bytes of the tail, past the digits.
    """

    precision: int
    int_quads: int
    spans: tuple[tuple[int, int, int], ...]  # per tail quad: first, last digit, zeros after
    seps: Quads  # (c, tail quads), OR-ed into the tail quads of each column


@lru_cache(maxsize=256)
def _layout(width: int, precision: int, seps: tuple[bytes, ...]) -> _Layout:
    dot = 1 if precision else 0
    tail = (dot + precision + max(map(len, seps), default=0) + 3) // 4
    sep_bytes = b"".join(bytes(4 * tail - len(s)) + s for s in seps)
    spans = tuple(
        (max(4 * j, 1), min(4 * j + 3, precision), 4 * j + 3 - min(4 * j + 3, precision))
        for j in range(tail)
    )
    sep_quads = np.frombuffer(sep_bytes, dtype=np.uint32).reshape(len(seps), tail)
    return _Layout(precision, (width + 4) // 4, spans, sep_quads)


def _split(x: Floats, precision: int) -> tuple[Floats, Floats, Mask, Mask]:
    """Integer part ``n`` and fraction digits ``r`` (integral floats), sign, fallback."""
    a = np.abs(x)
    ok = a < _FAST_LIMIT  # False for NaN and inf too
    a = np.where(ok, a, 0.0)
    n = np.floor(a)
    y = a - n  # exact
    y *= 10.0**precision  # rounded
    r = np.rint(y)
    # |y - r| + y 2^-51 >= 1/2 flags the products too near a half-integer (``a`` reused)
    np.abs(np.subtract(y, r, out=a), out=a)
    y *= _NEAR_HALF
    a += y
    fallback = (a >= 0.5) | ~ok
    carry = r == 10.0**precision
    r[carry | fallback] = 0.0  # keeps every later digit group exact and in range
    n += carry
    return n, r, (x < 0) & (n + r > 0), fallback


def _int_quads(n: Floats, count: int) -> list[Quads]:
    """Integer digits, right aligned, leading zeros blank (a lone 0 stays)."""
    out: list[Quads] = []
    blank = np.full(n.shape, 10000, dtype=np.int32)  # no nonzero digit yet: second table half
    for j in range(count):
        e = 4 * (count - 1 - j)
        g = np.floor(n / 10.0**e) if e else n
        if j:
            g = g - 10000.0 * np.floor(g / 10000.0)
        gi = g.astype(np.int32)
        table = _tables().int_units if j == count - 1 else _tables().int_lead
        out.append(np.take(table, gi + blank))
        if j < count - 1:
            blank *= gi == 0
    return out


def _tail_quads(r: Floats, lay: _Layout) -> list[Quads]:
    """'.', fraction digits and separator; trailing zeros (and a lone '.') blank."""
    p = lay.precision
    out: list[Quads] = []
    blank = np.full(r.shape, 10000, dtype=np.int32)  # no nonzero digit after this quad
    for j in range(len(lay.spans) - 1, -1, -1):
        lo, hi, pad = lay.spans[j]
        if lo > hi:
            out.append(np.broadcast_to(lay.seps[:, j], r.shape))
            continue
        g = np.floor(r / 10.0 ** (p - hi)) if p > hi else r
        if lo > 1:
            g = g - 10.0 ** (hi - lo + 1) * np.floor(g / 10.0 ** (hi - lo + 1))
        gi = (g * 10.0**pad if pad else g).astype(np.int32)
        quad = np.take(_tables().frac_dot if j == 0 else _tables().frac, gi + blank)
        out.append(quad | lay.seps[:, j] if lay.seps[:, j].any() else quad)
        if j:
            blank *= gi == 0
    return out[::-1]


def _block(b: _Block, prefix: Bytes, keep: Mask | None) -> bytes | bytearray:
    """Text of a block of rows: a quad matrix, its NUL bytes squeezed out."""
    rows, columns = b.v.shape
    parts = [_group_quads(b.v[:, cols], p, tuple(b.seps[j] for j in cols)) for p, cols in b.groups]
    width = [0] * columns
    for (_, cols), (quads, _) in zip(b.groups, parts, strict=True):
        for j in cols:
            width[j] = len(quads)
    lead = (prefix.shape[1] + 3) // 4
    raw = bytearray(4 * rows * (lead + sum(width)))  # squeezed in place, without a copy
    text = np.frombuffer(raw, dtype=np.uint32).reshape(rows, lead + sum(width))
    chars = text.view(np.uint8)
    chars[:, 4 * lead - prefix.shape[1] : 4 * lead] = prefix
    start = [lead + sum(width[:j]) for j in range(columns)]
    odd = np.zeros((rows, columns), dtype=bool)
    for (_, cols), (quads, fallback) in zip(b.groups, parts, strict=True):
        kept = None if keep is None else keep[:, cols]
        for j, q in enumerate(quads):
            q = q if kept is None else q * kept
            if len(cols) == columns:  # one precision: a strided slice takes every column
                text[:, lead + j :: len(quads)] = q
            else:
                for k, col in enumerate(cols):
                    text[:, start[col] + j] = q[:, k]
        odd[:, cols] = fallback if kept is None else fallback & kept
    if odd.any():  # rare: only then find the rows
        return _spliced(text, odd.sum(axis=1) > 0, b, prefix, keep)
    return raw.translate(None, b"\0")


def _group_quads(v: Floats, precision: int, seps: tuple[bytes, ...]) -> tuple[list[Quads], Mask]:
    """The quads ``(N, k)`` of columns sharing a precision, and their fallback fields."""
    n, r, negative, fallback = _split(v, precision)
    lay = _layout(len(str(int(n.max(initial=0)))), precision, seps)
    quads = _int_quads(n, lay.int_quads) + _tail_quads(r, lay)
    quads[0] = quads[0] | np.multiply(negative, _MINUS, dtype=np.uint32)
    return quads, fallback


def _spliced(text: Quads, fallback: Mask, b: _Block, prefix: Bytes, keep: Mask | None) -> bytes:
    """The block's text with its rare fallback rows formatted exactly."""
    text[fallback] = 0
    chars = text.view(np.uint8)
    length = np.count_nonzero(chars, axis=1)
    starts = np.cumsum(length) - length
    base = chars.tobytes().translate(None, b"\0")
    pieces: list[bytes] = []
    done = 0
    for i in np.flatnonzero(fallback):
        kept = range(b.v.shape[1]) if keep is None else np.flatnonzero(keep[i])
        row = prefix[0 if len(prefix) == 1 else i].tobytes() + b"".join(
            format_number(b.v[i, j], b.digits[j]).encode() + b.seps[j] for j in kept
        )
        pieces += [base[done : starts[i]], row]
        done = int(starts[i])
    pieces.append(base[done:])
    return b"".join(pieces)
