"""The lattice's strengths from platen tests (docs/MATERIAL.md): the
Brazilian test of a disc (sigma_t = 2 F / (pi D h)), the uniaxial
compression of a rectangle (sigma_c = F / (H h), and E from the slope) and
its uniaxial tension by grips (sigma_t = F / (H h), and E from the slope
against the static solve's open E of the same specimen, `brittle
material`), over seeds, each at two platen speeds, so that the
quasi-static check (halving the speed changes the strength by less than
its scatter) is read beside the strength itself.

    python examples/platen_tests.py OUT_CSV [SEEDS] [BRITTLE]

Runs `brittle run` for seeds 1..SEEDS (default 10) of each case into
a temporary folder, writes one row per run to OUT_CSV (the summary's
`platens` block) and prints per case the mean with a 95% bootstrap interval
over seeds, and the paired difference between the speeds. BRITTLE is the
binary (default target/release/brittle).
"""

import csv
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

RECTANGLE = ["--set", 'specimen="rectangle"', "--set", "width=20", "--set", "height=10"]
# Each case: its flags and its two platen speeds (cm/s, each platen), the
# default first. Tension is slower: its open lattice carries waves at 1/4
# of the pressed one's speed.
CASES = {
    "brazilian R=20": (["--set", 'specimen="disc"', "--radius", "20"], (10.0, 5.0)),
    "uniaxial 20x10": (RECTANGLE, (10.0, 5.0)),
    "tension 20x10": ([*RECTANGLE, "--set", 'platen_mode="tension"'], (5.0, 2.5)),
}


def bootstrap(values: np.ndarray, rng: np.random.Generator, n: int = 10000) -> tuple[float, float]:
    """95% percentile interval of the mean over `values`' resamples."""
    means = rng.choice(values, size=(n, len(values))).mean(axis=1)
    return float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def main() -> None:
    out = Path(sys.argv[1])
    seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    binary = sys.argv[3] if len(sys.argv) > 3 else "target/release/brittle"
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for case, (args, speeds) in CASES.items():
            for speed in speeds:
                for seed in range(1, seeds + 1):
                    folder = Path(tmp) / f"{case.split()[0]}_{speed}_{seed}"
                    subprocess.run(
                        [binary, "run", "--threads", "1", "--seed", str(seed),
                         "--set", 'loading="platens"', "--set", f"platen_speed={speed}",
                         "--set", "max_duration=0.2", *args, "--out", str(folder)],
                        check=True, stdout=subprocess.DEVNULL,
                    )
                    s = json.loads((folder / "summary.json").read_text())
                    p = s["platens"]
                    rows.append({"case": case, "speed": speed, "seed": seed,
                                 "peak_force": p["peak_force"], "closure_at_peak": p["closure_at_peak"],
                                 "strength": p.get("strength"), "modulus": p.get("modulus"),
                                 "force_imbalance": p["force_imbalance"], "failed": p["failed"],
                                 "n_broken": s["n_broken"], "duration": s["duration"]})
                    print(f"{case} u={speed} seed {seed}: strength {p.get('strength'):.4g} Ba", flush=True)
        # The static open E of the same rectangles, seed by seed.
        static = Path(tmp) / "material.json"
        subprocess.run([binary, "material", *RECTANGLE, "--seeds", str(seeds), "--json", str(static)],
                       check=True, stdout=subprocess.DEVNULL)
        open_e = {m["seed"]: m["open"]["young"] for m in json.loads(static.read_text())["seeds"]}
        for r in rows:
            r["static_open_modulus"] = open_e[r["seed"]] if r["case"].startswith("tension") else None
            r["modulus_ratio"] = (r["modulus"] / r["static_open_modulus"]
                                  if r["static_open_modulus"] and r["modulus"] else None)
    with out.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    rng = np.random.default_rng(1)
    for case, (_, speeds) in CASES.items():
        for key in ("strength", "modulus", "modulus_ratio", "closure_at_peak", "force_imbalance"):
            by_speed = {}
            for speed in speeds:
                v = np.array([r[key] for r in rows if r["case"] == case and r["speed"] == speed
                              and r[key] is not None], dtype=float)
                if len(v) == 0:
                    continue
                by_speed[speed] = v
                lo, hi = bootstrap(v, rng)
                print(f"{case:16s} {key:16s} u = {speed:4g} cm/s: {v.mean():.4g} [{lo:.4g}, {hi:.4g}]"
                      f" (sd {v.std(ddof=1):.3g}, {len(v)} seeds)")
            if len(by_speed) == 2:
                d = by_speed[speeds[1]] - by_speed[speeds[0]]
                lo, hi = bootstrap(d, rng)
                print(f"{'':16s} {'':16s} paired difference (u/2 − u): {d.mean():+.4g} [{lo:+.4g}, {hi:+.4g}]")


if __name__ == "__main__":
    main()
