"""The position lists of a JSON text, parsed at once: ``[[x, y, ...], ...]`` to arrays.

A GeoJSON collection is mostly numbers, and ``json.loads`` makes a Python
float of each and a list of each position, only for them to become arrays.
:func:`split` instead finds every *position list* (an array of arrays of
numbers, each with the same count, at least 2) in the bytes, parses all their
numbers as one table with :mod:`cli.numtext.parser`, and gives the text with
each such list replaced by ``NaN``, so that ``json.loads`` of that skeleton
makes only the rest.  :func:`hook` is its ``parse_constant``: each ``NaN`` of
the skeleton becomes, in document order, the :class:`Parsed` of its list.

Decisions:

* Sound or nothing: lists are replaced only when their text is JSON that
  ``json.loads`` reads as the same floats: the JSON number grammar (no ``.5``,
  ``5.``, ``05``, ``+5``; no space inside a number), finite, no field longer
  than :data:`_LONGEST` bytes (Python refuses integers of thousands of
  digits), and ``-0`` read as 0 (an integer, as ``json.loads`` reads it).  A
  list with anything but numbers in it (a string, ``true``) or positions of
  different lengths is left in the skeleton, for ``json.loads``; a text with
  ``NaN`` anywhere, or with any list of numbers that breaks those rules,
  gives None: the caller parses it all with ``json.loads`` (a valid
  collection keeps its fast path; a broken one is the slow path's to report).
* Where a list stands is not known here: a :class:`Parsed` left unread by the
  readers (a position list among a Feature's properties, say), or any error
  of a reader, makes the caller read the input again without :func:`split`
  (:func:`cli.read.read_input`), so what a reader sees and says is what
  ``json.loads`` alone would give.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from spline.points import MAX_COORDINATE

from ..numtext import parser
from .model import Array

_PLACE = b"NaN"
_LONGEST = 1000  # bytes of a number at most
_WS = b" \t\n\r"
_NUMBER = b"0123456789.eE+-"
_ALLOWED = _WS + _NUMBER + b"[],"
_OPEN, _CLOSE, _COMMA, _LF = ord("["), ord("]"), ord(","), ord("\n")


def _translation(classes: dict[bytes, int]) -> bytes:
    """A ``bytes.translate`` table giving each byte its class (0 for the rest)."""
    t = bytearray(256)
    for chars, c in classes.items():
        for ch in chars:
            t[ch] = c
    return bytes(t)


def _classes(data: bytes, table: bytes) -> NDArray[np.uint8]:
    return np.frombuffer(data.translate(table), dtype=np.uint8)


_STEPS = _translation({b"[{": 1, b"]}": 255, b'"': 2})  # as int8: +1, -1, and a quote
_SPACES = _translation({_WS: 1, _NUMBER: 2})


@dataclass(eq=False)
class Parsed:
    """A position list parsed at once, standing in the JSON value for ``[[x, y, ...], ...]``."""

    array: Array  # (n, numbers per position)
    read: bool = False
    beyond: bool = False  # an x or y beyond the library's range (MAX_COORDINATE)


def structure(data: bytes) -> tuple[NDArray[np.int64], NDArray[np.int8]]:
    """Offsets of the brackets and braces outside strings, and their steps (+1 open, -1 close)."""
    steps = _classes(data, _STEPS).view(np.int8)
    pos = np.flatnonzero(steps)
    step = steps[pos]
    quote = step == 2
    if not quote.any():
        return pos, step
    a = np.frombuffer(data, dtype=np.uint8)
    at = np.flatnonzero(quote)
    for i in at[a[np.maximum(pos[at] - 1, 0)] == ord("\\")]:  # \" inside a string
        j = int(pos[i]) - 1
        while j >= 0 and a[j] == ord("\\"):
            j -= 1
        quote[i] = (pos[i] - 1 - j) % 2 == 0  # an escaped quote toggles nothing
    outside = (np.cumsum(quote) % 2 == 0) & (step != 2)
    return pos[outside], step[outside]


def hook(lists: list[Parsed], other: Callable[[str], object]) -> Callable[[str], object]:
    """``parse_constant`` for the skeleton: ``NaN`` is the next list, the rest ``other``'s."""
    it: Iterator[Parsed] = iter(lists)

    def constant(name: str) -> object:
        return next(it) if name == "NaN" else other(name)

    return constant


