#!/usr/bin/env python3
"""Check brittle's maximum-likelihood τ against the `powerlaw` package.

    python3 -m pip install powerlaw
    python3 examples/tau_crosscheck.py SWEEP_DIR      # after `brittle analyze SWEEP_DIR`

For each radius in SWEEP_DIR/analysis/summary.json, this pools the fragment
masses (g) of every run at the energy brittle measured τ at (`tau_energy`),
as brittle does, and fits a continuous power law with `powerlaw.Fit`
(Alstott, Bullmore & Plenz 2014), an independent implementation of Clauset,
Shalizi & Newman (2009): x_min by the smallest Kolmogorov–Smirnov distance,
then the MLE of the exponent. It prints both fits, and the two exponents at
each other's x_min, where they must agree to round-off (the MLE at fixed x_min
is one formula). brittle tries at most 200 x_min candidates evenly spaced in
rank, powerlaw every distinct value; their KS distances differ by at most 1/n
in how the empirical CDF steps are counted; so their x_min may differ.
"""
import csv
import json
import sys
from pathlib import Path

import numpy as np
import powerlaw


def masses_at(sweep: Path, radius: float, energy: float) -> np.ndarray:
    out = []
    with open(sweep / "runs.csv") as f:
        for row in csv.DictReader(f):
            if float(row["radius"]) == radius and float(row["energy"]) == energy:
                with open(sweep / row["dir"] / "fragments.csv") as g:
                    out += [float(r["mass"]) for r in csv.DictReader(g)]
    return np.array(out)


def mle(x: np.ndarray, x_min: float) -> float:
    tail = x[x >= x_min]
    return 1.0 + len(tail) / np.log(tail / x_min).sum()


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    sweep = Path(sys.argv[1])
    summary = json.loads((sweep / "analysis" / "summary.json").read_text())
    for r in summary["radii"]:
        if r.get("tau_mle") is None:
            print(f"R = {r['radius']} cm: no τ in summary.json")
            continue
        x = masses_at(sweep, r["radius"], r["tau_energy"])
        fit = powerlaw.Fit(x, discrete=False, verbose=False)
        ours, ours_xmin = r["tau_mle"]["value"], r["tau_mle_xmin"]
        print(f"R = {r['radius']} cm, E_0 = {r['tau_energy']:.4g} erg, {len(x)} fragments")
        print(f"  brittle   τ = {ours:.4f} at x_min = {ours_xmin:.4g} g "
              f"({(x >= ours_xmin).sum()} in the tail)")
        print(f"  powerlaw  τ = {fit.power_law.alpha:.4f} at x_min = {fit.xmin:.4g} g "
              f"({(x >= fit.xmin).sum()} in the tail), KS D = {fit.power_law.D:.4f}")
        at_ours = powerlaw.Fit(x, discrete=False, xmin=ours_xmin, verbose=False).power_law.alpha
        print(f"  at brittle's x_min: powerlaw τ = {at_ours:.6f}, formula {mle(x, ours_xmin):.6f}")
        fails = abs(at_ours - ours) > 1e-9 * ours
        if fails:
            print("  MISMATCH at the same x_min")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
