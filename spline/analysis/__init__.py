"""The geometry report's analyses of built segments: pure functions of ``(k, 4, 2)`` arrays.

:mod:`.shape` (control-point rows and power coefficients, shared by all),
:mod:`.bounds` and :mod:`.roots` (the exact box), :mod:`.inflection`,
:mod:`.convexity`, :mod:`.crossings` (self-intersections; the one user of
shapely) and :mod:`.records` (the per-segment table).  :mod:`spline.report`
puts them together; :mod:`spline.region` answers area and containment.
"""
