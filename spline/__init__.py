"""cardinal's numeric library: natural-bias cardinal splines as Bezier segments.

``build`` turns points into a :class:`Curve` whose ``segments`` ``(k, 4, 2)``
array is the one currency of the program.  Pure numpy: no files, no printing.
"""

from .builder.curve import DEFAULT_BOUND, DEFAULT_TENSION, Curve, build
from .errors import SplineError

__all__ = ["DEFAULT_BOUND", "DEFAULT_TENSION", "Curve", "SplineError", "build"]
__version__ = "0.1.0"
