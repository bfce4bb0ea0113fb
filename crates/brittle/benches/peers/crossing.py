"""Steps brittle takes for the wave front to cross the peer disc (R = 59 cm,
11,094 polygons, E_0 = 1.39e9 erg: the paper's specific energy), measured as
disc2d_bpm_rotational.lmp's probe measures LAMMPS's: the first step at which
a polygon within 3 cm (three cell sizes) of the point opposite the impact
moves faster than a fraction f of the projectile's speed, f = 1e-3 and 1e-2.
Stepped from Python in pieces of 10 steps, as LAMMPS prints every 10.

    python crossing.py [key=value ...]     # config keys, e.g. time_step_safety=1.0

Prints one line per threshold: `f step time_ms`. Needs the brittle wheel
(run_peers.sh builds it).
"""

import sys

import numpy as np

import brittle


def value(text: str) -> object:
    try:
        return float(text)
    except ValueError:
        return text


keys = {k: value(v) for k, v in (a.split("=", 1) for a in sys.argv[1:])}
sim = brittle.Simulation(brittle.Config(radius=59.0, energy=1.39e9, **keys), threads=1)
summary = sim.summary()
opposite = -np.array(summary["impact_point"])
v0 = summary["projectile_speed"]
far = np.linalg.norm(sim.positions()[:, :2] - opposite, axis=1) < 3.0
print(f"# {sim.n_polygons} polygons, time_step {sim.dt:.4g} s, {far.sum()} polygons probed")
arrival: dict[float, tuple[int, float]] = {}
while len(arrival) < 2 and sim.time < 1e-2:
    sim.step(10)
    v = sim.velocities()[far, :2]
    fastest = float(np.sqrt((v * v).sum(axis=1)).max())
    for f in (1e-3, 1e-2):
        if f not in arrival and fastest > f * v0:
            arrival[f] = (sim.steps, sim.time)
for f in (1e-3, 1e-2):
    steps, t = arrival.get(f, (-1, float("nan")))
    print(f"{f:g} {steps} {t * 1e3:.4f}")
