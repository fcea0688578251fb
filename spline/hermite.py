"""The one Hermite builder: points and tangent pairs to cubic Bezier segments.

Notation: ``p0``, ``p1`` segment end points ``(k, 2)``, ``m0``, ``m1`` the
tangents leaving ``p0`` and arriving at ``p1`` in the segment parameter ``s``.
The Hermite segment ``H(s) [p0, p1, m0, m1]`` with the basis
``[1 - 3s^2 + 2s^3, 3s^2 - 2s^3, s - 2s^2 + s^3, -s^2 + s^3]`` is the Bezier
``[p0, p0 + m0/3, p1 - m1/3, p1]``.
"""

from __future__ import annotations

import numpy as np

from .points import Array


def hermite_to_bezier(p0: Array, p1: Array, m0: Array, m1: Array) -> Array:
    """Bezier control points ``(k, 4, 2)`` of the Hermite segments.

    >>> import numpy as np
    >>> z = np.zeros((1, 2)); one = np.array([[3.0, 0.0]])
    >>> hermite_to_bezier(z, one, one, one)[0].tolist()
    [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]
    """
    seg = np.empty((len(p0), 4, 2))
    seg[:, 0] = p0
    seg[:, 1] = p0 + m0 / 3.0
    seg[:, 2] = p1 - m1 / 3.0
    seg[:, 3] = p1
    return seg
