"""Kept points taken out again where the curve stays within the tolerance without them.

Notation as in :mod:`spline.simplify`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..builder.curve import Curve
from ..points import Array, Index
from .refine import deviations
from .start import spans, touching

CYCLES = 3


def pruned(
    keep: NDArray[np.bool_],
    p: Array,
    closed: bool,
    tol: float,
    curve_of: Callable[[Index], tuple[Curve, Any]],
) -> NDArray[np.bool_]:
    """Kept points taken out again where the curve stays within ``tol`` without them.

    Taking out kept point ``j`` changes the tangents at ``j - 1`` and ``j +
    1``, so segments ``j - 2`` to ``j + 1`` only: every fourth kept point is
    tried at once (their reaches do not overlap), and each one whose reach
    then strays is put back.  Four passes make a cycle; cycles repeat while
    they take points out, at most ``CYCLES``.  A stray outside every reach
    (``keep_simple`` relaxes the whole curve) puts the whole pass back.
    """
    keep = keep.copy()
    need = 3 if closed else 2
    for _ in range(CYCLES):
        taken = 0
        for r in range(4):
            idx = np.flatnonzero(keep)
            pos = np.arange(len(idx))
            lo, hi = (2, len(idx) - 3) if closed else (1, len(idx) - 2)
            tried = pos[(pos >= lo) & (pos <= hi) & (pos % 4 == r)]
            if not len(tried) or len(idx) - len(tried) < need:
                continue
            trial = keep.copy()
            trial[idx[tried]] = False
            if touching(trial, p, closed):
                continue  # two kept copies of one place would be neighbours (a loop)
            t_idx, span = spans(trial)
            curve, relaxed = curve_of(t_idx)
            if relaxed is not None and not relaxed.polygon_simple:
                continue  # the kept polygon would cross itself
            dev = deviations(curve.segments, closed, p, span, tol)
            dev[t_idx] = 0.0
            stray = np.flatnonzero(dev > tol)
            first = idx[np.maximum(tried - 2, 0)]  # the reach of each tried point
            last = idx[np.minimum(tried + 2, len(idx) - 1)]
            owner = np.searchsorted(first, stray, side="right") - 1
            inside = (owner >= 0) & (stray <= last[np.maximum(owner, 0)])
            if not inside.all():
                continue  # a change beyond the reaches: keep this pass's points
            trial[idx[tried[np.unique(owner)]]] = True
            taken += int(np.count_nonzero(~trial[idx[tried]]))
            keep = trial
        if not taken:
            break
    return keep