def split(data: bytes, pos: NDArray[np.int64]) -> tuple[bytes, list[Parsed]] | None:
    """The skeleton of ``data`` and its lists in order, or None (see the module docstring).

    ``pos`` is :func:`structure`'s offsets of ``data``; ``data`` is valid UTF-8.
    """
    if _PLACE in data:
        return None
    a = np.frombuffer(data, dtype=np.uint8)
    start, end = _candidates(a, pos)
    lo, hi = pos[start], pos[end]
    spans = _joined(data, lo, hi)
    if len(spans.translate(None, _ALLOWED)) > max(len(lo) - 1, 0):  # more than the cuts:
        # a quote, a letter: a list of more than numbers (a byte per byte of the lists only)
        bad = _classes(spans, _ALLOWED_NOT).view(bool)
        heads = np.concatenate([[0], np.cumsum(hi - lo + 2)[:-1]])  # each list's first byte
        ok = ~np.logical_or.reduceat(bad, heads)
        start, end, lo, hi = start[ok], end[ok], lo[ok], hi[ok]
    del spans
    k = (end - start - 1) // 2  # positions per list, at events start + 1, start + 3, ...
    counts = _counts(a, pos, start, k)
    arrays: dict[int, Parsed] = {}
    for c in np.unique(counts[counts >= 2]).tolist():
        members = np.flatnonzero(counts == c)
        got = _group(data, lo[members], hi[members], k[members], c)
        if got is None:
            return None
        arrays.update(zip(members.tolist(), got, strict=True))
    if not arrays:
        return None
    kept = sorted(arrays)
    pieces, at = [], 0
    for s, e in zip(lo[kept].tolist(), hi[kept].tolist(), strict=True):
        pieces.append(data[at:s])
        at = e + 1
    pieces.append(data[at:])
    return _PLACE.join(pieces), [arrays[r] for r in kept]


