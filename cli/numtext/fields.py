"""Whole-field tables: the text of a short field in one lookup, for large outputs.

Notation as in :mod:`cli.numtext.quads`; ``s`` the number scaled by ``10^P`` and
rounded (a signed integer), ``M = 10^(w+P)`` the bound of ``|s|`` in the block.

Decision: when a field's slot is at most two quads (``-12.345,`` fits eight
bytes) and ``2M`` is small, a table of every slot for ``-M < s < M`` replaces
the digit arithmetic: ``s`` is rounded from ``x 10^P`` shifted by the entry of
0 (one table per separator, end to end), so one lookup writes the whole slot
and the sign, the '.', blank zeros and the separator need no flags.  The
table is built from :mod:`cli.numtext.quads` itself (so the two paths agree by
construction) and costs about as much as formatting a few of its entries,
so it is made only for calls with several times more numbers than entries,
and kept for the next.

Exactness: ``y = x 10^P`` is rounded (error <= ``|y| 2^-53``) and so is ``y +
shift`` (error <= 2^-32 below 2^21); where ``|y + shift - rint(y + shift)| <
1/2 - 2^-30`` the exact ``x 10^P`` is within 1/2 of the same integer, which is
then its correct rounding.  The others (about 2^-29 of the fields) fall back
to the exact formatter, as in :mod:`cli.numtext.formatter`.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from . import quads

MAX_ENTRIES = 1 << 20  # 8 MB of uint64 at most
_MARGIN = 0.5 - 2.0**-30
_WORTH = 4  # numbers per table entry that pay for building it
_cache: dict[tuple[int, int, tuple[bytes, ...]], Slots] = {}


class Slots(NamedTuple):
    """Every slot text of one layout, for each column's separator."""

    size: int  # quads per slot: 1 or 2
    span: int  # M: the table holds -M < s < M
    table: NDArray[Any]  # uint32 or uint64, one run of 2M - 1 entries per distinct separator
    shifts: tuple[float, ...]  # per column: the index of s = 0


def entries(w: int, precision: int, seps: tuple[bytes, ...]) -> int:
    """Table entries of a layout (0 when the slot is too long for one lookup)."""
    if quads.plan(w, precision, seps).size > 2 or w + precision > 6:
        return 0
    return int((2 * 10 ** (w + precision) - 1) * len(set(seps)))


def possible(precision: int, seps: tuple[bytes, ...], numbers: int) -> bool:
    """Whether some layout of these columns could take a table (before looking at values)."""
    count = entries(1, precision, seps)
    kept = any(key[1:] == (precision, seps) for key in tuple(_cache))
    return kept or 0 < count <= MAX_ENTRIES and count * _WORTH <= numbers


def get(w: int, precision: int, seps: tuple[bytes, ...], numbers: int) -> Slots | None:
    """The tables of a layout, if kept or worth building for ``numbers`` numbers.

    Safe from several threads: at worst two build the same table.
    """
    key = (w, precision, seps)
    kept = _cache.get(key)
    if kept is not None:
        return kept
    count = entries(w, precision, seps)
    if not count or count > MAX_ENTRIES or count * _WORTH > numbers:
        return None
    for old in tuple(_cache)[: max(0, len(_cache) - 3)]:  # a few layouts at a time: a few MB
        _cache.pop(old, None)
    made = _cache[key] = _build(w, precision, seps)
    return made


def _build(w: int, p: int, seps: tuple[bytes, ...]) -> Slots:
    pl = quads.plan(w, p, seps)
    span = 10 ** (w + p)
    s = np.arange(1 - span, span, dtype=np.float64)
    a = np.abs(s)
    n = np.floor(a / 10.0**p)
    r = (a - n * 10.0**p)[:, None]
    n, negative = n[:, None], (s < 0)[:, None]
    distinct = list(dict.fromkeys(seps))
    base = np.zeros(len(s), dtype=np.uint64)  # the first column's slots
    for q, idx in quads.indices(pl, n, r, negative, quads.Work()):
        quad = pl.tables[q][0]
        base |= np.left_shift((quad[idx[:, 0]] if idx is not None else quad[:1]).astype(np.uint64),
                              np.uint64(32 * q))  # fmt: skip
    words = [
        sum(pl.seps[q][seps.index(sep)] << (32 * q) for q in range(pl.size)) for sep in distinct
    ]
    runs = []
    for word in words:  # another separator: its bytes are NUL in the digits' text
        run = base ^ np.uint64(words[0]) | np.uint64(word)
        runs.append(run if pl.size == 2 else run.astype(np.uint32))
    shifts = tuple(float(distinct.index(sep) * len(s) + span - 1) for sep in seps)
    return Slots(pl.size, span, np.concatenate(runs), shifts)


def indices(
    x: NDArray[np.float64], scale: float, slots: Slots, work: quads.Work, name: object
) -> tuple[quads.Index, quads.Mask | None]:
    """Table indices of ``x`` (every ``|x 10^P| < M``), and the fields that fall back."""
    y = np.multiply(x, scale, out=work.get((name, "y"), x.shape, np.float64))
    shifts = set(slots.shifts)
    if len(shifts) == 1:
        y += shifts.pop()
    else:  # one full array: a broadcast over short rows would be slow
        y += work.constant(name, x.shape, slots.shifts)
    r = np.rint(y, out=work.get((name, "r"), x.shape, np.float64))
    d = np.subtract(y, r, out=y)
    np.abs(d, out=d)
    fallback = None
    if d.max(initial=0.0) >= _MARGIN:
        fallback = d >= _MARGIN
        r[fallback] = np.broadcast_to(np.array(slots.shifts), x.shape)[fallback]
    idx = work.get((name, "i"), x.shape, np.intp)
    np.copyto(idx, r, casting="unsafe")
    return idx, fallback
