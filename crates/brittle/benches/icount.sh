#!/bin/sh
# Instructions per step of the R = 20 cm paper run, counted by valgrind's
# callgrind: repeatable to a few parts in 10^6 on a loaded or virtualised
# machine, where wall-clock benchmarks move by ±15%. Not run by CI.
#
#   crates/brittle/benches/icount.sh [BINARY] [DURATION_S] [-- extra `brittle run` flags]
#
# BINARY defaults to target/release/brittle (build it first), DURATION_S to
# 1.5e-4 (1,500 steps, the intact and first compressive phase; ~1 min under
# callgrind). Prints the instructions in Simulation::stages (the step, set-up
# and output excluded) per step and per polygon-step, and its largest parts.
set -eu
bin=${1:-target/release/brittle}
dur=${2:-1.5e-4}
[ $# -ge 2 ] && shift 2 || shift $#
[ "${1:-}" = "--" ] && shift
command -v valgrind >/dev/null || { echo "needs valgrind (apt-get install valgrind)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" \
    "$bin" run --threads 1 --duration "$dur" --out "$tmp/run" "$@" >/dev/null 2>&1
steps=$(python3 -c "import json;print(json.load(open('$tmp/run/summary.json'))['steps'])")
polys=$(python3 -c "import json;print(json.load(open('$tmp/run/summary.json'))['n_polygons'])")
callgrind_annotate --inclusive=yes "$tmp/cg.out" 2>/dev/null | python3 -c '
import re, sys
steps, polys = int(sys.argv[1]), int(sys.argv[2])
# Stage names of this build and of builds before the domain decomposition
# (seventh session), so that old binaries can be counted too.
parts = ["Simulation::stages", "contact_forces", "geometry::overlap_with",
         "beam_forces", "gather_forces", "update_world",
         "predict_dofs", "Gear::predict", "correct_dofs", "Gear::correct",
         "Simulation::break_beams"]
best = {}
for line in sys.stdin:
    m = re.match(r"\s*([\d,]+) \(.*?\)\s+(\S+)", line)
    if m:
        for part in parts:
            if m.group(2).endswith("::" + part):
                best[part] = max(best.get(part, 0), int(m.group(1).replace(",", "")))
print(f"{polys} polygons, {steps} steps; instructions (inclusive):")
for part in parts:
    if part in best:
        n = best[part] / steps
        print(f"  {part:28s} {n:12.0f} per step {n / polys:8.0f} per polygon-step")
' "$steps" "$polys"
