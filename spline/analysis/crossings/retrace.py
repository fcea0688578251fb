"""Stretches traced twice that the crossing search sees without pairing pieces.

Notation: ``p`` control points ``(k, 4, 2)`` (``segments``).

A segment equal to an earlier one, either way round, traces it again: an
overlap, found by sorting (one canonical row of 8 numbers per segment), at
no cost per pair.  The search then leaves the copies out, so that a stretch
traced ``r`` times costs what it costs once, not ``r^2`` pairs.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ...points import Array

Mask = NDArray[np.bool_]


def duplicates(segments: Array, curve: NDArray[np.intp] | None = None) -> Mask:
    """Segments ``(k,)`` equal to an earlier one of the same curve (``curve`` numbers each
    segment's; default all of one), forwards or backwards (not single points).

    >>> seg = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]], [[3, 0], [2, 0], [1, 0], [0, 0]]], float)
    >>> duplicates(seg).tolist(), duplicates(seg, np.array([0, 1])).tolist()
    ([False, True], [False, False])
    """
    k = len(segments)
    flat = segments.reshape(k, 8) + 0.0  # -0.0 is 0.0
    back = segments[:, ::-1].reshape(k, 8) + 0.0
    at = np.argmax(flat != back, axis=1)
    rows = np.arange(k)
    canon = np.where((flat[rows, at] <= back[rows, at])[:, None], flat, back)
    del back
    if curve is not None:
        canon = np.column_stack([curve, canon])
    # equal rows have equal sums (the same products, added in the same order); only rows
    # whose sums meet another's are compared exactly: a few of a curve's (K, 8) at a time
    key = np.zeros(k)
    with np.errstate(over="ignore", invalid="ignore"):  # inf or NaN keys tie, and are compared
        for n, w in enumerate(_WEIGHTS[: canon.shape[1]]):
            key += w * canon[:, n]
    order = np.argsort(key, kind="stable")
    tied = np.zeros(k, dtype=bool)
    same = (key[order[1:]] == key[order[:-1]]) | ~np.isfinite(key[order[1:]])
    tied[order[1:][same]] = True
    tied[order[:-1][same]] = True
    again = np.zeros(k, dtype=bool)
    some = np.flatnonzero(tied)  # in input order
    if len(some):
        _, first = np.unique(canon[some], axis=0, return_index=True)
        again[some] = True
        again[some[first]] = False
    point = (flat == np.tile(flat[:, :2], 4)).all(axis=1)
    out: Mask = again & ~point
    return out


# fixed weights of the rows' sums (irrational ratios: sums of distinct rows rarely meet)
_WEIGHTS = np.sqrt(np.array([2.0, 3.0, 5.0, 7.0, 11.0, 13.0, 17.0, 19.0, 23.0]))
