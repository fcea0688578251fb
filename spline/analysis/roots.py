"""Real roots of quadratics, vectorised and stable (no cancellation).

Light on purpose: the bounding box, which every command needs, uses it.
"""

from __future__ import annotations

import numpy as np

from ..points import Array


def quadratic_roots(c: Array, b: Array, a: Array) -> Array:
    """Real roots ``(k, 2, ...)`` of ``c + b s + a s^2`` (``(k, ...)`` arrays); NaN if none.

    ``q = -(b + sign(b) sqrt(b^2 - 4ac)) / 2``, roots ``q / a`` and ``c / q``; a
    vanishing ``a`` leaves the linear root ``-c / b`` and an infinite one.

    >>> quadratic_roots(np.array([2.0]), np.array([-3.0]), np.array([1.0])).tolist()
    [[2.0, 1.0]]
    """
    disc = b * b - 4.0 * a * c
    with np.errstate(invalid="ignore", divide="ignore"):
        q = -0.5 * (b + np.where(b < 0, -1.0, 1.0) * np.sqrt(disc))
        roots = np.stack([q / a, c / q], axis=1)
    out: Array = np.where((disc < 0)[:, None], np.nan, roots)
    return out
