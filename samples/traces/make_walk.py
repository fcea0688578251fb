"""Write ``walk.csv``: a synthetic 1 Hz GPS walk with 3 m noise and a 60 s stop.

Deterministic (a fixed seed): ten minutes at 1.4 m/s around two corners of a
block near 60.17 N, 24.94 E, with a stop at a crossing half way, each fix
moved by Gaussian noise of 3 m (a phone's GPS in a city) and written as a GPS
logger would: ``time,lat,lon,ele``, 6 decimals of a degree (about 0.1 m).

Run from the repository root: ``python3 samples/traces/make_walk.py``.
"""

from __future__ import annotations

import math
import random
from pathlib import Path

LAT0, LON0 = 60.17, 24.94
METRES_PER_DEGREE = 111_320.0


def track() -> list[tuple[float, float]]:
    """East and north in metres, one fix a second: legs, a stop, legs."""
    legs = [(0.0, 1.0, 150), (1.0, 0.0, 120), (0.0, 0.0, 60), (1.0, 0.0, 90), (0.0, -1.0, 180)]
    x = y = 0.0
    out = []
    for ex, ny, seconds in legs:
        for _ in range(seconds):
            x, y = x + 1.4 * ex, y + 1.4 * ny
            out.append((x, y))
    return out


def main() -> None:
    rng = random.Random(20261220)
    rows = ["time,lat,lon,ele"]
    for t, (x, y) in enumerate(track()):
        x, y = x + rng.gauss(0, 3), y + rng.gauss(0, 3)
        lat = LAT0 + y / METRES_PER_DEGREE
        lon = LON0 + x / (METRES_PER_DEGREE * math.cos(math.radians(LAT0)))
        rows.append(f"{t},{lat:.6f},{lon:.6f},{12 + 0.01 * t:.1f}")
    Path(__file__).with_name("walk.csv").write_text("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
