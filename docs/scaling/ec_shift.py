#!/usr/bin/env python3
"""How far E_c moves between two times of looking, or between two radii.

`brittle analyze --ec fit` gives E_c per radius (and `--observed-at K` per
time) each with its own bootstrap interval over seeds. A difference needs
its own interval:

* `times RUNS K1 K2`: the same runs read at two times. Each energy's runs
  are resampled once and both times read from the same resample (paired),
  so the shift's interval is much narrower than the two intervals' overlap
  suggests. Printed per radius: E_c(K2)/E_c(K1) − 1 as a percentage.
* `radii RUNS R1 R2 K`: two radii's runs (independent), resampled apart;
  the shift of the specific energy e_c = E_c/m_tot (erg/g) from R1 to R2,
  read at K (the question of the paper's "E_c/m_tot falls by ≈ 9% from
  R = 20 to 30").
* `late RUNS K`: how much breaking is left after K: per radius, the beams
  broken per run in each window between the runs' observations, and how
  many runs break, change their largest or their second fragment after K.

E_c is the fit of the top as `brittle analyze --ec fit` has it: the
least-squares parabola in ln E_0 through the top of m_2/m_tot at half
maximum, the stretch found on the means and found again on every
resample (from session 32, as analyze), the vertex clamped to the stretch;
the script reproduces analyze's values.
Intervals are 95% percentile intervals; the resamples draw seeds, each
bringing its runs at every energy (as `analyze --bootstrap seeds`), or,
with `--by-runs` anywhere on the line, each energy's runs apart. K is in s/cm as in
`observe_per_radius`; a K at the run's end (within 0.1%) reads the run's
end (summary.json's own m_second). Standard library only.

Usage:
    python3 ec_shift.py times RUNS_DIR K1 K2 [RESAMPLES] [--by-runs]
    python3 ec_shift.py radii RUNS_DIR R1 R2 K [RESAMPLES] [--by-runs]
    python3 ec_shift.py late RUNS_DIR K
"""

import glob
import json
import math
import os
import random
import sys
from collections import defaultdict


def m2_frac_at(summary, k):
    """m_2/m_tot of one run as it was at k × R (s/cm)."""
    for o in summary["observations"]:
        if abs(o["time_per_radius"] - k) < 1e-12:
            return o["m_second"] / summary["total_mass"]
    if abs(k * summary["radius"] - summary["duration"]) <= 1e-3 * summary["duration"]:
        return summary["m_second"] / summary["total_mass"]
    raise SystemExit(f"error: run seed {summary['seed']} E {summary['energy']} has no observation at {k} s/cm")


def top_stretch(y, se, level=0.5):
    """brittle's stats::top_stretch: the stretch above level × max, bridging one point within its error."""
    k = max(range(len(y)), key=lambda i: y[i])
    h = level * y[k]
    above = lambda i: y[i] > h  # noqa: E731
    lo = hi = k
    while lo > 0:
        if above(lo - 1):
            lo -= 1
        elif y[lo - 1] + se[lo - 1] > h and lo >= 2 and above(lo - 2):
            lo -= 2
        else:
            break
    n = len(y)
    while hi + 1 < n:
        if above(hi + 1):
            hi += 1
        elif y[hi + 1] + se[hi + 1] > h and hi + 2 < n and above(hi + 2):
            hi += 2
        else:
            break
    while hi - lo < 2 and hi - lo + 1 < n:
        left = y[lo - 1] if lo > 0 else -math.inf
        right = y[hi + 1] if hi + 1 < n else -math.inf
        if left >= right:
            lo -= 1
        else:
            hi += 1
    return lo, hi


