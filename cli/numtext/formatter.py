"""Fixed-point decimal text for arrays of floats, built with numpy, no call per number.

Notation: ``v`` the values ``(N, c)`` (``N`` rows of ``c`` fields), ``P`` the
precision (decimals kept), ``a = |v|``, ``n = floor(a)`` the integer part and
``r = rint((a - n) 10^P)`` the fraction digits as an integer.

The text of a number is ``format(v, f".{P}f")`` (correctly rounded, ties to
even, on the exact binary value), with trailing fraction zeros and a trailing
``.`` removed and ``-0`` written ``0``: :func:`format_number` is that reference,
one number at a time.  The array path splits ``a`` exactly into ``n + f`` and
rounds ``y = f 10^P``; that product is itself rounded (relative error <= 2^-53),
so the few products within ``y 2^-51`` of a half-integer, the values with
``a >= 2^52`` and the non-finite ones are formatted by :func:`format_number`
and spliced in.  Non-finite values come out as Python spells them (``nan``,
``inf``, ``-inf``); callers that need valid SVG or CSV check finiteness first.

Technique: rows go in blocks of ``BLOCK`` numbers (large enough to hide
numpy's cost per call, small enough for the cache); a block is a matrix of
fixed-size slots of text with NUL bytes where a number has no character
(:mod:`cli.numtext.blocks`: one lookup per four bytes from
:mod:`cli.numtext.quads`), and ``bytes.translate`` deletes the NULs, so separators
and prefixes must not hold NUL bytes.  The rare cases are found with one
reduction per block (a maximum), so a block without them pays no mask.
:func:`row_chunks` gives the text block by block, and :class:`Formatter`
formats rows made piece by piece, so that a large output is never held
whole.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import blocks, quads

MAX_PRECISION = 17
BLOCK = 1 << 16  # numbers per block: measured best of 2^12..2^17 (2 MB of temporaries)

Bytes = NDArray[np.uint8]
Mask = NDArray[np.bool_]
Quads = NDArray[np.uint32]
Floats = NDArray[np.float64]


def format_number(x: float, precision: int) -> str:
    """One number as text: the exact reference the array path must equal.

    >>> format_number(0.125, 2), format_number(-1e-9, 3), format_number(2.50, 3)
    ('0.12', '0', '2.5')
    """
    text = format(float(x), f".{precision}f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def default_precision(size: float) -> int:
    """Fewest decimals whose rounding loses at most 1e-4 of ``size``.

    The smallest ``P`` with ``0.5 10^-P <= 1e-4 size`` (decided exactly on the
    binary value), clamped to ``[0, 17]``; ``size = 0`` gives 17.

    >>> default_precision(100.0), default_precision(0.5), default_precision(1e9)
    (2, 4, 0)
    """
    if not np.isfinite(size) or size < 0:
        raise ValueError(f"`size` must be a finite number >= 0, got {size!r}")
    for p, least in enumerate(_LEAST):
        if size >= least:
            return p
    return MAX_PRECISION


def default_precisions(sizes: ArrayLike) -> NDArray[np.intp]:
    """:func:`default_precision` of every size at once (finite sizes >= 0, not checked).

    >>> default_precisions([100.0, 0.5, 1e9, 0.0]).tolist()
    [2, 4, 0, 17]
    """
    s = np.asarray(sizes, dtype=np.float64).reshape(-1, 1)
    counts: NDArray[np.intp] = np.count_nonzero(s < np.array(_LEAST), axis=1)
    return np.minimum(counts, MAX_PRECISION)


def _least_sizes() -> tuple[float, ...]:
    """``P``'s least size: the least double ``x`` with ``x 10^P >= 5000``, exactly.

    ``size >= least[P]`` is then ``size 10^P >= 5000`` on the binary value, a
    comparison of doubles in place of one of integers of 60 digits."""
    out = []
    for p in range(MAX_PRECISION + 1):
        x = 5000 / 10**p  # correctly rounded: at most one step below
        num, den = x.as_integer_ratio()
        if num * 10**p < 5000 * den:
            x = math.nextafter(x, math.inf)
        out.append(x)
    return tuple(out)


_LEAST = _least_sizes()


def equal_text(a: ArrayLike, b: ArrayLike, precision: int) -> Mask:
    """Elementwise: is ``format_number(a, P) == format_number(b, P)``?

    Decided on ``rint(v 10^P)``; where the product is too close to a tie (or too
    large) for its own rounding to be trusted, on the text itself.

    >>> equal_text([0.125, 1.0, -0.0001], [0.12, 1.04, 0.0], 2).tolist()
    [True, False, True]
    """
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    scale = 10.0**precision
    ya, yb = a * scale, b * scale
    same: Mask = np.rint(ya) == np.rint(yb)
    unsure = np.zeros(same.shape, dtype=bool)
    for y in (ya, yb):
        # the product's relative error is at most 2^-53: within that of a half, the text decides
        unsure |= np.abs(np.abs(y - np.rint(y)) - 0.5) <= 2.0**-50 * np.abs(y)
        unsure |= ~(np.abs(y) < 2.0**52)
    for i in np.flatnonzero(unsure).tolist():
        same[i] = format_number(a[i], precision) == format_number(b[i], precision)
    return same


def repeated_rows(xy: ArrayLike, precision: int) -> Mask:
    """Rows ``(N, 2)`` whose text at ``P`` decimals is that of the row before: ``(N,)`` bools.

    >>> repeated_rows([[0, 0], [0.0004, 0], [0.001, 0], [0.001, 0]], 3).tolist()
    [False, True, False, True]
    """
    v = np.asarray(xy, dtype=np.float64)
    out = np.zeros(len(v), dtype=bool)
    # only rows closer than a unit of the last decimal can print the same (a margin for
    # 10^-P itself and the differences being rounded)
    step = 10.0**-precision * (1 + 1e-9)
    for lo in range(1, len(v), BLOCK):  # in blocks: no temporary as large as the table
        hi = min(lo + BLOCK, len(v))
        near = np.abs(v[lo:hi, 0] - v[lo - 1 : hi - 1, 0]) <= step
        near &= np.abs(v[lo:hi, 1] - v[lo - 1 : hi - 1, 1]) <= step
        k = np.flatnonzero(near) + lo
        if len(k):
            same = equal_text(v[k, 0], v[k - 1, 0], precision)
            same &= equal_text(v[k, 1], v[k - 1, 1], precision)
            out[k[same]] = True
    return out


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
    return b"".join(row_chunks(values, precision, seps, prefix, keep=keep))


def row_chunks(
    values: ArrayLike,
    precision: int | Sequence[int],
    seps: Sequence[bytes],
    prefix: bytes | Bytes = b"",
    *,
    keep: ArrayLike | None = None,
) -> Iterator[bytes | bytearray]:
    """:func:`format_rows` as consecutive pieces of whole rows (checked now, formatted lazily).

    >>> [bytes(b) for b in row_chunks([[1.0], [2.0]], 0, [b";"])]
    [b'1;2;']
    """
    v, places, keep_arr, prefix_arr = _validated(values, precision, seps, prefix, keep)
    return Formatter(places, seps)._chunks(v, prefix_arr, keep_arr)


class Formatter:
    """Rows of ``c`` numbers formatted piece after piece, sharing buffers and tables.

    For callers that make their rows in pieces, to hold no large table of
    values.  The text equals :func:`format_rows` of each piece.

    >>> f = Formatter(1, [b",", b"\\n"])
    >>> f.text([[1.25, 2.0]]) + f.text([[3.0, -0.5]], b">")
    b'1.2,2\\n>3,-0.5\\n'
    """

    def __init__(self, precision: int | Sequence[int], seps: Sequence[bytes]):
        if not all(isinstance(s, bytes) and 0 not in s for s in seps):
            raise ValueError(f"`seps` must be bytes without NUL, got {seps!r}")
        self.places = _precisions(precision, len(seps))
        self.seps = tuple(seps)
        self.groups = tuple(
            (p, tuple(j for j, d in enumerate(self.places) if d == p))
            for p in sorted(set(self.places))
        )
        self._work = quads.Work()

    def text(
        self, values: ArrayLike, prefix: bytes | Bytes = b"", keep: ArrayLike | None = None
    ) -> bytes:
        """The text of some rows, as :func:`format_rows` with this precision and these seps."""
        v = np.asarray(values, dtype=np.float64)
        if v.ndim == 2 and v.shape[1] != len(self.seps):
            raise ValueError(f"`values` must have {len(self.seps)} columns, got shape {v.shape}")
        v, _, keep_arr, prefix_arr = _validated(v, self.places, self.seps, prefix, keep)
        return b"".join(self._chunks(v, prefix_arr, keep_arr))

    def _chunks(self, v: Floats, prefix: Bytes, keep: Mask | None) -> Iterator[bytes | bytearray]:
        step = max(1, BLOCK // max(1, v.shape[1]))
        for lo in range(0, len(v), step):
            hi = lo + step
            block = blocks.Block(v[lo:hi], self.places, self.groups, self.seps)
            block_keep = None if keep is None else keep[lo:hi]
            block_prefix = prefix if prefix.shape[0] == 1 else prefix[lo:hi]
            head, raw, text, odd = blocks.quad_matrix(block, block_prefix, block_keep,
                                                         self._work)  # fmt: skip
            if odd is None:
                if head:
                    yield head
                yield raw.translate(None, b"\0")
            else:  # rare: only then find the rows
                yield _spliced(raw, text, odd, block, block_prefix, block_keep)


def _validated(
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
    places = _precisions(precision, v.shape[1])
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
    return v, places, keep_arr, prefix_arr


def _precisions(precision: int | Sequence[int], columns: int) -> tuple[int, ...]:
    """Decimals per column, each an int in [0, 17]."""
    given: tuple[object, ...] = (precision,) * columns
    if isinstance(precision, Sequence | np.ndarray):
        given = tuple(precision)
    out = []
    for p in given:
        if isinstance(p, bool) or not isinstance(p, int | np.integer):
            raise ValueError(f"`precision` must be an int or {columns} ints, got {precision!r}")
        if not 0 <= p <= MAX_PRECISION:
            raise ValueError(f"`precision` must be in [0, {MAX_PRECISION}], got {p}")
        out.append(int(p))
    if len(out) != columns:
        raise ValueError(f"`precision` must be an int or {columns} ints, got {precision!r}")
    return tuple(out)


def _spliced(
    raw: bytearray, text: Quads, fallback: Mask, b: blocks.Block, prefix: Bytes,
    keep: Mask | None,
) -> bytes:  # fmt: skip
    """The block's text with its rare fallback rows formatted exactly.

    The rows are blanked, the NULs squeezed out once, and each row's exact text
    spliced in where the characters before it end (counted run by run).
    """
    text[fallback] = 0
    flat = text.view(np.uint8).reshape(-1)
    width = 4 * text.shape[1]
    base = raw.translate(None, b"\0")
    pieces: list[bytes | bytearray] = []
    done = count = placed = 0  # bytes of `flat` counted, characters in them, characters placed
    for i in np.flatnonzero(fallback).tolist():
        count += int(np.count_nonzero(flat[done : i * width]))
        done = i * width
        kept = range(b.v.shape[1]) if keep is None else np.flatnonzero(keep[i])
        row = prefix[0 if len(prefix) == 1 else i].tobytes() + b"".join(
            format_number(b.v[i, j], b.places[j]).encode() + b.seps[j] for j in kept
        )
        pieces += [base[placed:count], row]
        placed = count
    pieces.append(base[placed:])
    return b"".join(pieces)
