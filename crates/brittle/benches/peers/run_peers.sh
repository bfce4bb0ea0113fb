#!/usr/bin/env bash
# Side-by-side speed of brittle and LAMMPS (BPM package) on a 2D bonded disc of
# ~11,000 elements struck at its edge, one core each. Not run by CI: it
# downloads LAMMPS (~90 MB) from PyPI into a virtual environment.
#
#   crates/brittle/benches/peers/run_peers.sh            # prints both rates and their ratio
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../../../.."   # the workspace root
venv="${LAMMPS_VENV:-/tmp/brittle-lammps-venv}"
steps="${STEPS:-2000}"
if [ ! -x "$venv/bin/lmp" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet lammps mpich   # the wheel's lmp links libmpi from mpich
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "== LAMMPS bpm/rotational, 1 core, $steps steps"
(cd "$work" && OMP_NUM_THREADS=1 "$venv/bin/lmp" -in "$here/disc2d_bpm_rotational.lmp" -var steps "$steps" -log none) \
    | tee "$work/lammps.out" | grep -E "^Created [0-9]+ atoms|Loop time|Performance"
lammps=$(grep -oE '[0-9.]+ Matom-step/s' "$work/lammps.out" | grep -oE '^[0-9.]+')

echo "== brittle, 1 thread, $steps steps, R = 59 cm (≈ 11,000 polygons), E_0 scaled from the paper's 1.6e8 erg at R = 20"
(cd "$root" && cargo build --release --quiet)
"$root/target/release/brittle" run --radius 59 --energy 1.39e9 --duration "$(python3 -c "print($steps * 1e-7)")" \
    --threads 1 --out "$work/brittle" > "$work/brittle.out"
grep -E "polygons|wall time" "$work/brittle.out"
brittle=$(python3 -c "import json; print(json.load(open('$work/brittle/summary.json'))['polygon_steps_per_second'] / 1e6)")

python3 - "$lammps" "$brittle" <<'PY'
import sys
lmp, brt = map(float, sys.argv[1:])
print(f"LAMMPS bpm/rotational {lmp:.3f} M particle-steps/s; brittle {brt:.3f} M polygon-steps/s; ratio brittle/LAMMPS = {brt / lmp:.2f}")
PY