def fit_vertex(x, y, w, lo, hi):
    """brittle's stats::fit_vertex: the weighted least-squares parabola's vertex, clamped to the stretch."""
    k = max(range(lo, hi + 1), key=lambda i: y[i])
    if hi < lo + 2:
        return x[k]
    idx = range(lo, hi + 1)
    sw = sum(w[i] for i in idx)
    xm = sum(w[i] * x[i] for i in idx) / sw
    s = (x[hi] - x[lo]) / 2
    m = [0.0] * 5
    r = [0.0] * 3
    for i in idx:
        u = (x[i] - xm) / s
        for p in range(5):
            m[p] += w[i] * u**p
            if p < 3:
                r[p] += w[i] * u**p * y[i]
    mat = [[m[0], m[1], m[2]], [m[1], m[2], m[3]], [m[2], m[3], m[4]]]

    def det3(a):
        return (
            a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
        )

    d = det3(mat)
    if d == 0 or not math.isfinite(d):
        return x[k]

    def col(c):
        a = [row[:] for row in mat]
        for j in range(3):
            a[j][c] = r[j]
        return det3(a) / d

    c0, b, a = col(0), col(1), col(2)
    if a >= 0 or not math.isfinite(a) or not math.isfinite(b):
        return x[k]
    u = min(max(-b / (2 * a), (x[lo] - xm) / s), (x[hi] - xm) / s)
    return xm + s * u


def mean_se(v):
    n = len(v)
    mu = sum(v) / n
    var = sum((a - mu) ** 2 for a in v) / (n - 1) if n > 1 else 0.0
    return mu, math.sqrt(var / n)


def read_runs(runs, times):
    """{radius: {energy: [(seed, m_tot, m_2/m_tot at each of times)]}} of the finished runs."""
    by_radius = defaultdict(lambda: defaultdict(list))
    for f in sorted(glob.glob(os.path.join(runs, "*", "summary.json"))):
        with open(f) as fh:
            s = json.load(fh)
        by_radius[s["radius"]][s["energy"]].append((s["seed"], s["total_mass"], *[m2_frac_at(s, k) for k in times]))
    return by_radius


class Curve:
    """One radius's m_2/m_tot over energy at one time (column j of its runs), ready to resample."""

    def __init__(self, pts, j):
        self.energies = sorted(pts)
        self.x = [math.log(e) for e in self.energies]
        self.cols = [sorted(pts[e]) for e in self.energies]
        self.w = [len(c) for c in self.cols]
        self.j = j
        ms = [mean_se([r[j] for r in c]) for c in self.cols]
        self.lo, self.hi = top_stretch([a for a, _ in ms], [b for _, b in ms])
        self.ln_ec = fit_vertex(self.x, [a for a, _ in ms], self.w, self.lo, self.hi)
        self.mass = sum(r[1] for c in self.cols for r in c) / sum(self.w)

    def draw(self, rng):
        """One resample: per energy, the indices of its runs drawn. By seeds (the
        default, as `analyze --bootstrap seeds`): seeds drawn with replacement from
        all the curve's seeds, each bringing its runs at every energy (a draw that
        leaves an energy empty is drawn again); with --by-runs each energy's runs
        apart."""
        if BY_RUNS:
            return [[rng.randrange(len(c)) for _ in c] for c in self.cols]
        seeds = sorted({r[0] for c in self.cols for r in c})
        while True:
            drawn = [rng.choice(seeds) for _ in seeds]
            times = {s: drawn.count(s) for s in set(drawn)}
            picks = [[i for i, r in enumerate(c) for _ in range(times.get(r[0], 0))] for c in self.cols]
            if all(picks):
                return picks

    def ln_ec_of(self, picks, j=None):
        """ln E_c of one resample (`picks`: per energy, the indices of its runs drawn), its stretch found again on it."""
        j = self.j if j is None else j
        ms = [mean_se([c[i][j] for i in p]) for c, p in zip(self.cols, picks)]
        y = [a for a, _ in ms]
        lo, hi = top_stretch(y, [b for _, b in ms])
        return fit_vertex(self.x, y, [len(p) for p in picks], lo, hi)


def percent_interval(shifts):
    shifts = sorted(shifts)
    n = len(shifts)
    return math.expm1(shifts[int(0.025 * n)]), math.expm1(shifts[int(0.975 * n) - 1])


def times(runs, k1, k2, resamples):
    rng = random.Random(33)
    for radius, pts in sorted(read_runs(runs, [k1, k2]).items()):
        c1, c2 = Curve(pts, 2), Curve(pts, 3)
        shifts = []
        for _ in range(resamples):
            picks = c1.draw(rng)
            shifts.append(c2.ln_ec_of(picks) - c1.ln_ec_of(picks))
        lo, hi = percent_interval(shifts)
        print(
            f"R = {radius:g} cm: E_c {math.exp(c1.ln_ec):.3e} erg at {k1:g} s/cm, {math.exp(c2.ln_ec):.3e} at {k2:g}; "
            f"shift {math.expm1(c2.ln_ec - c1.ln_ec):+.1%} [{lo:+.1%}, {hi:+.1%}] "
            f"(paired, {resamples} resamples, {sum(c1.w)} runs)"
        )


