#!/usr/bin/env bash
# The paper's study on a cluster: one SLURM array task per shard.
#
#   BRITTLE_SHARDS=32 sbatch --array=1-32 examples/slurm_sweep.sh
#
# BRITTLE_SHARDS is the N of --shard K/N, the number of shards of the
# whole plan: it must be given, and be the same for every submission.
# (SLURM_ARRAY_TASK_COUNT counts the tasks of one submission, so it is
# wrong as soon as a task is resubmitted.) sbatch passes the environment on.
#
# Every task runs its deterministic 1/N of the plan into its own folder;
# afterwards merge the run folders and analyse:
#
#   examples/merge_shards.sh study study-shard-*
#   brittle analyze study        # rebuilds runs.csv from the run folders
#
# A task that dies (or a node that fails) is resubmitted alone, with the same
# N: its finished runs are kept, half-written ones discarded and run again,
# and merging again adds what is new:
#
#   BRITTLE_SHARDS=32 sbatch --array=3 examples/slurm_sweep.sh
#   examples/merge_shards.sh study study-shard-3
#
# Each run writes a checkpoint every BRITTLE_CHECKPOINT_EVERY seconds of
# simulated time (default 5e-4): a task killed at its time limit, resubmitted,
# goes on with its runs in flight from their checkpoints, to the same bytes.
#
# BRITTLE_PLAN holds the sweep's plan flags (default: the paper's study),
# e.g. BRITTLE_PLAN="--preset scaling --radii 40". --lean keeps only what
# the analysis reads (~50 kB a run instead of ~2 MB).
#SBATCH --job-name=brittle-sweep
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --mem=2G
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?run with sbatch --array=1-N}"
: "${BRITTLE_SHARDS:?set BRITTLE_SHARDS to the number of shards N (the N of --array=1-N) for every submission}"
BRITTLE="${BRITTLE:-./target/release/brittle}"
PREFIX="${BRITTLE_PREFIX:-study}"
# shellcheck disable=SC2086 # the plan is a list of flags
"$BRITTLE" sweep ${BRITTLE_PLAN:---preset paper} --jobs 1 \
    --shard "${SLURM_ARRAY_TASK_ID}/${BRITTLE_SHARDS}" --lean \
    --checkpoint-every "${BRITTLE_CHECKPOINT_EVERY:-5e-4}" \
    --out "${PREFIX}-shard-${SLURM_ARRAY_TASK_ID}"
