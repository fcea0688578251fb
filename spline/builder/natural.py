"""The natural-bias records of a built curve: :func:`natural_records`.

Whatever the bias mode, the report shows what natural bias makes of each
segment's tangents: their directions, the degenerate kind, the natural
magnitudes and ``x``, ``y``.  The build keeps only its cheap by-products
(:class:`spline.builder.curve.Drawing`), so these come from a second solve
of the same blocks, made when first asked for and kept for that curve.
"""

from __future__ import annotations

import threading
import weakref
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..points import Array
from . import bias as _bias
from .blocks import Tangents, base_tangents, each, solved

if TYPE_CHECKING:
    from .curve import Curve


class NaturalRecords(NamedTuple):
    """Per segment: unit ``directions`` ``(k, 2, 2)`` (leaving, arriving), degenerate
    ``kind`` ``(k,)`` (codes of :data:`spline.builder.bias.KINDS`), ``natural``
    magnitudes ``(k, 2)`` before tension, and ``xy`` ``(k, 2)`` (NaN where the
    tangent is zero)."""

    directions: Array
    kind: NDArray[np.int8]
    natural: Array
    xy: Array


_KEPT: weakref.WeakKeyDictionary[Curve, NaturalRecords] = weakref.WeakKeyDictionary()
_LOCK = threading.Lock()


def natural_records(curve: Curve) -> NaturalRecords:
    """The natural-bias records of ``curve``: solved once per curve, then kept.

    A curve of a set (:func:`spline.build_set`) takes its rows of one solve of
    the whole set, made when the first of its curves asks (:class:`SetSolve`).

    >>> from spline import build
    >>> natural_records(build([[0, 0], [1, 1], [2, 0]])).natural[0].round(6).tolist()
    [1.118034, 0.5]
    """
    with _LOCK:
        kept = _KEPT.get(curve)
    if kept is None:
        of_set = curve.__dict__.get("_set")
        if of_set is not None:
            kept = of_set[0].rows(of_set[1])
        else:
            tg = base_tangents(curve.points, curve.closed, curve.heuristic, curve.ends,
                               curve.given)  # fmt: skip
            kept = _solved(curve.points, tg, len(curve.segments))
        with _LOCK:
            kept = _KEPT.setdefault(curve, kept)
    return kept


class SetSolve:
    """A set's kept points and base tangents (as :func:`spline.build_set` gave them to the
    build), held by its curves: the first curve that asks solves the whole set, and each
    takes its rows (``offsets``: curve ``j`` owns segments ``offsets[j]:offsets[j + 1]``)."""

    def __init__(self, p: Array, tg: Tangents, offsets: list[int]) -> None:
        self.p, self.tg, self.offsets = p, tg, offsets
        self._all: NaturalRecords | None = None
        self._lock = threading.Lock()

    def rows(self, j: int) -> NaturalRecords:
        """Curve ``j``'s records: views of the set's."""
        with self._lock:
            if self._all is None:
                self._all = _solved(self.p, self.tg, self.offsets[-1])
        lo, hi, a = self.offsets[j], self.offsets[j + 1], self._all
        return NaturalRecords(a.directions[lo:hi], a.kind[lo:hi], a.natural[lo:hi], a.xy[lo:hi])


def _solved(p: Array, tg: Tangents, k: int) -> NaturalRecords:
    """The same solve as the build's over ``k`` segments, every block's records written in
    place."""
    out = NaturalRecords(
        np.empty((k, 2, 2)),
        np.empty(k, dtype=np.int8),
        np.empty((k, 2)),
        np.empty((k, 2)),
    )

    def one(lo: int, hi: int) -> None:
        _, _, r = solved(p, tg, lo, hi)
        a0, a1 = _bias.natural_magnitudes(r)
        rec = _bias.records(r, a0, a1)
        e = out.directions[lo:hi]
        e[:, 0, 0], e[:, 0, 1], e[:, 1, 0], e[:, 1, 1] = r.e0x, r.e0y, r.e1x, r.e1y
        out.natural[lo:hi, 0], out.natural[lo:hi, 1] = a0, a1
        out.xy[lo:hi, 0], out.xy[lo:hi, 1] = rec.xs, rec.ys
        out.kind[lo:hi] = rec.kind

    each(k, one)
    return out
