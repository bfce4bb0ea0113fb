"""Compare brittle's Voronoi cells with scipy.spatial.Voronoi (Qhull), an
independent construction, on the same generator points.

Reads JSON from stdin: {"generators": [[x, y], ...], "cells": [[[x, y], ...], ...],
"neighbours": [[j, ...], ...], "interior": [k, ...], "min_side": s}. For every
interior cell k (whose Voronoi neighbours are all cells of the disc), it
compares the area and centroid of Qhull's region of generator k with brittle's
cell k, and the neighbours across ridges longer than 10 min_side with
brittle's. Prints JSON with the largest deviations."""
import json
import sys

import numpy as np
from scipy.spatial import Voronoi

d = json.load(sys.stdin)
g = np.array(d["generators"])
vor = Voronoi(g)
ridges = {}
for (p, q), verts in zip(vor.ridge_points, vor.ridge_vertices):
    if -1 in verts:
        continue
    length = np.linalg.norm(vor.vertices[verts[0]] - vor.vertices[verts[1]])
    ridges.setdefault(int(p), []).append((int(q), length))
    ridges.setdefault(int(q), []).append((int(p), length))


def area_centroid(p):
    x, y = p[:, 0], p[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    c = x * yn - xn * y
    a = c.sum() / 2
    return a, np.array([((x + xn) * c).sum(), ((y + yn) * c).sum()]) / (6 * a)


worst_area = worst_centroid = 0.0
neighbour_mismatches = 0
for k in d["interior"]:
    region = vor.regions[vor.point_region[k]]
    assert -1 not in region and region, f"cell {k} unbounded in Qhull"
    p = vor.vertices[region]
    p = p[np.argsort(np.arctan2(p[:, 1] - g[k, 1], p[:, 0] - g[k, 0]))]
    a_ref, c_ref = area_centroid(p)
    a, c = area_centroid(np.array(d["cells"][k]))
    worst_area = max(worst_area, abs(a - a_ref) / a_ref)
    worst_centroid = max(worst_centroid, float(np.linalg.norm(c - c_ref)))
    ref = {q for q, length in ridges.get(k, []) if length > 10 * d["min_side"]}
    every = {q for q, _ in ridges.get(k, [])}
    ours = set(d["neighbours"][k])
    # Ours keep the sides longer than min_side: all of Qhull's long ridges,
    # and nothing that is not a Qhull ridge.
    if not ref <= ours <= every:
        neighbour_mismatches += 1
print(json.dumps({
    "n_interior": len(d["interior"]),
    "max_rel_area": worst_area,
    "max_centroid": worst_centroid,
    "neighbour_mismatches": neighbour_mismatches,
}))
