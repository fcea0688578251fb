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
    if curve is not None:
        canon = np.column_stack([curve, canon])
    _, first = np.unique(canon, axis=0, return_index=True)
    again = np.ones(k, dtype=bool)
    again[first] = False
    point = (flat == np.tile(flat[:, :2], 4)).all(axis=1)
    out: Mask = again & ~point
    return out
