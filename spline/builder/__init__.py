"""The build: points -> tangent directions -> magnitudes -> tension -> Bezier segments.

:mod:`.tangents` gives each segment's (leaving, arriving) base tangents,
:mod:`.bias` their magnitudes (natural, none, manual, and the bound),
:mod:`.hermite` the control points, and :mod:`.curve` runs them block by
block behind :func:`spline.build`, the one door.
"""
