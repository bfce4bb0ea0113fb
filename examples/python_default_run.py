"""The default run of `brittle run` from Python, and its fragment mass
distribution.

    python3 -m pip install ./crates/brittle-py matplotlib pandas
    python3 examples/python_default_run.py [OUT.png]

Runs the paper's impact (R = 20 cm, E_0 = 1.6e8 erg, seed 1; ~15 s), checks
that stepping it by hand gives the same fragments as `brittle.run`, and
plots n(m), the number of fragments per unit mass (1/g, log-binned), with
the power law m^-tau of the paper (tau = 1.93) for the eye over the
fragments of two polygons and more. Writes OUT.png
(default fragment_masses.png).
"""

import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import brittle

out = sys.argv[1] if len(sys.argv) > 1 else "fragment_masses.png"
cfg = brittle.Config()  # the defaults: what `brittle run` runs

start = time.perf_counter()
run = brittle.run(cfg)
print(f"brittle.run: {run.summary['n_fragments']} fragments in {time.perf_counter() - start:.1f} s")

# The same run, stepped from Python: a loop where your own diagnostics go.
sim = brittle.Simulation(cfg)
start = time.perf_counter()
largest = []
while not sim.finished:
    sim.step(1000)
    f = sim.fragments()
    largest.append((sim.time, f["mass"].max() / sim.masses().sum()))
print(f"Simulation.step: {sim.steps} steps in {time.perf_counter() - start:.1f} s")
frags = sim.fragments()
assert np.array_equal(frags["mass"], run.fragments["mass"].to_numpy()), "stepping differs from run"
e = sim.energy_balance()
print(f"energy: cracking {e['cracking']:.3e} erg of E_0 = {e['initial']:.3e} erg, ledger error {e['error'] / e['initial']:.1e}")

# n(m): fragments per mass bin / bin width, over all but the largest fragment.
m = np.sort(run.fragments["mass"].to_numpy())[:-1]
edges = np.logspace(np.log10(m.min()), np.log10(m.max()), 12)
counts, _ = np.histogram(m, edges)
centres = np.sqrt(edges[1:] * edges[:-1])
keep = counts > 0
density = counts[keep] / np.diff(edges)[keep]

fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
ax.loglog(centres[keep], density, "o", label="brittle, default run")
# The guide over the fragments of two polygons and more (m >= 2 rho h a^2,
# where the analysis fits tau), through the first such bin.
x, y = centres[keep], density
tail = x >= 2 * cfg["density"] * cfg["thickness"] * cfg["cell_size"] ** 2
ref = y[tail][0] * (x[tail] / x[tail][0]) ** -1.93
ax.loglog(x[tail], ref, "--", color="grey", label=r"$m^{-1.93}$ (paper's $\tau$)")
ax.set_xlabel("fragment mass m (g)")
ax.set_ylabel("n(m) (fragments per g)")
ax.set_title(f"R = {cfg['radius']:g} cm, E$_0$ = {cfg['energy']:.2g} erg")
ax.legend()
t, big = np.array(largest).T
bx.plot(t * 1e3, big)
bx.set_xlabel("time (ms)")
bx.set_ylabel(r"$m_{max}/m_{tot}$")
bx.set_title("largest fragment while stepping")
fig.tight_layout()
fig.savefig(out, dpi=150)
print(f"wrote {out}")
