#!/usr/bin/env python3
"""Does a seed (one lattice and disc offset) carry over from energy to energy?

A sweep runs the same seeds at many energies, so the runs of one seed share
their lattice. `brittle analyze` resamples the runs of each energy apart.
This script asks two questions of a runs folder, per radius, on
m_2/m_tot at the runs' ends (summary.json's m_second):

* `effects RUNS`: the seed effect. Over the energies run at seeds 1–20
  (at least two, near the peak: all such energies), each run's residual
  from its energy's mean, averaged per seed; the variance of those 20 seed
  means against the same with the residuals shuffled among seeds within
  each energy (2,000 shuffles): the p-value that seeds carry nothing.
* `ec RUNS`: E_c (the fit of the top, as `analyze --ec fit`, the stretch
  found again per resample) with three 95% intervals (1,000 resamples):
  runs resampled within each energy (analyze's); seeds resampled, each
  drawn seed bringing its runs at every energy (the cluster bootstrap: the
  seeds are the independent units); and seeds 1–10 alone, the seeds every
  energy has (a balanced design, no energy's mean made of other seeds
  than its neighbours'), seeds resampled.

Exploratory (session 32): no margin was fixed before it. Standard library
only; uses ec_shift.py's top_stretch and fit_vertex.

Usage:
    python3 seed_effects.py effects RUNS_DIR
    python3 seed_effects.py ec RUNS_DIR
"""

import collections
import glob
import json
import math
import os
import random
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ec_shift import fit_vertex, mean_se, top_stretch  # noqa: E402


def read(runs):
    """Per radius: {energy: {seed: m_2/m_tot}}."""
    by_radius = collections.defaultdict(lambda: collections.defaultdict(dict))
    for path in glob.glob(os.path.join(runs, "*", "summary.json")):
        with open(path) as f:
            s = json.load(f)
        by_radius[s["radius"]][s["energy"]][s["seed"]] = s["m_second"] / s["total_mass"]
    if not by_radius:
        raise SystemExit(f"error: no finished runs (summary.json) in {runs}")
    return by_radius


def effects(runs):
    rng = random.Random(1)
    seeds = list(range(1, 21))
    for radius, d in sorted(read(runs).items()):
        energies = [e for e in sorted(d) if all(s in d[e] for s in seeds)]
        if len(energies) < 2:
            print(f"R = {radius:g} cm: fewer than two energies with seeds 1-20")
            continue
        res = [[d[e][s] - statistics.mean(d[e][k] for k in seeds) for s in seeds] for e in energies]

        def spread(cols):
            return statistics.pvariance([statistics.mean(c[i] for c in cols) for i in range(len(seeds))])

        observed = spread(res)
        shuffles, above = 2000, 0
        for _ in range(shuffles):
            cols = [rng.sample(c, len(c)) for c in res]
            above += spread(cols) >= observed
        print(
            f"R = {radius:g} cm: {len(energies)} energies ({energies[0]:.3g}-{energies[-1]:.3g} erg) at seeds 1-20; "
            f"variance of the seed means {observed:.2e}, p = {above / shuffles:.3f} (shuffled within energies)"
        )


def ec_of(energies, cols):
    ms = [mean_se(c) for c in cols]
    y = [a for a, _ in ms]
    lo, hi = top_stretch(y, [b for _, b in ms])
    return math.exp(fit_vertex([math.log(e) for e in energies], y, [len(c) for c in cols], lo, hi))


def interval(d, seeds, by_seed, resamples, rng):
    energies = [e for e in sorted(d) if any(s in d[e] for s in seeds)]
    if seeds != sorted({s for e in d for s in d[e]}):
        energies = [e for e in energies if all(s in d[e] for s in seeds)]
    if len(energies) < 3:
        return f"— ({len(energies)} energies with these seeds)"
    runs_at = lambda e, drawn: [d[e][s] for s in drawn if s in d[e]]  # noqa: E731
    value = ec_of(energies, [runs_at(e, seeds) for e in energies])
    reps = []
    for _ in range(resamples):
        if by_seed:
            drawn = [rng.choice(seeds) for _ in seeds]
            cols = [runs_at(e, drawn) for e in energies]
            if any(not c for c in cols):
                continue
        else:
            cols = [[rng.choice(c) for _ in c] for c in (runs_at(e, seeds) for e in energies)]
        reps.append(ec_of(energies, cols))
    reps.sort()
    n = len(reps)
    return f"{value:.3e} [{reps[int(0.025 * n)]:.3e}, {reps[int(0.975 * n) - 1]:.3e}]"


def ec(runs, resamples=1000):
    for radius, d in sorted(read(runs).items()):
        rng = random.Random(7)
        every = sorted({s for e in d for s in d[e]})
        print(
            f"R = {radius:g} cm: E_c (erg) runs resampled per energy {interval(d, every, False, resamples, rng)}; "
            f"seeds resampled {interval(d, every, True, resamples, rng)}; "
            f"seeds 1-10 alone {interval(d, list(range(1, 11)), True, resamples, rng)}"
        )


def main():
    args = sys.argv[1:]
    if len(args) == 2 and args[0] == "effects":
        return effects(args[1])
    if len(args) == 2 and args[0] == "ec":
        return ec(args[1])
    raise SystemExit(__doc__)


if __name__ == "__main__":
    main()
