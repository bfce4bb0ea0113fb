#!/usr/bin/env bash
# The cluster path on a real SLURM (issue 22): one node, the daemons started
# here by hand, examples/slurm_sweep.sh submitted as a job array over a tiny
# plan, merged with examples/merge_shards.sh and compared, byte for byte,
# with the same plan swept locally; then one task resubmitted alone and
# merged again, which must change nothing.
#
#   crates/brittle/tests/slurm/run.sh [BRITTLE]     # BRITTLE: the binary (default target/release/brittle)
#
# Needs root and Debian's slurm-wlm and munge (installed here with apt-get
# if missing). Prints "SKIPPED: why" and exits 0 when the machine does not
# allow it (not root, no apt-get, the packages cannot be installed, the
# daemons do not come up); with BRITTLE_REQUIRE_SLURM=1 that is a failure.
# .ci/run calls it after the test suite.
set -euo pipefail
cd "$(dirname "$0")/../../../.."   # the workspace root
root=$PWD
BRITTLE=$(realpath "${1:-target/release/brittle}")

skip() {
    echo "SKIPPED: the SLURM test: $*"
    if [ -n "${BRITTLE_REQUIRE_SLURM:-}" ]; then exit 1; fi
    exit 0
}

[ "$(id -u)" = 0 ] || skip "needs root to start slurmctld, slurmd and munged"
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    command -v apt-get >/dev/null || skip "no slurmctld/munged and no apt-get to install them"
    export DEBIAN_FRONTEND=noninteractive
    { apt-get update -q && apt-get install -y -q slurm-wlm munge; } >/tmp/brittle-slurm-apt.log 2>&1 ||
        skip "apt-get install slurm-wlm munge failed (/tmp/brittle-slurm-apt.log)"
fi

work=$(mktemp -d /tmp/brittle-slurm.XXXXXX)
chmod 755 "$work"   # munged, as its own user, reaches its folder inside
host=$(hostname -s)
cpus=$(nproc)
mem=$(awk '/MemTotal/ {print int($2 / 1024) - 512}' /proc/meminfo)   # MB, for the example's --mem
[ "$mem" -ge 2048 ] || skip "the node has $mem MB, less than the example's --mem=2G"
conf="$work/slurm.conf"
mkdir -p "$work/spool/ctld" "$work/spool/d" "$work/log"
cat >"$conf" <<CONF
ClusterName=brittle-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$work/spool/ctld
SlurmdSpoolDir=$work/spool/d
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$conf"

# The daemons go whatever happens (each waited for: slurmctld writes its
# state as it stops); the folder (logs) stays if the test failed. The exit
# status is the script's, not the clean-up's.
passed=
alive() {
    local s
    s=$(ps -o stat= -p "$1" 2>/dev/null || true)
    [ -n "$s" ] && [ "${s:0:1}" != Z ]
}
stop() {
    kill "$1" 2>/dev/null || true
    for _ in $(seq 50); do alive "$1" || return 0; sleep 0.2; done
    kill -9 "$1" 2>/dev/null || true
}
cleanup() {
    local status=$?
    for p in slurmd slurmctld; do
        if [ -f "$work/$p.pid" ]; then stop "$(cat "$work/$p.pid")"; fi
    done
    if [ -n "${munge_pid:-}" ]; then stop "$munge_pid"; fi
    if [ -n "$passed" ]; then rm -rf "$work" 2>/dev/null || true; else echo "SLURM test folder kept: $work"; fi
    exit "$status"
}
trap cleanup EXIT

# munged as its own user, on a socket of its own (no system munged needed).
mkdir -p "$work/munge"
chown munge: "$work/munge"
[ -s /etc/munge/munge.key ] || skip "no /etc/munge/munge.key"
runuser -u munge -- munged --socket="$work/munge/socket" --pid-file="$work/munge/pid" \
    --log-file="$work/munge/log" --seed-file="$work/munge/seed" ||
    skip "munged did not start ($work/munge/log)"
munge_pid=$(cat "$work/munge/pid")
echo "AuthInfo=socket=$work/munge/socket" >>"$conf"

