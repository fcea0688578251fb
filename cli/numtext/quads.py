"""Fields of fixed-point text as quads (four bytes), by table lookup: the formatter's kernel.

Notation: a field is one number's text followed by its separator; ``n`` its
integer part and ``r`` its fraction digits as an integer (``0 <= r < 10^P``),
both exact integral floats below 2^52, ``w`` the integer digits of the
largest ``n`` of the block, ``P`` the decimals; a *quad* is four bytes of text
held in one uint32.

Every field of a column is a fixed run of quads, the *slot*: byte 0 the sign,
bytes ``1..w`` the integer digits, then the '.' and the ``P`` fraction digits,
then NUL padding and the separator in the slot's last bytes.  Bytes a number
does not use (leading and trailing zeros, the '.' of an integer, a '+' sign)
are NUL; :mod:`cli.numtext.formatter` deletes them with ``bytes.translate``.

Decision: each quad of the slot is one lookup in a table made for its place
in the layout, indexed by ``g + G c``: ``g`` the (at most four) digits the quad
holds, read off ``n`` or ``r`` as one integer, and ``c`` the context bits that
decide its blanks: the sign (quad 0), "every integer digit before it is 0"
and "every fraction digit after it is 0".  ``w`` is widened (blank leading
digits) when that costs no quad and saves passes over the block (counted by
:func:`_cost`; e.g. the '.' last in its quad, so that no quad mixes integer
and fraction digits).  For the usual coordinates (two integer digits, three
decimals) a field is two quads, ``[-12.][345,]``: two lookups, no digit
arithmetic.  A block's plan (tables, separators) is cached per layout.
"""

from __future__ import annotations

from collections.abc import Iterator
from functools import lru_cache
from math import prod
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

Quads = NDArray[np.uint32]
Floats = NDArray[np.float64]
Mask = NDArray[np.bool_]
Index = NDArray[np.intp]


class _Quad(NamedTuple):
    """One quad of a slot: digit ranges ``[i0, i1)`` of ``n`` and ``[j0, j1)`` of ``r``."""

    i0: int
    i1: int
    j0: int
    j1: int
    sign: bool  # byte 0 is the sign
    dot: bool  # holds the '.'
    lead: bool  # context: the integer digits before i0 are all 0
    trail: bool  # context: the fraction digits after j1 are all 0


class Plan(NamedTuple):
    """How to write the fields of some columns sharing ``w`` and ``P``."""

    w: int
    precision: int
    size: int  # quads per slot
    quads: tuple[_Quad, ...]
    tables: tuple[tuple[Quads, ...], ...]  # per quad: one table per column, or one for all
    seps: tuple[tuple[int, ...], ...]  # per quad: the separator bytes of each column


def _quads(w: int, p: int, text: int, size: int) -> tuple[_Quad, ...]:
    out = []
    for q in range(size):
        lo, hi = 4 * q, 4 * q + 4  # byte range; digit i of n is byte 1 + i, of r byte w + 2 + j
        i0, i1 = min(max(lo - 1, 0), w), min(max(hi - 1, 0), w)
        j0, j1 = (min(max(lo - w - 2, 0), p), min(max(hi - w - 2, 0), p)) if p else (0, 0)
        dot = bool(p) and lo <= w + 1 < hi
        lead = 0 < i0 < min(i1, w - 1)  # holds a digit that is not the units and may blank
        trail = (dot or j1 > j0) and j1 < p
        out.append(_Quad(i0, i1, j0, j1, q == 0, dot, lead, trail if lo < text else False))
    return tuple(out)