def radii(runs, r1, r2, k, resamples):
    by_radius = read_runs(runs, [k])
    for r in (r1, r2):
        if r not in by_radius:
            raise SystemExit(f"error: no finished runs at R = {r:g} cm in {runs} (radii: {sorted(by_radius)})")
    rng = random.Random(33)
    a, b = Curve(by_radius[r1], 2), Curve(by_radius[r2], 2)
    # e_c = E_c / m_tot: ln e_c(R2) − ln e_c(R1).
    offset = math.log(a.mass) - math.log(b.mass)
    shifts = [b.ln_ec_of(b.draw(rng)) - a.ln_ec_of(a.draw(rng)) + offset for _ in range(resamples)]
    lo, hi = percent_interval(shifts)
    ea, eb = math.exp(a.ln_ec) / a.mass, math.exp(b.ln_ec) / b.mass
    print(
        f"at {k:g} s/cm: e_c {ea:.4g} erg/g at R = {r1:g} cm ({sum(a.w)} runs), {eb:.4g} at R = {r2:g} ({sum(b.w)} runs); "
        f"shift {eb / ea - 1:+.1%} [{lo:+.1%}, {hi:+.1%}] ({resamples} resamples)"
    )


def late(runs, k):
    by_radius = defaultdict(list)
    for f in sorted(glob.glob(os.path.join(runs, "*", "summary.json"))):
        with open(f) as fh:
            by_radius[None].append(json.load(fh))
    per = defaultdict(list)
    for s in by_radius[None]:
        per[s["radius"]].append(s)
    for radius, ss in sorted(per.items()):
        windows = defaultdict(float)
        broke = largest = second = 0
        for s in ss:
            obs = sorted(s["observations"], key=lambda o: o["time_per_radius"])
            at = [o for o in obs if abs(o["time_per_radius"] - k) < 1e-12]
            if not at:
                raise SystemExit(f"error: run seed {s['seed']} E {s['energy']} has no observation at {k} s/cm")
            at = at[0]
            previous = (0.0, 0)
            for o in obs + [{"time_per_radius": s["duration"] / s["radius"], "n_broken": s["n_broken"]}]:
                windows[(previous[0], o["time_per_radius"])] += o["n_broken"] - previous[1]
                previous = (o["time_per_radius"], o["n_broken"])
            broke += s["n_broken"] > at["n_broken"]
            largest += s["m_max"] != at["m_max"]
            second += s["m_second"] != at["m_second"]
        n = len(ss)
        # Windows keyed by their ends in ms/cm, rounded so that runs' ends a step apart merge.
        merged = defaultdict(float)
        for (a, b), v in windows.items():
            merged[(round(a * 1e3, 3), round(b * 1e3, 3))] += v
        cells = ", ".join(f"{a:g}–{b:g}: {v / n:.3g}" for (a, b), v in sorted(merged.items()))
        print(f"R = {radius:g} cm, {n} runs: beams broken per run in each window (ms/cm) {cells}")
        print(
            f"    after {k * 1e3:g} ms/cm: {broke} runs break again, {largest} change their largest "
            f"fragment, {second} their second"
        )


BY_RUNS = False


def main():
    global BY_RUNS
    args = sys.argv[1:]
    if "--by-runs" in args:
        BY_RUNS = True
        args.remove("--by-runs")
    try:
        if len(args) >= 4 and args[0] == "times":
            return times(args[1], float(args[2]), float(args[3]), int(args[4]) if len(args) > 4 else 2000)
        if len(args) == 3 and args[0] == "late":
            return late(args[1], float(args[2]))
        if len(args) >= 5 and args[0] == "radii":
            return radii(args[1], float(args[2]), float(args[3]), float(args[4]), int(args[5]) if len(args) > 5 else 2000)
    except ValueError as e:
        raise SystemExit(f"error: {e}\n{__doc__}")
    raise SystemExit(__doc__)


if __name__ == "__main__":
    main()
