#!/usr/bin/env bash
# Time to answer, brittle against LAMMPS (BPM package), on a 2D bonded disc of
# ~11,000 elements struck at its edge, one core each: each code's rate
# (element-steps per second), the steps its wave front takes to cross the disc
# (measured from the runs themselves, the same way in both: crossing.py and
# the .lmp's probe), and the wall seconds per crossing, their product. Not run
# by CI: it downloads LAMMPS (~90 MB) from PyPI into a virtual environment and
# builds brittle's wheel into another.
#
#   crates/brittle/benches/peers/run_peers.sh
#
# Environment: LAMMPS_VENV, BRITTLE_VENV (virtual environments, made if
# missing), STEPS (LAMMPS steps timed, 2000). Stop other work first: the
# rates are wall-clock (this machine's noise is 15-40%).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../../../.."   # the workspace root
venv="${LAMMPS_VENV:-/tmp/brittle-lammps-venv}"
bvenv="${BRITTLE_VENV:-/tmp/brittle-py-venv}"
steps="${STEPS:-2000}"
if [ ! -x "$venv/bin/lmp" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet lammps mpich   # the wheel's lmp links libmpi from mpich
fi
(cd "$root" && cargo build --release --quiet)
if ! "$bvenv/bin/python" -c 'import brittle' 2>/dev/null; then
    python3 -m venv "$bvenv"
    "$bvenv/bin/pip" install --quiet maturin numpy
    "$bvenv/bin/maturin" build --quiet --release --manifest-path "$root/crates/brittle-py/Cargo.toml" --out "$bvenv/wheels"
    "$bvenv/bin/pip" install --quiet "$bvenv"/wheels/brittle-*.whl
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
lmp() { (cd "$work" && OMP_NUM_THREADS=1 "$venv/bin/lmp" -in "$here/disc2d_bpm_rotational.lmp" -log none "$@"); }
# The first step at which the probe's speed exceeds f × 0.1 (the projectile's speed).
lmp_crossing() {
    awk -v f="$1" '/Step +c_vfar/ {go = 1; next} /^Loop/ {go = 0}
        go && NF == 2 && $2 > f * 0.1 {print $1; exit}' "$work/probe.out"
}

echo "== LAMMPS bpm/rotational, 1 core, $steps steps at dt = 0.1 (half its blow-up step)"
lmp -var steps "$steps" | tee "$work/lammps.out" | grep -E "^Created [0-9]+ atoms|Loop time|Performance"
lmp_rate=$(grep -oE '[0-9.]+ Matom-step/s' "$work/lammps.out" | grep -oE '^[0-9.]+')
lmp_atoms=$(awk '/^Created [0-9]+ atoms/ {n += $2} END {print n}' "$work/lammps.out")
lmp -var steps 1500 -var probe 1 > "$work/probe.out"
lmp_x3=$(lmp_crossing 1e-3); lmp_x2=$(lmp_crossing 1e-2)
echo "crossing: $lmp_x3 steps (f = 1e-3), $lmp_x2 (f = 1e-2)"

brittle_rate() {   # M polygon-steps/s over the first 3 ms, one thread; extra `run` flags
    "$root/target/release/brittle" run --radius 59 --energy 1.39e9 --duration 3e-3 \
        --threads 1 --out "$work/b" --force "$@" > /dev/null
    python3 -c "import json; d = json.load(open('$work/b/summary.json')); print(d['polygon_steps_per_second'] / 1e6, d['n_polygons'])"
}
declare -A b_rate b_x3 b_x2
for safety in 0.375 1.0; do
    echo "== brittle, 1 thread, R = 59 cm, E_0 = 1.39e9 erg, time_step_safety = $safety"
    read -r rate polygons < <(brittle_rate --set "time_step_safety=$safety")
    "$bvenv/bin/python" "$here/crossing.py" "time_step_safety=$safety" > "$work/crossing.out"
    x3=$(awk '$1 == "0.001" {print $2}' "$work/crossing.out")
    x2=$(awk '$1 == "0.01" {print $2}' "$work/crossing.out")
    b_rate[$safety]=$rate; b_x3[$safety]=$x3; b_x2[$safety]=$x2
    echo "$polygons polygons, $rate M polygon-steps/s; crossing: $x3 steps (f = 1e-3), $x2 (f = 1e-2)"
done

python3 - "$lmp_rate" "$lmp_atoms" "$lmp_x3" "$lmp_x2" "$polygons" \
    "${b_rate[0.375]}" "${b_x3[0.375]}" "${b_x2[0.375]}" "${b_rate[1.0]}" "${b_x3[1.0]}" "${b_x2[1.0]}" <<'PY'
import sys
a = [float(x) for x in sys.argv[1:]]
lmp_rate, atoms, lx3, lx2, polys = a[:5]
lmp = [lx3 * atoms / (lmp_rate * 1e6), lx2 * atoms / (lmp_rate * 1e6)]
print(f"\nLAMMPS: {lmp_rate:.3f} M atom-steps/s, {lmp[0]:.2f} / {lmp[1]:.2f} s per crossing (f = 1e-3 / 1e-2)")
for label, (rate, x3, x2) in (("default, time_step_safety = 0.375 (proven, TIMESTEP §12)", a[5:8]),
                              ("time_step_safety = 1.0 (half its blow-up step, not proven)", a[8:11])):
    b = [x3 * polys / (rate * 1e6), x2 * polys / (rate * 1e6)]
    print(f"brittle {label}: {rate:.3f} M polygon-steps/s, {b[0]:.2f} / {b[1]:.2f} s per crossing;"
          f" brittle / LAMMPS = {b[0] / lmp[0]:.2f} / {b[1] / lmp[1]:.2f} (below 1: brittle faster)")
PY
