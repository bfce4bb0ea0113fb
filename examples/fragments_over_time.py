#!/usr/bin/env python3
"""The fragments a run had at earlier times, from its full run folder
(beams.csv: every beam's break time; polygons.csv: every polygon's mass):
at each time t, the fragments are the connected components of the beams
still intact at t (MODEL §1.11, as brittle finds them at the end), so
m_max/m_tot, m_2/m_tot, the number of fragments and M2/M1 (the moments
without the largest fragment, g) follow the run through time, from the
first break to its end. For the question "would the run's fragments have
changed had it gone on, or had it stopped earlier?" (the stop rule).

    python3 examples/fragments_over_time.py RUN_DIR [STEP_MS] > fragments_t.csv

STEP_MS: the spacing of the times in ms (default 1). The last row is the
run's end; it is checked against the run's own summary.json (m_max,
m_second, n_fragments), and the script exits 1 if they differ. Needs only
the standard library. Lean run folders (`--lean`) have no beams.csv.
"""
import csv
import json
import os
import sys


def main():
    run = sys.argv[1]
    step = float(sys.argv[2]) * 1e-3 if len(sys.argv) > 2 else 1e-3
    if not os.path.isfile(os.path.join(run, "beams.csv")):
        sys.exit(f"{run}: no beams.csv (a lean run folder?): a full run folder is needed")
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(run, "polygons.csv")) as f:
        mass = [float(p["mass"]) for p in csv.DictReader(f)]
    intact, broken = [], []
    with open(os.path.join(run, "beams.csv")) as f:
        for b in csv.DictReader(f):
            ends = (int(b["i"]), int(b["j"]))
            if b["broken"] == "true":
                broken.append((float(b["t_break"]), ends))
            else:
                intact.append(ends)
    # Backwards in time: from the end state, put the broken beams back, the
    # latest first; at each time t the beams broken after t are back.
    parent = list(range(len(mass)))
    size = mass[:]

    def find(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    def join(a, b):
        a, b = find(a), find(b)
        if a != b:
            if size[a] < size[b]:
                a, b = b, a
            parent[b] = a
            size[a] += size[b]

    def observe(t):
        roots = sorted((size[k] for k in range(len(mass)) if find(k) == k), reverse=True)
        total = sum(roots)
        rest = roots[1:]
        m1, m2 = sum(rest), sum(m * m for m in rest)
        return {
            "time_ms": t * 1e3,
            "n_fragments": len(roots),
            "m_max_frac": roots[0] / total,
            "m_second_frac": (roots[1] / total) if len(roots) > 1 else 0.0,
            "mbar_g": (m2 / m1) if m1 > 0 else 0.0,
            "m_max_g": roots[0],
            "m_second_g": roots[1] if len(roots) > 1 else 0.0,
        }

    for i, j in intact:
        join(i, j)
    end = summary["duration"]
    rows = [observe(end)]
    last = rows[0]
    if not (abs(last["m_max_g"] - summary["m_max"]) <= 1e-9 * summary["m_max"]
            and abs(last["m_second_g"] - summary["m_second"]) <= 1e-9 * max(summary["m_second"], 1.0)
            and last["n_fragments"] == summary["n_fragments"]):
        sys.exit(f"{run}: the fragments at the end ({last}) are not the run's own "
                 f"(m_max {summary['m_max']}, m_second {summary['m_second']}, "
                 f"{summary['n_fragments']} fragments)")
    broken.sort(reverse=True)
    first = broken[-1][0] if broken else end
    times = []
    t = step * int(end / step)
    while t >= first - step:
        if t < end:
            times.append(max(t, 0.0))
        t -= step
    k = 0
    for t in times:
        while k < len(broken) and broken[k][0] > t:
            join(*broken[k][1])
            k += 1
        rows.append(observe(t))
    w = csv.DictWriter(sys.stdout, fieldnames=list(rows[0].keys()), lineterminator="\n")
    w.writeheader()
    for r in reversed(rows):
        w.writerow({k: f"{v:.6g}" if isinstance(v, float) else v for k, v in r.items()})


if __name__ == "__main__":
    main()