def _candidates(
    a: NDArray[np.uint8], pos: NDArray[np.int64]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Arrays whose members are all innermost arrays: the events of their ``[`` and ``]``."""
    kind = a[pos]
    opens, closes = kind == _OPEN, kind == _CLOSE
    pair = np.zeros(len(pos) + 1, dtype=bool)  # event i opens an innermost array
    pair[:-2] = opens[:-1] & closes[1:]
    stop = np.empty(len(pair), dtype=np.int64)  # the next event at stride 2 that is no pair
    for r in (0, 1):
        idx = np.arange(r, len(pair), 2)
        at = np.where(pair[idx], len(pair) - 1, idx)
        stop[idx] = np.minimum.accumulate(at[::-1])[::-1]
    start = np.flatnonzero(opens & pair[1:])
    end = stop[start + 1]
    ok = end < len(pos)
    ok[ok] = closes[end[ok]]
    return start[ok], end[ok]


def _counts(
    a: NDArray[np.uint8], pos: NDArray[np.int64], start: NDArray[np.int64], k: NDArray[np.int64]
) -> NDArray[np.int64]:
    """Numbers per position of each list of ``k`` positions (commas + 1), or 0 where its
    positions differ."""
    if not len(start):
        return np.zeros(0, dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum(k)])
    o = np.repeat(start + 1 - 2 * offsets[:-1], k) + 2 * np.arange(offsets[-1])
    commas = np.flatnonzero(a == _COMMA)
    c = np.searchsorted(commas, pos[o + 1]) - np.searchsorted(commas, pos[o]) + 1
    least, most = np.minimum.reduceat(c, offsets[:-1]), np.maximum.reduceat(c, offsets[:-1])
    return np.where(least == most, least, 0)


def _group(
    data: bytes, lo: NDArray[np.int64], hi: NDArray[np.int64], k: NDArray[np.int64], c: int
) -> list[Parsed] | None:
    """The lists ``data[lo:hi + 1]``, of ``k`` positions of ``c`` numbers, or None."""
    text = _joined(data, lo, hi)
    if _spaced(text):
        return None
    compact = text.translate(None, _WS)
    if not _grammar(compact):
        return None
    rows = compact[2:-2].replace(b"]]|[[", b"\n").replace(b"],[", b"\n") + b"\n"
    t = np.frombuffer(rows, dtype=np.uint8)
    seps = np.flatnonzero((t == _COMMA) | (t == _LF))
    if len(seps) != c * int(k.sum()) or np.diff(seps, prepend=-1).max() > _LONGEST + 1:
        return None
    arr = parser.parse(rows, 0, ",", c)
    if arr is None or len(arr) * c != len(seps):
        return None
    _zero_integers(t, seps, arr)
    ends = np.cumsum(k).tolist()  # views, as np.split gives them, at a tenth of its cost
    firsts = [0, *ends[:-1]]
    # beyond the library's range, per list at once: said with its place when read
    wide = np.maximum.reduceat(np.abs(arr[:, :2]).max(axis=1), firsts) > MAX_COORDINATE
    return [Parsed(arr[a:b], beyond=w) for a, b, w in zip(firsts, ends, wide.tolist(), strict=True)]


def _zero_integers(t: NDArray[np.uint8], seps: NDArray[np.int64], arr: Array) -> None:
    """A field ``-0`` (an integer) is 0 to ``json.loads``; ``float("-0")`` is -0.0."""
    minus = np.flatnonzero((t[:-2] == ord("-")) & (t[1:-1] == ord("0")))
    if not len(minus):
        return
    before = np.where(minus > 0, t[np.maximum(minus - 1, 0)], _LF)
    after = t[minus + 2]
    whole = ((before == _COMMA) | (before == _LF)) & ((after == _COMMA) | (after == _LF))
    arr.reshape(-1)[np.searchsorted(seps, minus[whole])] = 0.0


def _joined(data: bytes, lo: NDArray[np.int64], hi: NDArray[np.int64]) -> bytes:
    """The lists ``data[lo:hi + 1]``, cut by ``|``."""
    return b"|".join([data[s : e + 1] for s, e in zip(lo.tolist(), hi.tolist(), strict=True)])


def _spaced(text: bytes) -> bool:
    """Whitespace inside a number (``1 2``): JSON allows it only around ``[``, ``]``, ``,``."""
    j = _classes(text, _SPACES)  # 1 whitespace, 2 a number's byte
    ws = np.flatnonzero(j == 1)  # never first or last: each list is in brackets
    if not len(ws):
        return False
    first, last = ws[j[ws - 1] != 1], ws[j[ws + 1] != 1]
    return bool(((j[first - 1] == 2) & (j[last + 1] == 2)).any())


def _grammar(compact: bytes) -> bool:
    """Lists ``[[n,n],[n,n]]`` cut by ``|``, without whitespace, in JSON's grammar.

    The brackets nest right already (:func:`_candidates`); here every two
    neighbouring bytes must be a pair JSON allows (a ``.`` between digits, a
    ``+`` after an exponent's ``e``, ...), and no number has a leading zero.
    The caller's count of fields refuses a number between positions, the
    table parser the rest (``1.2.3``, ``1e5e5``).
    """
    c = _classes(compact, _GRAMMAR)
    pairs = c[:-1] * np.uint8(_K)
    pairs += c[1:]
    if b"\x00" in pairs.tobytes().translate(_PAIRS):
        return False
    z = np.flatnonzero(c[2:-1] == _CLASS[ord("0")]) + 2  # a 0 after [ or , (and a sign)
    sign = c[z - 1] == _CLASS[ord("-")]
    starts = _STARTS[c[z - 1]] | (sign & _STARTS[c[z - 2]])
    return not (starts & _DIGIT[c[z + 1]]).any()


# the classes of _GRAMMAR: 1, 2, ... for these, 0 for every other byte
_CHARS = (b"123456789", b"0", b"[", b"]", b",", b"-", b"+", b".", b"eE", b"|")
_CLASS = {ch: k + 1 for k, chars in enumerate(_CHARS) for ch in chars}
_GRAMMAR = bytes(_CLASS.get(b, 0) for b in range(256))
_K = len(_CHARS) + 1


def _rules() -> tuple[bytes, NDArray[np.bool_], NDArray[np.bool_]]:
    """Which neighbouring classes JSON allows (a translation: ``x * _K + y`` to 1 if so);
    which classes start a number, which are digits."""
    d = b"0123456789"
    before = {b"[": b"|[,", b"]": d + b"]", b",": d + b"]", b"-": b"[,e", b"+": b"e", b".": d,
              b"e": d, b"|": b"]"}  # fmt: skip
    after = {b"[": d + b"[-", b"]": b",]|", b",": d + b"[-", b"-": d, b"+": d, b".": d,
             b"e": d + b"+-", b"|": b"["}  # fmt: skip
    known = set(range(1, _K))  # a digit may stand before or after anything known

    def rule(rules: dict[bytes, bytes], x: int) -> set[int]:
        got = [v for k, v in rules.items() if _CLASS[k[0]] == x]
        return {_CLASS[ch] for ch in got[0]} if got else known

    allowed = np.zeros((_K, _K), dtype=bool)
    for x in known:
        for y in known:
            allowed[x, y] = y in rule(after, x) and x in rule(before, y)
    starts, digits = np.zeros(_K, dtype=bool), np.zeros(_K, dtype=bool)
    starts[[_CLASS[ord("[")], _CLASS[ord(",")]]] = True
    digits[[_CLASS[ord("1")], _CLASS[ord("0")]]] = True
    return bytes(allowed.reshape(-1).astype(np.uint8)) + bytes(256 - _K * _K), starts, digits


_PAIRS, _STARTS, _DIGIT = _rules()
_OTHER = bytes(sorted(set(range(256)) - set(_ALLOWED + b"|")))  # "|" cuts the lists apart
_ALLOWED_NOT = _translation({_OTHER: 1})
