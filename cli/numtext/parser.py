"""All-numeric text tables parsed at once with numpy, exactly as ``float()`` would.

:func:`parse` takes the body of a table (the bytes from its first data row on)
and gives its numbers as ``(rows, ncols)`` float64, or None when the body is
anything but the plain shape below; the caller then takes a slower path, which
also finds and reports any error.  So this module never raises on bad input and
needs no error messages: it accepts only what it parses exactly right.

Decisions:

* The shape: LF or CRLF line ends, the same on every line (no other CR);
  fields separated by exactly one delimiter byte (one space for a whitespace
  table), ``ncols`` on every line; no blank or comment lines, no spaces around
  fields; whitespace after the last row is ignored.  A field is ``[+-]``
  digits with an optional ``.`` (``.5`` and ``5.`` too), here no exponent and
  at most 15 digits in all; a block with longer fields or exponents (repr,
  ``%.18e``, ``%g``) is :mod:`cli.numtext.exponents`'s, once its separators and signs check.
* Any mix of decimal counts and integers is exact; the common case is the
  fast one: per block of rows (:data:`BLOCK` bytes, cut at a line end) every
  field with the decimals of the first (fixed-point output), or no dots.
* Exactness: a field is the integer ``M`` of its digits over ``10^F``.  With
  at most 15 digits ``M < 2^53`` and ``F <= 15``, so both are exact doubles and
  one IEEE division rounds ``M / 10^F`` correctly, to the double ``float()``
  gives; the sign is then set (``-0`` is ``-0.0``, as ``float("-0")``).
* Validation counts: the non-digit bytes of a block must be exactly its
  separators, its dots and the signs that start fields, each where expected.

Technique: a block's arrays stay in the cache.  In a fixed-point block the
dots give the field ends (each ``F + 1`` bytes on), else the separators do,
and the dots are matched to fields; :mod:`cli.numtext.mantissas` turns each field's
last 16 bytes into the integer of its digits.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .mantissas import Buffer, mantissas

BLOCK = 1 << 19  # bytes per block
_LONGEST = 4 * BLOCK  # bytes of a block at most: past that (one line that long), not plain
_DIGITS = 15  # most digits in a field: M < 10^15 < 2^53
_PAD = 24  # bytes read before a field's end

U8, U64 = np.uint8, np.uint64
_POW10 = np.array([float(10**k) for k in range(_DIGITS + 1)])
_S63 = U64(63)


def parse(data: bytes, start: int, delim: str | None, ncols: int) -> NDArray[np.float64] | None:
    """The table in ``data[start:]`` as ``(rows, ncols)``, or None if it is not plain."""
    end = len(data)
    while end > start and data[end - 1] in b" \t\r\n":
        end -= 1
    if end == start:
        return None
    # CRLF or LF line ends, the same on every line (a CR anywhere else gives None)
    newline = b"\r\n" if data.find(b"\r", start, end) >= 0 else b"\n"
    sep = ord(delim or " ")
    whole = Buffer(data) if end - start > max(BLOCK, _PAD) else None
    blocks = []
    lo = start
    while lo < end:
        hi = data.find(b"\n", min(lo + BLOCK, end), end) + 1
        if whole is not None and lo >= _PAD and hi:
            block = _block(whole, lo, hi, sep, ncols, len(newline))
        else:
            # the first bytes (no 24 before them) or the last line (no newline): a copy
            stop = hi or end
            copy = Buffer(bytes(_PAD) + data[lo:stop] + (b"" if hi else newline))
            block = _block(copy, _PAD, len(copy.data), sep, ncols, len(newline))
        if block is None:
            return None
        blocks.append(block)
        lo = hi or end
    return np.concatenate(blocks) if len(blocks) > 1 else blocks[0]


def giant(data: bytes, start: int) -> bool:
    """Whether ``data[start:]`` has a line of megabytes: then no table here is plain.

    Such a line (one huge field, say) would make the vectorised parsers'
    per-byte arrays many times the input; the caller reads it as text instead.
    """
    lo, end = start, len(data)
    while lo < end:
        hi = data.find(b"\n", min(lo + BLOCK, end), end)
        hi = end if hi < 0 else hi + 1
        if hi - lo > _LONGEST:
            return True
        lo = hi
    return False


def _block(
    buf: Buffer, lo: int, hi: int, sep: int, ncols: int, newline: int
) -> NDArray[np.float64] | None:
    """Lines ``lo .. hi - 1`` of ``buf``, or None; ``newline`` is 1 for LF, 2 for CRLF.

    First as fixed-point (one count of decimals, from the first field), then field by field.
    """
    dots = np.flatnonzero(buf.bytes[lo:hi] == 46)
    frac = _decimals(buf, lo, dots)
    x = None if frac is None else _fields(buf, lo, hi, sep, ncols, newline, dots, frac)
    return _fields(buf, lo, hi, sep, ncols, newline, dots, None) if x is None else x


def _fields(
    buf: Buffer,
    lo: int,
    hi: int,
    sep: int,
    ncols: int,
    newline: int,
    dots: NDArray[np.int64],
    frac: int | None,
) -> NDArray[np.float64] | None:
    """The block's numbers; ``frac``: every field has a dot and that many digits after it."""
    b = buf.bytes[lo:hi]
    line_end = 10 if newline == 1 else 13  # the byte that ends a line's last field
    if frac is not None:
        ends = dots + (frac + 1)  # every field ends F digits after its dot, if the rest checks
    else:
        ends = np.flatnonzero((b == line_end) | (b == sep))
    n = len(ends)
    if not n or n % ncols or ends[-1] != len(b) - newline:
        return None
    seps = b[ends].reshape(-1, ncols)
    if not ((seps[:, -1] == line_end).all() and (seps[:, :-1] == sep).all()):
        return None
    starts = np.empty(n, np.int64)
    starts[0] = 0
    np.add(ends[:-1], 1, out=starts[1:])
    if newline == 2:
        if not (b[ends[ncols - 1 :: ncols] + 1] == 10).all():
            return None
        starts[ncols::ncols] += 1  # past the LF too
    first = b[starts]
    neg = first == 45
    sign = neg | (first == 43)
    signs = np.count_nonzero(sign)
    lfs = n // ncols if newline == 2 else 0
    others = int(np.count_nonzero((b - U8(48)) > 9) - (n + lfs + len(dots) + signs))
    if others and frac is not None:
        return None  # another non-digit: a second dot, a sign inside, an exponent, ...
    if others:
        from . import exponents  # exponents and long mantissas only

        x = exponents.fields(buf, lo, ends, starts, sign, neg, dots, others)
        return None if x is None else x.reshape(-1, ncols)
    # L, the digits of each field, and where its dot is in the window of its last 16 bytes
    length = ends - starts
    if signs:
        length -= sign
    dot: int | NDArray[np.int64] | None = None
    if frac is not None:
        dot = 15 - frac
        length -= 1
        if (dots < starts + sign).any():
            return None  # the dot of another field
    elif len(dots) == n and (dots < ends).all() and (dots[1:] > ends[:-1]).all():
        decimals = ends - dots - 1  # a dot in every field
        dot = 15 - decimals
        length -= 1
    elif len(dots):
        tok = np.searchsorted(ends, dots)
        if len(tok) > 1 and not (tok[1:] > tok[:-1]).all():
            return None  # two dots in a field
        decimals = np.zeros(n, np.int64)
        decimals[tok] = ends[tok] - dots - 1
        dot = np.full(n, 16, np.int64)  # 16: no dot
        dot[tok] = 15 - decimals[tok]
        length[tok] -= 1
    if int(length.min()) < 1:
        return None
    if int(length.max()) > _DIGITS:
        if frac is not None:
            return None
        from . import exponents

        x = exponents.fields(buf, lo, ends, starts, sign, neg, dots, 0)
        return None if x is None else x.reshape(-1, ncols)
    x = mantissas(buf, ends + (lo - 16), length, dot)
    if frac:
        x /= float(10**frac)
    elif frac is None and len(dots):
        x /= _POW10[decimals]
    if signs:
        bits = x.view(U64)
        bits |= neg.astype(U64) << _S63
    return x.reshape(-1, ncols)


def _decimals(buf: Buffer, lo: int, dots: NDArray[np.int64]) -> int | None:
    """The digits after the first dot, if every field could have that many; else None."""
    if not len(dots):
        return None
    after = k = lo + int(dots[0]) + 1
    while 48 <= buf.data[k] <= 57:
        k += 1
    return k - after
