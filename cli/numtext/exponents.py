"""Fields with an exponent or more than 15 digits: what repr, ``%.18e`` and ``%g`` write.

:func:`fields` finishes a block for :mod:`cli.numtext.parser` once the field ends,
starts and leading signs are known and checked: it accepts the block when every
byte left over is explained, else gives None, and never raises.

Decisions:

* A field is ``[+-]`` mantissa, then optionally ``[eE][+-]`` and 1 to 4
  exponent digits; the mantissa is digits with at most one ``.`` and at least
  one digit (``.5``, ``5.``, leading zeros).  Validation counts as in
  :mod:`cli.numtext.parser`: the bytes that are not digits, separators, dots or
  leading signs must be exactly one ``e`` or ``E`` per field that has one, and
  the sign just after it.
* Value: the mantissa's digits as ``M`` (up to 24 of them when the first ones
  are zeros, from one 24-byte window, :func:`cli.numtext.mantissas.wide_mantissas`) and
  ``e`` = exponent minus decimals, rounded by :func:`cli.numtext.powers.scale`.
* Whatever that cannot vouch for (a mantissa of more than 24 bytes, ``M`` of
  2^64 or more, near a halfway point, near overflow or underflow) is Python's
  ``float()`` of the field's bytes, one by one, spliced in.  If that is
  infinite (``1e999``) the block is None, so the row-by-row reader reports it.
  ``float()`` of a field costs about what ``np.loadtxt`` does, so even a block
  of such fields is no slower than the fallback.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .mantissas import TOP_MAX, Buffer, wide_mantissas
from .powers import scale

U8, U64 = np.uint8, np.uint64
_WINDOW = 24  # bytes of a mantissa read at once
_EXP_DIGITS = 4
_S63 = U64(63)


def fields(
    buf: Buffer,
    lo: int,
    ends: NDArray[np.int64],
    starts: NDArray[np.int64],
    sign: NDArray[np.bool_],
    neg: NDArray[np.bool_],
    dots: NDArray[np.int64],
    others: int,
) -> NDArray[np.float64] | None:
    """The numbers of the block at ``lo`` (1-D); ``others``: its bytes not yet explained.

    ``ends``, ``starts`` and ``dots`` are offsets from ``lo``; ``buf`` has at
    least 24 bytes before ``lo``.
    """
    b = buf.bytes[lo:]
    n = len(ends)
    e10 = np.zeros(n, np.int64)
    mend = ends
    if others:
        es = np.flatnonzero((b[: ends[-1]] | U8(32)) == 101)  # e or E
        ok = _exponents(b, ends, es, others, e10)
        if not ok:
            return None
        mend = ends.copy()
        mend[_fields_of(ends, es)] = es
    first = starts + sign
    length = mend - first  # the mantissa's bytes
    q = np.full(n, _WINDOW, np.int64)  # the dot's byte in the window; 24: none
    if len(dots):
        tok = _fields_of(ends, dots)
        if tok is None:
            return None  # two dots in a field
        if (dots >= mend[tok]).any():
            return None  # a dot in the exponent
        decimals = mend[tok] - dots - 1
        e10[tok] -= decimals
        q[tok] = _WINDOW - 1 - decimals
        length[tok] -= 1
    if int(length.min()) < 1:
        return None  # no digit: "-", ".", "e5"
    wide = length + (q < _WINDOW) > _WINDOW
    if wide.any():
        length = np.minimum(length, _WINDOW)
        q[wide] = _WINDOW
    m, top = wide_mantissas(buf, mend + (lo - _WINDOW), length, q)
    x, unsure = scale(m, e10)
    unsure |= wide | (top > TOP_MAX)
    if neg.any():
        bits = x.view(U64)
        bits |= neg.astype(U64) << _S63
    data = buf.data
    for k in np.flatnonzero(unsure).tolist():
        v = float(data[lo + int(starts[k]) : lo + int(ends[k])])
        if math.isinf(v):
            return None  # out of range: the slow path reports it
        x[k] = v
    return x


def _exponents(
    b: NDArray[np.uint8],
    ends: NDArray[np.int64],
    es: NDArray[np.int64],
    others: int,
    e10: NDArray[np.int64],
) -> bool:
    """Check the exponents at ``es`` and put their values in ``e10``; False if not plain."""
    if not len(es):
        return False
    tok = _fields_of(ends, es)
    if tok is None:
        return False  # two in a field
    after = b[es + 1]
    eneg = after == 45
    esign = eneg | (after == 43)
    if len(es) + int(np.count_nonzero(esign)) != others:
        return False  # another byte: a sign inside, a letter, ...
    end = ends[tok]
    digits = end - es - 1 - esign
    if int(digits.min()) < 1 or int(digits.max()) > _EXP_DIGITS:
        return False
    value = np.zeros(len(es), np.int64)
    for j in range(1, int(digits.max()) + 1):
        d = b[end - j].astype(np.int64) - 48
        value += np.where(digits >= j, d * 10 ** (j - 1), 0)
    e10[tok] = np.where(eneg, -value, value)
    return True


def _fields_of(ends: NDArray[np.int64], at: NDArray[np.int64]) -> NDArray[np.int64] | slice | None:
    """The field of each byte at ``at`` (none at an end), or None if two share one."""
    if len(at) == len(ends) and (at < ends).all() and (at[1:] > ends[:-1]).all():
        return slice(None)  # one in every field: the common case, no search
    tok = np.searchsorted(ends, at)
    if len(tok) > 1 and not (tok[1:] > tok[:-1]).all():
        return None
    return tok
