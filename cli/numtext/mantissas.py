"""The digits of many short decimal fields to integers, eight at a time, with numpy.

Each field is read from the 16 bytes that end where it ends (two little-endian
64-bit words, the low word first): the bytes before the field are masked off,
its dot (if any) is shifted out, and the digits, as nibbles with the first in
the low byte, become an integer with three multiply-shift steps per word
(pairs, then fours, then eights).  Callers check the field's shape: these
functions trust ``length`` (at most 15 digits, so the result is below 2^53 and
exact as a double) and the dot's place.  :func:`wide_mantissas` does the same
with 24 bytes (three words) and up to 24 digits, as a ``uint64``: exact when the
first word's digits are at most :data:`TOP_MAX`, which the caller checks.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

U8, U64 = np.uint8, np.uint64
_NIB = 0x0F0F0F0F0F0F0F0F


def _bytes(lo: int, hi: int) -> int:
    """The mask of bytes ``lo .. hi - 1`` of a little-endian word."""
    return ((1 << (8 * hi)) - 1) ^ ((1 << (8 * lo)) - 1)


# digit nibbles of the top k bytes of a word, k = 0..8
_TOP = [_NIB & _bytes(8 - k, 8) for k in range(9)]
# by the field's digit count L: the masks of the high word (its last 8 digits)
# and of the low word (the L - 8 before them)
_HIGH = np.array([_TOP[min(k, 8)] for k in range(17)], U64)
_LOW = np.array([_TOP[min(max(k - 8, 0), 8)] for k in range(17)], U64)
# by the dot's byte q in the 16-byte window (16: none): the bytes at or below it,
# of the high word and of the low word
_ALL = U64(_bytes(0, 8))
_BELOW_HIGH = np.array([_bytes(0, q - 7) if 8 <= q < 16 else 0 for q in range(17)], U64)
_BELOW_LOW = np.array([_bytes(0, min(q + 1, 8)) if q < 16 else 0 for q in range(17)], U64)
_STEPS = [
    (U64(10 * 2**8 + 1), U64(8), U64(0x00FF00FF00FF00FF)),
    (U64(100 * 2**16 + 1), U64(16), U64(0x0000FFFF0000FFFF)),
    (U64(10000 * 2**32 + 1), U64(32), None),
]
_S8, _S56 = U64(8), U64(56)
# 24-byte windows: word i (0: the lowest) of the masks by dot byte q and by digit count L
_BELOW3 = np.array(
    [
        [_bytes(0, min(max(q + 1 - 8 * i, 0), 8)) if q < 24 else 0 for q in range(25)]
        for i in range(3)
    ],
    U64,
)
_DIG3 = np.array(
    [[_TOP[min(max(k - 8 * (2 - i), 0), 8)] for k in range(25)] for i in range(3)], U64
)
TOP_MAX = 1843  # the first word's digits D: D * 10^16 + 10^16 - 1 < 1844 * 10^16 < 2^64


class Buffer:
    """Bytes seen as bytes and as the 16- and 24-byte windows starting at each offset."""

    def __init__(self, data: bytes):
        self.data = data
        self.bytes = np.frombuffer(data, U8)
        self.windows = np.ndarray((len(data) - 15,), "V16", buffer=data, strides=(1,))
        self.wide = np.ndarray((len(data) - 23,), "V24", buffer=data, strides=(1,))


def mantissas(
    buf: Buffer,
    at: NDArray[np.int64],
    length: NDArray[np.int64],
    dot: int | NDArray[np.int64] | None,
) -> NDArray[np.float64]:
    """The integer of each field's ``length`` digits, from the 16 bytes at ``at``.

    ``dot`` is the dot's byte in the window (16 or None: no dot), one for all
    fields or one per field.
    """
    w = buf.windows[at].view(U64).reshape(-1, 2)
    low, high = w[:, 0], w[:, 1]
    if dot is not None:
        # the bytes before the dot move up one, over it
        bh: NDArray[np.uint64] = np.asarray(_BELOW_HIGH[dot])
        bl: NDArray[np.uint64] = np.asarray(_BELOW_LOW[dot])
        if not isinstance(dot, int) or bh:
            high = (high & ~bh) | (((high << _S8) | (low >> _S56)) & bh)
        if isinstance(dot, int) and bl == _ALL:
            low = low << _S8
        else:
            low = (low & ~bl) | ((low << _S8) & bl)
    # the digits now end at the window's top; bytes before the field are masked off
    m = _eight(high & (U64(_NIB) if int(length.min()) >= 8 else _HIGH[length]))
    if int(length.max()) > 8:
        m += _eight(low & _LOW[length]) * U64(10**8)
    return m.astype(np.float64)


def _eight(v: NDArray[np.uint64]) -> NDArray[np.uint64]:
    """Eight digit nibbles (the first in the low byte) to their integer, in place."""
    for mul, shift, mask in _STEPS:
        v *= mul
        v >>= shift
        if mask is not None:
            v &= mask
    return v


def wide_mantissas(
    buf: Buffer, at: NDArray[np.int64], length: NDArray[np.int64], dot: NDArray[np.int64]
) -> tuple[NDArray[np.uint64], NDArray[np.uint64]]:
    """The integer of each field's ``length`` (1..24) digits from the 24 bytes at ``at``.

    ``dot`` is the dot's byte in the window per field (24: none).  Also the digits
    of the first word: the integer is exact (below 2^64) when they are at most
    :data:`TOP_MAX`.
    """
    w = buf.wide[at].view(U64).reshape(-1, 3).T.copy()
    words = _undot([w[0], w[1], w[2]], dot)
    low, high = int(length.min()), int(length.max())
    digits = []
    for i, word in enumerate(words):
        # word i holds the digits from 8 * (2 - i) to 8 * (3 - i) from the end
        first, last = (min(max(k - 8 * (2 - i), 0), 8) for k in (low, high))
        if last:
            digits.append(_eight(word & (_DIG3[i][length] if first < last else U64(_TOP[last]))))
        else:
            digits.append(np.zeros(len(word), U64))
    top, m = digits[0], digits[2]
    if high > 8:
        m += digits[1] * U64(10**8)
    if high > 16:
        m += top * U64(10**16)
    return m, top


def _undot(words: list[NDArray[np.uint64]], dot: NDArray[np.int64]) -> list[NDArray[np.uint64]]:
    """The three words with the bytes at or below the dot moved up one, over it.

    Per word: unchanged if no field's dot reaches it, all moved if every
    field's dot is above it, else by a mask per field.
    """
    low, high = int(dot.min()), int(dot.max())
    if low == 24:
        return words  # no dots
    out = []
    for i, word in enumerate(words):
        if high < 24 and high < 8 * i:
            out.append(word)
            continue
        moved = word << _S8
        if i:
            moved |= words[i - 1] >> _S56
        if high < 24 and low >= 8 * i + 7:
            out.append(moved)
            continue
        mask = _BELOW3[i][dot] if low < high else _BELOW3[i][low]
        out.append((word & ~mask) | (moved & mask))
    return out
