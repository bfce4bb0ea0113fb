"""The P-wave speed of the lattice measured in dynamic runs, to set beside
`brittle material`'s static one (docs/MATERIAL.md).

A projectile of low energy (E_0 = 1e6 erg x (R/20)^2, breaking off, so the
disc stays whole and the pulse is compressive) strikes discs of several
radii; the pulse "arrives" at the first instant a polygon within 3 cm of
the point opposite the impact moves faster than f times the projectile's
speed (f = 1e-3, 1e-2), sampled every 5 steps. The speed is the
difference of the distances travelled over the difference of the arrival
times between consecutive radii, which cancels the delay of the contact's
onset.

    python examples/pulse_speed.py [R ...]        # default radii 10 20 40

Prints per radius the arrival times and per pair of radii the speeds (cm/s).
Needs the brittle wheel (`maturin develop` in crates/brittle-py).
"""

import sys

import numpy as np

import brittle

THRESHOLDS = (1e-3, 1e-2)


def arrivals(radius: float) -> tuple[float, dict[float, float]]:
    """(distance from the impact point to the probed polygons in cm, the
    arrival time in s per threshold)."""
    sim = brittle.Simulation(
        brittle.Config(radius=radius, energy=1e6 * (radius / 20) ** 2, breaking=False),
        threads=1,
    )
    summary = sim.summary()
    impact = np.array(summary["impact_point"])
    v0 = summary["projectile_speed"]
    far = np.linalg.norm(sim.positions()[:, :2] + impact, axis=1) < 3.0
    distance = float(np.linalg.norm(sim.positions()[far, :2] - impact, axis=1).mean())
    out: dict[float, float] = {}
    while len(out) < len(THRESHOLDS) and sim.time < 10 * distance / 3e4:
        sim.step(5)
        v = sim.velocities()[far, :2]
        fastest = float(np.sqrt((v * v).sum(axis=1)).max())
        for f in THRESHOLDS:
            if f not in out and fastest > f * v0:
                out[f] = sim.time
    return distance, out


radii = [float(r) for r in sys.argv[1:]] or [10.0, 20.0, 40.0]
measured = [(r, *arrivals(r)) for r in radii]
for r, d, out in measured:
    times = ", ".join(f"f = {f:g}: {t * 1e3:.4f} ms" for f, t in out.items())
    print(f"R = {r:g} cm: {d:.2f} cm from the impact; {times}")
for (r1, d1, a1), (r2, d2, a2) in zip(measured, measured[1:]):
    speeds = ", ".join(
        f"f = {f:g}: {(d2 - d1) / (a2[f] - a1[f]):.4g} cm/s" for f in THRESHOLDS if f in a1 and f in a2
    )
    print(f"R = {r1:g} -> {r2:g} cm: {speeds}")