slurmctld -f "$conf" || skip "slurmctld did not start ($work/log/slurmctld.log)"
slurmd -f "$conf" || skip "slurmd did not start ($work/log/slurmd.log)"
for _ in $(seq 60); do
    sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)$' && break
    sleep 1
done
sinfo -h -o %t | grep -qE '^(idle|mix|alloc)$' || skip "the node did not come up: $(sinfo -h 2>&1 || true)"

plan="--radii 6 --energies 1e7,2e7,3e7 --seeds 2 --set duration=1e-3"
cd "$work"
# The same plan on the cluster (3 shards of 6 runs) and locally.
# --wait returns when the tasks end; timeout bounds a job that never starts.
BRITTLE=$BRITTLE BRITTLE_SHARDS=3 BRITTLE_PLAN=$plan BRITTLE_PREFIX=$work/study \
    timeout 600 sbatch --wait --array=1-3 --output="$work/log/task-%a.out" "$root/examples/slurm_sweep.sh" >/dev/null ||
    { echo "FAILED: the job array did not finish ($work/log)"; exit 1; }
# shellcheck disable=SC2086 # the plan is a list of flags
"$BRITTLE" sweep $plan --lean --jobs 1 --out local >/dev/null 2>&1
"$root/examples/merge_shards.sh" study study-shard-*
"$BRITTLE" analyze study >/dev/null
"$BRITTLE" analyze local >/dev/null
# summary.json without the fields a clock sets (wall_seconds,
# polygon_steps_per_second, the stage_seconds object), keys sorted.
strip_clock() {
    python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
for k in ("wall_seconds", "polygon_steps_per_second", "stage_seconds"):
    d.pop(k, None)
print(json.dumps(d, sort_keys=True))' "$1"
}
# Run folders: byte for byte, but for the wall-clock fields of summary.json.
same_runs() {
    [ "$(ls "$1")" = "$(ls "$2")" ] || return 1
    for r in "$1"/*; do
        n=$(basename "$r")
        [ "$(ls "$r")" = "$(ls "$2/$n")" ] || return 1
        for f in "$r"/*; do
            if [ "$(basename "$f")" = summary.json ]; then
                diff <(strip_clock "$f") <(strip_clock "$2/$n/summary.json") >/dev/null || return 1
            else
                cmp -s "$f" "$2/$n/$(basename "$f")" || return 1
            fi
        done
    done
}
same_runs local/runs study/runs || { echo "FAILED: the merged runs differ from the local sweep's"; exit 1; }
cmp local/runs.csv study/runs.csv || { echo "FAILED: runs.csv differs"; exit 1; }
diff -r local/analysis study/analysis >/dev/null || { echo "FAILED: analysis/ differs"; exit 1; }
[ "$(ls study/runs | grep -c '^R')" = 6 ] || { echo "FAILED: not 6 runs merged"; exit 1; }

# A task resubmitted alone, with the same BRITTLE_SHARDS: it finds its runs
# finished, and merging again keeps the folder as it was.
BRITTLE=$BRITTLE BRITTLE_SHARDS=3 BRITTLE_PLAN=$plan BRITTLE_PREFIX=$work/study \
    timeout 600 sbatch --wait --array=2 --output="$work/log/resubmit-%a.out" "$root/examples/slurm_sweep.sh" >/dev/null ||
    { echo "FAILED: the resubmitted task did not finish ($work/log)"; exit 1; }
grep -q "already finished" "$work/log/resubmit-2.out" || { echo "FAILED: the resubmitted task ran its runs again"; cat "$work/log/resubmit-2.out"; exit 1; }
"$root/examples/merge_shards.sh" study study-shard-2
"$BRITTLE" analyze study >/dev/null
diff -r local/analysis study/analysis >/dev/null || { echo "FAILED: analysis/ differs after the resubmission"; exit 1; }
echo "SLURM: sbatch --array=1-3 over 6 runs, merged: byte-identical to the local sweep; a resubmitted task changed nothing"
passed=1
