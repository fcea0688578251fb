"""The one exception family of the library."""


class SplineError(ValueError):
    """Invalid input to :mod:`spline`; the message names the argument and the value."""
