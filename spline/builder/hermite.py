"""The one Hermite builder: points and tangent pairs to cubic Bezier segments.

Notation: ``p0``, ``p1`` segment end points ``(k, 2)``, ``m0``, ``m1`` the
tangents leaving ``p0`` and arriving at ``p1`` in the segment parameter ``s``.
The Hermite segment ``H(s) [p0, p1, m0, m1]`` with the basis
``[1 - 3s^2 + 2s^3, 3s^2 - 2s^3, s - 2s^2 + s^3, -s^2 + s^3]`` is the Bezier
``[p0, p0 + m0/3, p1 - m1/3, p1]``.
"""

from __future__ import annotations

import numpy as np

from ..points import Array


def hermite_to_bezier(p0: Array, p1: Array, m0: Array, m1: Array) -> Array:
    """Bezier control points ``(k, 4, 2)`` of the Hermite segments.

    >>> import numpy as np
    >>> z = np.zeros((1, 2)); one = np.array([[3.0, 0.0]])
    >>> hermite_to_bezier(z, one, one, one)[0].tolist()
    [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]
    """
    seg = np.empty((len(p0), 4, 2))
    bezier_into(seg, p0, p1, (m0[:, 0], m0[:, 1]), (m1[:, 0], m1[:, 1]))
    return seg


def bezier_into(
    seg: Array, p0: Array, p1: Array, m0: tuple[Array, Array], m1: tuple[Array, Array]
) -> None:
    """Write the Bezier points of ``H [p0, p1, m0, m1]`` into ``seg`` ``(k, 4, 2)``.

    The tangents come as components ``(x, y)``, each ``(k,)``; ``seg`` must be
    C-contiguous.  The eight coordinates are computed as contiguous rows and
    written with one transposed copy: eight strided writes into fresh memory
    cost twice as much.
    """
    k = len(p0)
    buf = np.empty((8, k))
    buf[0], buf[1], buf[6], buf[7] = p0[:, 0], p0[:, 1], p1[:, 0], p1[:, 1]
    x0, y0, cx0, cy0, cx1, cy1, x1, y1 = buf
    np.divide(m0[0], 3.0, out=cx0)
    np.divide(m0[1], 3.0, out=cy0)
    np.divide(m1[0], 3.0, out=cx1)
    np.divide(m1[1], 3.0, out=cy1)
    cx0 += x0
    cy0 += y0
    np.subtract(x1, cx1, out=cx1)
    np.subtract(y1, cy1, out=cy1)
    seg.reshape(k, 8)[:] = buf.T
