"""The ring study's table (docs/rings/README.md) from docs/rings/sweep.

    python3 docs/rings/rings.py [SWEEP_DIR]

Per thickness w = R - r_in (cm) and strain rate (1/s): the mean number of
fragments, of fragments of at least two cells (m >= 2 rho h a^2 = 10 g),
and m_max/m_tot over the seeds, each with a 95% bootstrap interval of the
mean (2,000 resamples of the seeds); and tau by maximum likelihood above
x_min = 10 g (two cells) on the fragments pooled over the seeds, with a
bootstrap interval over the seeds (runs resampled, fragments pooled again).
Prints a Markdown table. Standard library only.
"""

import csv
import json
import math
import random
import sys
from pathlib import Path

X_MIN = 10.0  # g: two cells of rho h a^2 = 5 g
RESAMPLES = 2000


def tau_mle(masses: list[float]) -> float:
    tail = [m for m in masses if m >= X_MIN]
    if len(tail) < 30:
        return float("nan")
    return 1.0 + len(tail) / sum(math.log(m / X_MIN) for m in tail)


def interval(values: list, stat, rng: random.Random) -> tuple[float, float]:
    reps = []
    for _ in range(RESAMPLES):
        sample = [values[rng.randrange(len(values))] for _ in values]
        v = stat(sample)
        if math.isfinite(v):
            reps.append(v)
    reps.sort()
    if len(reps) < RESAMPLES // 2:
        return float("nan"), float("nan")
    return reps[int(0.025 * (len(reps) - 1))], reps[int(0.975 * (len(reps) - 1))]


def mean(xs: list[float]) -> float:
    return sum(xs) / len(xs)


def main() -> None:
    sweep = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/rings/sweep")
    plan = (sweep / "plan.toml").read_text()
    inner = float(plan.split("inner_radius = ")[1].split()[0])
    groups: dict[tuple[float, float], list[dict]] = {}
    with open(sweep / "runs.csv") as f:
        for row in csv.DictReader(f):
            if row["status"] != "finished":
                continue
            run = sweep / row["dir"]
            with open(run / "fragments.csv") as g:
                masses = sorted(float(r["mass"]) for r in csv.DictReader(g))
            summary = json.loads((run / "summary.json").read_text())
            groups.setdefault((float(row["radius"]), float(row["control_value"])), []).append(
                {
                    "n": float(row["n_fragments"]),
                    "n2": float(sum(m >= X_MIN for m in masses)),
                    "m1": float(row["m_max"]) / float(row["total_mass"]),
                    # Without the largest (as the moments M_k are): an
                    # unbroken ring is no distribution.
                    "masses": masses[:-1],
                    "error": abs(summary["energy_balance"]["error"]) / float(row["energy"]),
                }
            )
    rng = random.Random(1)
    print(
        "| w = R − r_in (cm) | ε̇ (1/s) | runs | fragments | fragments ≥ 2 cells "
        "| per cm of mid-circumference | per 100 cm² | m_max/m_tot | τ (MLE, m ≥ 10 g, largest excluded) |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for (radius, rate), runs in sorted(groups.items()):
        cells = []
        for key in ("n", "n2", "m1"):
            xs = [r[key] for r in runs]
            lo, hi = interval(xs, mean, rng)
            fmt = "{:.2f}" if key == "m1" else "{:.1f}"
            cells.append(f"{fmt.format(mean(xs))} [{fmt.format(lo)}, {fmt.format(hi)}]")
        pooled = [m for r in runs for m in r["masses"]]
        tau = tau_mle(pooled)
        lo, hi = interval(runs, lambda s: tau_mle([m for r in s for m in r["masses"]]), rng)
        tau_cell = "—" if not math.isfinite(tau) else f"{tau:.2f} [{lo:.2f}, {hi:.2f}]"
        w = radius - inner
        n2 = mean([r["n2"] for r in runs])
        length = 2.0 * math.pi * (inner + 0.5 * w)
        area = math.pi * (radius * radius - inner * inner)
        cells.insert(2, f"{n2 / length:.3f} | {100.0 * n2 / area:.2f}")
        print(f"| {w:g} | {rate:g} | {len(runs)} | {' | '.join(cells)} | {tau_cell} |")
    worst = max(r["error"] for runs in groups.values() for r in runs)
    print(f"\nlargest ledger error of a run: {worst:.1e} E_0")


if __name__ == "__main__":
    main()
