"""Shapely geometry arrays in, smoothed geometry arrays out: a GeoSeries in one call.

Notation: ``coords`` all positions ``(N, 2)``, ``offsets`` shapely's ragged
offsets (``shapely.to_ragged_array``): for lines ``(line starts,)``, for
polygons ``(ring starts, polygon starts)``, and one level more for the Multi
forms; every line or ring is one curve.

:func:`smooth` takes an array of one geometry type (LineString,
MultiLineString, Polygon, MultiPolygon: what ``shapely.to_ragged_array``
takes), builds every line or ring as one set (:func:`spline.build_set`: rings
closed, the ring's closing position dropped), samples each curve, and gives
back the same geometry type with the same structure (``from_ragged_array``):
a polygon keeps its holes, each ring its direction, a line its ends.  No
geometry may be empty or missing, and a line or ring that cannot be built
(two distinct points) is refused, numbered among all lines and rings in
order.  With geopandas::

    smoothed = geopandas.GeoSeries(spline.ragged.smooth(gdf.geometry.values), crs=gdf.crs)

and with dask-geopandas, per partition on a cluster::

    ddf.geometry.map_partitions(lambda s: geopandas.GeoSeries(smooth(s.values), index=s.index))

It needs nothing beyond shapely, which cardinal already depends on.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .builder.curveset import build_set
from .errors import SplineError
from .points import Array, Index, offsets_of
from .sample import flatten, per_segment_set


def _flat(lines: list[Array]) -> tuple[Array, Index]:
    sizes = np.array([len(p) for p in lines], dtype=np.int64)
    coords = np.concatenate(lines) if lines else np.zeros((0, 2))
    return coords, offsets_of(sizes).astype(np.int64)


def smooth(
    geometries: Any,
    *,
    per_segment: int | None = None,
    tolerance: float | None = None,
    **build_kwargs: Any,
) -> Any:
    """The geometries with every line and ring made a smooth curve, sampled.

    Parameters
    ----------
    geometries : array_like of shapely geometries
        One type: LineString, MultiLineString, Polygon or MultiPolygon.
    per_segment : int, optional
        Points per Bezier segment (default 16, unless ``tolerance`` is given).
    tolerance : float, optional
        Flatten each curve within this distance instead (:func:`spline.sample.flatten`).
    **build_kwargs
        :func:`spline.build_set` keywords (``tension``, ``bias``, ``tangents``, ...).

    Examples
    --------
    >>> import shapely
    >>> square = shapely.Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (1, 2), (2, 2)]])
    >>> out = smooth([square, square], per_segment=4)
    >>> [len(g.interiors) for g in out], round(float(out[0].exterior.length), 3)
    ([1, 1], 18.246)
    """
    import shapely

    if per_segment is not None and tolerance is not None:
        raise SplineError("give `per_segment` or `tolerance`, not both")
    if "closed" in build_kwargs:
        raise SplineError("`closed` follows the geometry type: rings are closed, lines open")
    kind, coords, offsets = shapely.to_ragged_array(np.asarray(geometries, dtype=object))
    coords = np.ascontiguousarray(coords[:, :2], dtype=np.float64)
    starts = np.asarray(offsets[0], dtype=np.intp)
    rings = kind in (shapely.GeometryType.POLYGON, shapely.GeometryType.MULTIPOLYGON)
    try:
        built = build_set(coords, starts, closed=rings, **build_kwargs)
    except SplineError as exc:
        raise SplineError(
            f"line or ring {str(exc)[6:]}"
        ) from None  # "curve j: ..." -> "line or ring j: ..."
    if tolerance is not None:
        lines = [flatten(c.segments, tolerance).points for c in built.curves]
    else:
        n = 16 if per_segment is None else per_segment
        lines = [x.points for x in per_segment_set(built.segments, built.offsets, n)]
    new, line_offsets = _flat(lines)
    return shapely.from_ragged_array(kind, new, (line_offsets, *offsets[1:]))
