#!/usr/bin/env bash
# Time to answer (issue 19): wall time and simulated ms per wall second of
# three cases, at the paper's Δt = 1e-7 s and at time_step = "auto", each
# pair run one right after the other on this machine. Not run by CI
# (≈ 10 minutes on 2 cores at 1e-7, most of it the R = 30 run).
#
#   crates/brittle/benches/time_to_answer.sh [THREADS] [CASE...]   # prints a Markdown table
#
# CASE is default, r30 or r60 (all three without any).
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"   # the workspace root
threads="${1:-2}"
shift || true
want="${*:-default r30 r60}"
(cd "$root" && cargo build --release --quiet)
bin="$root/target/release/brittle"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cases=()
[[ " $want " == *" default "* ]] && cases+=("default run (R = 20, 1.6e8 erg)|")
[[ " $want " == *" r30 "* ]] && cases+=("whole R = 30 run (3.6e8 erg)|--radius 30 --energy 3.6e8")
[[ " $want " == *" r60 "* ]] && cases+=("R = 60, first 5 ms (1.44e9 erg)|--radius 60 --energy 1.44e9 --duration 5e-3")
echo "| case | Δt (s) | steps | simulated (ms) | wall (s) | simulated ms per wall s | polygon-steps/s | speed-up |"
echo "|---|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
    name="${c%%|*}"
    args="${c#*|}"
    base=""
    for step in 1e-7 '"auto"'; do
        out="$work/run"
        rm -rf "$out"
        # shellcheck disable=SC2086
        "$bin" run $args --threads "$threads" --set "time_step=$step" --out "$out" > /dev/null
        row=$(python3 - "$out/summary.json" "$base" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
wall = s["wall_seconds"]
speed = "" if not sys.argv[2] else f"{float(sys.argv[2]) / wall:.1f}×"
print(f"{s['time_step']:.3e}|{s['steps']}|{s['duration'] * 1e3:.2f}|{wall:.1f}|"
      f"{s['duration'] * 1e3 / wall:.3f}|{s['polygon_steps_per_second'] / 1e6:.2f} M|{speed}|{wall}")
EOF
)
        IFS='|' read -r dt steps sim wall rate pss speed raw <<< "$row"
        echo "| $name | $dt | $steps | $sim | $wall | $rate | $pss | $speed |"
        base="$raw"
    done
done
