#!/usr/bin/env python3
"""Crack paths by class and by distance from the impact point, from full
run folders (cracks.csv, polygons.csv): per energy, class and distance band
of the chord's midpoint, the number of paths, their length per run (cm) and
the median over paths of their median and first break times (ms).

    python3 examples/crack_paths_by_distance.py SWEEP_DIR [BANDS_CM]

BANDS_CM: comma-separated band edges in cm (default 0,6,12,1000). The
impact point is the projectile polygon of largest x at t = 0 (as brittle
chooses it). Needs only the standard library.
"""
import csv
import glob
import math
import os
import statistics
import sys


def main():
    sweep = sys.argv[1]
    edges = [float(x) for x in (sys.argv[2] if len(sys.argv) > 2 else "0,6,12,1000").split(",")]
    rows, seeds = [], {}
    for d in sorted(glob.glob(os.path.join(sweep, "runs", "R*"))):
        if not os.path.isfile(os.path.join(d, "cracks.csv")):
            continue  # a lean folder
        energy = float(os.path.basename(d).split("_E")[1].split("_")[0])
        seeds[energy] = seeds.get(energy, 0) + 1
        polys = list(csv.DictReader(open(os.path.join(d, "polygons.csv"))))
        centre = max((p for p in polys if p["projectile"] == "true"),
                     key=lambda p: (float(p["x0"]), -int(p["id"])))
        ix, iy = float(centre["x0"]), float(centre["y0"])
        for r in csv.DictReader(open(os.path.join(d, "cracks.csv"))):
            mx = (float(r["x_start"]) + float(r["x_end"])) / 2
            my = (float(r["y_start"]) + float(r["y_end"])) / 2
            rows.append((energy, r["class"], math.hypot(mx - ix, my - iy), float(r["length"]),
                         float(r["t_first"]), float(r["t_median"])))
    print("energy_erg,class,band_cm,n_paths,length_per_run_cm,median_t_median_ms,median_t_first_ms")
    for energy in sorted(seeds):
        for cls in ("radial", "transverse", "oblique"):
            for lo, hi in zip(edges, edges[1:]):
                sel = [r for r in rows if r[0] == energy and r[1] == cls and lo <= r[2] < hi]
                if not sel:
                    print(f"{energy:g},{cls},{lo:g}-{hi:g},0,0,,")
                    continue
                per_run = sum(r[3] for r in sel) / seeds[energy]
                tm = statistics.median(r[5] for r in sel) * 1e3
                tf = statistics.median(r[4] for r in sel) * 1e3
                print(f"{energy:g},{cls},{lo:g}-{hi:g},{len(sel)},{per_run:.1f},{tm:.2f},{tf:.2f}")


if __name__ == "__main__":
    main()
