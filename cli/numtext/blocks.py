"""One block of rows as a matrix of quads, NUL where a number has no character.

Notation as in :mod:`cli.numtext.formatter` and :mod:`cli.numtext.quads`.
Columns sharing a precision form a *group*, formatted together, quad by quad
(:mod:`cli.numtext.quads`).  :mod:`cli.numtext.formatter` squeezes the NULs
out and splices in the rows with a field that needs the exact formatter.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from . import quads

_FAST_LIMIT = 2.0**52  # below it float division by 10^e and floor are exact on integers
_NEAR_HALF = 2.0**-51  # 4x the product's rounding error bound, 2^-53 relative

Bytes = NDArray[np.uint8]
Floats = NDArray[np.float64]
Mask = NDArray[np.bool_]
Quads = NDArray[np.uint32]


class Block(NamedTuple):
    v: Floats  # (N, c) values
    places: tuple[int, ...]  # decimals per column
    groups: tuple[tuple[int, tuple[int, ...]], ...]  # columns by precision
    seps: tuple[bytes, ...]


def split(
    x: Floats, precision: int, work: quads.Work, name: object
) -> tuple[Floats, Floats, Mask, Mask | None]:
    """Integer part ``n`` and fraction digits ``r`` (integral floats), sign, fallback.

    ``a = n + f`` is split exactly and ``y = f 10^P`` rounded.  The fallback
    fields get ``n = r = 0`` (every later digit group stays in range).  The
    sign is ``x < -0.5 10^-P``: exact for every field that does not fall back,
    since those are not near the half that rounds to 0.  The rare cases cost
    one reduction each when absent.
    """
    scale = 10.0**precision
    y, n, r, d = (work.get((name, k), x.shape, np.float64) for k in "ynrd")
    np.abs(x, out=y)
    np.floor(y, out=n)
    fallback = None
    if not n.max(initial=0.0) < _FAST_LIMIT:  # NaN, inf or huge somewhere
        fallback = ~(n < _FAST_LIMIT)
        y[fallback] = n[fallback] = 0.0
    y -= n  # exact
    y *= scale  # rounded
    np.rint(y, out=r)
    np.subtract(y, r, out=d)
    np.abs(d, out=d)
    if d.max(initial=0.0) >= 0.5 - scale * _NEAR_HALF:  # some may be too near a half-integer
        y *= _NEAR_HALF
        near = (d + y) >= 0.5
        fallback = near if fallback is None else fallback | near
    if fallback is not None:
        r[fallback] = 0.0
        n[fallback] = 0.0
    if r.max(initial=0.0) >= scale:  # rounded up to the next integer
        carry = r == scale
        r[carry] = 0.0
        n[carry] += 1.0
    negative = np.less(x, -0.5 / scale, out=work.get((name, "s"), x.shape, np.bool_))
    return n, r, negative, fallback


class _Group(NamedTuple):
    cols: tuple[int, ...]
    size: int  # quads per slot
    text: int  # bytes of a slot before padding and separator
    plan: quads.Plan  # digit quads, from `n`, `r`, `negative`
    n: Floats
    r: Floats
    negative: Mask
    fallback: Mask | None


def _group(b: Block, k: int, work: quads.Work) -> _Group:
    p, cols = b.groups[k]
    x = b.v if len(cols) == b.v.shape[1] else b.v[:, cols]
    seps = tuple(b.seps[j] for j in cols)
    dot = p + 1 if p else 0
    n, r, negative, fallback = split(x, p, work, k)
    plan = quads.plan(len(str(int(n.max(initial=0.0)))), p, seps)
    return _Group(cols, plan.size, 1 + plan.w + dot, plan, n, r, negative, fallback)


def _fill_quads(text: Quads, start: list[int], g: _Group, work: quads.Work) -> None:
    """One lookup per quad."""
    size = g.size
    together = len(g.cols) * size == text.shape[1] - start[g.cols[0]]  # the row's only group
    for q, idx in quads.indices(g.plan, g.n, g.r, g.negative, work):
        tables, seps = g.plan.tables[q], g.plan.seps[q]
        if together and len(tables) == 1:  # one strided slice for every column
            out = text[:, start[g.cols[0]] + q :: size]
            if idx is None:
                out[...] = seps[0]
            else:
                np.take(tables[0], idx, out=out, mode="wrap")
            continue
        for k, j in enumerate(g.cols):
            if idx is None:
                text[:, start[j] + q] = seps[k]
            else:
                table = tables[k if len(tables) > 1 else 0]
                np.take(table, idx[:, k], out=text[:, start[j] + q], mode="wrap")


def quad_matrix(
    b: Block, prefix: Bytes, keep: Mask | None, work: quads.Work, shift: bool = True
) -> tuple[bytes, bytearray, Quads, Mask | None]:
    """The block's text with NULs: ``head`` (bytes), the NUL text and its quad view
    ``(N, width)``, and the rows that need the exact formatter (None: none).

    ``shift``: when the last field has no separator and its slot room to
    spare, each row's prefix is written at the end of the row before (the
    first row's is ``head``), so that no quad of prefix breaks the run of
    slots; the fallback rows are then found on a second pass without it.
    """
    rows, columns = b.v.shape
    groups = [_group(b, k, work) for k in range(len(b.groups))]
    sizes, spare = [0] * columns, 0
    for g in groups:
        for j in g.cols:
            sizes[j] = g.size
            spare = 4 * g.size - g.text if j == columns - 1 else spare
    shift = shift and 0 < prefix.shape[1] <= spare and b.seps[-1] == b""
    lead = 0 if shift else (prefix.shape[1] + 3) // 4
    start = [lead + sum(sizes[:j]) for j in range(columns)]
    raw = bytearray(4 * rows * (lead + sum(sizes)))  # squeezed in place, without a copy
    text = np.frombuffer(raw, dtype=np.uint32).reshape(rows, lead + sum(sizes))
    chars = text.view(np.uint8)
    if prefix.shape[1] and not shift:
        chars[:, 4 * lead - prefix.shape[1] : 4 * lead] = prefix
    odd = None
    for g in groups:
        _fill_quads(text, start, g, work)
        if g.fallback is not None and g.fallback.any():
            odd = np.zeros((rows, columns), dtype=bool) if odd is None else odd
            odd[:, g.cols] = g.fallback
    if keep is not None:
        for j in range(columns):
            kept = keep[:, j]
            if not kept.all():
                for q in range(start[j], start[j] + sizes[j]):  # 1-D: a broadcast is slower
                    text[:, q] *= kept
        odd = None if odd is None else odd & keep
    if odd is not None and odd.any():
        if shift:
            return quad_matrix(b, prefix, keep, work, shift=False)
        return b"", raw, text, np.any(odd, axis=1)
    head = b""
    if shift:
        head = prefix[0].tobytes()
        width = chars.shape[1]
        chars[:-1, width - prefix.shape[1] :] = prefix[1:] if len(prefix) > 1 else prefix
    return head, raw, text, None
