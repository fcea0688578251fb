"""cardinal's numeric library: natural-bias cardinal splines as Bezier segments.

``build`` turns points into a :class:`Curve` whose ``segments`` ``(k, 4, 2)``
array is the one currency of the program; ``build_set`` builds many curves at
once into a :class:`CurveSet`: all segments ``(K, 4, 2)`` and ``offsets``
``(m + 1,)``, curve by curve the same bits.  ``simplify(points, tolerance, ...)``
keeps a subset of the points whose curve passes within the tolerance of them all
(:mod:`spline.simplify`, which is also the function: calling the package calls
it).  Pure numpy: no files, no printing.
"""

from . import simplify
from .builder.curve import DEFAULT_BOUND, DEFAULT_TENSION, Curve, build
from .builder.curveset import CurveSet, build_set
from .errors import SplineError

__all__ = [
    "DEFAULT_BOUND", "DEFAULT_TENSION", "Curve", "CurveSet", "SplineError", "build", "build_set",
    "simplify",
]  # fmt: skip
__version__ = "0.1.0"
