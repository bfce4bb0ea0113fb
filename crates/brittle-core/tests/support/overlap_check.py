"""Overlaps of convex polygon pairs by GEOS (Python `shapely`), an independent
implementation of polygon intersection, for tests/overlap.rs.

Reads JSON from stdin: [[a, b], ...], each polygon a list of [x, y]. Prints,
per pair, [area, cx, cy, line]: the intersection's area and centroid, and the
largest distance between two points where the boundaries cross (0 if fewer
than two)."""
import json
import sys
from itertools import combinations

from shapely.geometry import Polygon

out = []
for a, b in json.load(sys.stdin):
    pa, pb = Polygon(a), Polygon(b)
    inter = pa.intersection(pb)
    if inter.area == 0.0:
        out.append([0.0, 0.0, 0.0, 0.0])
        continue
    crossing = pa.exterior.intersection(pb.exterior)
    pts = [g.coords[0] for g in getattr(crossing, "geoms", [crossing]) if g.geom_type == "Point"]
    line = max((((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2) ** 0.5 for p, q in combinations(pts, 2)),
               default=0.0)
    out.append([inter.area, inter.centroid.x, inter.centroid.y, line])
print(json.dumps(out))