@lru_cache(maxsize=1024)
def plan(w: int, precision: int, seps: tuple[bytes, ...]) -> Plan:
    """The plan for columns whose largest integer part has ``w`` digits (see the docstring)."""
    p = precision
    dot = p + 1 if p else 0
    longest = max(len(s) for s in seps)
    size = (1 + w + dot + longest + 3) // 4
    wide = [v for v in range(w, w + 4) if (1 + v + dot + longest + 3) // 4 == size]
    w = min(wide, key=lambda v: (_cost(_quads(v, p, 1 + v + dot, size), v, p), v))
    quads = _quads(w, p, 1 + w + dot, size)
    sep_quads = [np.frombuffer(bytes(4 * size - len(s)) + s, dtype=np.uint32) for s in seps]
    per_quad = tuple(tuple(int(s[q]) for s in sep_quads) for q in range(size))
    tables = []
    for q in range(size):
        uniform = len(set(per_quad[q])) == 1
        tables.append(
            tuple(_table(w, p, quads[q], q, s) for s in per_quad[q][: 1 if uniform else None])
        )
    return Plan(w, p, size, quads, tuple(tables), per_quad)


def _cost(quads: tuple[_Quad, ...], w: int, p: int) -> int:
    """Passes over the block that :func:`indices` makes for a layout (to choose ``w``)."""
    cost, quotients = 0, set()
    for quad in quads:
        ni, nf = quad.i1 - quad.i0, quad.j1 - quad.j0
        for of_n, e, k, whole in ((True, w - quad.i1, ni, quad.i0 == 0),
                                  (False, p - quad.j1, nf, quad.j0 == 0)):  # fmt: skip
            if k:
                quotients |= {(of_n, e)} if e else set()
                quotients |= set() if whole else {(of_n, e + k)}
                cost += 0 if whole else 2
        cost += 2 * (ni > 0 and nf > 0) + 3 * len(_bits(quad)) + 3
        if quad.trail and quad.j1:
            quotients.add((False, p - quad.j1))
    return cost + 2 * len(quotients)


def _bits(quad: _Quad) -> list[str]:
    return [name for name in ("sign", "lead", "trail") if getattr(quad, name)]


def _table(w: int, p: int, quad: _Quad, q: int, sep: int) -> Quads:
    """The text of quad ``q`` for every index ``g + G c``, ``sep`` OR-ed into every entry."""
    ni, nf = quad.i1 - quad.i0, quad.j1 - quad.j0
    big_g = 10 ** (ni + nf)
    bits = _bits(quad)
    index = np.arange(big_g << len(bits))
    g, c = index % big_g, index // big_g
    flag = {name: (c >> k) & 1 == 1 for k, name in enumerate(bits)}
    digits = g[:, None] // 10 ** np.arange(ni + nf - 1, -1, -1) % 10  # most significant first
    nonzero = digits != 0
    ints, fracs = nonzero[:, :ni], nonzero[:, ni:]
    none = np.zeros(len(g), dtype=bool)
    before = ~flag["lead"] if quad.lead else none  # a nonzero integer digit before the quad
    after = ~flag["trail"] if quad.trail else none  # a nonzero fraction digit after the quad
    out = np.zeros((len(g), 4), dtype=np.uint8)
    for b, pos in enumerate(range(4 * q, 4 * q + 4)):
        if pos == 0:
            out[:, b] = np.where(flag["sign"], ord("-"), 0)
        elif pos <= w:
            k = pos - 1 - quad.i0
            shown = before | ints[:, : k + 1].any(axis=1) | (pos == w)
            out[:, b] = np.where(shown, digits[:, k] + ord("0"), 0)
        elif p and pos == w + 1:
            out[:, b] = np.where(fracs.any(axis=1) | after, ord("."), 0)
        elif p and pos <= w + 1 + p:
            k = pos - w - 2 - quad.j0
            shown = after | fracs[:, k:].any(axis=1)
            out[:, b] = np.where(shown, digits[:, ni + k] + ord("0"), 0)
    result: Quads = out.view(np.uint32).ravel() | np.uint32(sep)
    return result


_SMALL = 1 << 12  # smaller arrays come from the allocator's free lists, fast


class Work:
    """Arrays reused from block to block: fresh ones of a block's size would cost page faults."""

    def __init__(self) -> None:
        self._arrays: dict[tuple[object, str], NDArray[Any]] = {}

    def get(self, name: object, shape: tuple[int, ...], dtype: type) -> NDArray[Any]:
        size = prod(shape)
        if size < _SMALL:
            return np.empty(shape, dtype)
        key = (name, np.dtype(dtype).str)
        buf = self._arrays.get(key)
        if buf is None or buf.size < size:
            buf = self._arrays[key] = np.empty(max(size, 1), dtype)
        return buf[:size].reshape(shape)

    def constant(self, name: object, shape: tuple[int, ...], row: tuple[float, ...]) -> Floats:
        """``row`` repeated along the first axes of ``shape`` (filled once, then reused)."""
        key = (("constant", name, row), "<f8")
        size = prod(shape)
        buf = self._arrays.get(key)
        if buf is None or buf.size < size:
            buf = self._arrays[key] = np.empty(max(size, len(row)), np.float64)
            buf.reshape(-1, len(row))[...] = row
        out: Floats = buf[:size].reshape(shape)
        return out


def indices(
    pl: Plan, n: Floats, r: Floats, negative: Mask, work: Work
) -> Iterator[tuple[int, Index | None]]:
    """The table index of every quad of the slot (None: a quad of separator bytes only).

    Each index array is overwritten by the next: use it before asking for more.
    ``floor(x / 10^e)`` is exact for integral ``x < 2^52`` (the division's error
    is below the distance ``10^-e`` to the next integer); a group in the middle
    of a number is ``floor(x / 10^e) - 10^k floor(x / 10^(e+k))``, each quotient
    computed once.
    """
    p = pl.precision
    shape = n.shape
    quotients: dict[tuple[bool, int], Floats] = {}

    def quotient(of_n: bool, e: int) -> Floats:
        if e == 0:
            return n if of_n else r
        if (of_n, e) not in quotients:
            q = work.get(("quotient", of_n, e), shape, np.float64)
            np.divide(n if of_n else r, 10.0**e, out=q)
            quotients[of_n, e] = np.floor(q, out=q)
        return quotients[of_n, e]

    code = work.get("code", shape, np.float64)
    term = work.get("term", shape, np.float64)
    part = work.get("part", shape, np.float64)
    flag = work.get("flag", shape, np.bool_)
    idx = work.get("index", shape, np.intp)
    for q, quad in enumerate(pl.quads):
        ni, nf = quad.i1 - quad.i0, quad.j1 - quad.j0
        if not (ni or nf or quad.sign or quad.dot):
            yield q, None
            continue
        src: Floats | None = None  # the index so far, as floats
        for of_n, e, k, whole in ((True, pl.w - quad.i1, ni, quad.i0 == 0),
                                  (False, p - quad.j1, nf, quad.j0 == 0)):  # fmt: skip
            if not k:
                continue
            if src is not None:  # digits of n, then of r: shift the first ones left
                src = np.multiply(src, 10.0**k, out=code)
            group = quotient(of_n, e)
            if not whole:
                np.multiply(quotient(of_n, e + k), -(10.0**k), out=part)
                group = np.add(part, group, out=part)
            src = group if src is None else np.add(src, group, out=code)
        step = 10 ** (ni + nf)
        for name in _bits(quad):
            if name == "sign":
                bit = negative
            elif name == "lead":
                bit = np.less(n, 10.0 ** (pl.w - quad.i0), out=flag)
            elif quad.j1 == 0:
                bit = np.equal(r, 0.0, out=flag)
            else:
                t = p - quad.j1
                np.multiply(quotient(False, t), 10.0**t, out=term)
                bit = np.equal(r, term, out=flag)
            if src is None:
                src = np.multiply(bit, float(step), out=code)
            else:
                np.multiply(bit, float(step), out=term)
                src = np.add(src, term, out=code)
            step *= 2
        np.copyto(idx, 0 if src is None else src, casting="unsafe")
        yield q, idx
