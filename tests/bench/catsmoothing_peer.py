"""The catsmoothing peer of ``cardinal sample --format geojson``: IN.geojson OUT.geojson N.

Reads the FeatureCollection of LineStrings at once, smooths every line with
``catsmoothing.smooth_linestrings`` (its centripetal Catmull-Rom, Rust) to N
points a line, and writes the lines back as a GeoJSON FeatureCollection.
"""

import json
import sys

import shapely
from catsmoothing import smooth_linestrings

source, target, points = sys.argv[1], sys.argv[2], int(sys.argv[3])
with open(source, encoding="utf-8") as handle:
    doc = json.load(handle)
lines = [shapely.LineString(f["geometry"]["coordinates"]) for f in doc["features"]]
smooth = smooth_linestrings(lines, n_pts=[points] * len(lines))
features = [
    {
        "type": "Feature",
        "properties": f["properties"],
        "geometry": json.loads(shapely.to_geojson(g)),
    }
    for f, g in zip(doc["features"], smooth, strict=True)
]
with open(target, "w", encoding="utf-8") as handle:
    json.dump({"type": "FeatureCollection", "features": features}, handle)
