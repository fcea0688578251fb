"""Rows of an array at an index array or a mask, gathered the fast way.

``x[at]`` of an array with more than one dimension, ``at`` an index array or
a mask along its first axis, costs numpy several times what ``np.take`` and
``np.compress`` cost for the same rows (700,000 rows of ``(k, 4, 2)``
control points: 61 ms against 18 ms; of ``(n, 2)`` points: 9 ms against
0.7 ms), and the crossing search gathers rows of pieces and pairs a few
dozen times a round.  The result is the same array, bit for bit.  Only a
C-contiguous ``x`` goes so: ``np.take`` of a strided view copies the whole
array first (a column of a million segments, to gather a few of its rows).
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

T = TypeVar("T", bound=np.generic)


def rows(x: NDArray[T], at: NDArray[np.intp] | NDArray[np.bool_]) -> NDArray[T]:
    """``x[at]`` for an index array or a mask ``at`` along the first axis.

    >>> x = np.arange(6.0).reshape(3, 2)
    >>> rows(x, np.array([2, 0])).tolist(), rows(x, np.array([True, False, True])).tolist()
    ([[4.0, 5.0], [0.0, 1.0]], [[0.0, 1.0], [4.0, 5.0]])
    """
    if not x.flags.c_contiguous:
        return x[at]
    if at.dtype == np.bool_:
        return x.compress(at, axis=0)
    return x.take(at, axis=0)
